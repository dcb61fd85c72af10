// shallowbox sweep SCENE --param KEY=FROM:TO:COUNT [--param ...] --seeds A:B --periods N --out DIR
// The full simulator over a grid of scene values x seeds, each run analysed as it finishes.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <sstream>

#include "../cli_common.hpp"
#include "../mpi_ranks.hpp"
#include "../progress.hpp"
#include "shallowbox/runs/directory_lock.hpp"
#include "shallowbox/runs/run_analysis.hpp"
#include "shallowbox/runs/run_directory.hpp"
#include "shallowbox/core/output.hpp"
#include "simulate_run.hpp"

namespace shallowbox::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// One axis of the grid: a scene key and its values.
struct SweepAxis {
  std::string key;
  std::vector<double> values;
};

// KEY=FROM:TO:COUNT (as scan) or KEY=V1,V2,... (any values, e.g. log-spaced; one is a single
// value).  KEY may be KEY1+KEY2+...: every one of them takes the axis' value.
SweepAxis parse_sweep_axis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq != std::string::npos && (text.find(',', eq) != std::string::npos || text.find(':', eq) == std::string::npos)) {
    SweepAxis a{text.substr(0, eq), {}};
    std::stringstream list(text.substr(eq + 1));
    for (std::string item; std::getline(list, item, ',');) {
      char* end = nullptr;
      const double v = std::strtod(item.c_str(), &end);
      if (item.empty() || *end != '\0' || !std::isfinite(v))
        throw BadInput("--param " + text + ": '" + item + "' is not a number (KEY=V1,V2,... or KEY=FROM:TO:COUNT)");
      a.values.push_back(v);
    }
    return a;
  }
  const maps::ScanAxis s = parse_scan_axis(text);
  SweepAxis a{s.key, {}};
  for (int i = 0; i < s.count; ++i) a.values.push_back(s.value(i));
  return a;
}

// The columns of sweep.csv: name[units], one per statistic, from a run's analysis record.
struct Statistic {
  const char* column;
  const char* units;  // "" for dimensionless
  std::function<double(const json&)> get;
};

double field(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nan("");
  if (it->is_boolean()) return it->get<bool>() ? 1.0 : 0.0;
  return it->get<double>();
}

// The trigger hazard pooled over analyze's area-fraction bins inside [lo, hi): bursts / periods.
double hazard_between(const json& j, double lo, double hi) {
  const auto it = j.find("trigger_hazard");
  if (it == j.end() || !it->is_array()) return std::nan("");
  double bursts = 0, periods = 0;
  for (const json& b : *it)
    if (b["area_fraction"][0].get<double>() >= lo - 1e-12 && b["area_fraction"][1].get<double>() <= hi + 1e-12)
      bursts += b["bursts"].get<double>(), periods += b["periods"].get<double>();
  return periods > 0 ? bursts / periods : std::nan("");
}

