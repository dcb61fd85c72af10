#include "shallowbox/edmd/shallow_box.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shallowbox/maps/closed_form.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"

using namespace shallowbox;
using namespace shallowbox::edmd;

namespace {

// S2 with periodic sides and a flat bottom (what the engine handles so far).
Scene s2_periodic(const std::string& waveform, double side = 33.0) {
  return load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml",
                    {"box.boundaries=periodic", "box.bottom=flat", "drive.waveform=" + waveform,
                     "box.length_x=" + std::to_string(side)});
}

template <class Drive>
void expect_single_grain_settles_on_the_fixed_point(const std::string& waveform) {
  const Scene s = s2_periodic(waveform);
  const int heavy = s.species_index("heavy");
  // The maps tier's stable bottom-lid orbit with gravity.
  maps::PeriodicOrbit fixed;
  for (const auto& o : maps::find_periodic_orbits(maps::single_grain_model(s, heavy, true), 1, {}, {"bt"}))
    if (o.stable()) fixed = o;
  ASSERT_EQ(fixed.status, maps::OrbitStatus::converged);
  // One heavy grain, launched off the fixed point.
  Grain g;
  g.species = heavy;
  g.position = Vec3(5.0, 5.0, 0.8);
  g.velocity = Vec3(0.01, 0.0, 0.3);
  ShallowBox<Drive> box(s, {g});
  PlateImpactRecord last_bottom;
  box.on_plate_impact = [&](const PlateImpactRecord& r) {
    if (!r.lid) last_bottom = r;
  };
  box.run_until(600.0 * drive_period);
  EXPECT_NEAR(last_bottom.velocity_after, fixed.impacts[0].velocity, 1e-6) << waveform;
  EXPECT_NEAR(maps::wrap_phase(last_bottom.time), fixed.bottom_impact_phase(), 1e-6) << waveform;
  // Friction has killed the horizontal kick (transverse multipliers 0.94 per period).
  EXPECT_LT(std::abs(box.grains()[0].velocity.x()), 1e-10);
}

}  // namespace

TEST(ShallowBox, SingleGrainSettlesOnTheFixedPointOfTheMapsTier) {
  expect_single_grain_settles_on_the_fixed_point<BiparabolicDrive>("biparabolic");
  expect_single_grain_settles_on_the_fixed_point<SineDrive>("sine");
}

TEST(ShallowBox, ManyGrainsStayInsideAndNeverOverlapAndTheSameStartGivesTheSameRun) {
  const Scene s = s2_periodic("biparabolic", 12.0);
  auto run = [&] {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::vector<Grain> grains;
    for (int x = 0; x < 8; ++x)
      for (int y = 0; y < 8; ++y) {
        Grain g;
        g.species = (x + y) % 3 == 0 ? s.species_index("heavy") : s.species_index("light");
        g.position = Vec3(0.75 + 1.5 * x, 0.75 + 1.5 * y, 0.6 + 0.6 * U(rng));
        g.velocity = Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5);
        grains.push_back(g);
      }
    ShallowBox<BiparabolicDrive> box(s, grains);
    box.run_until(30.0 * drive_period);
    return std::make_tuple(box.grains(), box.pair_collisions(), box.plate_collisions(), box.overlaps());
  };
  const auto [a, pairs, plates, overlaps] = run();
  EXPECT_GT(pairs, 100);
  EXPECT_GT(plates, 1000);
  EXPECT_EQ(overlaps, 0);
  const BiparabolicDrive drive(s.drive.amplitude);
  for (const Grain& g : a) {
    const double Z = drive.position(30.0 * drive_period);
    EXPECT_GE(g.position.z(), Z + 0.5 - 1e-9);
    EXPECT_LE(g.position.z(), Z + s.box.height - 0.5 + 1e-9);
  }
  const auto [b, pairs_b, plates_b, overlaps_b] = run();
  EXPECT_EQ(pairs, pairs_b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].position, b[i].position);
}

TEST(ShallowBox, RejectsWhatItDoesNotHandleYet) {
  const Scene s2 = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");  // walls and bowl
  EXPECT_THROW(ShallowBox<BiparabolicDrive>(s2, {}), std::invalid_argument);
  const Scene s = s2_periodic("biparabolic");
  Grain outside;
  outside.position = Vec3(1, 1, 5.0);
  EXPECT_THROW(ShallowBox<BiparabolicDrive>(s, {outside}), std::invalid_argument);
}
