#include "shallowbox/edmd/periodic_hard_spheres.hpp"

#include <gtest/gtest.h>

#include "shallowbox/core/errors.hpp"

#include <cmath>
#include <random>

using namespace shallowbox;
using namespace shallowbox::edmd;

TEST(PeriodicHardSpheres, ElasticGasConservesEnergyOverAMillionCollisionsAndMomentumExactly) {
  const GasState g = lattice_gas(16, 0.2, 1);
  PeriodicHardSpheres gas(g.box, g.positions, g.velocities);
  const double e0 = gas.kinetic_energy();
  ASSERT_LT(gas.momentum().norm(), 1e-12);
  gas.run_collisions(1000000);
  EXPECT_EQ(gas.collisions(), 1000000);
  EXPECT_LT(std::abs(gas.kinetic_energy() - e0) / e0, 1e-9);
  EXPECT_LT(gas.momentum().norm(), 1e-9);  // rounding only: every impulse is +J on one, -J on the other
  EXPECT_EQ(gas.overlaps(), 0);
}

TEST(PeriodicHardSpheres, CollisionRateAtPackingFractionPointTwoMatchesEnskogWithinTwoPercent) {
  // For hard spheres in equilibrium the collision frequency is exactly 4 n g(sigma)
  // sqrt(pi kT/m); Carnahan-Starling's g(sigma) is the only approximation.
  const GasState g = lattice_gas(16, 0.2, 2);
  PeriodicHardSpheres gas(g.box, g.positions, g.velocities);
  const double n = static_cast<double>(gas.size());
  gas.run_collisions(static_cast<std::int64_t>(30 * n));  // melt the lattice
  const double t0 = gas.time();
  const std::int64_t c0 = gas.collisions();
  gas.run_collisions(800000);
  const double rate = 2.0 * static_cast<double>(gas.collisions() - c0) / (n * (gas.time() - t0));
  const double enskog = enskog_collision_frequency(0.2);
  EXPECT_NEAR(rate / enskog, 1.0, 0.02) << "rate " << rate << " Enskog " << enskog;
  // The mean free time in sigma sqrt(m/kT) is its inverse.
  EXPECT_NEAR(1.0 / rate, 1.0 / enskog, 0.02 / enskog);
}

TEST(PeriodicHardSpheres, SameSeedGivesTheSameRunBitwise) {
  auto run = [] {
    const GasState g = lattice_gas(8, 0.3, 7);
    PeriodicHardSpheres gas(g.box, g.positions, g.velocities);
    gas.run_collisions(100000);
    return std::make_pair(gas.positions(), gas.time());
  };
  const auto a = run(), b = run();
  EXPECT_EQ(a.second, b.second);
  ASSERT_EQ(a.first.size(), b.first.size());
  for (std::size_t i = 0; i < a.first.size(); ++i) ASSERT_EQ(a.first[i], b.first[i]) << i;
}

TEST(PeriodicHardSpheres, InelasticGasCoolsAndNeverOverlaps) {
  const GasState g = lattice_gas(8, 0.2, 3);
  PeriodicHardSpheres gas(g.box, g.positions, g.velocities, 0.9);
  double e = gas.kinetic_energy();
  for (int k = 0; k < 20; ++k) {
    gas.run_collisions(1000);
    const double now = gas.kinetic_energy();
    EXPECT_LT(now, e);
    e = now;
  }
  EXPECT_EQ(gas.overlaps(), 0);
}

TEST(PeriodicHardSpheres, RunUntilStopsAtTheRequestedTime) {
  const GasState g = lattice_gas(6, 0.2, 4);
  PeriodicHardSpheres gas(g.box, g.positions, g.velocities);
  gas.run_until(2.5);
  EXPECT_EQ(gas.time(), 2.5);
  EXPECT_GT(gas.collisions(), 0);
  EXPECT_EQ(gas.overlaps(), 0);
}

TEST(PeriodicHardSpheres, RejectsBoxesTooSmallAndOverlappingStarts) {
  const std::vector<Vec3> one{Vec3(1, 1, 1)}, still{Vec3::Zero()};
  EXPECT_THROW(PeriodicHardSpheres(Eigen::Vector3d(2.5, 5, 5), one, still), shallowbox::InputError);
  const std::vector<Vec3> two{Vec3(1, 1, 1), Vec3(1.5, 1, 1)}, both{Vec3::Zero(), Vec3::Zero()};
  EXPECT_THROW(PeriodicHardSpheres(Eigen::Vector3d(5, 5, 5), two, both), shallowbox::InputError);
  EXPECT_THROW(lattice_gas(4, 0.6, 1), shallowbox::InputError);  // above simple-cubic packing
}

TEST(PeriodicHardSpheres, CellsHoldingMoreThanTheirInlineSlotsStayConsistent) {
  // A cell keeps three spheres inline and the rest in a spill array.  Eight spheres at the
  // corners of a cube of side 1.05 all start in one cell (side 1.1): five spill, and as they
  // fly apart, collide and come back, spheres leave and enter cells through both paths.
  const Eigen::Vector3d box(4.4, 4.4, 4.4);
  std::vector<Vec3> r, v;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int c = 0; c < 8; ++c) {
    r.emplace_back(0.02 + 1.05 * (c & 1), 0.02 + 1.05 * ((c >> 1) & 1), 0.02 + 1.05 * ((c >> 2) & 1));
    v.emplace_back(gauss(rng), gauss(rng), gauss(rng));
  }
  PeriodicHardSpheres gas(box, r, v);
  const double e0 = gas.kinetic_energy();
  const Vec3 p0 = gas.momentum();
  for (int k = 0; k < 200; ++k) {
    gas.run_until(0.05 * (k + 1));
    ASSERT_EQ(gas.overlaps(), 0) << "at t = " << gas.time();
  }
  gas.run_collisions(20000);
  EXPECT_EQ(gas.overlaps(), 0);
  EXPECT_GT(gas.collisions(), 20000);
  EXPECT_LT(std::abs(gas.kinetic_energy() - e0) / e0, 1e-11);
  EXPECT_LT((gas.momentum() - p0).norm(), 1e-11);
}

TEST(PeriodicHardSpheres, DenseGasStaysExact) {
  // Packing fraction 0.5, near freezing: a cell (side ~1 sigma) holds one sphere on average.
  const GasState g = lattice_gas(10, 0.5, 5);
  PeriodicHardSpheres gas(g.box, g.positions, g.velocities);
  const double e0 = gas.kinetic_energy();
  gas.run_collisions(200000);
  EXPECT_EQ(gas.collisions(), 200000);
  EXPECT_LT(std::abs(gas.kinetic_energy() - e0) / e0, 1e-10);
  EXPECT_LT(gas.momentum().norm(), 1e-10);
  EXPECT_EQ(gas.overlaps(), 0);
}
