// shallowbox analyze RUN_DIR [--json]: bursts, their regularity and their link to the
// fixed point, from a simulate run directory (observables.h5, scene.toml, snapshots/).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../cli_common.hpp"
#include "shallowbox/analysis/events.hpp"
#include "shallowbox/analysis/spectrum.hpp"
#include "shallowbox/analysis/statistics.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/runs/run_analysis.hpp"
#include "shallowbox/runs/run_directory.hpp"

namespace shallowbox::cli {

namespace {
namespace fs = std::filesystem;

struct AnalyzeArgs {
  std::string dir;
  bool json = false, no_plots = false;
  int surrogates = 200;
  double threshold = 0, hysteresis = 0;
  long min_gap = -1, skip = -1;
};

// A run's files: spectrum.csv, analysis.json (the record, with the figures drawn or why not)
// and, unless `no_plots`, timeseries.png and spectrum.png (the script reads analysis.json, so it
// is written before them too).  Returns the record; `written` gets every file's path.
nlohmann::json write_run_analysis(const fs::path& dir, const runs::RunReport& report, bool no_plots,
                                  std::vector<std::string>& written) {
  nlohmann::json out = runs::run_report_json(report);
  out["run"] = dir.string();
  write_file_atomically(dir / "spectrum.csv", runs::spectrum_csv(report.statistics));
  out["plots"] = nullptr;
  if (!no_plots) {
    write_file_atomically(dir / "analysis.json", out.dump(2) + "\n");
    if (run_plot_script("shallowbox_plots.py", {"run", dir.string(), "--format", "png"})) out["plots"] = {"timeseries.png", "spectrum.png"};
    else out["plots_note"] = "figures not drawn (needs /usr/bin/python3 with python3-matplotlib and python3-h5py)";
  }
  write_file_atomically(dir / "analysis.json", out.dump(2) + "\n");
  written.push_back((dir / "analysis.json").string());
  written.push_back((dir / "spectrum.csv").string());
  if (out["plots"].is_array())
    for (const auto& f : out["plots"]) written.push_back((dir / f.get<std::string>()).string());
  return out;
}

// "  TITLE: 0-0.45 7.4 (63 in 8545 T), ..." or nothing without bins.
void print_hazard(const char* title, const std::vector<analysis::HazardBin>& bins) {
  if (bins.empty()) return;
  std::string line;
  for (const auto& b : bins)
    line += (line.empty() ? "" : ", ") + number_text(b.lo) + (std::isfinite(b.hi) ? "-" + number_text(b.hi) : "+") + " " +
            (b.periods > 0 ? console_number(1e3 * b.hazard(), 2) : std::string("-")) + " (" + std::to_string(b.bursts) +
            " in " + std::to_string(b.periods) + " T)";
  std::printf("  %s: %s\n", title, line.c_str());
}
void print_hazards(const std::vector<analysis::HazardBin>& by_area, const std::vector<analysis::HazardBin>& by_time) {
  print_hazard("trigger hazard of the gathered cluster per 10^3 T, by its area fraction", by_area);
  print_hazard("hazard per 10^3 T by the time since the last burst's end [T]", by_time);
}
// The gathered cluster between bursts (analysis.json's cluster_after_burst): trapped light grains
// and area fraction by the time since the last burst's end.
// The quiet stretches' shape (runs pooled): what a renewal process would not show.
void print_quiet_stretches(const std::vector<analysis::QuietSeries>& runs) {
  const analysis::QuietStatistics q = analysis::quiet_statistics(runs);
  if (q.stretches < 3) return;
  std::printf("  %ld quiet stretches: median %s T, 5-95 %% %s-%s T, skewness %s; successive ones correlate r = %s +- %s\n",
              q.stretches, console_number(q.quantiles[2], 3).c_str(),
              console_number(q.quantiles[0], 3).c_str(), console_number(q.quantiles[4], 3).c_str(),
              console_number(q.skewness, 2).c_str(), console_number(q.serial_correlation, 2).c_str(),
              console_number(q.serial_correlation_se, 1).c_str());
  std::printf("  bursts last %s +- %s T, their sizes' CV %s; their expansion %s +- %s (sd), r = %s +- %s with their size and "
              "%s +- %s with the stretch after\n",
              console_number(q.duration_mean, 3).c_str(), console_number(q.duration_sd, 2).c_str(),
              console_number(q.size_cv, 2).c_str(), console_number(q.expansion_mean, 3).c_str(),
              console_number(q.expansion_sd, 2).c_str(), console_number(q.expansion_size_correlation, 2).c_str(),
              console_number(q.expansion_size_correlation_se, 1).c_str(), console_number(q.expansion_correlation, 2).c_str(),
              console_number(q.expansion_correlation_se, 1).c_str());
}

void print_cluster_after_burst(const std::vector<analysis::ClusterBin>& bins) {
  std::string line;
  for (const auto& b : bins) {
    if (b.periods < 100) continue;
    if (!line.empty()) line += ", ";
    line += console_number(b.lo, 4) + (std::isinf(b.hi) ? std::string("+") : "-" + console_number(b.hi, 4)) + " " +
            console_number(b.mean_light_inside(), 3) + " / " + console_number(b.mean_area_fraction(), 2);
  }
  if (!line.empty())
    std::printf("  gathered cluster by the time since the last burst's end [T]: trapped light grains / area fraction %s\n",
                line.c_str());
}
// Chain-reaction attempts (analysis.json's attempt_*): how often one starts, how many grow.
void print_attempt_bins(const char* title, const std::vector<analysis::AttemptBin>& bins) {
  std::string line;
  for (const auto& b : bins) {
    if (!line.empty()) line += ", ";
    line += console_number(b.lo, 2) + (std::isinf(b.hi) ? std::string("+") : "-" + console_number(b.hi, 2)) + " " +
            (b.attempts > 0 ? console_number(b.growth(), 2) : std::string("-")) + " (" + std::to_string(b.grown) + "/" +
            std::to_string(b.attempts) + ")";
  }
  if (!line.empty()) std::printf("  %s: %s\n", title, line.c_str());
}
void print_attempts(bool defined, long attempts, long grown, long periods, const std::vector<analysis::AttemptBin>& by_area,
                    const std::vector<analysis::AttemptBin>& by_light) {
  if (!defined) return std::printf("  chain-reaction attempts: not counted (their level is within 3x E_Hh's quiet level)\n"), void();
  std::printf("  chain-reaction attempts: %s per 10^3 T, %ld of %ld grew into bursts (%s)\n",
              console_number(1e3 * static_cast<double>(attempts) / static_cast<double>(std::max(periods, 1L)), 3).c_str(), grown,
              attempts, attempts > 0 ? console_number(static_cast<double>(grown) / static_cast<double>(attempts), 2).c_str() : "-");
  print_attempt_bins("their growth by the gathered cluster's area fraction", by_area);
  print_attempt_bins("from a loose one (area fraction 0.45-0.65), by the light grains trapped in it", by_light);
}

// An ensemble: every run's files as a single analyze writes them, the ensemble's record and a
// per-seed table with the pooled line.
int analyze_ensemble(const AnalyzeArgs& a, const fs::path& dir, const runs::BurstLevels& levels) {
  const runs::EnsembleReport e = runs::analyze_ensemble(dir, a.skip, levels, a.surrogates);
  std::vector<std::string> written;
  for (std::size_t k = 0; k < e.runs.size(); ++k) write_run_analysis(e.dirs[k], e.runs[k], a.no_plots, written);
  nlohmann::json out = runs::ensemble_report_json(e);
  out["ensemble_dir"] = dir.string();
  write_file_atomically(dir / "analysis.json", out.dump(2) + "\n");
  written.insert(written.begin(), (dir / "analysis.json").string());
  out["written"] = written;
  if (a.json) {
    std::cout << out.dump(2) << "\n";
    return exit_ok;
  }
  std::printf("%s: ensemble of %zu runs, each analysed after its first %ld periods\n", dir.c_str(), e.runs.size(),
              e.runs.empty() ? 0L : e.runs.front().skip);
  std::printf("  %6s %8s %16s %8s %s\n", "seed", "bursts", "mean period [T]", "CV", "PSD(delta) peak");
  for (std::size_t k = 0; k < e.runs.size(); ++k) {
    const analysis::RunStatistics& st = e.runs[k].statistics;
    std::string peak = "none sought";
    if (st.peak_delta.found)
      peak = console_number(st.peak_delta.period) + " T, p " + console_number(st.peak_delta.surrogate_p, 2) +
             (st.psd_delta_significant() ? "" : " (not significant)");
    std::printf("  %6ld %8zu %16s %8s %s\n", e.seeds[k], st.detection.bursts.size(),
                st.cv_defined() ? console_number(st.intervals.mean).c_str() : "-",
                st.cv_defined() ? console_number(st.intervals.cv).c_str() : "-", peak.c_str());
  }
  std::printf("  pooled (%s): mean period %s +- %s T, CV %s +- %s; over seeds sd %s T and %s; significant PSD(delta) "
              "peak in %ld of %zu runs\n",
              counted(e.intervals, "interval").c_str(), console_number(e.mean_period).c_str(),
              console_number(e.mean_period_se, 2).c_str(), console_number(e.cv, 3).c_str(), console_number(e.cv_se, 2).c_str(),
              console_number(e.seed_mean_period_sd, 3).c_str(), console_number(e.seed_cv_sd, 2).c_str(),
              e.significant_delta_peaks, e.runs.size());
  print_hazards(e.trigger_hazard, e.hazard_after_burst);
  print_attempts(e.attempt_periods > 0, e.attempts, e.grown_attempts, e.attempt_periods, e.attempts_by_area_fraction,
                 e.attempts_by_light_inside);
  print_cluster_after_burst(e.cluster_after_burst);
  std::vector<analysis::QuietSeries> quiet;
  for (const runs::RunReport& r : e.runs) quiet.push_back(r.statistics.quiet);
  print_quiet_stretches(quiet);
  std::printf("  written: %s\n", comma_list(written).c_str());
  return exit_ok;
}

}  // namespace

void register_analyze(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "analyze",
      "Summarise a run directory of 'shallowbox simulate': energy bursts in E_Hh (start when\n"
      "E_Hh > burst_threshold x its reference, end below burst_hysteresis x reference; the\n"
      "reference is E_Hh's median or, with burst_reference = \"fixed_point\", the heavy grains'\n"
      "fixed-point vertical energy; [analysis] section of the run's scene), their rate, mean\n"
      "period, CV, local variation Lv and Fano factor, the Welch PSD of E_Hh and of delta (the\n"
      "paper's Figure 3) with the peak at periods >= psd_min_period, its quality factor Q and\n"
      "significance against AR(1) surrogates, the lag of the E_Hh - sigma_Hz cross-correlation\n"
      "maximum, E_Hv between bursts beside the maps tier's fixed-point energy of the heavy grains,\n"
      "E_Lh and E_Hh before bursts, the heavy cluster between and before bursts, the time to\n"
      "re-compaction after a burst and the wait after it, the trigger hazard of the gathered\n"
      "cluster by its area fraction and the hazard by the time since a burst (bursts per period\n"
      "spent there), the chain-reaction attempts (excursions of E_Hh above a tenth of the burst\n"
      "threshold's level) and the share of them that grew into bursts (by the cluster's area\n"
      "fraction, by the light grains trapped in it, and by the time since a burst), the gathered\n"
      "cluster's trapped light grains and area fraction by the time since a burst, the light\n"
      "grains' and heavy grains' horizontal energy and the attempt rate by the time since a burst\n"
      "(gas_after_burst), the shape of the quiet stretches between bursts (quantiles, skewness,\n"
      "the correlation of successive ones and with the expansion of the burst before, the bursts'\n"
      "duration, their sizes' spread and the expansion against the size: quiet_stretches), a\n"
      "power-law fit of burst sizes, and the segregation index of every snapshot\n"
      "(docs/analysis.md). Times in periods T, energies in m_L (sigma omega)^2. Writes DIR/analysis.json, DIR/spectrum.csv and, with Debian's\n"
      "python3-matplotlib, DIR/timeseries.png (as the paper's Figure 2) and DIR/spectrum.png\n"
      "(Figure 3). --json prints the JSON; otherwise a short table.\n"
      "An ensemble directory (simulate --seeds: ensemble.json, seed_K/) is analysed as one: each\n"
      "run as above (its own files in seed_K/), then per-seed lines and the pooled statistics\n"
      "(all intervals together: mean period and CV with standard errors; their spread over\n"
      "seeds; the runs with a significant PSD(delta) peak; the hazards summed) in\n"
      "DIR/analysis.json.");
  auto a = std::make_shared<AnalyzeArgs>();
  cmd->add_option("run_dir", a->dir, "Run directory written by shallowbox simulate (or an ensemble directory)")->required();
  cmd->add_flag("--json", a->json, "Print the analysis as JSON");
  cmd->add_flag("--no-plots", a->no_plots, "Do not draw the PNG figures");
  cmd->add_option("--threshold", a->threshold, "Burst start level, x the reference (default: the scene's burst_threshold)")
      ->check(positive_real());
  cmd->add_option("--hysteresis", a->hysteresis, "Burst end level, x the reference (default: the scene's burst_hysteresis)")
      ->check(positive_real());
  cmd->add_option("--skip", a->skip,
                  "Leave out the first SKIP periods (the mixing transient; default 1000, or a tenth of a run shorter than\n"
                  "10000 periods, as every command); times stay absolute")
      ->check(period_offset());
  cmd->add_option("--min-gap", a->min_gap, "Merge bursts closer than this many periods (default: the scene's burst_min_gap)")->check(period_offset());
  cmd->add_option("--surrogates", a->surrogates, "AR(1) surrogates for the PSD peak's significance (default 200)")
      ->check(CLI::Range(0, 100000));
  cmd->callback([&run, a] {
    run = [a] {
      const fs::path dir(a->dir);
      runs::BurstLevels levels;
      if (a->threshold > 0) levels.threshold = a->threshold;
      if (a->hysteresis > 0) levels.hysteresis = a->hysteresis;
      if (a->min_gap >= 0) levels.min_gap = a->min_gap;
      if (runs::is_ensemble(dir)) return analyze_ensemble(*a, dir, levels);
      const runs::RunReport report = runs::analyze_run(runs::RunDirectory{dir}, a->skip, levels, a->surrogates);
      const long n = report.statistics.periods;
      std::vector<std::string> written;
      nlohmann::json out = write_run_analysis(dir, report, a->no_plots, written);
      if (a->json) {
        std::cout << out.dump(2) << "\n";
        return exit_ok;
      }
      // The console rounds to 4 significant digits (analysis.json has every digit); "-" where a
      // value is undefined.
      auto show = [&](const char* key) {
        const nlohmann::json& v = out[key];
        if (v.is_null()) return std::string("-");
        return v.is_number_float() ? console_number(v.get<double>()) : v.dump();
      };
      const long bursts = out["bursts"].get<long>();
      std::printf("%s: %ld periods analysed after the first %ld (the start-up transient), %ld burst%s\n", a->dir.c_str(), n,
                  report.skip, bursts, bursts == 1 ? "" : "s");
      std::printf("  mean period %s T, CV %s, Lv %s\n", show("mean_period").c_str(), show("cv").c_str(), show("lv").c_str());
      // A spectral peak is named as one only when it stands out of the AR(1) surrogates.
      auto peak = [&](const std::string& key, const char* what) {
        if (out[key + "_period"].is_null()) return std::printf("  %s: no spectral peak sought (%s)\n", what, out["psd_note"].dump().c_str()), void();
        const bool significant = out[key + "_significant"].is_boolean() && out[key + "_significant"].get<bool>();
        if (significant)
          std::printf("  PSD peak of %s at %s T, Q %s, p %s against %d AR(1) surrogates\n", what, show((key + "_period").c_str()).c_str(),
                      show((key + "_q").c_str()).c_str(), show((key + "_p_value").c_str()).c_str(), a->surrogates);
        else
          std::printf("  no significant PSD peak of %s (the highest, at %s T, has p %s against %d AR(1) surrogates)\n", what,
                      show((key + "_period").c_str()).c_str(), show((key + "_p_value").c_str()).c_str(), a->surrogates);
      };
      peak("psd_peak", "E_Hh");
      peak("psd_delta_peak", "delta");
      std::printf("  E_Hh-sigma_Hz cross-correlation maximum at lag %s T (r = %s)\n", show("xcorr_lag").c_str(),
                  show("xcorr_max").c_str());
      std::printf("  E_Hv between bursts %s, fixed point %s m_L (sigma omega)^2\n", show("E_Hv_between_bursts").c_str(),
                  show("fixed_point_energy").c_str());
      std::printf("  before bursts: E_Lh %s, E_Hh %s; re-compaction %s T after a burst, then %s T to the next\n",
                  show("E_Lh_before_bursts").c_str(), show("E_Hh_before_bursts").c_str(), show("recompaction_time").c_str(),
                  show("wait_after_recompaction").c_str());
      print_hazards(report.statistics.trigger_hazard, report.statistics.hazard_after_burst);
      const analysis::RunStatistics& st = report.statistics;
      print_attempts(st.attempts_defined(), st.attempts, st.grown_attempts, st.periods, st.attempts_by_area_fraction,
                     st.attempts_by_light_inside);
      print_cluster_after_burst(st.cluster_after_burst);
      print_quiet_stretches({st.quiet});
      std::printf("  written: %s\n", comma_list(written).c_str());
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
