#include "shallowbox/calibration/scene_answer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>

#include "shallowbox/core/errors.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"
#include "shallowbox/maps/single_grain.hpp"

namespace shallowbox::calibration {

namespace {
double largest_modulus(const std::array<std::complex<double>, 2>& z) { return std::max(std::abs(z[0]), std::abs(z[1])); }
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

SceneAnswer answer_scene(const Scene& scene, const PredictionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (!scene.box.has_plates()) throw InputError("a periodic_3d gas has no plates, fixed points or bursts");
  SceneAnswer a;
  // (1) Fixed points, maps tier.
  const maps::OrbitOptions orbit = maps::orbit_options(scene);
  a.newton_tolerance = orbit.tolerance;
  bool heavy_locks = false;
  for (std::size_t s = 0; s < scene.species.size(); ++s) {
    const auto t0 = std::chrono::steady_clock::now();
    const maps::SingleGrainModel model = maps::single_grain_model(scene, static_cast<int>(s), scene.drive.gravity);
    const auto orbits = maps::find_periodic_orbits(model, 1, orbit, {"bt"});
    const maps::PeriodicOrbit* chosen = nullptr;
    for (const auto& o : orbits)
      if (!chosen || (o.stable() && !chosen->stable())) chosen = &o;
    FixedPointAnswer f;
    f.species = scene.species[s].name;
    if (chosen) {
      f.found = true;
      f.stable = chosen->stable();
      f.vertical_energy = chosen->vertical_energy;
      f.bottom_impact_phase = chosen->bottom_impact_phase();
      f.bottom_impact_velocity = chosen->impacts[0].velocity;
      f.classification = maps::to_string(chosen->vertical.type);
      f.transverse_classification = maps::to_string(chosen->transverse.type);
      f.largest_multiplier = largest_modulus(chosen->vertical.multipliers);
      f.largest_transverse_multiplier = largest_modulus(chosen->transverse.multipliers);
      f.orbits_found = static_cast<long>(orbits.size());
      if (static_cast<int>(s) == scene.heavy_species() && chosen->stable()) heavy_locks = true;
    }
    f.wall_seconds = seconds_since(t0);
    a.fixed_points.push_back(std::move(f));
  }
  // (2) Where the calibration's validation holds.
  const LatticeSettings ls = scene.lattice.value_or(LatticeSettings{});
  a.calibrated = !ls.calibration.empty();
  a.outside = outside_domain(scene);
  a.nearby = nearest_validation(scene);
  a.domain_recorded = !ls.domain.empty() || !ls.domain_settings.empty();
  a.errors_apply = a.domain_recorded && a.outside.empty();
  // (3) Bursts.
  if (scene.heavy_species() < 0) {
    a.burst_tier = BurstTier::none;
    a.no_burst_note = "the scene has no heavy species: no cluster to burst";
  } else if (!heavy_locks && !ls.excitation_energy) {
    a.burst_tier = BurstTier::impact_map;
    a.no_burst_note = "the heavy grains have no stable vertical fixed point to lock into: no locked cluster, no bursts";
  } else {
    a.burst_tier = BurstTier::lattice;
    a.bursts = predict_bursts(scene, options);
  }
  a.wall_seconds = seconds_since(start);
  return a;
}

}  // namespace shallowbox::calibration
