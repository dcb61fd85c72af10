#include "shallowbox/calibration/validation.hpp"

#include <algorithm>

#include "shallowbox/calibration/run_targets.hpp"
#include "shallowbox/core/errors.hpp"

namespace shallowbox::calibration {

bool calibration_names_run(const std::string& calibration, const std::string& run) {
  if (run.empty()) return false;
  // An entry ends at a comma, a blank or the end, and starts after a blank or at the start.
  for (std::size_t at = calibration.find(run); at != std::string::npos; at = calibration.find(run, at + 1)) {
    const std::size_t end = at + run.size();
    const bool starts = at == 0 || calibration[at - 1] == ' ';
    const bool ends = end == calibration.size() || calibration[end] == ',' || calibration[end] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

ValidationReport validate(const Scene& calibrated, const std::vector<std::string>& runs, const ValidationOptions& options,
                          const std::function<void(long, long)>& progress) {
  if (!calibrated.lattice) throw InputError("the calibrated scene has no [lattice] section: not a calibrated scene");
  const BurstStatisticsOptions so = burst_statistics_options(calibrated);
  ValidationReport report;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunBursts r = load_run_bursts(runs[k], options.skip, so);
    ValidationRow row;
    row.run = runs[k];
    row.training = calibration_names_run(calibrated.lattice->calibration, runs[k]);
    row.scene = r.scene;
    row.simulator = r.samples;
    row.simulator_value = summarize(r.samples);
    row.simulator_error = bootstrap_errors(r.samples);
    row.simulator_bursts = r.samples.bursts() >= 3;
    row.simulator_wall_seconds = r.wall_seconds;
    PredictionOptions po;
    po.replicates = options.replicates;
    po.periods = options.periods > 0 ? options.periods : std::max(100000L, r.samples.periods);
    try {
      row.model = predict_bursts(with_run_keys(options.run_keys, runs[k], with_calibration(r.scene, calibrated)), po);
    } catch (const InputError& e) {
      throw InputError(runs[k] + ": " + e.what());  // which run's scene it was
    }
    const StatisticVector& sim = row.simulator_value;
    const StatisticVector& model = row.model.value;
    if (row.simulator_bursts && row.model.occur) {
      row.period_error = (model.mean_period() - sim.mean_period()) / sim.mean_period();
      if (std::isfinite(model.cv())) row.cv_error = (model.cv() - sim.cv()) / sim.cv();
    }
    report.occurrence_agrees += row.simulator_bursts == row.model.occur;
    // Time to answer: the simulator's run against the lattice's (which simulates at least as many periods).
    if (row.model.wall_seconds > 0 && row.simulator_wall_seconds > 0)
      row.speedup = row.simulator_wall_seconds / row.model.wall_seconds;
    report.rows.push_back(std::move(row));
    if (progress) progress(static_cast<long>(k + 1), static_cast<long>(runs.size()));
  }
  // RMS errors and the slope of the model's period on the simulator's, over the held-out rows
  // compared, and over those of them whose simulator bursts are regular.
  auto summarise = [&](bool regular_only, int& count, double& rms_p, double& rms_c, double& slope) {
    double sp = 0, sc = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    count = 0;
    for (const ValidationRow& row : report.rows) {
      if (row.training || !std::isfinite(row.period_error) || !std::isfinite(row.cv_error)) continue;
      if (regular_only && !(row.simulator_value.cv() < ValidationReport::regular_cv)) continue;
      const double x = row.simulator_value.mean_period(), y = row.model.value.mean_period();
      sp += row.period_error * row.period_error, sc += row.cv_error * row.cv_error;
      sx += x, sy += y, sxx += x * x, sxy += x * y, ++count;
    }
    if (count == 0) return;
    rms_p = std::sqrt(sp / count), rms_c = std::sqrt(sc / count);
    const double n = count, var = sxx - sx * sx / n;
    if (count >= 3 && var > 0) slope = (sxy - sx * sy / n) / var;
  };
  summarise(false, report.held_out_compared, report.rms_period_error, report.rms_cv_error, report.period_slope);
  summarise(true, report.regular_compared, report.rms_period_error_regular, report.rms_cv_error_regular,
            report.period_slope_regular);
  return report;
}

Scene validated_scene(const Scene& calibrated, const ValidationReport& report) {
  if (!calibrated.lattice) throw InputError("the calibrated scene has no [lattice] section: not a calibrated scene");
  if (report.held_out_compared == 0) throw InputError("no held-out run where both tiers burst: no error to record");
  Scene validated = calibrated;
  LatticeSettings& l = *validated.lattice;
  l.expected_period_error = report.rms_period_error;
  l.expected_cv_error = report.rms_cv_error;
  l.expected_period_error_regular.reset(), l.expected_cv_error_regular.reset(), l.regular_scenes.reset();
  if (report.regular_compared > 0) {
    l.expected_period_error_regular = report.rms_period_error_regular;
    l.expected_cv_error_regular = report.rms_cv_error_regular;
    l.regular_scenes = report.regular_compared;
  }
  std::vector<Scene> scenes;
  l.validation_runs.clear();
  for (const ValidationRow& row : report.rows) {
    scenes.push_back(row.scene);
    l.validation_runs.push_back(validation_result(row.run, row.training, row.scene, calibrated, row.simulator_bursts,
                                                  row.model.occur, row.period_error, row.cv_error));
  }
  l.domain = validated_domain(scenes);
  l.domain_settings = validated_settings(scenes);
  return validated;
}

}  // namespace shallowbox::calibration
