#include "shallowbox/edmd/heavy_cluster.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace shallowbox::edmd {
namespace {

constexpr double pi = 3.14159265358979323846;

// Heavy grains on a hexagonal patch of `rings` rings around (cx, cy), pitch a.
void hex_patch(std::vector<Eigen::Vector3d>& r, std::vector<std::uint8_t>& role, double cx, double cy, int rings, double a) {
  for (int i = -rings; i <= rings; ++i)
    for (int j = -rings; j <= rings; ++j) {
      if (std::abs(i + j) > rings) continue;
      r.emplace_back(cx + a * (i + 0.5 * j), cy + a * (std::sqrt(3.0) / 2.0) * j, 0.5);
      role.push_back(1);
    }
}

TEST(HeavyCluster, AHexagonalDiscIsOneDenseCentredCluster) {
  std::vector<Eigen::Vector3d> r;
  std::vector<std::uint8_t> role;
  hex_patch(r, role, 16.5, 16.5, 7, 1.0);  // 169 grains, touching
  const HeavyCluster c = largest_heavy_cluster(r, role, 33, 33, false);
  EXPECT_EQ(c.size, 169);
  EXPECT_NEAR(c.centre_offset, 0.0, 1e-12);
  // 169 discs of pi/4 in a hexagon of side 7 dilated by 1/2: (3 sqrt3/2) 49 + 42/2 + pi/4.
  const double hull = 1.5 * std::sqrt(3.0) * 49 + 42 * 0.5 + pi / 4;
  EXPECT_NEAR(c.area_fraction, 169 * pi / 4 / hull, 1e-9);
  EXPECT_GT(c.area_fraction, 0.8);
  EXPECT_EQ(c.light_inside, 0);
  // The same grains 1.2 sigma apart are still bonded (< 1.3) but less dense; 1.4 apart they are not.
  std::vector<Eigen::Vector3d> loose;
  std::vector<std::uint8_t> loose_role;
  hex_patch(loose, loose_role, 16.5, 16.5, 7, 1.2);
  const HeavyCluster l = largest_heavy_cluster(loose, loose_role, 33, 33, false);
  EXPECT_EQ(l.size, 169);
  EXPECT_LT(l.area_fraction, c.area_fraction / 1.3);
  loose.clear(), loose_role.clear();
  hex_patch(loose, loose_role, 16.5, 16.5, 7, 1.4);
  EXPECT_EQ(largest_heavy_cluster(loose, loose_role, 33, 33, false).size, 1);
}

TEST(HeavyCluster, TheLargestOfTwoClustersIsReportedWithItsOwnCentre) {
  std::vector<Eigen::Vector3d> r;
  std::vector<std::uint8_t> role;
  hex_patch(r, role, 8, 8, 2, 1.05);    // 19 grains
  hex_patch(r, role, 22, 20, 3, 1.05);  // 37 grains
  const HeavyCluster c = largest_heavy_cluster(r, role, 33, 33, false);
  EXPECT_EQ(c.size, 37);
  EXPECT_NEAR(c.centre_offset, std::hypot(22 - 16.5, 20 - 16.5), 1e-9);
}

TEST(HeavyCluster, LightGrainsCountAsInsideOnlyWhenSurroundedByTheCluster) {
  std::vector<Eigen::Vector3d> r;
  std::vector<std::uint8_t> role;
  hex_patch(r, role, 16.5, 16.5, 4, 1.05);
  // A vacancy at the centre filled by a light grain (6 heavy neighbours): trapped.
  for (std::size_t k = 0; k < r.size(); ++k)
    if ((r[k] - Eigen::Vector3d(16.5, 16.5, 0.5)).norm() < 1e-9) role[k] = 2;
  // A light grain just outside an edge (2 heavy neighbours): not trapped.
  r.emplace_back(16.5 + 1.05 * 4.5, 16.5 + 1.05 * std::sqrt(3.0) / 2.0, 0.5);
  role.push_back(2);
  const HeavyCluster c = largest_heavy_cluster(r, role, 33, 33, false);
  EXPECT_EQ(c.size, 60);
  EXPECT_EQ(c.light_inside, 1);
}

TEST(HeavyCluster, PeriodicSidesJoinAClusterAcrossTheBoundaryAndMeasureItWhole) {
  std::vector<Eigen::Vector3d> r, wrapped;
  std::vector<std::uint8_t> role;
  hex_patch(r, role, 20, 20, 3, 1.05);
  const HeavyCluster whole = largest_heavy_cluster(r, role, 40, 40, true);
  // The same patch moved so that it straddles the corner x = y = 0.
  for (const auto& p : r) {
    Eigen::Vector3d q = p - Eigen::Vector3d(20, 20, 0);
    q.x() -= 40 * std::floor(q.x() / 40), q.y() -= 40 * std::floor(q.y() / 40);
    wrapped.push_back(q);
  }
  const HeavyCluster split = largest_heavy_cluster(wrapped, role, 40, 40, true);
  EXPECT_EQ(split.size, whole.size);
  EXPECT_NEAR(split.area_fraction, whole.area_fraction, 1e-9);
  EXPECT_NEAR(split.centre_offset, std::hypot(20.0, 20.0), 1e-9);
  EXPECT_NEAR(whole.centre_offset, 0.0, 1e-9);
  // Without periodic sides the split patch is four clusters.
  EXPECT_LT(largest_heavy_cluster(wrapped, role, 40, 40, false).size, whole.size);
}

TEST(HeavyCluster, AClusterThatWrapsAroundTheBoxHasTheBoxAreaAndNoCentre) {
  std::vector<Eigen::Vector3d> r;
  std::vector<std::uint8_t> role;
  for (int k = 0; k < 10; ++k) r.emplace_back(0.5 + k, 5.0, 0.5), role.push_back(1);  // a row around a 10-wide box
  const HeavyCluster c = largest_heavy_cluster(r, role, 10, 10, true);
  EXPECT_EQ(c.size, 10);
  EXPECT_TRUE(std::isnan(c.centre_offset));
  EXPECT_NEAR(c.area_fraction, 10 * pi / 4 / 100, 1e-12);
}

TEST(HeavyCluster, NoHeavyGrainsNoCluster) {
  const std::vector<Eigen::Vector3d> r = {{1, 1, 0.5}, {2, 1, 0.5}};
  const HeavyCluster c = largest_heavy_cluster(r, {2, 2}, 10, 10, false);
  EXPECT_EQ(c.size, 0);
  EXPECT_EQ(c.light_inside, 0);
  EXPECT_EQ(c.area_fraction, 0.0);
}

}  // namespace
}  // namespace shallowbox::edmd
