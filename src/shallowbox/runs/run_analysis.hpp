#pragma once
// The analysis of a run as `analyze` and `sweep` report it: the burst levels and spectral
// band of the scene's [analysis] section (with a command's overrides), the heavy grains' fixed
// point from the maps tier, and the JSON record with units.  The series it analyses come from
// run_directory.hpp.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "shallowbox/analysis/run_statistics.hpp"
#include "shallowbox/analysis/statistics.hpp"
#include "shallowbox/runs/run_directory.hpp"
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

// A run directory analysed as `analyze` reports it: its statistics after `skip` periods with
// the scene's [analysis] levels (and `levels`' overrides), the power law of its burst sizes
// (fitted when it has at least 20 bursts), and the segregation index of every snapshot.
struct SegregationPoint {
  std::int64_t period = 0;
  double index = 0;  // (f - f0)/(1 - f0): 0 mixed, 1 segregated
};
struct RunReport {
  RunAnalysis setup;
  long skip = 0;
  analysis::RunStatistics statistics;
  std::optional<analysis::PowerLawFit> size_power_law;
  std::vector<SegregationPoint> segregation;  // by period
};
// InputError for a directory without observables.h5 and scene.toml, a gas run (no bursts), a
// skip that leaves fewer than 16 periods, or levels out of range.
RunReport analyze_run(const RunDirectory& run, long skip, const BurstLevels& levels = {}, int surrogates = 200);
// run_statistics_json with the power law and the segregation.
nlohmann::json run_report_json(const RunReport& report);
// An ensemble of `simulate --seeds` (DIR/ensemble.json, DIR/seed_K/): every run analysed as
// analyze_run does, and the ensemble's statistics: the burst intervals of all runs pooled (mean
// period and CV with standard errors: sd/sqrt(n) and CV sqrt((1 + 2 CV^2) / (2 n))), the spread
// over seeds (sd) of the runs' mean period and CV, and the runs with a significant PSD(delta)
// peak.  InputError for a directory without ensemble.json or with a seed's run missing.
struct EnsembleReport {
  std::vector<long> seeds;
  std::vector<std::filesystem::path> dirs;
  std::vector<RunReport> runs;
  long intervals = 0;  // pooled
  double mean_period = analysis::RunStatistics::undefined, mean_period_se = analysis::RunStatistics::undefined;
  double cv = analysis::RunStatistics::undefined, cv_se = analysis::RunStatistics::undefined;
  double seed_mean_period_sd = analysis::RunStatistics::undefined, seed_cv_sd = analysis::RunStatistics::undefined;
  long significant_delta_peaks = 0;
  std::vector<analysis::HazardBin> trigger_hazard, hazard_after_burst;  // the runs' periods and bursts per bin, summed
  // Chain-reaction attempts summed over the runs that define them, and those runs' periods.
  long attempts = 0, grown_attempts = 0, attempt_periods = 0;
  std::vector<analysis::AttemptBin> attempts_by_area_fraction, attempts_by_light_inside;  // the runs' counts per bin, summed
  std::vector<analysis::AttemptBin> attempts_after_burst, attempts_by_light_inside_settled;  // the same
  std::vector<analysis::ClusterBin> cluster_after_burst;  // the runs' periods and sums per bin, summed
  std::vector<analysis::GasBin> gas_after_burst;          // the same
};
EnsembleReport analyze_ensemble(const std::filesystem::path& dir, long skip, const BurstLevels& levels = {},
                                int surrogates = 200);
// The ensemble's record (analysis.json of the ensemble directory): per-seed summaries and the
// pooled statistics, with units.
nlohmann::json ensemble_report_json(const EnsembleReport& report);

// The Welch PSDs of E_Hh and delta as CSV (frequency in 1/T; powers with units in the header).
std::string spectrum_csv(const analysis::RunStatistics& s);

}  // namespace shallowbox::runs
