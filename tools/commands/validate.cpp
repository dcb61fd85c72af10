// shallowbox validate CALIBRATED_SCENE --against RUN_DIR... : a calibration carried to the
// runs' scenes, predicted by the lattice tier and compared with the simulator.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../cli_common.hpp"
#include "../progress.hpp"
#include "shallowbox/calibration/run_targets.hpp"
#include "shallowbox/calibration/prediction.hpp"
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
      "[T] and CV with standard errors from both, relative errors, wall times [s] and the speed-up.\n"
      "Prints a table and the RMS relative errors over the held-out runs where both burst.\n"
      "--write-scene FILE: CALIBRATED with those errors as [lattice] expected_period_error /\n"
      "expected_cv_error, [lattice.domain] (every physics number's range over the runs'\n"
      "scenes) and one [[lattice.validation]] record per run (what its scene changed from\n"
      "CALIBRATED and the errors found there): the file 'shallowbox predict' reads to say where\n"
      "its error bars hold and what the validation found nearest a scene.");
  struct Args {
    std::string calibrated, out, write_scene;
    std::vector<std::string> against;
    long skip = 1000, periods = 0;
    int replicates = 8;
    bool json = false, force = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("calibrated", a->calibrated, "A calibrated scene (from shallowbox calibrate)")->required();
  cmd->add_option("--against", a->against, "Simulator run directories")->required()->expected(1, -1);
  cmd->add_option("--out", a->out, "CSV file for the table");
  cmd->add_option("--write-scene", a->write_scene,
                  "TOML file: the calibrated scene with the held-out errors and the validated domain");
  add_force_flag(*cmd, a->force);
  cmd->add_option("--skip", a->skip, "Periods of each run left out (default 1000)")->check(period_offset());
  cmd->add_option("--periods", a->periods, "Periods per lattice replicate (default: the run's analysed length, >= 10^5)")
      ->check(period_count());
  cmd->add_option("--replicates", a->replicates, "Lattice replicates (default 8)")->check(CLI::Range(1, 100000));
  cmd->add_flag("--json", a->json, "Print JSON");
  cmd->callback([&run, a] {
    run = [a] {
      if (!a->out.empty()) check_output_file(a->out, ".csv", a->force);
      if (!a->write_scene.empty()) check_output_file(a->write_scene, ".toml", a->force);
      std::vector<Scene> run_scenes;
      std::vector<LatticeSettings::ValidationResult> records;
      const Scene calibrated = load_scene(a->calibrated);
      if (!calibrated.lattice) throw BadInput(a->calibrated + ": no [lattice] section: not a calibrated scene");
      const calibration::BurstStatisticsOptions so = calibration::burst_statistics_options(calibrated);
      nlohmann::json rows = nlohmann::json::array();
      std::ostringstream csv;
      csv << "# shallowbox validate " << a->calibrated << ": lattice tier vs simulator; times in T, wall times in s, "
             "relative errors (model - simulator) / simulator\n"
             "run,role,sim_periods,sim_bursts,sim_mean_period,sim_mean_period_se,sim_cv,sim_cv_se,model_periods,model_bursts,"
             "model_mean_period,model_mean_period_se,model_cv,model_cv_se,period_error,cv_error,sim_wall_seconds,"
             "model_wall_seconds,speedup\n";
      double sum_p = 0, sum_c = 0;
      int n_both = 0, agree = 0;
      Progress progress("validate");
      for (std::size_t k = 0; k < a->against.size(); ++k) {
        const std::string& dir = a->against[k];
        const calibration::RunBursts r = calibration::load_run_bursts(dir, a->skip, so);
        run_scenes.push_back(r.scene);
        const calibration::StatisticVector sv = calibration::summarize(r.samples);
        const calibration::StatisticVector se = calibration::bootstrap_errors(r.samples);
        calibration::PredictionOptions po;
        po.replicates = a->replicates;
        po.periods = a->periods > 0 ? a->periods : std::max(100000L, r.samples.periods);
        calibration::BurstPrediction p;
        try {
          p = calibration::predict_bursts(calibration::with_calibration(r.scene, calibrated), po);
        } catch (const InputError& e) {
          throw BadInput(dir + ": " + e.what());  // which run's scene it was
        }
        const bool sim_bursts = r.samples.bursts() >= 3;
        const bool training = calibrated.lattice->calibration.find(dir) != std::string::npos;
        const double ep = sim_bursts && p.occur ? (p.value[0] - sv[0]) / sv[0] : std::nan("");
        const double ec = sim_bursts && p.occur && std::isfinite(p.value[1]) ? (p.value[1] - sv[1]) / sv[1] : std::nan("");
        agree += sim_bursts == p.occur;
        records.push_back(calibration::validation_result(dir, training, r.scene, calibrated, sim_bursts, p.occur, ep, ec));
        if (!training && std::isfinite(ep) && std::isfinite(ec)) sum_p += ep * ep, sum_c += ec * ec, ++n_both;
        // Time to answer: the simulator's run against the lattice's (which simulates at least as many periods).
        const double speedup = p.wall_seconds > 0 && r.wall_seconds > 0 ? r.wall_seconds / p.wall_seconds : std::nan("");
        csv << dir << "," << (training ? "training" : "held-out") << "," << r.samples.periods << "," << r.samples.bursts() << ","
            << (sim_bursts ? cell(sv[0]) : "") << "," << (sim_bursts ? cell(se[0]) : "") << "," << cell(sv[1]) << "," << cell(se[1])
            << "," << p.periods << "," << p.bursts << "," << (p.occur ? cell(p.value[0]) : "") << "," << cell(p.period_error) << ","
            << cell(p.value[1]) << "," << cell(p.cv_error) << "," << cell(ep) << "," << cell(ec) << "," << cell(r.wall_seconds) << ","
            << cell(p.wall_seconds) << "," << cell(speedup) << "\n";
        rows.push_back({{"run", dir},
                        {"role", training ? "training" : "held-out"},
                        {"simulator", {{"periods", r.samples.periods}, {"bursts", r.samples.bursts()},
                                       {"mean_period", sim_bursts ? number_or_null(sv[0]) : nlohmann::json(nullptr)},
                                       {"mean_period_se", sim_bursts ? number_or_null(se[0]) : nlohmann::json(nullptr)},
                                       {"cv", number_or_null(sv[1])}, {"cv_se", number_or_null(se[1])},
                                       {"wall_seconds", r.wall_seconds}}},
                        {"lattice", {{"periods", p.periods}, {"bursts", p.bursts}, {"occur", p.occur},
                                     {"mean_period", p.occur ? number_or_null(p.value[0]) : nlohmann::json(nullptr)},
                                     {"mean_period_se", number_or_null(p.period_error)}, {"cv", number_or_null(p.value[1])},
                                     {"cv_se", number_or_null(p.cv_error)}, {"wall_seconds", p.wall_seconds}}},
                        {"period_error", number_or_null(ep)},
                        {"cv_error", number_or_null(ec)},
                        {"speedup", number_or_null(speedup)}});
        progress(static_cast<long>(k + 1), static_cast<long>(a->against.size()));
      }
      const double rms_p = n_both > 0 ? std::sqrt(sum_p / n_both) : std::nan("");
      const double rms_c = n_both > 0 ? std::sqrt(sum_c / n_both) : std::nan("");
      if (!a->out.empty()) write_file_atomically(a->out, csv.str());
      if (!a->write_scene.empty()) {
        if (n_both == 0) throw BadInput("--write-scene: no held-out run where both tiers burst: no error to record");
        Scene validated = calibrated;
        validated.lattice->expected_period_error = rms_p;
        validated.lattice->expected_cv_error = rms_c;
        validated.lattice->domain = calibration::validated_domain(run_scenes);
        validated.lattice->domain_settings = calibration::validated_settings(run_scenes);
        validated.lattice->validation_runs = records;
        write_file_atomically(a->write_scene, "# shallowbox validate " + a->calibrated + ": the calibrated scene with its held-out errors\n"
                                              "# and the domain they were measured on\n" + to_toml(validated));
      }
      const nlohmann::json out = {{"calibrated_scene", a->calibrated},
                                  {"runs", rows},
                                  {"held_out_compared", n_both},
                                  {"rms_period_error", number_or_null(rms_p)},
                                  {"rms_cv_error", number_or_null(rms_c)},
                                  {"occurrence_agrees", agree},
                                  {"units", {{"time", "T"}, {"wall", "s"}}}};
      if (a->json) {
        std::cout << out.dump(2) << "\n";
        return exit_ok;
      }
      std::printf("%-34s %-9s %7s %9s %6s   %7s %9s %6s   %8s %8s %9s\n", "run", "role", "bursts", "period", "CV", "bursts",
                  "period", "CV", "err(T)", "err(CV)", "speed-up");
      std::printf("%-34s %-9s %24s   %24s\n", "", "", "--- simulator ---", "--- lattice ---");
      for (const auto& r : rows) {
        auto f = [](const nlohmann::json& x, const char* fmt, double scale = 1.0) {
          char b[32] = "-";
          if (x.is_number()) std::snprintf(b, sizeof b, fmt, scale * x.get<double>());
          return std::string(b);
        };
        std::printf("%-34s %-9s %7ld %9s %6s   %7ld %9s %6s   %8s %8s %9s\n", r["run"].get<std::string>().c_str(),
                    r["role"].get<std::string>().c_str(), r["simulator"]["bursts"].get<long>(),
                    f(r["simulator"]["mean_period"], "%.0f").c_str(), f(r["simulator"]["cv"], "%.3f").c_str(),
                    r["lattice"]["bursts"].get<long>(), f(r["lattice"]["mean_period"], "%.0f").c_str(),
                    f(r["lattice"]["cv"], "%.3f").c_str(), f(r["period_error"], "%+.1f%%", 100).c_str(),
                    f(r["cv_error"], "%+.1f%%", 100).c_str(), f(r["speedup"], "%.3g").c_str());
      }
      std::printf("held-out runs compared: %d; RMS relative error: mean period %s, CV %s; burst occurrence agrees in %d of %zu\n",
                  n_both, std::isfinite(rms_p) ? number_text(rms_p).c_str() : "-", std::isfinite(rms_c) ? number_text(rms_c).c_str() : "-",
                  agree, rows.size());
      if (!a->out.empty()) std::printf("written: %s\n", a->out.c_str());
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
