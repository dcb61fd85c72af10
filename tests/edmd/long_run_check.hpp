#pragma once
// Shared by the default and the slow edmd tests: a single heavy grain on S2's fixed point
// for many periods keeps its impact phase as exact as early on.
#include <gtest/gtest.h>

#include "shallowbox/edmd/shallow_box.hpp"
#include "shallowbox/maps/closed_form.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"

namespace shallowbox::edmd::long_run {

// The maps tier's stable bottom-lid orbit for one species of a scene, with gravity.
inline maps::PeriodicOrbit stable_bottom_lid_orbit(const Scene& s, int species) {
  maps::PeriodicOrbit fixed;
  for (const auto& o : maps::find_periodic_orbits(maps::single_grain_model(s, species, true), 1, {}, {"bt"}))
    if (o.stable()) fixed = o;
  return fixed;
}

// One heavy grain launched off the fixed point (x, y given, z = 0.8, v_z = 0.3 plus a small
// horizontal kick); the returned engine records its last bottom impact in `last_bottom`.
template <class Drive>
ShallowBox<Drive> launch_single_grain(const Scene& s, int species, double x, double y, double vx,
                                      PlateImpactRecord& last_bottom) {
  Grain g;
  g.species = species;
  g.position = Vec3(x, y, 0.8);
  g.velocity = Vec3(vx, 0.0, 0.3);
  ShallowBox<Drive> box(s, {g});
  box.on_plate_impact = [&last_bottom](const PlateImpactRecord& r) {
    if (!r.lid) last_bottom = r;
  };
  return box;
}

inline Scene s2_periodic_flat() {
  return load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"box.boundaries=periodic", "box.bottom=flat"});
}

// A single heavy grain on S2's fixed point for `periods` periods: its bottom impact phase
// and velocity at the end against the maps tier's orbit.
inline void expect_phase_exact_after(std::int64_t periods) {
  const Scene s = s2_periodic_flat();
  const int heavy = s.species_index("heavy");
  const maps::PeriodicOrbit fixed = stable_bottom_lid_orbit(s, heavy);
  ASSERT_EQ(fixed.status, maps::OrbitStatus::converged);
  PlateImpactRecord last_bottom;
  auto box = launch_single_grain<BiparabolicDrive>(s, heavy, 5.0, 5.0, 0.0, last_bottom);
  box.run_periods(300);
  const double phase_early = maps::wrap_phase(last_bottom.local_time);
  box.run_periods(periods - 300);
  EXPECT_EQ(box.periods(), periods);
  EXPECT_GE(box.local_time(), 0.0);
  EXPECT_LT(box.local_time(), drive_period);
  // The impact phase, from the engine's local time: as exact at the end as after 300 periods.
  const double phase_late = maps::wrap_phase(last_bottom.local_time);
  EXPECT_NEAR(phase_late, fixed.bottom_impact_phase(), 1e-9);
  EXPECT_NEAR(phase_late, phase_early, 1e-12);
  EXPECT_NEAR(last_bottom.velocity_after, fixed.impacts[0].velocity, 1e-9);
}



}  // namespace shallowbox::edmd::long_run
