// shallowbox validate CALIBRATED_SCENE --against RUN_DIR... : a calibration carried to the
// runs' scenes, predicted by the lattice tier and compared with the simulator.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../cli_common.hpp"
#include "../progress.hpp"
#include "shallowbox/calibration/validation.hpp"
#include "shallowbox/core/output.hpp"

namespace shallowbox::cli {

namespace {
std::string cell(double x) { return std::isfinite(x) ? number_text(x) : ""; }
}  // namespace

void register_validate(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "validate",
      "Held-out validation of a calibration (docs/VALIDATION.md): for every simulator run, the\n"
      "lattice tier with CALIBRATED's [lattice] and [analysis] sections carried to the run's own\n"
      "scene (what the maps tier derives follows that scene) predicts the bursts, and the run's\n"
      "bursts are measured with the same detection levels after --skip periods. One CSV row per\n"
      "run: role (training if the calibration names the run, else held-out), bursts, mean period\n"
      "[T] and CV with standard errors from both, relative errors, wall times [s], the speed-up,\n"
      "and both tiers' chain-reaction attempts per T and the share of them that grew into bursts\n"
      "(docs/analysis.md).\n"
      "Prints a table and the RMS relative errors over the held-out runs where both burst, the\n"
      "least-squares slope of the lattice's mean period on the simulator's over them (1: the model\n"
      "follows the scenes), and the same three over those whose simulator CV is below 1.\n"
      "--write-scene FILE: CALIBRATED with those errors as [lattice] expected_period_error /\n"
      "expected_cv_error, [lattice.domain] (every physics number's range over the runs'\n"
      "scenes) and one [[lattice.validation]] record per run (what its scene changed from\n"
      "CALIBRATED and the errors found there): the file 'shallowbox predict' reads to say where\n"
      "its error bars hold and what the validation found nearest a scene.\n"
      "--run-keys FILE: per-run [lattice] values (CSV `run,KEY,...`, docs/calibration.md), set on\n"
      "each run's scene after CALIBRATED's, for a value the lattice takes from a measurement of\n"
      "that scene (closing_ready from the cluster probe); not with --write-scene, since a scene\n"
      "given to predict would not have them.");
  struct Args {
    std::string calibrated, out, write_scene, run_keys;
    std::vector<std::string> against;
    long skip = -1, periods = 0;
    int replicates = 8;
    bool json = false, force = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("calibrated", a->calibrated, "A calibrated scene (from shallowbox calibrate)")->required();
  cmd->add_option("--against", a->against, "Simulator run directories (an ensemble directory of simulate --seeds is one row, its seeds' bursts pooled)")->required()->expected(1, -1);
  cmd->add_option("--out", a->out, "CSV file for the table");
  cmd->add_option("--write-scene", a->write_scene,
                  "TOML file: the calibrated scene with the held-out errors and the validated domain");
  add_force_flag(*cmd, a->force);
  cmd->add_option("--skip", a->skip, "Periods of each run left out (default 1000, or a tenth of a run shorter than 10000 periods)")->check(period_offset());
  cmd->add_option("--periods", a->periods, "Periods per lattice replicate (default: the run's analysed length, >= 10^5)")
      ->check(period_count());
  cmd->add_option("--replicates", a->replicates, "Lattice replicates (default 8)")->check(CLI::Range(1, 100000));
  cmd->add_option("--run-keys", a->run_keys, "CSV of per-run [lattice] values (header run,KEY,...; one row per run)");
  cmd->add_flag("--json", a->json, "Print JSON");
  cmd->callback([&run, a] {
    run = [a] {
      namespace fs = std::filesystem;
      if (!a->run_keys.empty() && !a->write_scene.empty())
        throw BadInput("--write-scene with --run-keys " + a->run_keys +
                       ": the errors would be measured with per-run values that a scene given to predict does not have");
      if (!a->out.empty()) check_output_file(a->out, ".csv", a->force);
      if (!a->write_scene.empty()) check_output_file(a->write_scene, ".toml", a->force);
      const Scene calibrated = load_scene(a->calibrated);
      if (!calibrated.lattice) throw BadInput(a->calibrated + ": no [lattice] section: not a calibrated scene");
      calibration::ValidationOptions vo;
      vo.skip = a->skip;
      vo.periods = a->periods;
      vo.replicates = a->replicates;
      if (!a->run_keys.empty()) {
        vo.run_keys = calibration::read_run_keys(a->run_keys);
        for (const auto& r : a->against)
          if (!vo.run_keys.has(r)) throw BadInput("--run-keys " + a->run_keys + ": no row for run " + r);
      }
      Progress progress("validate");
      const calibration::ValidationReport report = calibration::validate(calibrated, a->against, vo, std::ref(progress));
      // Written: the CSV table, the validated scene (when asked), the JSON record.
      nlohmann::json rows = nlohmann::json::array();
      std::ostringstream csv;
      // One header row with units (docs/cli.md); what the table is goes to FILE.json beside it.
      csv << "run,role,sim_periods[T],sim_bursts,sim_mean_period[T],sim_mean_period_se[T],sim_cv,sim_cv_se,model_periods[T],"
             "model_bursts,model_mean_period[T],model_mean_period_se[T],model_cv,model_cv_se,period_error,cv_error,"
             "sim_wall_seconds[s],model_wall_seconds[s],speedup,sim_attempt_rate[1/T],sim_attempt_growth,"
             "model_attempt_rate[1/T],model_attempt_growth\n";
      for (const calibration::ValidationRow& r : report.rows) {
        const calibration::StatisticVector &sv = r.simulator_value, &se = r.simulator_error;
        const calibration::BurstPrediction& p = r.model;
        const bool sim_bursts = r.simulator_bursts;
        const char* role = r.training ? "training" : "held-out";
        csv << r.run << "," << role << "," << r.simulator.periods << "," << r.simulator.bursts() << ","
            << (sim_bursts ? cell(sv.mean_period()) : "") << "," << (sim_bursts ? cell(se.mean_period()) : "") << "," << cell(sv.cv())
            << "," << cell(se.cv()) << "," << p.periods << "," << p.bursts << "," << (p.occur ? cell(p.value.mean_period()) : "")
            << "," << cell(p.period_error) << "," << cell(p.value.cv()) << "," << cell(p.cv_error) << "," << cell(r.period_error)
            << "," << cell(r.cv_error) << "," << cell(r.simulator_wall_seconds) << "," << cell(p.wall_seconds) << ","
            << cell(r.speedup) << "," << cell(r.simulator.attempt_rate()) << "," << cell(r.simulator.attempt_growth()) << ","
            << cell(p.attempt_rate) << "," << cell(p.attempt_growth) << "\n";
        rows.push_back({{"run", r.run},
                        {"role", role},
                        {"simulator", {{"periods", r.simulator.periods}, {"bursts", r.simulator.bursts()},
                                       {"mean_period", sim_bursts ? number_or_null(sv.mean_period()) : nlohmann::json(nullptr)},
                                       {"mean_period_se", sim_bursts ? number_or_null(se.mean_period()) : nlohmann::json(nullptr)},
                                       {"cv", number_or_null(sv.cv())}, {"cv_se", number_or_null(se.cv())},
                                       {"wall_seconds", r.simulator_wall_seconds},
                                       {"attempt_rate", number_or_null(r.simulator.attempt_rate())},
                                       {"attempt_growth", number_or_null(r.simulator.attempt_growth())}}},
                        {"lattice", {{"periods", p.periods}, {"bursts", p.bursts}, {"occur", p.occur},
                                     {"mean_period", p.occur ? number_or_null(p.value.mean_period()) : nlohmann::json(nullptr)},
                                     {"mean_period_se", number_or_null(p.period_error)}, {"cv", number_or_null(p.value.cv())},
                                     {"cv_se", number_or_null(p.cv_error)}, {"wall_seconds", p.wall_seconds},
                                     {"attempt_rate", number_or_null(p.attempt_rate)},
                                     {"attempt_growth", number_or_null(p.attempt_growth)}}},
                        {"period_error", number_or_null(r.period_error)},
                        {"cv_error", number_or_null(r.cv_error)},
                        {"speedup", number_or_null(r.speedup)}});
        if (const calibration::RunKeys::Row* given = vo.run_keys.find(r.run)) {  // its per-run values
          nlohmann::json values = nlohmann::json::object();
          for (std::size_t c = 0; c < vo.run_keys.keys.size(); ++c) values[vo.run_keys.keys[c]] = given->values[c];
          rows.back()["run_keys"] = values;
        }
      }
      const double rms_p = report.rms_period_error, rms_c = report.rms_cv_error;
      const int n_both = report.held_out_compared, agree = report.occurrence_agrees;
      if (!a->write_scene.empty()) {
        if (n_both == 0) throw BadInput("--write-scene: no held-out run where both tiers burst: no error to record");
        write_file_atomically(a->write_scene, "# shallowbox validate " + a->calibrated + ": the calibrated scene with its held-out errors\n"
                                              "# and the domain they were measured on\n" +
                                                  to_toml(calibration::validated_scene(calibrated, report)));
      }
      const nlohmann::json out = {{"calibrated_scene", a->calibrated},
                                  {"run_keys", a->run_keys.empty() ? nlohmann::json(nullptr) : nlohmann::json(a->run_keys)},
                                  {"runs", rows},
                                  {"held_out_compared", n_both},
                                  {"rms_period_error", number_or_null(rms_p)},
                                  {"rms_cv_error", number_or_null(rms_c)},
                                  {"period_slope", number_or_null(report.period_slope)},
                                  {"regular",
                                   {{"simulator_cv_below", calibration::ValidationReport::regular_cv},
                                    {"held_out_compared", report.regular_compared},
                                    {"rms_period_error", number_or_null(report.rms_period_error_regular)},
                                    {"rms_cv_error", number_or_null(report.rms_cv_error_regular)},
                                    {"period_slope", number_or_null(report.period_slope_regular)}}},
                                  {"occurrence_agrees", agree},
                                  {"units", {{"time", "T"}, {"wall", "s"}, {"attempt_rate", "1/T"}}},
                                  {"attempts",
                                   "chain-reaction attempts: excursions of E_Hh above a tenth of the burst threshold's level after "
                                   ">= 20 T below it; attempt_growth: the share of them that reached the burst threshold "
                                   "(docs/analysis.md)"},
                                  {"relative_errors", "(model - simulator) / simulator"}};
      if (!a->out.empty()) {
        write_file_atomically(a->out, csv.str());
        write_file_atomically(fs::path(a->out).replace_extension(".json"), out.dump(2) + "\n");
      }
      if (a->json) {
        std::cout << out.dump(2) << "\n";
        return exit_ok;
      }
      std::printf("%-34s %-9s %7s %9s %6s %6s   %7s %9s %6s %6s   %8s %8s %9s\n", "run", "role", "bursts", "period", "CV",
                  "growth", "bursts", "period", "CV", "growth", "err(T)", "err(CV)", "speed-up");
      std::printf("%-34s %-9s %31s   %31s\n", "", "", "------- simulator -------", "-------- lattice --------");
      for (const auto& r : rows) {
        auto f = [](const nlohmann::json& x, const char* fmt, double scale = 1.0) {
          char b[32] = "-";
          if (x.is_number()) std::snprintf(b, sizeof b, fmt, scale * x.get<double>());
          return std::string(b);
        };
        std::printf("%-34s %-9s %7ld %9s %6s %6s   %7ld %9s %6s %6s   %8s %8s %9s\n", r["run"].get<std::string>().c_str(),
                    r["role"].get<std::string>().c_str(), r["simulator"]["bursts"].get<long>(),
                    f(r["simulator"]["mean_period"], "%.0f").c_str(), f(r["simulator"]["cv"], "%.3f").c_str(),
                    f(r["simulator"]["attempt_growth"], "%.2f").c_str(), r["lattice"]["bursts"].get<long>(),
                    f(r["lattice"]["mean_period"], "%.0f").c_str(), f(r["lattice"]["cv"], "%.3f").c_str(),
                    f(r["lattice"]["attempt_growth"], "%.2f").c_str(), f(r["period_error"], "%+.1f%%", 100).c_str(),
                    f(r["cv_error"], "%+.1f%%", 100).c_str(), f(r["speedup"], "%.3g").c_str());
      }
      std::printf("held-out runs compared: %d; RMS relative error: mean period %s, CV %s; burst occurrence agrees in %d of %zu\n",
                  n_both, console_number(rms_p, 3).c_str(), console_number(rms_c, 3).c_str(), agree, rows.size());
      std::printf("slope of the lattice's period on the simulator's: %s; over the %d whose simulator CV is below %g: "
                  "RMS period %s, CV %s, slope %s\n",
                  console_number(report.period_slope, 3).c_str(), report.regular_compared,
                  calibration::ValidationReport::regular_cv, console_number(report.rms_period_error_regular, 3).c_str(),
                  console_number(report.rms_cv_error_regular, 3).c_str(),
                  console_number(report.period_slope_regular, 3).c_str());
      if (!a->out.empty())
        std::printf("written: %s, %s%s\n", a->out.c_str(), fs::path(a->out).replace_extension(".json").c_str(),
                    a->write_scene.empty() ? "" : (", " + a->write_scene).c_str());
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
