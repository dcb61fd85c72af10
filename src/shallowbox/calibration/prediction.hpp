#pragma once
// Burst predictions from the lattice tier (issue 7): what `shallowbox predict` and
// `shallowbox validate` answer for a scene.  The lattice model with the scene's [lattice]
// values (and what lattice_parameters derives from the maps tier) runs `replicates` times
// with seeds seed..seed+R-1; bursts are detected with the scene's [analysis] levels; the
// answer is the pooled statistics with the replicates' standard errors and the mean PSD.

#include <cmath>

#include "shallowbox/analysis/spectrum.hpp"
#include "shallowbox/analysis/statistics.hpp"
#include "shallowbox/calibration/burst_statistics.hpp"
#include "shallowbox/core/scene.hpp"

namespace shallowbox::calibration {

struct PredictionOptions {
  long periods = 100000;  // per replicate
  int replicates = 8;
};

struct BurstPrediction {
  bool occur = false;      // bursts recur: at least 3 per replicate on average
  long bursts = 0, periods = 0;
  StatisticVector value{};                 // pooled (summarize)
  double period_error = 0, cv_error = 0;   // standard errors over the replicates (NaN: too few)
  analysis::SpectralPeak peak;             // of the replicates' mean Welch PSD of E_Hh
  double excitation_energy = 0, relaxation_rate = 0;          // what the lattice ran with (derived or set)
  double gathering_rate = 0, recompression_rate = 0, edge_trigger = 0;  // per period
  double expansion = 0;  // compaction a burst takes off a site (set, or with the mass ratio)
  // The fronts' dephasing (docs/lattice.md, "Dephasing"; 0 when lattice.dephasing is 0): V per
  // light grain's kicks per heavy grain, the gas's kicks in light grains', R_v, an excited
  // grain's kicks in light grains', and the trapped light grains' intake and release.
  double front_noise = 0, gas_exposure = 0, kick_response = 0, excited_weight = 0, trap_intake = 0, trap_release = 0;
  long long site_updates = 0;
  double wall_seconds = 0;
  double attempt_rate = std::nan(""), attempt_growth = std::nan("");  // chain-reaction attempts, pooled (BurstSamples)
};

// Burst detection with the scene's [analysis] levels (threshold, hysteresis, min gap).
BurstStatisticsOptions burst_statistics_options(const Scene& scene);
// `options` for the series of a run of `scene`: with a fixed-point reference the baseline is
// the heavy species' stable fixed point's vertical energy in `scene` (each run its own: the
// fixed point moves with amplitude and gap); otherwise unchanged.  InputError if there is none.
BurstStatisticsOptions for_scene(BurstStatisticsOptions options, const Scene& scene);

// The regularity of one series of E_Hh (one row per period, any tier): its bursts measured as
// the scene's [analysis] says (for_scene), their interval statistics, and the PSD peak (Welch,
// analysis::welch_options_for the scene's welch_segment; significance against `surrogates`
// AR(1) surrogates; not sought below 3 bursts).
struct Regularity {
  long bursts = 0;
  analysis::IntervalStatistics intervals;
  analysis::SpectralPeak peak;
};
Regularity regularity(const std::vector<double>& E_Hh, const Scene& scene, int surrogates = 100);

// Throws InputError when the lattice parameters cannot be derived.
BurstPrediction predict_bursts(const Scene& scene, const PredictionOptions& options = {});

// `target`'s physics with `calibrated`'s [lattice] and [analysis] sections: a calibration
// carried to another scene (cluster size, fixed-point energy and relaxation are derived
// again from the target's own physics unless the calibrated scene fixed them).
Scene with_calibration(const Scene& target, const Scene& calibrated);

// The applicability domain of a validation: for every physics number (core's
// physics_numbers) of `scenes` its [min, max] over them.
std::vector<LatticeSettings::DomainRange> validated_domain(const std::vector<Scene>& scenes);
// ... and every setting's values over them (physics_settings), in the order first seen.
std::vector<LatticeSettings::DomainValues> validated_settings(const std::vector<Scene>& scenes);
// Where `scene` lies outside its [lattice.domain]: each key whose value is outside the range
// (relative slack 1e-9), each physics number the domain does not name (never varied, never
// validated), and each setting (physics_settings) whose value no validation scene had (when
// the domain records settings).  Empty when inside or when no domain is recorded.
struct DomainDeparture {
  std::string key;
  double value = 0, min = 0, max = 0;
  bool unvalidated = false;  // the key is not in the domain at all
  std::string setting;       // a setting (physics_settings) whose value no validation run had; then `value` is unused
};
std::vector<DomainDeparture> outside_domain(const Scene& scene);

// A validation run's record for [[lattice.validation]]: the physics numbers (core's
// physics_numbers, species by role) `run_scene` changes from `calibrated`, and what was found
// there.  Errors are NaN (not recorded) unless both tiers burst.
LatticeSettings::ValidationResult validation_result(const std::string& run, bool training, const Scene& run_scene,
                                                    const Scene& calibrated, bool simulator_bursts, bool model_bursts,
                                                    double period_error, double cv_error);
// For each physics number in which `scene` differs from the calibrated scene (as its
// [[lattice.validation]] records give that scene's values), the validation runs that changed
// the same number and lie nearest `scene`'s value: the nearest at or below it and the nearest
// at or above it (one when a run had exactly this value).  A run of the calibrated scene
// itself (nothing changed) lies at the calibrated value of every number.  Empty without records.
struct NearbyValidation {
  std::string key;
  double value = 0, reference = 0;  // this scene's value and the calibrated scene's
  std::vector<LatticeSettings::ValidationResult> nearest;
  std::vector<double> nearest_value;  // each nearest run's value of `key`
  // For a setting that is not a number (physics_settings: box.bottom, drive.waveform, ...):
  // the runs that had this scene's value, and the values as text.
  bool setting = false;
  std::string value_text, reference_text;
};
std::vector<NearbyValidation> nearest_validation(const Scene& scene);

}  // namespace shallowbox::calibration
