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
#include "../run_files.hpp"
#include "maps_common.hpp"
#include "shallowbox/analysis/events.hpp"
#include "shallowbox/analysis/spectrum.hpp"
#include "shallowbox/analysis/statistics.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/maps/single_grain.hpp"

namespace shallowbox::cli {

namespace {
namespace fs = std::filesystem;

double mean_over(const std::vector<double>& x, const std::vector<std::uint8_t>& mask, bool want) {
  double s = 0;
  long n = 0;
  for (std::size_t t = 0; t < x.size(); ++t)
    if ((mask[t] != 0) == want) s += x[t], ++n;
  return n > 0 ? s / static_cast<double>(n) : std::nan("");
}

}  // namespace

void register_analyze(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "analyze",
      "Summarise a run directory of 'shallowbox simulate': energy bursts in E_Hh (start when\n"
      "E_Hh > burst_threshold x its median, end below burst_hysteresis x median; [analysis]\n"
      "section of the run's scene), their mean period, CV, local variation Lv and Fano factor,\n"
      "the Welch PSD of E_Hh (and of delta, as the paper's Figure 3) with its peak period,\n"
      "quality factor Q and significance against\n"
      "AR(1) surrogates, the lag of the E_Hh - sigma_Hz cross-correlation maximum, E_Hv between\n"
      "bursts beside the maps tier's fixed-point energy of the heavy grains, a power-law fit of\n"
      "burst sizes, and the segregation index of every snapshot. Times in periods T, energies in\n"
      "m_L (sigma omega)^2. Writes DIR/analysis.json, DIR/spectrum.csv and, with Debian's\n"
      "python3-matplotlib, DIR/timeseries.png (as the paper's Figure 2) and DIR/spectrum.png\n"
      "(Figure 3). --json prints the JSON; otherwise a short table.");
  struct Args {
    std::string dir;
    bool json = false, no_plots = false;
    int surrogates = 200;
    double threshold = 0, hysteresis = 0;
    long min_gap = -1, skip = 0;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("run_dir", a->dir, "Run directory written by shallowbox simulate")->required();
  cmd->add_flag("--json", a->json, "Print the analysis as JSON");
  cmd->add_flag("--no-plots", a->no_plots, "Do not draw the PNG figures");
  cmd->add_option("--threshold", a->threshold, "Burst start level, x median E_Hh (default: the scene's burst_threshold)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--hysteresis", a->hysteresis, "Burst end level, x median E_Hh (default: the scene's burst_hysteresis)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--skip", a->skip, "Leave out the first SKIP periods (the mixing transient); times stay absolute")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--min-gap", a->min_gap, "Merge bursts closer than this many periods (default: the scene's burst_min_gap)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--surrogates", a->surrogates, "AR(1) surrogates for the PSD peak's significance (default 200)")
      ->check(CLI::Range(0, 100000));
  cmd->callback([&run, a] {
    run = [a] {
      const fs::path dir(a->dir), table = dir / "observables.h5";
      if (!fs::exists(table)) throw BadInput(a->dir + ": no observables.h5 (not a simulate run directory?)");
      const Scene scene = load_scene(dir / "scene.toml");
      if (!scene.box.has_plates()) throw BadInput(a->dir + ": a periodic_3d gas run has no bursts to analyse");
      const AnalysisSettings settings = scene.analysis.value_or(AnalysisSettings{});
      auto column = [&](const char* name) {
        std::vector<double> v = read_column(table, name);
        if (a->skip >= static_cast<long>(v.size()))
          throw BadInput("--skip " + std::to_string(a->skip) + ": the run has only " + std::to_string(v.size()) + " periods");
        v.erase(v.begin(), v.begin() + a->skip);
        return v;
      };
      const std::vector<double> Ehh = column("E_Hh"), Ehv = column("E_Hv"), sz = column("sigma_Hz"), delta = column("delta");
      const long n = static_cast<long>(Ehh.size()), skip = a->skip;
      if (n < 16) throw BadInput(a->dir + ": " + std::to_string(n) + " periods: at least 16 are needed for an analysis");
      nlohmann::json out = {{"run", a->dir}, {"periods", n}, {"skipped_periods", skip},
                            {"units", {{"time", "T"}, {"energy", "m_L (sigma omega)^2"}, {"length", "sigma"}}}};

      analysis::BurstOptions bo;
      bo.threshold = a->threshold > 0 ? a->threshold : settings.burst_threshold;
      bo.hysteresis = a->hysteresis > 0 ? a->hysteresis : settings.burst_hysteresis;
      bo.min_gap = a->min_gap >= 0 ? a->min_gap : settings.burst_min_gap;
      if (bo.hysteresis > bo.threshold)
        throw BadInput("--hysteresis " + number_text(bo.hysteresis) + ": expected at most the threshold " +
                       number_text(bo.threshold));
      const analysis::BurstDetection bursts = analysis::detect_bursts(Ehh, bo);
      std::vector<double> times, sizes;
      nlohmann::json list = nlohmann::json::array();
      for (const auto& b : bursts.bursts) {
        times.push_back(static_cast<double>(b.peak + skip));
        sizes.push_back(b.size);
        list.push_back({{"start", b.start + skip}, {"peak", b.peak + skip}, {"end", b.end + skip}, {"peak_E_Hh", b.peak_value},
                        {"size", b.size}});
      }
      const analysis::IntervalStatistics st = analysis::interval_statistics(times);
      out["bursts"] = static_cast<long>(bursts.bursts.size());
      out["burst_list"] = list;
      out["E_Hh_baseline"] = bursts.baseline;
      out["burst_threshold"] = bo.threshold;
      out["burst_hysteresis"] = bo.hysteresis;
      out["burst_min_gap"] = bo.min_gap;
      out["mean_period"] = st.events >= 3 ? nlohmann::json(st.mean) : nlohmann::json(nullptr);
      out["cv"] = st.events >= 3 ? nlohmann::json(st.cv) : nlohmann::json(nullptr);
      out["lv"] = st.events >= 4 ? nlohmann::json(st.lv) : nlohmann::json(nullptr);
      out["fano"] = st.events >= 3 && st.fano > 0 ? nlohmann::json(st.fano) : nlohmann::json(nullptr);
      out["fano_window"] = st.fano_window;

      analysis::WelchOptions w;
      w.segment = std::min<long>(settings.welch_segment, std::max<long>(8, n / 4));
      const analysis::Spectrum psd = analysis::welch_psd(Ehh, 1.0, w);
      analysis::PeakOptions po;
      po.surrogates = a->surrogates;
      const analysis::SpectralPeak peak = analysis::find_peak(psd, Ehh, 1.0, w, po);
      out["psd_segment"] = psd.segment;
      out["psd_segments"] = psd.segments;
      out["psd_peak_period"] = peak.found ? nlohmann::json(peak.period) : nlohmann::json(nullptr);
      out["psd_peak_q"] = peak.found ? nlohmann::json(peak.q) : nlohmann::json(nullptr);
      out["psd_peak_p_value"] = peak.found ? nlohmann::json(peak.surrogate_p) : nlohmann::json(nullptr);
      out["psd_peak_significant"] = peak.found && peak.surrogate_p < 0.05;
      out["psd_note"] = "E_Hh, Hann window, 50% overlap; p-value against " + std::to_string(po.surrogates) +
                        " AR(1) surrogates with the series' lag-1 autocorrelation";
      // The paper's Figure 3 is the PSD of delta/sigma: the same analysis on delta.
      const analysis::Spectrum psd_delta = analysis::welch_psd(delta, 1.0, w);
      const analysis::SpectralPeak peak_delta = analysis::find_peak(psd_delta, delta, 1.0, w, po);
      out["psd_delta_peak_period"] = peak_delta.found ? nlohmann::json(peak_delta.period) : nlohmann::json(nullptr);
      out["psd_delta_peak_q"] = peak_delta.found ? nlohmann::json(peak_delta.q) : nlohmann::json(nullptr);
      out["psd_delta_peak_p_value"] = peak_delta.found ? nlohmann::json(peak_delta.surrogate_p) : nlohmann::json(nullptr);
      std::ostringstream csv;
      csv << "# Welch PSD of E_Hh and of delta: frequency in 1/T, power in (m_L (sigma omega)^2)^2 T and sigma^2 T\n"
             "frequency,power,power_delta\n";
      for (std::size_t k = 0; k < psd.power.size(); ++k)
        csv << psd.frequency[k] << ',' << psd.power[k] << ',' << psd_delta.power[k] << '\n';
      write_file_atomically(dir / "spectrum.csv", csv.str());

      const long max_lag = std::min<long>(200, n / 4);
      const std::vector<double> r = analysis::cross_correlation(Ehh, sz, max_lag);
      long best = 0;
      for (long k = 0; k < static_cast<long>(r.size()); ++k)
        if (std::abs(r[k]) > std::abs(r[best])) best = k;
      out["xcorr_lag"] = best - max_lag;
      out["xcorr_max"] = r.empty() ? 0.0 : r[best];
      out["xcorr_note"] = "corr(E_Hh(t), sigma_Hz(t + lag)), lag in T, largest |r| within +-" + std::to_string(max_lag);

      out["E_Hv_between_bursts"] = number_or_null(mean_over(Ehv, bursts.quiescent, true));
      out["E_Hv_in_bursts"] = number_or_null(mean_over(Ehv, bursts.quiescent, false));
      out["sigma_Hz_between_bursts"] = number_or_null(mean_over(sz, bursts.quiescent, true));
      out["sigma_Hz_in_bursts"] = number_or_null(mean_over(sz, bursts.quiescent, false));
      out["delta_between_bursts"] = number_or_null(mean_over(delta, bursts.quiescent, true));
      const int heavy = scene.species_index("heavy");
      out["fixed_point_energy"] = nullptr;
      if (heavy >= 0) {
        const maps::SingleGrainModel model = maps::single_grain_model(scene, heavy, scene.drive.gravity);
        const auto orbits = maps::find_periodic_orbits(model, 1, orbit_options(scene), {"bt"});
        for (const auto& o : orbits)
          if (o.stable()) {
            out["fixed_point_energy"] = o.vertical_energy;
            break;
          }
        out["fixed_point_note"] = "stable period-1 bt orbit of one heavy grain (maps tier, with gravity if the scene has it)";
      }

      if (sizes.size() >= 20) {
        const analysis::PowerLawFit f = analysis::fit_power_law(sizes, 0, 100, 1, 10);
        out["burst_size_power_law"] = {{"fitted", f.fitted}, {"alpha", f.alpha}, {"alpha_error", f.alpha_error},
                                       {"s_min", f.s_min}, {"tail", f.tail}, {"ks", f.ks}, {"p_value", f.p_value}};
      } else {
        out["burst_size_power_law"] = {{"fitted", false}, {"reason", "fewer than 20 bursts"}};
      }

      nlohmann::json seg = nlohmann::json::array();
      if (fs::exists(dir / "snapshots"))
        for (const auto& entry : std::vector<fs::directory_entry>(fs::directory_iterator(dir / "snapshots"), {})) {
          if (entry.path().extension() != ".h5") continue;
          const Snapshot s = read_snapshot(entry.path());
          std::vector<std::uint8_t> is_heavy;
          for (int k : s.species) is_heavy.push_back(s.species_names[k] == "heavy");
          seg.push_back({{"period", s.period},
                         {"index", analysis::segregation_index(s.position, is_heavy, s.box(0), s.box(1), s.periodic_xy)}});
        }
      std::sort(seg.begin(), seg.end(), [](const auto& x, const auto& y) { return x["period"] < y["period"]; });
      out["segregation"] = seg;
      out["segregation_note"] = "(f - f0)/(1 - f0), f the fraction of like neighbours closer than 1.3 sigma: 0 mixed, 1 segregated";

      out["plots"] = nullptr;
      if (!a->no_plots) {
        const std::string script = std::string(SHALLOWBOX_SOURCE_DIR) + "/tools/plots/analysis_plots.py";
        if (fs::exists("/usr/bin/python3") && fs::exists(script)) {
          write_file_atomically(dir / "analysis.json", out.dump(2) + "\n");
          const std::string command = "/usr/bin/python3 '" + script + "' '" + dir.string() + "' > /dev/null 2>&1";
          if (std::system(command.c_str()) == 0) out["plots"] = {"timeseries.png", "spectrum.png"};
          else out["plots_note"] = "plotting failed (python3-matplotlib and python3-h5py needed)";
        } else {
          out["plots_note"] = "no /usr/bin/python3 or plotting script: figures not drawn";
        }
      }
      write_file_atomically(dir / "analysis.json", out.dump(2) + "\n");
      if (a->json) {
        std::cout << out.dump(2) << "\n";
        return exit_ok;
      }
      auto show = [&](const char* key) { return out[key].is_null() ? std::string("-") : out[key].dump(); };
      std::printf("%s: %ld periods, %s bursts\n", a->dir.c_str(), n, show("bursts").c_str());
      std::printf("  mean period %s T, CV %s, Lv %s\n", show("mean_period").c_str(), show("cv").c_str(), show("lv").c_str());
      std::printf("  PSD peak period %s T, Q %s, p %s (E_Hh); %s T, Q %s, p %s (delta)\n", show("psd_peak_period").c_str(),
                  show("psd_peak_q").c_str(), show("psd_peak_p_value").c_str(), show("psd_delta_peak_period").c_str(),
                  show("psd_delta_peak_q").c_str(), show("psd_delta_peak_p_value").c_str());
      std::printf("  E_Hh-sigma_Hz cross-correlation maximum at lag %s T (r = %s)\n", show("xcorr_lag").c_str(),
                  show("xcorr_max").c_str());
      std::printf("  E_Hv between bursts %s, fixed point %s m_L (sigma omega)^2\n", show("E_Hv_between_bursts").c_str(),
                  show("fixed_point_energy").c_str());
      std::printf("  written: %s\n", (dir / "analysis.json").c_str());
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
