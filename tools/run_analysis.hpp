#pragma once
// The analysis of a simulate run directory as `analyze` and `sweep` report it: the run's
// series from observables.h5 (or a run in memory), the burst levels and spectral band of the
// scene's [analysis] section (with a command's overrides), the heavy grains' fixed point from
// the maps tier, and the JSON record with units.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "shallowbox/analysis/run_statistics.hpp"
#include "shallowbox/core/scene.hpp"
#include "shallowbox/edmd/simulation.hpp"

namespace shallowbox::cli {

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

// Options for `scene`'s runs.  BadInput for levels out of range for the reference (median:
// threshold > 1; fixed_point: 0 < levels <= 1), hysteresis above threshold, or a fixed_point
// reference in a scene whose heavy species has no stable fixed point.
RunAnalysis run_analysis(const Scene& scene, const BurstLevels& levels = {}, int surrogates = 200);

// The series after the first `skip` periods: from a run directory's observables.h5 (E_Lh and
// the cluster columns when the run has them: a lattice run has neither), or from a run's rows.  BadInput if skip leaves < 16 periods.
analysis::RunSeries read_run_series(const std::filesystem::path& dir, long skip);
analysis::RunSeries run_series(const std::vector<edmd::PeriodObservables>& rows, long skip);

// The JSON record of a run's statistics; times absolute (skip added back), units stated.
nlohmann::json run_statistics_json(const analysis::RunStatistics& s, const RunAnalysis& a, long skip);

}  // namespace shallowbox::cli
