#pragma once
// The analysis of a run as `analyze` and `sweep` report it: the burst levels and spectral
// band of the scene's [analysis] section (with a command's overrides), the heavy grains' fixed
// point from the maps tier, and the JSON record with units.  The series it analyses come from
// run_directory.hpp.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "shallowbox/analysis/run_statistics.hpp"
#include "shallowbox/core/scene.hpp"

namespace shallowbox::runs {

// A command's overrides of the scene's [analysis] levels (unset: the scene's).
struct BurstLevels {
  std::optional<double> threshold, hysteresis;
  std::optional<long> min_gap;
};

struct RunAnalysis {
  analysis::RunStatisticsOptions options;
  std::optional<double> fixed_point_energy;  // heavy species, stable period-1 orbit, m_L (sigma omega)^2
  BurstReference reference = BurstReference::median;
};

// Options for `scene`'s runs.  InputError for levels out of range for the reference (median:
// threshold > 1; fixed_point: 0 < levels <= 1), hysteresis above threshold, or a fixed_point
// reference in a scene whose heavy species has no stable fixed point.
RunAnalysis run_analysis(const Scene& scene, const BurstLevels& levels = {}, int surrogates = 200);

// The JSON record of a run's statistics; times absolute (skip added back), units stated.
nlohmann::json run_statistics_json(const analysis::RunStatistics& s, const RunAnalysis& a, long skip);

}  // namespace shallowbox::runs
