#include "shallowbox/calibration/calibration_report.hpp"

#include <cmath>

namespace shallowbox::calibration {

nlohmann::json calibration_report_json(const LatticeObjective& objective, const CalibrationResult& result,
                                       const CalibrationRun& run) {
  using nlohmann::json;
  auto finite_or_null = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  const std::vector<FreeParameter>& free = objective.free();
  const std::vector<CalibrationTarget>& targets = objective.targets();
  const ObjectiveOptions& oo = objective.options();
  json params = json::array();
  for (std::size_t i = 0; i < result.parameters.size() && i < free.size(); ++i) {
    const ParameterEstimate& p = result.parameters[i];
    json j = {{"key", "lattice." + p.key}, {"value", p.value},        {"lower", p.lower},
              {"upper", p.upper},          {"log_scale", free[i].log_scale},
              {"standard_error", std::isfinite(p.standard_error) ? json(p.standard_error) : json("unbounded")}};
    if (result.bootstrap_done > 0) j["bootstrap_16_84"] = {p.bootstrap_low, p.bootstrap_high};
    params.push_back(j);
  }
  json corr = json::array();
  for (Eigen::Index i = 0; i < result.correlation.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < result.correlation.cols(); ++j) row.push_back(result.correlation(i, j));
    corr.push_back(row);
  }
  json tj = json::array();
  for (std::size_t t = 0; t < targets.size(); ++t) {
    json stats = json::object();
    for (int k = 0; k < statistic_count; ++k)
      stats[std::string(statistic_names[k])] = {{"run", finite_or_null(targets[t].value[k])},
                                                {"error", finite_or_null(targets[t].error[k])},
                                                {"model", finite_or_null(result.best.model[t][k])},
                                                {"matched", oo.use[k]},
                                                {"units", std::string(statistic_units[k])}};
    tj.push_back({{"run", targets[t].name},
                  {"periods_analysed", targets[t].samples.periods},
                  {"skipped_periods", targets[t].skip},
                  {"bursts", targets[t].samples.bursts()},
                  {"model_bursts", result.best.model_bursts[t]},
                  {"baseline_E_Hh", targets[t].baseline},
                  {"statistics", stats}});
  }
  return {{"scene", run.scene_path},
          {"method", run.method},
          {"status", result.status},
          {"message", result.message},
          {"evaluations", result.evaluations},
          {"wall_seconds", result.wall_seconds},
          {"chi2_start", result.chi2_start},
          {"chi2", result.best.chi2},
          {"degrees_of_freedom", result.degrees_of_freedom},
          {"parameters", params},
          {"correlation", corr},
          {"bootstrap_refits", result.bootstrap_done},
          {"targets", tj},
          {"options",
           {{"replicates", oo.replicates},
            {"periods", oo.periods},
            {"seed", oo.seed},
            {"skip", run.skip >= 0 ? json(run.skip) : json("default: 1000, or a tenth of a run shorter than 10000 periods")},
            {"threshold", oo.statistics.bursts.threshold},
            {"hysteresis", oo.statistics.bursts.hysteresis},
            {"min_gap", oo.statistics.bursts.min_gap},
            {"jump_window", oo.statistics.jump_window},
            {"error_floor", oo.relative_floor}}},
          {"units", {{"time", "T"}, {"energy", "m_L (sigma omega)^2"}}}};
}

}  // namespace shallowbox::calibration