const std::vector<Statistic>& statistics() {
  static const std::vector<Statistic> s = {
      {"periods_analysed", "T", [](const json& j) { return field(j, "periods"); }},
      {"bursts", "", [](const json& j) { return field(j, "bursts"); }},
      {"burst_rate", "1/T", [](const json& j) { return field(j, "burst_rate"); }},
      {"mean_period", "T", [](const json& j) { return field(j, "mean_period"); }},
      {"cv", "", [](const json& j) { return field(j, "cv"); }},
      {"psd_delta_peak_period", "T", [](const json& j) { return field(j, "psd_delta_peak_period"); }},
      {"psd_delta_peak_p", "", [](const json& j) { return field(j, "psd_delta_peak_p_value"); }},
      {"psd_delta_significant", "", [](const json& j) { return field(j, "psd_delta_peak_significant"); }},
      {"psd_E_Hh_peak_period", "T", [](const json& j) { return field(j, "psd_peak_period"); }},
      {"psd_E_Hh_peak_p", "", [](const json& j) { return field(j, "psd_peak_p_value"); }},
      {"E_Hv_between", "m_L*(sigma*omega)^2", [](const json& j) { return field(j, "E_Hv_between_bursts"); }},
      {"E_Hv_fixed_point", "m_L*(sigma*omega)^2", [](const json& j) { return field(j, "fixed_point_energy"); }},
      {"E_Hv_between_over_fixed_point", "",
       [](const json& j) { return field(j, "E_Hv_between_bursts") / field(j, "fixed_point_energy"); }},
      {"sigma_Hz_between", "sigma", [](const json& j) { return field(j, "sigma_Hz_between_bursts"); }},
      {"sigma_Hz_jump", "", [](const json& j) { return field(j, "sigma_Hz_jump"); }},
      {"xcorr_lag", "T", [](const json& j) { return field(j, "xcorr_lag"); }},
      {"xcorr_r", "", [](const json& j) { return field(j, "xcorr_max"); }},
      {"E_Lh_before", "m_L*(sigma*omega)^2", [](const json& j) { return field(j, "E_Lh_before_bursts"); }},
      {"E_Hh_before", "m_L*(sigma*omega)^2", [](const json& j) { return field(j, "E_Hh_before_bursts"); }},
      {"E_Lh_over_E_Hh_before", "",
       [](const json& j) { return field(j, "E_Lh_before_bursts") / field(j, "E_Hh_before_bursts"); }},
      {"delta_between", "sigma", [](const json& j) { return field(j, "delta_between_bursts"); }},
      {"cluster_size_between", "", [](const json& j) { return field(j, "cluster_size_between_bursts"); }},
      {"cluster_area_fraction_between", "", [](const json& j) { return field(j, "cluster_area_fraction_between_bursts"); }},
      {"cluster_offset_between", "sigma", [](const json& j) { return field(j, "cluster_offset_between_bursts"); }},
      {"light_inside_between", "", [](const json& j) { return field(j, "light_inside_between_bursts"); }},
      {"light_inside_before", "", [](const json& j) { return field(j, "light_inside_before_bursts"); }},
      {"recompaction_time", "T", [](const json& j) { return field(j, "recompaction_time"); }},
      {"wait_after_recompaction", "T", [](const json& j) { return field(j, "wait_after_recompaction"); }},
      {"burst_expansion", "", [](const json& j) { return field(j, "burst_expansion"); }},
      {"hazard_gathered", "1/T", [](const json& j) { return hazard_between(j, 0.45, 0.65); }},
      {"hazard_closed", "1/T", [](const json& j) { return hazard_between(j, 0.72, 1.0); }},
      {"attempt_rate", "1/T", [](const json& j) { return field(j, "attempt_rate"); }},
      {"attempt_growth", "", [](const json& j) { return field(j, "attempt_growth"); }},
      {"events", "", [](const json& j) { return field(j, "events"); }},
      {"wall_seconds", "s", [](const json& j) { return field(j, "wall_seconds"); }},
  };
  return s;
}

std::string header_name(const Statistic& s) { return std::string(s.column) + (*s.units ? std::string("[") + s.units + "]" : ""); }

std::string cell_name(long cell) {
  char name[32];
  std::snprintf(name, sizeof name, "cell_%04ld", cell);
  return name;
}

// Mean and sample standard deviation of the finite values.
std::pair<double, double> mean_sd(const std::vector<double>& v) {
  double s = 0, s2 = 0;
  long n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, s2 += x * x, ++n;
  if (n == 0) return {std::nan(""), std::nan("")};
  const double m = s / static_cast<double>(n);
  return {m, n > 1 ? std::sqrt(std::max(0.0, (s2 - static_cast<double>(n) * m * m) / static_cast<double>(n - 1))) : std::nan("")};
}

struct Args {
  SceneArguments scene;
  std::vector<std::string> params;
  std::string seeds, out;
  long periods = 0, skip = -1, checkpoint_every = 1000;
  int threads = 0, surrogates = 200;
  double threshold = 0, hysteresis = 0;
  long min_gap = -1;
  bool no_plot = false, force = false, json = false;
};

