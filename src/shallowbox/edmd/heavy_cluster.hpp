#pragma once
// The largest cluster of heavy grains in a configuration, seen from above: what the paper's
// explanation of regular bursts is about (one cluster, dense, few light grains inside).
//
// Two heavy grains are bonded when their horizontal centre distance is below
// `bond_distance` (default 1.3 sigma: between the first neighbour shell of a dense packing of
// the projected discs, at 1.0-1.1 sigma, and the second, at sqrt(3) sigma; the same
// like-neighbour distance as the segregation index).  The largest connected set of bonded
// heavy grains is "the cluster".  Its area is the area of the convex hull of its centres
// dilated by sigma/2 (Steiner: A_hull + P_hull sigma/2 + pi sigma^2/4), so a hexagonal
// disc-shaped cluster has area fraction ~0.8-0.9 and a loose or elongated one much less.
// A light grain is trapped in the cluster when at least `trapped_neighbours` (default 4) of
// the cluster's heavy grains are within the bond distance of it: an impurity surrounded by
// heavy grains (at the cluster's edge a light grain has 2-3 such neighbours).
// With periodic sides, distances are minimum images and the cluster is unwrapped as it is
// found; a cluster that wraps around the box has the box's area and no centre.
//
// Units: sigma.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace shallowbox::edmd {

struct HeavyClusterOptions {
  double bond_distance = 1.3;  // sigma
  int trapped_neighbours = 4;
};

struct HeavyCluster {
  std::int64_t size = 0;          // heavy grains in the largest cluster
  double area_fraction = 0;       // size * pi/4 over its dilated hull area; 0 without heavy grains
  double centre_offset = 0;       // horizontal distance of its centre of mass from the box centre; NaN if it wraps
  std::int64_t light_inside = 0;  // light grains trapped in it
};

// role[k]: 1 heavy, 2 light, 0 neither (another species).
HeavyCluster largest_heavy_cluster(const std::vector<Eigen::Vector3d>& position, const std::vector<std::uint8_t>& role,
                                   double length_x, double length_y, bool periodic, const HeavyClusterOptions& options = {});

}  // namespace shallowbox::edmd
