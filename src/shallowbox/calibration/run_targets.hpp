#pragma once
// A simulator run directory (runs/run_directory.hpp) as the calibration and the validation
// read it: its resolved scene and its bursts after the transient, measured as the scene's
// [analysis] says (calibration::for_scene), with the run's quiet level and its cost.
#include <filesystem>
#include <optional>

#include "shallowbox/calibration/burst_statistics.hpp"
#include "shallowbox/calibration/lattice_calibration.hpp"
#include "shallowbox/core/scene.hpp"

namespace shallowbox::calibration {

struct RunBursts {
  Scene scene;                  // the run's scene.toml
  BurstSamples samples;         // after the skipped transient
  double baseline = 0;          // median E_Hh, m_L (sigma omega)^2
  double detection_baseline = 0;  // what its bursts were measured against (median or fixed point)
  double wall_seconds = 0;      // from summary.json (0 if absent)
  long skip = 0;                // periods left out (runs::default_skip when asked with skip < 0)
};

// InputError for a directory that is not a run (no observables.h5 and scene.toml), a gas run,
// or one too short for `skip` (fewer than 16 periods left).  skip < 0: runs::default_skip.
// An ensemble directory (simulate --seeds: ensemble.json, seed_K/) is read as one run of its
// scene: every seed's bursts pooled (intervals within each run, periods and wall times summed,
// baselines averaged), the scene that of its first seed; InputError when a seed's scene
// differs in more than the seed (runs::same_simulated_scene) or a seed's run is missing.
RunBursts load_run_bursts(const std::filesystem::path& run_dir, long skip, const BurstStatisticsOptions& options);

// A run as a calibration target: its scene with `lattice` as the [lattice] section (the
// scene being calibrated supplies the model), its bursts after `skip` periods.  InputError
// when it has fewer than 3 bursts there.
CalibrationTarget load_calibration_target(const std::filesystem::path& run_dir, const std::optional<LatticeSettings>& lattice,
                                          long skip, const BurstStatisticsOptions& options);

}  // namespace shallowbox::calibration