int run_sweep(const Args& a) {
  const MpiRanks& ranks = mpi_ranks();
  if (a.params.empty() || a.params.size() > 2) throw BadInput("--param: expected one or two axes KEY=FROM:TO:COUNT or KEY=V1,V2,...");
  std::vector<SweepAxis> axes;
  for (const auto& p : a.params) axes.push_back(parse_sweep_axis(p));
  if (axes.size() == 2 && axes[0].key == axes[1].key) throw BadInput("--param " + axes[1].key + ": the same key on both axes");
  const auto [first_seed, last_seed] = parse_seed_range(a.seeds, "1:4");
  const long skip = a.skip >= 0 ? a.skip : runs::default_skip(a.periods);  // as every command reading bursts
  // With --json, standard output is the JSON: the progress lines go to standard error.
  std::FILE* progress_out = a.json ? stderr : stdout;
  if (skip + 16 > a.periods)
    throw BadInput("--skip " + std::to_string(skip) + ": at least 16 of the --periods " + std::to_string(a.periods) +
                   " must remain for the analysis");
  const Scene base = a.scene.load();
  if (!base.box.has_plates()) throw BadInput(a.scene.path + ": sweep runs shallow-box scenes (this one is periodic_3d)");

  // Every cell's scene, through the loader's own checks: a bad value stops the sweep before
  // anything runs, naming the cell and the key.
  const long n1 = static_cast<long>(axes[0].values.size()), n2 = axes.size() > 1 ? static_cast<long>(axes[1].values.size()) : 1;
  const long cells = n1 * n2, seeds = last_seed - first_seed + 1, runs = cells * seeds;
  std::vector<Scene> scene_of(static_cast<std::size_t>(cells));
  std::vector<std::vector<double>> value_of(static_cast<std::size_t>(cells));
  std::vector<runs::RunAnalysis> analysis_of(static_cast<std::size_t>(cells));
  runs::BurstLevels levels;
  if (a.threshold > 0) levels.threshold = a.threshold;
  if (a.hysteresis > 0) levels.hysteresis = a.hysteresis;
  if (a.min_gap >= 0) levels.min_gap = a.min_gap;
  for (long c = 0; c < cells; ++c) {
    std::vector<std::string> overrides = a.scene.overrides;
    std::string where;
    for (std::size_t k = 0; k < axes.size(); ++k) {
      const double v = axes[k].values[static_cast<std::size_t>(k == 0 ? c / n2 : c % n2)];
      value_of[c].push_back(v);
      // KEY1+KEY2: one axis setting several keys to the same value (e.g. both species' beta0).
      std::stringstream keys(axes[k].key);
      for (std::string key; std::getline(keys, key, '+');) overrides.push_back(key + "=" + number_text(v));
      where += (where.empty() ? "" : ", ") + axes[k].key + " = " + number_text(v);
    }
    try {
      scene_of[c] = load_scene(a.scene.path, overrides);
      if (!a.force) check_feasible(scene_of[c]);
      analysis_of[c] = runs::run_analysis(scene_of[c], levels, a.surrogates);
    } catch (const SceneError& e) {
      throw BadInput("sweep " + cell_name(c) + " (" + where + "):\n" + e.what());
    } catch (const BadInput& e) {
      throw BadInput("sweep " + cell_name(c) + " (" + where + "): " + e.what());
    }
    Scene& s = scene_of[c];
    if (!s.simulation) s.simulation = SimulationSettings{};
    s.simulation->periods = a.periods;
    s.simulation->checkpoint_every = a.checkpoint_every;
    s.simulation->snapshot_every = a.periods;  // the start and the end only
  }

  const fs::path dir(a.out);
  fs::create_directories(dir);
  std::optional<runs::DirectoryLock> lock;
  if (ranks.root()) lock.emplace(dir, "sweep");
  // The plan: what makes the runs these runs.  A directory holding another plan is refused.
  json plan = {{"scene", to_toml(base)}, {"periods", a.periods}, {"seeds", {first_seed, last_seed}}, {"axes", json::array()}};
  for (const auto& ax : axes) plan["axes"].push_back({{"key", ax.key}, {"values", ax.values}});
  if (std::ifstream in(dir / "sweep_plan.json"); in) {
    json previous;
    try {
      previous = json::parse(in);
    } catch (const json::exception&) {
      throw BadInput(dir.string() + "/sweep_plan.json: not JSON; not a sweep directory");
    }
    // The same sweep: the same axes, seeds and periods, and the same scene as far as the runs go
    // (runs::same_simulated_scene: a changed [lattice] or [maps] of the base scene, such as a
    // refit of the bundled scene, does not make its runs another sweep's).
    bool same = previous.is_object() && previous.value("periods", json()) == plan["periods"] &&
                previous.value("seeds", json()) == plan["seeds"] && previous.value("axes", json()) == plan["axes"] &&
                previous.contains("scene") && previous["scene"].is_string();
    if (same) {
      try {
        same = runs::same_simulated_scene(parse_scene(previous["scene"].get<std::string>(), "sweep_plan.json"), base);
      } catch (const InputError&) {
        same = false;
      }
    }
    if (!same)
      throw BadInput("--out " + dir.string() + ": holds another sweep (its sweep_plan.json differs: scene, axes, seeds or periods)");
  } else if (ranks.root()) {
    if (!runs::DirectoryLock::empty_but_the_lock(dir))
      throw BadInput("--out " + dir.string() + ": exists, is not empty and is not a sweep directory");
    write_file_atomically(dir / "sweep_plan.json", plan.dump(2) + "\n");
  }

  // This rank's runs, the threads taking them one at a time.
  const auto [begin, end] = ranks.block(runs);
  if (a.threads > 0) omp_set_num_threads(a.threads);
  std::vector<json> record(static_cast<std::size_t>(end - begin));
  std::mutex report;
  std::atomic<long> done{0}, simulated{0};
  std::exception_ptr failure;
  int status = exit_ok;
  const auto start = std::chrono::steady_clock::now();
  std::fprintf(progress_out, "sweep: %ld cells x %ld seeds = %ld runs of %ld T%s into %s\n", cells, seeds, runs, a.periods,
              ranks.size() > 1 ? (", " + std::to_string(end - begin) + " on this rank").c_str() : "", dir.c_str());
  std::fflush(progress_out);
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = begin; k < end; ++k) {
    try {
      const long cell = k / seeds, seed = first_seed + k % seeds;
      const fs::path run_dir = dir / cell_name(cell) / ("seed_" + std::to_string(seed));
      Scene s = scene_of[static_cast<std::size_t>(cell)];
      s.simulation->seed = static_cast<std::uint64_t>(seed);
      const runs::RunDirectory run{run_dir};
      json summary = runs::read_summary(run);
      bool ran = false;
      if (summary.value("periods", 0L) < a.periods) {
        const bool resume = fs::exists(run.checkpoint());
        if (!resume && fs::exists(run_dir)) fs::remove_all(run_dir);  // killed before its first checkpoint
        const int rc = simulate_one(s, run_dir, resume, true);
        summary = runs::read_summary(run);
        ran = true;
        if (rc != exit_ok) {
          std::lock_guard<std::mutex> guard(report);
          status = std::max(status, rc);
        }
      }
      const runs::RunAnalysis& setup = analysis_of[static_cast<std::size_t>(cell)];
      const analysis::RunStatistics st = analysis::run_statistics(runs::read_series(run, skip), setup.options);
      json r = runs::run_statistics_json(st, setup, skip);
      r["run"] = run_dir.string();
      write_file_atomically(run_dir / "analysis.json", r.dump(2) + "\n");
      r["cell"] = cell;
      r["seed"] = seed;
      r["events"] = summary.value("events", 0LL);
      r["wall_seconds"] = summary.value("wall_seconds", 0.0);
      r["overlaps"] = summary.value("overlaps", 0LL);
      r.erase("burst_list");
      record[static_cast<std::size_t>(k - begin)] = r;
      const long now_done = ++done;
      const long now_simulated = ran ? ++simulated : simulated.load();
      std::lock_guard<std::mutex> guard(report);
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const long left = (end - begin) - now_done;
      const std::string eta = now_simulated > 0 ? Progress::duration(elapsed / static_cast<double>(now_simulated) * static_cast<double>(left))
                                                : std::string("-");
      std::string where;
      for (std::size_t x = 0; x < axes.size(); ++x)
        where += (where.empty() ? "" : ", ") + axes[x].key + " = " + number_text(value_of[cell][x]);
      std::fprintf(progress_out, "sweep: %ld/%ld %s seed %ld (%s): %s; %s, CV %s, PSD(delta) peak %s T p %s; ETA %s\n", now_done,
                  end - begin, cell_name(cell).c_str(), seed, where.c_str(), ran ? "simulated" : "already done",
                  counted(r.value("bursts", 0L), "burst").c_str(), r["cv"].is_null() ? "-" : console_number(r["cv"].get<double>()).c_str(),
                  r["psd_delta_peak_period"].is_null() ? "-" : console_number(r["psd_delta_peak_period"].get<double>()).c_str(),
                  r["psd_delta_peak_p_value"].is_null() ? "-" : console_number(r["psd_delta_peak_p_value"].get<double>(), 2).c_str(),
                  eta.c_str());
      std::fflush(progress_out);
    } catch (...) {
      std::lock_guard<std::mutex> guard(report);
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) {
    if (ranks.size() > 1) {
      try {
        std::rethrow_exception(failure);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "shallowbox sweep, rank %d: %s\n", ranks.rank(), e.what());
      }
      ranks.abort(exit_failure);
    }
    std::rethrow_exception(failure);
  }

  // Rank 0 gathers every rank's records (one JSON line per rank, rank order = run order).
  json mine = json::array();
  for (auto& r : record) mine.push_back(std::move(r));
  const std::string text = ranks.gather(mine.dump() + "\n");
  if (!ranks.root()) return status;
  std::vector<json> all;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty())
      for (auto& r : json::parse(line)) all.push_back(std::move(r));

  std::ostringstream csv;
  csv << "kind,cell";
  for (const auto& ax : axes) csv << "," << ax.key;
  csv << ",seed";
  for (const auto& s : statistics()) csv << "," << header_name(s);
  csv << ",seeds,bursts_sd,burst_rate_sd[1/T],mean_period_sd[T],cv_sd\n";
  auto values = [&](long cell) {
    std::string v;
    for (double x : value_of[static_cast<std::size_t>(cell)]) v.append(",").append(number_text(x));
    return v;
  };
  for (const json& r : all) {
    const long cell = r["cell"].get<long>();
    csv << "run," << cell << values(cell) << "," << r["seed"].get<long>();
    for (const auto& s : statistics()) csv << "," << number_text(s.get(r));
    csv << ",1,,,,\n";
  }
  json cell_records = json::array();
  for (long c = 0; c < cells; ++c) {
    std::vector<const json*> of;
    for (const json& r : all)
      if (r["cell"].get<long>() == c) of.push_back(&r);
    csv << "cell," << c << values(c) << ",";
    json cr = {{"cell", c}, {"values", value_of[static_cast<std::size_t>(c)]}, {"seeds", of.size()}};
    std::vector<double> sd;
    for (const auto& s : statistics()) {
      std::vector<double> v;
      for (const json* r : of) v.push_back(s.get(*r));
      const auto [m, d] = mean_sd(v);
      csv << "," << number_text(m);
      cr[s.column] = number_or_null(m);
      const std::string name = s.column;
      if (name == "bursts" || name == "burst_rate" || name == "mean_period" || name == "cv") sd.push_back(d), cr[name + "_sd"] = number_or_null(d);
    }
    csv << "," << of.size();
    for (double d : sd) csv << "," << number_text(d);
    csv << "\n";
    cell_records.push_back(cr);
  }
  write_file_atomically(dir / "sweep.csv", csv.str());

  json columns = json::object();
  for (const auto& s : statistics()) columns[s.column] = s.units;
  const runs::RunAnalysis& first = analysis_of[0];
  json meta = {{"scene", a.scene.path},
               {"overrides", a.scene.overrides},
               {"axes", plan["axes"]},
               {"seeds", {first_seed, last_seed}},
               {"periods", a.periods},
               {"skipped_periods", skip},
               {"burst_reference", first.reference == BurstReference::median ? "median" : "fixed_point"},
               {"burst_threshold", first.options.bursts.threshold},
               {"burst_hysteresis", first.options.bursts.hysteresis},
               {"burst_min_gap", first.options.bursts.min_gap},
               {"psd_min_period", 1.0 / first.options.peak.max_frequency},
               {"ranks", ranks.size()},
               {"column_units", columns},
               {"cells", cell_records},
               {"note", "sweep.csv: one 'run' row per run and one 'cell' row per cell (means over its seeds; _sd the "
                        "sample standard deviation; psd_delta_significant the fraction of seeds with a significant "
                        "PSD(delta) peak). Each run's directory holds its observables.h5 and analysis.json."}};
  write_file_atomically(dir / "sweep.json", meta.dump(2) + "\n");
  std::vector<std::string> written = {"sweep.csv", "sweep.json"};
  if (!a.no_plot && run_plot_script("shallowbox_plots.py", {"sweep", dir.string(), "--format", "png"})) written.push_back("sweep.png");
  std::string list;
  for (const auto& w : written) list += (list.empty() ? "" : ", ") + (dir / w).string();
  if (a.json) {
    nlohmann::json shown = meta;
    shown["written"] = nlohmann::json::array();
    for (const auto& w : written) shown["written"].push_back((dir / w).string());
    std::printf("%s\n", shown.dump(2).c_str());
  } else {
    std::printf("sweep: %ld runs analysed; written %s\n", runs, list.c_str());
  }
  return status;
}

}  // namespace

