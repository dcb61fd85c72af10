#pragma once
// Held-out validation of a calibration (docs/VALIDATION.md): for every run directory, the
// lattice tier with the calibrated scene's [lattice] and [analysis] carried to the run's own
// scene (calibration::with_calibration: what the maps tier derives follows that scene)
// predicts the bursts, and the run's bursts are measured with the same detection levels.
// What `shallowbox validate` prints and writes is this report.
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "shallowbox/calibration/burst_statistics.hpp"
#include "shallowbox/calibration/prediction.hpp"
#include "shallowbox/calibration/run_keys.hpp"
#include "shallowbox/core/scene.hpp"

namespace shallowbox::calibration {

// Whether a calibration's provenance (`calibration = "... against RUN, RUN, ..."`) names `run`:
// as a whole entry, so that a run whose path begins another's (held_062_h170 and
// held_062_h170_seed2) is not taken for it.
bool calibration_names_run(const std::string& calibration, const std::string& run);

struct ValidationOptions {
  long skip = 1000;    // periods of each run left out (the transient)
  long periods = 0;    // per lattice replicate; 0: the run's analysed length, at least 10^5
  int replicates = 8;  // lattice replicates per run
  RunKeys run_keys;    // per-run [lattice] values, set on each run's scene after the calibrated ones
};

struct ValidationRow {
  std::string run;        // the run directory as given
  bool training = false;  // the calibration names the run
  Scene scene;            // the run's scene
  BurstSamples simulator;
  StatisticVector simulator_value, simulator_error;  // summarize, bootstrap standard errors
  bool simulator_bursts = false;                      // at least 3 bursts
  double simulator_wall_seconds = 0;                  // from the run's summary.json (0: unknown)
  BurstPrediction model;
  // (model - simulator) / simulator; NaN unless both tiers burst.  speedup: the simulator's
  // wall time over the lattice's (NaN when either is unknown).
  double period_error = std::nan(""), cv_error = std::nan(""), speedup = std::nan("");
};

struct ValidationReport {
  std::vector<ValidationRow> rows;
  int held_out_compared = 0;  // held-out rows where both tiers burst
  int occurrence_agrees = 0;  // rows where both tiers agree whether bursts recur
  double rms_period_error = std::nan(""), rms_cv_error = std::nan("");  // over the held-out rows compared
  // The least-squares slope of the model's mean period on the simulator's over those rows (the
  // model follows the simulator across the scenes when it is near 1; NaN with fewer than 3).
  double period_slope = std::nan("");
  // The same over the held-out rows compared whose simulator bursts are regular or nearly so
  // (CV below regular_cv): without the scenes where rare long spells set the mean period.
  static constexpr double regular_cv = 1.0;
  int regular_compared = 0;
  double rms_period_error_regular = std::nan(""), rms_cv_error_regular = std::nan(""), period_slope_regular = std::nan("");
};

// InputError for a scene without [lattice], a directory that is not a run, or a run whose
// scene the calibration cannot be carried to (naming the run).  `progress(done, total)` after
// each run.
ValidationReport validate(const Scene& calibrated, const std::vector<std::string>& runs, const ValidationOptions& options = {},
                          const std::function<void(long, long)>& progress = {});

// `calibrated` with the report's held-out RMS errors (expected_period_error, _cv_error), its
// validated domain ([lattice.domain]: every physics number's range and every setting's values
// over the runs' scenes) and one [[lattice.validation]] record per row.  InputError when no
// held-out row had both tiers bursting (no error to record).
Scene validated_scene(const Scene& calibrated, const ValidationReport& report);

}  // namespace shallowbox::calibration
