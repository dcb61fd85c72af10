#include "shallowbox/edmd/heavy_cluster.hpp"
#include "shallowbox/core/cluster_area.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shallowbox::edmd {

namespace {

// A grid of cells no smaller than the bond distance: bonded grains are in neighbouring cells.
class Grid {
 public:
  Grid(double lx, double ly, double cell, bool periodic)
      : nx_(std::max(1, static_cast<int>(lx / cell))), ny_(std::max(1, static_cast<int>(ly / cell))), lx_(lx), ly_(ly),
        periodic_(periodic), head_(static_cast<std::size_t>(nx_) * ny_, -1) {}
  void insert(int k, double x, double y) {
    const std::size_t c = index(x, y);
    if (next_.size() <= static_cast<std::size_t>(k)) next_.resize(static_cast<std::size_t>(k) + 1, -1);
    next_[static_cast<std::size_t>(k)] = head_[c];
    head_[c] = k;
  }
  // f(m) for every grain m in the 3x3 cells around (x, y), each cell once.
  template <class F>
  void around(double x, double y, F&& f) const {
    const int i = cx(x), j = cy(y);
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        int ii = i + di, jj = j + dj;
        if (periodic_) {
          if ((nx_ < 3 && di != 0) || (ny_ < 3 && dj != 0)) continue;  // a tiny grid would visit cells twice
          ii = (ii + nx_) % nx_, jj = (jj + ny_) % ny_;
        } else if (ii < 0 || jj < 0 || ii >= nx_ || jj >= ny_) {
          continue;
        }
        for (int m = head_[static_cast<std::size_t>(jj) * nx_ + ii]; m >= 0; m = next_[static_cast<std::size_t>(m)]) f(m);
      }
  }

 private:
  int cx(double x) const { return std::clamp(static_cast<int>(std::floor(x / lx_ * nx_)), 0, nx_ - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>(std::floor(y / ly_ * ny_)), 0, ny_ - 1); }
  std::size_t index(double x, double y) const { return static_cast<std::size_t>(cy(y)) * nx_ + cx(x); }
  int nx_, ny_;
  double lx_, ly_;
  bool periodic_;
  std::vector<int> head_, next_;
};

}  // namespace

HeavyCluster largest_heavy_cluster(const std::vector<Eigen::Vector3d>& position, const std::vector<std::uint8_t>& role,
                                   double length_x, double length_y, bool periodic, const HeavyClusterOptions& options) {
  const int n = static_cast<int>(position.size());
  const double bond2 = options.bond_distance * options.bond_distance;
  // Horizontal separation of k from m (minimum image with periodic sides).
  auto separation = [&](int k, int m) {
    double dx = position[k].x() - position[m].x(), dy = position[k].y() - position[m].y();
    if (periodic) dx -= length_x * std::round(dx / length_x), dy -= length_y * std::round(dy / length_y);
    return Eigen::Vector2d(dx, dy);
  };
  Grid heavy(length_x, length_y, options.bond_distance, periodic);
  for (int k = 0; k < n; ++k)
    if (role[k] == 1) heavy.insert(k, position[k].x(), position[k].y());

  // Connected components by breadth-first search, unwrapping positions as grains are reached.
  std::vector<int> label(static_cast<std::size_t>(n), -1), queue;
  std::vector<Eigen::Vector2d> unwrapped(static_cast<std::size_t>(n));
  int best_label = -1;
  std::size_t best_size = 0;
  std::vector<int> best_members, members;
  for (int seed = 0, next_label = 0; seed < n; ++seed) {
    if (role[seed] != 1 || label[seed] >= 0) continue;
    members.clear();
    queue.assign(1, seed);
    label[seed] = next_label;
    unwrapped[seed] = position[seed].head<2>();
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int k = queue[q];
      members.push_back(k);
      heavy.around(position[k].x(), position[k].y(), [&](int m) {
        if (label[m] >= 0) return;
        const Eigen::Vector2d d = separation(m, k);
        if (d.squaredNorm() >= bond2) return;
        label[m] = next_label;
        unwrapped[m] = unwrapped[k] + d;
        queue.push_back(m);
      });
    }
    if (members.size() > best_size) best_size = members.size(), best_label = next_label, best_members = members;
    ++next_label;
  }
  HeavyCluster c;
  if (best_label < 0) return c;
  c.size = static_cast<std::int64_t>(best_size);

  std::vector<Eigen::Vector2d> centres;
  centres.reserve(best_members.size());
  Eigen::Vector2d lo = unwrapped[best_members[0]], hi = lo, sum = Eigen::Vector2d::Zero();
  for (int k : best_members) {
    centres.push_back(unwrapped[k]);
    lo = lo.cwiseMin(unwrapped[k]), hi = hi.cwiseMax(unwrapped[k]);
    sum += unwrapped[k];
  }
  const bool wraps = periodic && (hi.x() - lo.x() > length_x - options.bond_distance ||
                                  hi.y() - lo.y() > length_y - options.bond_distance);
  // A cluster round the periodic box fills it: its area is the box's.
  c.area_fraction = wraps ? static_cast<double>(best_size) * std::acos(-1.0) * 0.25 / (length_x * length_y)
                          : dilated_hull_area_fraction(centres, best_size);
  const Eigen::Vector2d centre = sum / static_cast<double>(best_size);
  c.centre_offset = wraps ? std::numeric_limits<double>::quiet_NaN()
                          : [&] {
                              Eigen::Vector2d d = centre - Eigen::Vector2d(0.5 * length_x, 0.5 * length_y);
                              if (periodic) d.x() -= length_x * std::round(d.x() / length_x), d.y() -= length_y * std::round(d.y() / length_y);
                              return d.norm();
                            }();

  // Light grains with enough of the cluster's heavy grains around them.
  for (int k = 0; k < n; ++k) {
    if (role[k] != 2) continue;
    int around = 0;
    heavy.around(position[k].x(), position[k].y(), [&](int m) {
      if (label[m] == best_label && separation(k, m).squaredNorm() < bond2) ++around;
    });
    if (around >= options.trapped_neighbours) ++c.light_inside;
  }
  return c;
}

}  // namespace shallowbox::edmd
