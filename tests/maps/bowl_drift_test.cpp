#include "shallowbox/maps/bowl_drift.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "shallowbox/edmd/shallow_box.hpp"

using namespace shallowbox;

namespace {

Scene s2_with_heavy_beta0(double beta0) {
  return load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"species.heavy.tangential_restitution=" + std::to_string(beta0)});
}

maps::BowlDrift theory(const Scene& s) {
  const int h = s.heavy_species();
  const auto fp = maps::stable_fixed_point(s, h, s.drive.gravity);
  EXPECT_TRUE(fp.has_value());
  return maps::bowl_drift(maps::single_grain_model(s, h, s.drive.gravity), *fp, s.box.bowl().curvature);
}

// The rate of dr/dt = -K r of one heavy grain in the simulator's bowl: least squares on
// ln r after it has settled on its fixed point (its vertical motion) for `settle` periods.
double simulated_rate(const Scene& s, double r0, int settle, int periods) {
  edmd::Grain g;
  g.species = s.heavy_species();
  const BowlShape bowl = s.box.bowl();
  g.position = Vec3(bowl.centre_x + r0, bowl.centre_y, 0.9);
  edmd::ShallowBox<BiparabolicDrive> box(s, {g});
  box.run_periods(settle);
  double st = 0, sy = 0, stt = 0, sty = 0;
  const int samples = 50;
  for (int k = 0; k < samples; ++k) {
    box.run_periods(periods / samples);
    const Vec3& p = box.grains()[0].position;
    const double t = static_cast<double>((k + 1) * (periods / samples)), y = std::log(std::hypot(p.x() - bowl.centre_x, p.y() - bowl.centre_y));
    st += t, sy += y, stt += t * t, sty += t * y;
  }
  return -(samples * sty - st * sy) / (samples * stt - st * st);
}

}  // namespace

TEST(BowlDrift, TheLinearTheoryGivesTheLoneGrainsDriftInTheSimulatorsBowl) {
  // beta0 = -0.5 (e-folding ~800 T) and 0 (~2300 T), the bundled bowl.
  for (double beta0 : {-0.5, 0.0}) {
    const Scene s = s2_with_heavy_beta0(beta0);
    const maps::BowlDrift d = theory(s);
    ASSERT_TRUE(d.ok) << d.message;
    const double measured = simulated_rate(s, 12.0, 300, beta0 < 0 ? 1500 : 3000);
    EXPECT_NEAR(d.rate / measured, 1.0, 0.05) << "beta0 " << beta0 << ": theory " << d.rate << " /T, simulator " << measured;
  }
}

TEST(BowlDrift, TangentialRestitutionNearOneLetsTheGrainRockInsteadOfDrift) {
  // beta0 = 0.94: the velocity after the lid has the opposite sign of the one after the
  // bottom, and the mean drift is a few percent of what beta0 = 0 gives.
  const maps::BowlDrift springy = theory(s2_with_heavy_beta0(0.94)), sticky = theory(s2_with_heavy_beta0(0.0));
  ASSERT_TRUE(springy.ok && sticky.ok);
  EXPECT_LT(springy.after_bottom_per_slope * springy.after_lid_per_slope, 0.0);
  EXPECT_GT(sticky.after_bottom_per_slope * sticky.after_lid_per_slope, 0.0);
  EXPECT_LT(springy.rate, 0.05 * sticky.rate);
  // Down to beta0 = -0.9 the drift only speeds up.
  double previous = 0;
  for (double beta0 : {0.94, 0.5, 0.0, -0.5, -0.9}) {
    const maps::BowlDrift d = theory(s2_with_heavy_beta0(beta0));
    EXPECT_GT(d.rate, previous) << beta0;
    previous = d.rate;
  }
}

TEST(BowlDrift, TheRateIsProportionalToTheCurvatureAndZeroWithoutABowl) {
  const Scene s = s2_with_heavy_beta0(0.3);
  const int h = s.heavy_species();
  const auto fp = maps::stable_fixed_point(s, h, true);
  const auto m = maps::single_grain_model(s, h, true);
  const double c = s.box.bowl().curvature;
  EXPECT_NEAR(maps::bowl_drift(m, *fp, 3 * c).rate, 3 * maps::bowl_drift(m, *fp, c).rate, 1e-15);
  EXPECT_EQ(maps::bowl_drift(m, *fp, 0.0).rate, 0.0);
}

TEST(BowlDrift, ASmoothGrainHasNoSteadyDrift) {
  Scene s = s2_with_heavy_beta0(0.3);
  s.species[static_cast<std::size_t>(s.heavy_species())].coefficients.static_friction = 0.0;
  s.species[static_cast<std::size_t>(s.heavy_species())].coefficients.dynamic_friction = 0.0;
  const int h = s.heavy_species();
  const auto m = maps::single_grain_model(s, h, true);
  // Not "stable" (its transverse multipliers are 1), but its vertical fixed point exists.
  const auto orbits = maps::find_periodic_orbits(m, 1, maps::orbit_options(s), {"bt"});
  ASSERT_FALSE(orbits.empty());
  const maps::BowlDrift d = maps::bowl_drift(m, orbits.front(), s.box.bowl().curvature);
  EXPECT_FALSE(d.ok);
  EXPECT_NE(d.message.find("smooth"), std::string::npos);
}
