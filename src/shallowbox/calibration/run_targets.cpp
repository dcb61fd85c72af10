#include "shallowbox/calibration/run_targets.hpp"

#include "shallowbox/analysis/events.hpp"
#include "shallowbox/calibration/prediction.hpp"
#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/runs/run_directory.hpp"
#include "shallowbox/runs/run_files.hpp"

namespace shallowbox::calibration {

namespace {
RunBursts load_one_run(const std::filesystem::path& run_dir, long skip, const BurstStatisticsOptions& options) {
  const runs::RunDirectory run{run_dir};
  if (!run.readable())
    throw InputError(run_dir.string() + ": no observables.h5 and scene.toml (not a simulate run directory?)");
  RunBursts r;
  r.scene = load_scene(run.scene());
  if (!r.scene.box.has_plates()) throw InputError(run_dir.string() + ": a periodic_3d gas run has no bursts");
  std::vector<double> e = runs::read_column(run.observables(), "E_Hh"), d = runs::read_column(run.observables(), "delta");
  if (skip < 0) skip = runs::default_skip(static_cast<long>(e.size()));
  r.skip = skip;
  if (skip + 16 > static_cast<long>(e.size()))
    throw InputError("--skip " + std::to_string(skip) + ": " + run_dir.string() + " has only " + std::to_string(e.size()) +
                     " periods");
  e.erase(e.begin(), e.begin() + skip);
  d.erase(d.begin(), d.begin() + skip);
  BurstStatisticsOptions median = options;
  median.bursts.baseline = 0;  // the run's own median: its quiet level
  r.baseline = analysis::detect_bursts(e, median.bursts).baseline;
  const BurstStatisticsOptions o = for_scene(median, r.scene);
  r.detection_baseline = o.bursts.baseline > 0 ? o.bursts.baseline : r.baseline;
  r.samples = burst_samples(e, d, o);
  r.wall_seconds = runs::read_summary(run).value("wall_seconds", 0.0);
  return r;
}
}  // namespace

RunBursts load_run_bursts(const std::filesystem::path& run_dir, long skip, const BurstStatisticsOptions& options) {
  if (!runs::is_ensemble(run_dir)) return load_one_run(run_dir, skip, options);
  // An ensemble: one scene with several seeds, its bursts pooled (intervals within each run).
  const runs::EnsembleRuns e = runs::ensemble_runs(run_dir);
  if (e.dirs.empty()) throw InputError(run_dir.string() + ": an ensemble without runs");
  RunBursts pooled = load_one_run(e.dirs.front(), skip, options);
  for (std::size_t k = 1; k < e.dirs.size(); ++k) {
    const RunBursts r = load_one_run(e.dirs[k], skip, options);
    if (!runs::same_simulated_scene(r.scene, pooled.scene))
      throw InputError(e.dirs[k].string() + ": its scene differs from " + e.dirs.front().string() +
                       "'s in more than the seed (an ensemble is one scene)");
    pooled.samples.append(r.samples);
    pooled.wall_seconds = pooled.wall_seconds > 0 && r.wall_seconds > 0 ? pooled.wall_seconds + r.wall_seconds : 0.0;
    pooled.baseline += r.baseline;
    pooled.detection_baseline += r.detection_baseline;
  }
  pooled.baseline /= static_cast<double>(e.dirs.size());
  pooled.detection_baseline /= static_cast<double>(e.dirs.size());
  return pooled;
}

CalibrationTarget load_calibration_target(const std::filesystem::path& run_dir, const std::optional<LatticeSettings>& lattice,
                                          long skip, const BurstStatisticsOptions& options) {
  RunBursts r = load_run_bursts(run_dir, skip, options);
  CalibrationTarget t;
  t.name = run_dir.string();
  t.scene = std::move(r.scene);
  t.scene.lattice = lattice;
  t.baseline = r.baseline;
  t.detection_baseline = r.detection_baseline;
  t.samples = std::move(r.samples);
  t.skip = r.skip;
  const long skipped = r.skip;
  if (t.samples.bursts() < 3)
    throw InputError(run_dir.string() + ": " + std::to_string(t.samples.bursts()) + " bursts after " + std::to_string(skipped) +
                     " periods (threshold " + number_text(options.bursts.threshold) + " x baseline " +
                     number_text(t.detection_baseline) +
                     "); calibration needs at least 3 in every run: run it longer or lower --threshold");
  finish_target(t);
  return t;
}

}  // namespace shallowbox::calibration
