// shallowbox lattice SCENE --periods N --out DIR   and   shallowbox lattice-scan SCENE --param ... --out FILE
#include <chrono>
#include <iostream>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <sstream>

#include "../cli_common.hpp"
#include "../mpi_ranks.hpp"
#include "../progress.hpp"
#include "shallowbox/analysis/events.hpp"
#include "shallowbox/calibration/prediction.hpp"
#include "shallowbox/analysis/spectrum.hpp"
#include "shallowbox/analysis/statistics.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/lattice/lattice_scene.hpp"
#include "shallowbox/runs/run_directory.hpp"

namespace shallowbox::cli {

namespace {
namespace fs = std::filesystem;

// A run's E_Hh series, the one regularity reads.
std::vector<double> heavy_horizontal_energy(const std::vector<lattice::LatticeObservables>& rows) {
  std::vector<double> e;
  e.reserve(rows.size());
  for (const auto& r : rows) e.push_back(r.E_Hh);
  return e;
}


}  // namespace

void register_lattice(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "lattice",
      "The lattice chain-reaction model of bursts (docs/lattice.md) on the scene's heavy cluster:\n"
      "fronts of excitation on a triangular lattice, gated by compaction, blocked by light-grain\n"
      "impurities; with lattice.dephasing > 0 also failing where the light grains' kicks leave the\n"
      "cluster in phase; with lattice.readiness_trapped/_share its triggers scaled by the cluster\n"
      "probe's burst share at its trapped light grains (a what-if: docs/lattice.md, \"Readiness\n"
      "gate\"); with lattice.closing_ready > 0 its triggers also times the simulator's attempt growth\n"
      "at the closing cluster's area fraction (a what-if: \"Closing gate\"). Parameters from the\n"
      "[lattice] section; unset ones derived from the scene\n"
      "(cluster size = count of heavy grains, excitation energy and relaxation rate from the heavy\n"
      "fixed point of the maps tier, the dephasing's kick response and weights too). Writes\n"
      "DIR/scene.toml, DIR/observables.h5 (one row per period T, the simulator's names E_Hh, E_Hv,\n"
      "delta, sigma_Hz, plus excited_fraction, mean_compaction, newly_excited, trapped_light, and\n"
      "the simulator's cluster columns cluster_size, cluster_area_fraction (measured as the\n"
      "simulator measures its cluster's), cluster_offset, cluster_light_inside; units as\n"
      "attributes) and DIR/summary.json with bursts, mean period and CV.\n"
      "'shallowbox analyze DIR' analyses it like a simulator run, the cluster's density and its\n"
      "attempts' growth by the time since a burst included.");
  struct Args {
    SceneArguments scene;
    std::string out;
    long periods = 0;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  a->scene.add_to(*cmd);
  cmd->add_option("--periods", a->periods, "Periods T to run (default [lattice] periods)")->check(period_count());
  cmd->add_option("--out", a->out, "Run directory (created; must be empty or absent)")->required();
  cmd->add_flag("--json", a->json, "Print summary.json (with the run directory) on standard output instead of the line");
  cmd->callback([&run, a] {
    run = [a] {
      Scene scene = a->scene.load();
      if (!scene.lattice) scene.lattice = LatticeSettings{};
      if (a->periods > 0) scene.lattice->periods = a->periods;
      const fs::path dir(a->out);
      if (fs::exists(dir) && !fs::is_empty(dir)) throw BadInput("--out " + dir.string() + ": exists and is not empty");
      const lattice::DerivedParameters d = lattice::lattice_parameters(scene);
      lattice::ChainReaction model(d.parameters);
      fs::create_directories(dir);
      write_resolved_scene(dir, scene);
      std::vector<lattice::LatticeObservables> rows;
      rows.reserve(static_cast<std::size_t>(scene.lattice->periods));
      const auto start = std::chrono::steady_clock::now();
      Progress progress("lattice");
      const long total = scene.lattice->periods, chunk = std::max(1L, total / 100);
      for (long done = 0; done < total;) {
        const long n = std::min(chunk, total - done);
        model.run(n, &rows);
        done += n;
        progress(done, total);
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      runs::write_observables(runs::RunDirectory{dir}, rows);
      const calibration::Regularity g = calibration::regularity(heavy_horizontal_energy(rows), scene, 100);
      const auto& p = d.parameters;
      const nlohmann::json summary = {
          {"model", "lattice chain reaction"},
          {"periods", model.periods()},
          {"sites", p.sites},
          {"heavy_sites", model.heavy_sites()},
          {"edge_sites", model.edge_sites()},
          {"site_updates", model.site_updates()},
          {"wall_seconds", wall},
          {"site_updates_per_second", static_cast<double>(model.site_updates()) / std::max(wall, 1e-9)},
          {"bursts", g.bursts},
          {"mean_period", g.intervals.events >= 3 ? nlohmann::json(g.intervals.mean) : nlohmann::json(nullptr)},
          {"cv", g.intervals.events >= 3 ? nlohmann::json(g.intervals.cv) : nlohmann::json(nullptr)},
          {"psd_peak_period", g.peak.found ? nlohmann::json(g.peak.period) : nlohmann::json(nullptr)},
          {"psd_peak_q", g.peak.found ? nlohmann::json(g.peak.q) : nlohmann::json(nullptr)},
          {"parameters",
           {{"excitation_energy", p.excitation_energy}, {"excitation_energy_source", d.excitation_energy_source},
            {"relaxation_rate", p.relaxation_rate}, {"relaxation_rate_source", d.relaxation_source},
            {"sites_source", d.sites_source}, {"impurity_fraction", p.impurity_fraction},
            {"recompression_rate", p.recompression_rate}, {"compaction_threshold", p.compaction_threshold},
            {"expansion", p.expansion}, {"expansion_source", d.expansion_source},
            {"front_noise", p.front_noise}, {"gas_exposure", p.gas_exposure}, {"kick_response", d.kick_response},
            {"excited_weight", p.excited_weight}, {"trap_intake", p.trap_intake},
            {"trap_release", p.trap_release}, {"edge_keeps_trapped", p.edge_keeps_trapped},
            {"readiness_trapped", p.readiness_trapped}, {"readiness_share", p.readiness_share},
            {"readiness_hazard", p.readiness_hazard}, {"closing_ready", p.closing_ready},
            {"closing_amplitude", p.closing_amplitude}, {"closing_time", p.closing_time},
            {"growth_area_fraction", p.growth_area_fraction}, {"growth_share", p.growth_share}}},
          {"units", {{"time", "T"}, {"energy", "m_L (sigma omega)^2"}}}};
      write_file_atomically(dir / "summary.json", summary.dump(2) + "\n");
      if (a->json) {
        nlohmann::json shown = summary;
        shown["run"] = dir.string();
        std::cout << shown.dump(2) << "\n";
        return exit_ok;
      }
      auto shown_number = [&](const char* key) {
        return summary[key].is_number() ? console_number(summary[key].get<double>()) : std::string("-");
      };
      std::printf("%ld periods, %s, mean period %s T, CV %s, %.3g site updates/s: %s\n", model.periods(),
                  counted(static_cast<long long>(g.bursts), "burst").c_str(), shown_number("mean_period").c_str(),
                  shown_number("cv").c_str(), summary["site_updates_per_second"].get<double>(), dir.c_str());
      return exit_ok;
    };
  });
}

void register_lattice_scan(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "lattice-scan",
      "Regularity phase diagram of the lattice model: on a grid of one or two scene keys (e.g.\n"
      "lattice.impurity_fraction=0:0.3:16, lattice.recompression_rate=0.001:0.02:16,\n"
      "lattice.compaction_threshold=0.5:0.95:10), run the model for --periods (default [lattice]\n"
      "periods) with the scene's seed in every cell (common random numbers) and write one CSV row\n"
      "per cell: bursts, mean period [T], CV, Lv, PSD peak period [T] and Q. Every cell is\n"
      "validated like the scene file. Parallel (OpenMP; identical results for any thread count),\n"
      "progress and ETA on a terminal.");
  struct Args {
    SceneArguments scene;
    std::vector<std::string> params;
    std::string out;
    long periods = 0;
    int threads = 0;
    bool force = false, json = false;
  };
  auto a = std::make_shared<Args>();
  a->scene.add_to(*cmd);
  cmd->add_flag("--json", a->json, "Print {\"cells\", \"out\", \"scene\"} as JSON on standard output instead of the line");
  cmd->add_option("--param", a->params, "Axis KEY=FROM:TO:COUNT (once or twice), a scene key; KEY=FROM:TO:COUNT:log for values evenly spaced in log")->required();
  cmd->add_option("--periods", a->periods, "Periods T per cell (default [lattice] periods)")->check(period_count());
  cmd->add_option("--out", a->out, "Output CSV file")->required();
  add_force_flag(*cmd, a->force);
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->callback([&run, a] {
    run = [a] {
      check_output_file(a->out, ".csv", a->force);
      const Scene base = a->scene.load();
      if (a->params.size() > 2) throw BadInput("--param: expected one or two axes KEY=FROM:TO:COUNT");
      std::vector<maps::ScanAxis> axes;
      for (const auto& p : a->params) axes.push_back(parse_scan_axis(p));
      if (axes.size() == 2 && axes[0].key == axes[1].key)
        throw BadInput("--param " + axes[0].key + " twice: the two axes must be different keys");
      if (axes.empty()) throw BadInput("--param: expected one or two axes KEY=FROM:TO:COUNT");
      const maps::ScanAxis first = axes.front();
      const int n1 = first.count, n2 = axes.size() > 1 ? axes.back().count : 1;
      // Every cell's scene, validated up front like the file (bad values fail before any run).
      std::vector<Scene> scenes;
      std::vector<lattice::ChainReactionParameters> params;
      const std::string text = to_toml(base);
      for (int i = 0; i < n1; ++i)
        for (int j = 0; j < n2; ++j) {
          std::vector<std::string> set{axes[0].key + "=" + number_text(axes[0].value(i))};
          if (axes.size() > 1) set.push_back(axes[1].key + "=" + number_text(axes[1].value(j)));
          Scene s = parse_scene(text, a->scene.path, set);
          if (!s.lattice) s.lattice = LatticeSettings{};
          if (a->periods > 0) s.lattice->periods = a->periods;
          params.push_back(lattice::lattice_parameters(s).parameters);
          lattice::ChainReaction validated(params.back());  // every cell checked before any runs
          scenes.push_back(std::move(s));
        }
      if (a->threads > 0) omp_set_num_threads(a->threads);
      const long cells = static_cast<long>(scenes.size());
      // Under mpirun each rank runs its block of cells; rank 0 gathers and writes.
      const MpiRanks& ranks = mpi_ranks();
      const auto [begin, end] = ranks.block(cells);
      std::vector<calibration::Regularity> result(static_cast<std::size_t>(cells));
      Progress progress(ranks.size() > 1 ? "lattice-scan (rank 0's block)" : "lattice-scan");
      long done = 0;
#pragma omp parallel for schedule(dynamic, 1)
      for (long c = begin; c < end; ++c) {
        lattice::ChainReaction model(params[c]);
        std::vector<double> e(static_cast<std::size_t>(scenes[c].lattice->periods));  // E_Hh alone, period by period
        for (double& x : e) model.step(), x = model.last().E_Hh;
        result[c] = calibration::regularity(e, scenes[c], 0);
#pragma omp critical
        if (ranks.root()) progress(++done, end - begin);
      }
      std::ostringstream csv;
      // One header row with units; empty cells: fewer than 3 bursts (no intervals, no spectral
      // peak). The scene is FILE.scene.toml beside it.
      csv << axes[0].key << "," << (axes.size() > 1 ? axes[1].key + "," : "")
          << "bursts,mean_period[T],cv,lv,psd_peak_period[T],psd_peak_q\n";
      std::ostringstream block;
      for (long c = begin; c < end; ++c) {
        const int i = static_cast<int>(c / n2), j = static_cast<int>(c % n2);
        const calibration::Regularity& g = result[c];
        const bool stats = g.intervals.events >= 3;
        block << number_text(axes[0].value(i)) << "," << (axes.size() > 1 ? number_text(axes[1].value(j)) + "," : "")
            << g.bursts << "," << (stats ? number_text(g.intervals.mean) : "") << ","
            << (stats ? number_text(g.intervals.cv) : "") << "," << (g.intervals.events >= 4 ? number_text(g.intervals.lv) : "")
            << "," << (g.peak.found ? number_text(g.peak.period) : "") << "," << (g.peak.found ? number_text(g.peak.q) : "")
            << "\n";
      }
      csv << ranks.gather(block.str());
      if (!ranks.root()) return exit_ok;
      write_file_atomically(a->out, csv.str());
      fs::path spath(a->out);
      write_file_atomically(spath.replace_extension(".scene.toml"), text);
      if (a->json) std::cout << nlohmann::json{{"cells", cells}, {"out", a->out}, {"scene", spath.string()}}.dump(2) << "\n";
      else std::printf("%ld cells; written: %s, %s\n", cells, a->out.c_str(), spath.c_str());
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
