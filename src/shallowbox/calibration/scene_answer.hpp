#pragma once
// What `shallowbox predict` answers for a scene, from the fast tiers (docs/calibration.md,
// "Prediction"): each species' vertical fixed point (maps tier), whether and how regularly the
// heavy cluster bursts (lattice tier, or "no" from the maps tier when the heavy grains have no
// stable fixed point to lock into), and where the calibration's validation holds for the scene
// (its domain and the validation runs nearest it).  The command only prints this.
#include <string>
#include <vector>

#include "shallowbox/calibration/prediction.hpp"
#include "shallowbox/core/scene.hpp"

namespace shallowbox::calibration {

// One species' period-1 bottom-lid orbit (the stable one if any; else the first found).
struct FixedPointAnswer {
  std::string species;
  bool found = false, stable = false;
  double vertical_energy = 0;          // m_L (sigma omega)^2
  double bottom_impact_phase = 0;      // rad, drive phase
  double bottom_impact_velocity = 0;   // sigma omega
  double largest_multiplier = 0, largest_transverse_multiplier = 0;  // moduli
  std::string classification, transverse_classification;
  long orbits_found = 0;
  double wall_seconds = 0;
};

enum class BurstTier {
  none,        // no heavy species: no cluster
  impact_map,  // the heavy grains have no stable fixed point: no locked cluster, no bursts
  lattice,     // the lattice model answered (bursts)
};

struct SceneAnswer {
  std::vector<FixedPointAnswer> fixed_points;  // one per species, in the scene's order
  double newton_tolerance = 0;                 // of the fixed points ([maps] tolerance)
  BurstTier burst_tier = BurstTier::none;
  std::string no_burst_note;                   // why not, for BurstTier::none / impact_map
  BurstPrediction bursts;                      // for BurstTier::lattice
  bool calibrated = false;                     // [lattice] calibration is set
  std::vector<DomainDeparture> outside;        // outside_domain(scene)
  std::vector<NearbyValidation> nearby;        // nearest_validation(scene)
  bool domain_recorded = false;
  bool errors_apply = false;                   // the held-out errors hold here (inside a recorded domain)
  double wall_seconds = 0;
};

// InputError for a periodic_3d gas (no plates) or lattice parameters that cannot be derived.
SceneAnswer answer_scene(const Scene& scene, const PredictionOptions& options = {});

}  // namespace shallowbox::calibration
