#pragma once
// A simulator (or lattice) run directory's bursts, shared by calibrate and validate.
#include <string>

#include "shallowbox/calibration/burst_statistics.hpp"
#include "shallowbox/core/scene.hpp"

namespace shallowbox::cli {

struct RunBursts {
  Scene scene;                        // the run's scene.toml
  calibration::BurstSamples samples;  // after the skipped transient
  double baseline = 0;                // median E_Hh
  double detection_baseline = 0;      // what its bursts were measured against (median or fixed point)
  double wall_seconds = 0;            // from summary.json (0 if absent)
};

// BadInput for a directory that is not a run, a gas run, or too short for `skip`.
RunBursts read_run_bursts(const std::string& run_dir, long skip, const calibration::BurstStatisticsOptions& options);

}  // namespace shallowbox::cli
