#pragma once
// The area fraction of a cluster of grains of diameter sigma = 1, as the simulator's cluster
// diagnostics measure it (docs/cluster.md) and the lattice model reports it (docs/lattice.md):
// `grains` discs of area pi/4 over the convex hull of the centres dilated by a radius 1/2,
// hull area + perimeter/2 + pi/4.  One formula for both tiers, so their densities compare.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace shallowbox {

// 0 without centres.
double dilated_hull_area_fraction(const std::vector<Eigen::Vector2d>& centres, std::size_t grains);

}  // namespace shallowbox
