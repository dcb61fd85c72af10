#include "shallowbox/core/cluster_area.hpp"

#include <gtest/gtest.h>

#include <cmath>

using shallowbox::dilated_hull_area_fraction;

namespace {
const double pi = std::acos(-1.0), disc = pi / 4;
}

// The dilated hull of two centres a distance d apart is a stadium: a d x 1 rectangle and two
// half discs.  Of one centre, the disc itself.
TEST(ClusterArea, TwoGrainsFillTheirStadiumAndOneItsDisc) {
  EXPECT_NEAR(dilated_hull_area_fraction({{0, 0}}, 1), 1.0, 1e-12);
  for (double d : {1.0, 2.5})
    EXPECT_NEAR(dilated_hull_area_fraction({{0, 0}, {d, 0}}, 2), 2 * disc / (d + disc), 1e-12) << d;
  EXPECT_EQ(dilated_hull_area_fraction({}, 0), 0.0);
}

// Seven grains close-packed, a centre and its six neighbours: the hull is a unit hexagon (area
// 3 sqrt(3)/2, perimeter 6), dilated by 1/2; interior points and their order do not matter.
TEST(ClusterArea, AClosePackedHexagonOfSevenIsItsDilatedHexagon) {
  std::vector<Eigen::Vector2d> c = {{0, 0}};
  for (int k = 5; k >= 0; --k) c.emplace_back(std::cos(k * pi / 3), std::sin(k * pi / 3));
  const double expected = 7 * disc / (1.5 * std::sqrt(3.0) + 3.0 + disc);
  EXPECT_NEAR(dilated_hull_area_fraction(c, 7), expected, 1e-12);
  c.emplace_back(0.2, -0.1);  // one more inside: the area is the same, the count says how many
  EXPECT_NEAR(dilated_hull_area_fraction(c, 8), expected * 8 / 7, 1e-12);
}