void register_sweep(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "sweep",
      "The full simulator over a grid of one or two scene parameters x seeds (the campaign of\n"
      "docs/REGIME.md): every cell's scene goes through the loader's checks first (a bad value\n"
      "stops the sweep before anything runs, naming the cell and key); then each run is\n"
      "simulated into DIR/cell_CCCC/seed_S (a 'simulate' run directory: observables.h5 with the\n"
      "cluster diagnostics, checkpoint.bin, summary.json, the start and end snapshots) and\n"
      "analysed as it finishes (analysis.json, as 'analyze' writes it, after --skip periods).\n"
      "Runs are spread over the cores (one run per thread) and, under 'mpirun -np K', over the\n"
      "ranks; one line per finished run with an ETA. Resumable: rerun the same command after a\n"
      "kill (finished runs are kept and re-analysed, interrupted ones resume from their\n"
      "checkpoint bitwise); a directory holding another sweep is refused. Writes DIR/sweep.csv\n"
      "(one row per run and one per cell with the mean and spread over seeds: bursts, rate,\n"
      "mean period, CV, PSD(delta) peak and its significance, E_Hv between bursts vs the fixed\n"
      "point, E_Lh/E_Hh before bursts, the heavy cluster, re-compaction time and the wait\n"
      "after it; units in the header), DIR/sweep.json (the plan, levels and units) and, with\n"
      "Debian's python3-matplotlib, DIR/sweep.png (burst rate and CV over the grid).");
  auto a = std::make_shared<Args>();
  a->scene.add_to(*cmd);
  cmd->add_option("--param", a->params, "Axis KEY=FROM:TO:COUNT[:log] or KEY=V1,V2,... (once or twice); any scene key, as for --set;\n"
                  "KEY1+KEY2=... sets several keys to the same value")
      ->required();
  cmd->add_option("--seeds", a->seeds, "Seeds FIRST:LAST of every cell, e.g. 1:4")->required();
  cmd->add_option("--periods", a->periods, "Periods T per run")->required()->check(CLI::Range(17L, 1000000000L));
  cmd->add_option("--out", a->out, "Sweep directory (created; rerun the same command to resume)")->required();
  cmd->add_option("--skip", a->skip, "Periods left out of each run's analysis (the mixing transient), default 1000 or a tenth of\n"
                  "runs shorter than 10000 periods")
      ->check(CLI::Range(0L, 1000000000L));
  cmd->add_option("--checkpoint-every", a->checkpoint_every, "Periods between a run's checkpoints, default 1000")
      ->check(CLI::Range(1L, 1000000000L));
  cmd->add_option("--threads", a->threads, "Runs at once on this process (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_option("--threshold", a->threshold, "Burst start level, x the scene's burst reference (default: its [analysis])")
      ->check(positive_real());
  cmd->add_option("--hysteresis", a->hysteresis, "Burst end level (default: the scene's [analysis])")->check(positive_real());
  cmd->add_option("--min-gap", a->min_gap, "Merge bursts closer than this many periods (default: the scene's)")
      ->check(CLI::Range(0L, 1000000000L));
  cmd->add_option("--surrogates", a->surrogates, "AR(1) surrogates for each PSD peak's significance (default 200)")
      ->check(CLI::Range(0, 100000));
  cmd->add_flag("--no-plot", a->no_plot, "Do not draw sweep.png");
  cmd->add_flag("--json", a->json, "Print sweep.json (with the files written) on standard output; progress lines go to standard error");
  cmd->add_flag("--force", a->force, "Run cells refused as runs that would not finish (peak acceleration < g, gap < 0.01 sigma)");
  cmd->callback([&run, a] { run = [a] { return run_sweep(*a); }; });
}

}  // namespace shallowbox::cli
