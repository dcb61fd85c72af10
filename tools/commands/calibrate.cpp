// shallowbox calibrate SCENE --against RUN_DIR... --out DIR: the lattice model's free
// parameters fitted to simulator runs (src/shallowbox/calibration, docs/calibration.md).
#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <sstream>

#include "../cli_common.hpp"
#include "../mpi_ranks.hpp"
#include "../progress.hpp"
#include "shallowbox/calibration/calibration_report.hpp"
#include "shallowbox/calibration/lattice_calibration.hpp"
#include "shallowbox/calibration/prediction.hpp"
#include "shallowbox/calibration/run_keys.hpp"
#include "shallowbox/calibration/run_targets.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/lattice/lattice_scene.hpp"

namespace shallowbox::cli {

namespace {
namespace fs = std::filesystem;
using namespace shallowbox::calibration;

// The objective's lattice runs split across MPI ranks: each rank runs its block of jobs
// (OpenMP within), the bursts travel as doubles, every rank gets all of them in job order,
// so every rank's optimiser sees the same chi2 and takes the same steps.
JobRunner mpi_job_runner(const MpiRanks& ranks) {
  return [&ranks](long jobs, const std::function<BurstSamples(long)>& job) {
    const auto [begin, end] = ranks.block(jobs);
    const std::vector<BurstSamples> mine = run_jobs_here(end - begin, [&](long k) { return job(begin + k); });
    std::vector<double> flat;
    auto put = [&flat](const std::vector<double>& v) {
      flat.push_back(static_cast<double>(v.size()));
      flat.insert(flat.end(), v.begin(), v.end());
    };
    for (const auto& s : mine) {
      flat.push_back(static_cast<double>(s.periods));
      put(s.intervals), put(s.sizes), put(s.peaks), put(s.jumps);
    }
    const std::string all = ranks.all_gather(std::string(reinterpret_cast<const char*>(flat.data()), flat.size() * sizeof(double)));
    std::vector<double> in(all.size() / sizeof(double));
    std::memcpy(in.data(), all.data(), in.size() * sizeof(double));
    std::vector<BurstSamples> out(static_cast<std::size_t>(jobs));
    std::size_t at = 0;
    auto get = [&](std::vector<double>& v) {
      const auto n = static_cast<std::size_t>(in.at(at++));
      v.assign(in.begin() + static_cast<long>(at), in.begin() + static_cast<long>(at + n));
      at += n;
    };
    for (auto& s : out) {
      s.periods = static_cast<long>(in.at(at++));
      get(s.intervals), get(s.sizes), get(s.peaks), get(s.jumps);
    }
    return out;
  };
}

// KEY=LO:HI or KEY=LO:HI:log (KEY with or without "lattice.").
FreeParameter parse_free(const std::string& text) {
  const auto eq = text.find('=');
  const std::string bad = "--free " + text + ": expected KEY=LOWER:UPPER or KEY=LOWER:UPPER:log (e.g. edge_trigger=1e-6:1e-2:log)";
  if (eq == std::string::npos) throw BadInput(bad);
  FreeParameter f;
  f.key = text.substr(0, eq);
  if (f.key.rfind("lattice.", 0) == 0) f.key = f.key.substr(8);
  std::vector<std::string> parts;
  std::stringstream ss(text.substr(eq + 1));
  for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
  if (parts.size() < 2 || parts.size() > 3 || (parts.size() == 3 && parts[2] != "log")) throw BadInput(bad);
  try {
    std::size_t used = 0;
    f.lower = std::stod(parts[0], &used);
    if (used != parts[0].size()) throw BadInput(bad);
    f.upper = std::stod(parts[1], &used);
    if (used != parts[1].size()) throw BadInput(bad);
  } catch (const std::logic_error&) {
    throw BadInput(bad);
  }
  f.log_scale = parts.size() == 3;
  return f;
}

}  // namespace

void register_calibrate(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "calibrate",
      "Fit the lattice model's free parameters to simulator runs (docs/calibration.md). Each\n"
      "RUN_DIR (from 'shallowbox simulate') gives its bursts in E_Hh after --skip periods and seven\n"
      "statistics with bootstrap errors: mean period [T], CV, mean size [m_L (sigma omega)^2 T],\n"
      "size CV, mean peak E_Hh [m_L (sigma omega)^2], delta jump, and the share of the chain-reaction\n"
      "attempts that grew into a burst (binomial error; matched only when --statistics names it).\n"
      "For every trial parameter set the lattice model runs --replicates times on each run's own\n"
      "scene (fixed point energies from the maps tier follow the scene) with the same seeds every\n"
      "time (common random numbers),\n"
      "and chi2 = sum ((model - run) / error)^2 is minimised with NLopt: bobyqa or neldermead\n"
      "(local, restarted from the best point), crs2 or direct (global, then polished by\n"
      "neldermead), within the --free bounds. Uncertainty: Gauss-Newton standard errors and\n"
      "correlations, and with --bootstrap B a bootstrap (bursts resampled, fresh seeds, refit).\n"
      "Writes DIR/scene.toml (SCENE with the fitted [lattice] values; its quiescent_share set to\n"
      "the runs' median E_Hh) and DIR/calibration.json (the fit report); prints a table.\n"
      "--run-keys FILE: per-run [lattice] values (CSV `run,KEY,...`, docs/calibration.md), set on\n"
      "each run's scene after SCENE's, for a value the lattice takes from a measurement of that\n"
      "scene (closing_ready from the cluster probe); they are not fitted and not written to\n"
      "DIR/scene.toml, whose provenance names the file.\n"
      "Under 'mpirun -np K' the lattice runs of every evaluation are split across the ranks (the\n"
      "result is the single-process one; rank 0 writes it).");
  struct Args {
    SceneArguments scene;
    std::vector<std::string> against, free, statistics;
    std::string out, method = "bobyqa", run_keys;
    int evaluations = 150, replicates = 4, bootstrap = 0, threads = 0;
    long periods = 0, skip = -1, min_gap = -1, jump_window = 50;
    double threshold = 0, hysteresis = 0, floor = 0.05;
    std::uint64_t seed = 1;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  a->scene.add_to(*cmd);
  cmd->add_flag("--json", a->json, "Print calibration.json (with the files written) on standard output instead of the table");
  cmd->add_option("--against", a->against, "Simulator run directories to match (one or more; an ensemble directory of simulate --seeds counts as one run, its seeds pooled)")->required()->expected(1, -1);
  cmd->add_option("--out", a->out, "Output directory (created; must be empty or absent)")->required();
  cmd->add_option("--free", a->free,
                  "A free parameter KEY=LOWER:UPPER[:log] (repeatable); default edge_trigger=1e-6:1e-2:log,\n"
                  "recompression_rate=1e-4:0.05:log, propagation=0.3:1, expansion=0.02:0.9,\n"
                  "excitation_share=0.005:1:log");
  cmd->add_option("--method", a->method, "bobyqa (default), neldermead, crs2 or direct")
      ->check(CLI::IsMember({"bobyqa", "neldermead", "crs2", "direct"}));
  cmd->add_option("--evaluations", a->evaluations, "Objective evaluations (default 150)")->check(CLI::Range(4, 1000000));
  cmd->add_option("--replicates", a->replicates, "Lattice runs per target and evaluation (default 4)")->check(CLI::Range(1, 10000));
  cmd->add_option("--periods", a->periods, "Periods T per lattice run (default: as long as the run)")->check(period_count());
  cmd->add_option("--seed", a->seed, "First seed of the common random numbers, 0 .. 10^15 (default 1)")->check(real_range(0, 1e15));
  cmd->add_option("--bootstrap", a->bootstrap, "Bootstrap refits for the uncertainty (default 0: Gauss-Newton only)")
      ->check(CLI::Range(0, 10000));
  const std::vector<std::string> names(statistic_names.begin(), statistic_names.end());
  std::string listed;
  for (const auto& n : names) listed += " " + n;
  cmd->add_option("--statistics", a->statistics, "Statistics to match (default the first six):" + listed)
      ->check(CLI::IsMember(names));
  cmd->add_option("--skip", a->skip, "Periods of each run left out (mixing transient; default 1000, or a tenth of a run shorter than 10000 periods)")->check(period_offset());
  cmd->add_option("--threshold", a->threshold, "Burst start, x the scene's burst reference: the run's median E_Hh or the heavy fixed point's E_v (default: the scene's burst_threshold)")
      ->check(positive_real());
  cmd->add_option("--hysteresis", a->hysteresis, "Burst end, x median (default: the scene's burst_hysteresis)")
      ->check(positive_real());
  cmd->add_option("--min-gap", a->min_gap, "Merge bursts closer than this many periods (default: the scene's burst_min_gap)")->check(period_offset());
  cmd->add_option("--jump-window", a->jump_window, "Periods before/after a burst for the delta jump (default 50)")
      ->check(period_count());
  cmd->add_option("--error-floor", a->floor, "Relative error floor of every statistic (default 0.05)")->check(real_range(0.0, 10.0));
  cmd->add_option("--run-keys", a->run_keys, "CSV of per-run [lattice] values (header run,KEY,...; one row per run)");
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: all cores; results do not depend on it)")
      ->check(CLI::Range(1, 1024));
  cmd->callback([&run, a] {
    run = [a] {
      Scene scene = a->scene.load();
      if (!scene.lattice) scene.lattice = LatticeSettings{};
      const fs::path dir(a->out);
      if (fs::exists(dir) && !fs::is_empty(dir)) throw BadInput("--out " + dir.string() + ": exists and is not empty");
      const AnalysisSettings as = scene.analysis.value_or(AnalysisSettings{});
      ObjectiveOptions oo;
      oo.replicates = a->replicates;
      oo.periods = a->periods;
      oo.seed = a->seed;
      oo.relative_floor = a->floor;
      const MpiRanks& ranks = mpi_ranks();
      if (ranks.size() > 1) oo.runner = mpi_job_runner(ranks);
      oo.statistics.bursts.threshold = a->threshold > 0 ? a->threshold : as.burst_threshold;
      oo.statistics.bursts.hysteresis = a->hysteresis > 0 ? a->hysteresis : as.burst_hysteresis;
      oo.statistics.bursts.min_gap = a->min_gap >= 0 ? a->min_gap : as.burst_min_gap;
      oo.statistics.jump_window = a->jump_window;
      oo.statistics.fixed_point_reference = as.burst_reference == BurstReference::fixed_point;
      if (oo.statistics.bursts.hysteresis > oo.statistics.bursts.threshold)
        throw BadInput("--hysteresis " + number_text(oo.statistics.bursts.hysteresis) + ": expected at most the threshold " +
                       number_text(oo.statistics.bursts.threshold));
      if (!a->statistics.empty()) {
        oo.use.fill(false);
        for (const auto& s : a->statistics)
          for (int k = 0; k < statistic_count; ++k)
            if (statistic_names[k] == s) oo.use[k] = true;
      }
      std::vector<FreeParameter> free;
      for (const auto& f : a->free) free.push_back(parse_free(f));
      if (free.empty()) {
        for (const auto& f : default_free_parameters())
          if (f.key != "excitation_share" || !scene.lattice->excitation_energy) free.push_back(f);
      }
      const RunKeys run_keys = a->run_keys.empty() ? RunKeys{} : read_run_keys(a->run_keys);
      for (const auto& key : run_keys.keys)
        for (const auto& f : free)
          if (key == "lattice." + f.key)
            throw BadInput("--run-keys " + a->run_keys + ": " + key + " is also --free; a per-run value is not fitted");
      for (const auto& r : a->against)
        if (!run_keys.empty() && !run_keys.has(r)) throw BadInput("--run-keys " + a->run_keys + ": no row for run " + r);
      std::vector<CalibrationTarget> targets;
      for (const auto& r : a->against) {
        targets.push_back(load_calibration_target(r, scene.lattice, a->skip, oo.statistics));
        targets.back().scene = with_run_keys(run_keys, r, targets.back().scene);
      }
      if (a->threads > 0) omp_set_num_threads(a->threads);
      std::optional<LatticeObjective> objective;
      objective.emplace(targets, free, oo);
      CalibrationOptions co;
      co.method = method_from_string(a->method);
      co.max_evaluations = a->evaluations;
      co.bootstrap = a->bootstrap;
      Progress progress("calibrate");
      const long total = a->evaluations + 2L * static_cast<long>(free.size()) +
                         (co.method == Method::crs2 || co.method == Method::direct ? co.polish_evaluations : 0) +
                         static_cast<long>(a->bootstrap) * (co.bootstrap_evaluations + 1);
      const CalibrationResult result =
          calibrate(*objective, co, [&](int done, double) {
            if (ranks.root()) progress(std::min<long>(done, total - 1), total);
          });
      if (ranks.root()) progress(total, total);

      // The calibrated scene (fitted values, quiet level, provenance, the detection matched).
      std::string runs;
      for (const auto& r : a->against) runs += (runs.empty() ? "" : ", ") + r;
      const std::time_t now = std::time(nullptr);
      char date[16];
      std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
      const Scene calibrated =
          calibrated_scene(scene, *objective, result,
                           "shallowbox calibrate (" + a->method + ", chi2 " + number_text(result.best.chi2) + " for " +
                               std::to_string(result.degrees_of_freedom) + " dof) against " + runs +
                               (a->run_keys.empty() ? "" : " with the per-run values of " + a->run_keys) + ", " + date);
      const std::string text = to_toml(calibrated);

      nlohmann::json report = calibration_report_json(*objective, result, {a->scene.path, a->method, a->skip});
      if (!run_keys.empty()) {  // what each target's scene was given besides the shared [lattice]
        nlohmann::json given = nlohmann::json::object();
        for (const auto& r : a->against) {
          const RunKeys::Row* row = run_keys.find(r);
          nlohmann::json values = nlohmann::json::object();
          for (std::size_t c = 0; c < run_keys.keys.size(); ++c) values[run_keys.keys[c]] = row->values[c];
          given[r] = values;
        }
        report["run_keys"] = {{"file", a->run_keys}, {"values", given}};
      }
      if (!ranks.root()) return exit_ok;  // every rank has the same result; rank 0 writes it
      fs::create_directories(dir);
      write_file_atomically(dir / "calibration.json", report.dump(2) + "\n");
      write_file_atomically(dir / "scene.toml", text);

      if (a->json) {
        nlohmann::json shown = report;
        shown["written"] = {(dir / "scene.toml").string(), (dir / "calibration.json").string()};
        std::printf("%s\n", shown.dump(2).c_str());
        return exit_ok;
      }
      std::printf("%s; %s\n", result.message.c_str(), result.status.c_str());
      std::printf("  %-28s %12s %12s   %s\n", "parameter", "value", "std. error", "bounds");
      for (const auto& p : result.parameters) {
        char se[32] = "unbounded";
        if (std::isfinite(p.standard_error)) std::snprintf(se, sizeof se, "%.4g", p.standard_error);
        std::printf("  %-28s %12.5g %12s   [%g, %g]", ("lattice." + p.key).c_str(), p.value, se, p.lower, p.upper);
        if (result.bootstrap_done > 0) std::printf("  bootstrap 16-84%%: %.4g - %.4g", p.bootstrap_low, p.bootstrap_high);
        std::printf("\n");
      }
      for (std::size_t t = 0; t < targets.size(); ++t) {
        std::printf("  %s: %s\n", targets[t].name.c_str(), counted(targets[t].samples.bursts(), "burst").c_str());
        for (int k = 0; k < statistic_count; ++k)
          std::printf("    %-12s run %10.4g +- %-10.3g model %10.4g%s\n", std::string(statistic_names[k]).c_str(),
                      targets[t].value[k], targets[t].error[k], result.best.model[t][k], oo.use[k] ? "" : "  (not matched)");
      }
      std::printf("  written: %s, %s\n", (dir / "scene.toml").c_str(), (dir / "calibration.json").c_str());
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
