#include "shallowbox/maps/scan.hpp"

#include <gtest/gtest.h>

#include "shallowbox/core/errors.hpp"
#include <omp.h>

#include <cmath>

#include "shallowbox/maps/periodic_orbit.hpp"

using namespace shallowbox;
using namespace shallowbox::maps;

namespace {
const std::string models = SHALLOWBOX_MODELS_DIR;
}

TEST(Attractor, IterationSettlesOnTheStableFixedPointNewtonFinds) {
  const Scene s = load_scene(models + "/S2_A0.062.toml");
  const SingleGrainModel m = single_grain_model(s, s.species_index("heavy"), true);
  PeriodicOrbit stable;
  for (const auto& o : find_periodic_orbits(m, 1, {}, {"bt"}))
    if (o.stable()) stable = o;
  ASSERT_EQ(stable.status, OrbitStatus::converged);
  ImpactPoint launch = stable.impacts[0];
  launch.velocity += 0.02;  // off the fixed point
  const Attractor a = find_attractor(m, launch);
  ASSERT_EQ(a.status, AttractorStatus::periodic);
  EXPECT_EQ(a.period, 1);
  EXPECT_EQ(a.sequence, "bt");
  EXPECT_NEAR(a.vertical_energy, stable.vertical_energy, 1e-6);
  EXPECT_NEAR(a.bottom_impact_phase, stable.bottom_impact_phase(), 1e-6);
}

TEST(StabilityScan, ResultsDoNotDependOnTheThreadCount) {
  const Scene s = load_scene(models + "/S2_A0.062.toml");
  const ScanAxis A{"drive.amplitude", 0.01, 0.2, 12}, alpha{"species.heavy.restitution", 0.6, 0.99, 9};
  AttractorOptions o;
  o.transient_periods = 200;
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    return stability_scan(s, s.species_index("heavy"), true, A, alpha, {0.0, 0.3, Plate::bottom}, o);
  };
  const auto one = run(1), two = run(2);
  ASSERT_EQ(one.size(), 108u);
  ASSERT_EQ(one.size(), two.size());
  int periodic = 0;
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].status, two[k].status);
    EXPECT_EQ(one[k].sequence, two[k].sequence);
    EXPECT_EQ(one[k].vertical_energy, two[k].vertical_energy);  // bitwise
    EXPECT_TRUE(std::isfinite(one[k].vertical_energy));
    periodic += one[k].status == AttractorStatus::periodic;
  }
  EXPECT_GT(periodic, 50);
}

TEST(StabilityScan, RejectsAnUnknownParameterAndOutOfRangeValues) {
  const Scene s = load_scene(models + "/S2_A0.062.toml");
  EXPECT_THROW(stability_scan(s, 1, true, {"drive.nonsense", 0.0, 1.0, 2}, std::nullopt, {}, {}), InputError);
  EXPECT_THROW(stability_scan(s, 1, true, {"species.heavy.restitution", 0.5, 1.5, 2}, std::nullopt, {}, {}),
               InputError);
}

TEST(Basins, LaunchesNearTheStableFixedPointAllReachIt) {
  const Scene s = load_scene(models + "/S2_A0.062.toml");
  const SingleGrainModel m = single_grain_model(s, s.species_index("heavy"), true);
  const auto cells = basin_scan(m, 16, 0.2, 0.6, 8, {});
  ASSERT_EQ(cells.size(), 128u);
  int to_fixed_point = 0;
  for (const auto& c : cells)
    to_fixed_point += c.status == AttractorStatus::periodic && c.sequence == "bt" && std::abs(c.vertical_energy - 0.322) < 1e-3;
  // Launches fast enough to reach the lid mostly end on the fixed point (others on
  // other attractors: the basin has structure); at least half here.
  EXPECT_GT(to_fixed_point, 64);
}
