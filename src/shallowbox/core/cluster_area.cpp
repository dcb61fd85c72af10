#include "shallowbox/core/cluster_area.hpp"

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_point.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>

namespace shallowbox {

double dilated_hull_area_fraction(const std::vector<Eigen::Vector2d>& centres, std::size_t grains) {
  namespace bg = boost::geometry;
  using Point = bg::model::d2::point_xy<double>;
  if (centres.empty()) return 0.0;
  bg::model::multi_point<Point> points;
  for (const auto& c : centres) bg::append(points, Point(c.x(), c.y()));
  bg::model::polygon<Point> hull;
  bg::convex_hull(points, hull);
  const double r = 0.5, disc = std::acos(-1.0) * r * r;
  const double area = std::abs(static_cast<double>(bg::area(hull))) + static_cast<double>(bg::perimeter(hull)) * r + disc;
  return static_cast<double>(grains) * disc / area;
}

}  // namespace shallowbox
