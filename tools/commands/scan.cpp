// shallowbox scan SCENE --species NAME --param KEY=a:b:n [--param KEY=a:b:n] --out FILE
#include <charconv>
#include <cmath>
#include <cstdio>
#include <omp.h>
#include <sstream>

#include <iostream>
#include <nlohmann/json.hpp>

#include "../cli_common.hpp"
#include "../mpi_ranks.hpp"
#include "../progress.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/maps/scan.hpp"

namespace shallowbox::cli {


void register_scan(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "scan",
      "Brute-force stability diagram of one grain: on a grid of one or two scene parameters,\n"
      "iterate the impact map from a fixed launch (after a bottom impact at --initial-phase,\n"
      "--initial-velocity relative to the plate) through a transient, then identify the\n"
      "attractor: status (periodic, aperiodic, stuck, escaped), period in drive periods T,\n"
      "impact sequence, time-averaged vertical energy (m_L (sigma omega)^2), bottom impact\n"
      "phase (rad). With --basins, a grid of launches (phase x relative velocity) at the\n"
      "scene's parameters instead. Parallel (OpenMP; identical results for any thread count).\n"
      "Writes FILE (CSV, one row per cell, units in the header) and FILE.scene.toml beside it;\n"
      "progress and ETA on a terminal.");
  struct Args {
    SceneArguments scene;
    std::string species, out, basins;
    bool force = false, json = false;
    std::vector<std::string> params;
    bool no_gravity = false;
    double initial_phase = 0.0, initial_velocity = 0.3;
    int threads = 0;
    maps::AttractorOptions attractor;
  };
  auto a = std::make_shared<Args>();
  a->scene.add_to(*cmd);
  cmd->add_option("--species", a->species, "Species name in the scene (e.g. heavy)")->required();
  cmd->add_flag("--json", a->json, "Print {\"cells\", \"periodic\", \"out\", \"scene\"} as JSON on standard output instead of the line");
  cmd->add_option("--param", a->params, "Axis KEY=FROM:TO:COUNT (once or twice); keys as for 'continue'; KEY=FROM:TO:COUNT:log for values evenly spaced in log");
  cmd->add_option("--basins", a->basins,
                  "Basins instead: NPHASE:VLO:VHI:NVEL launches, relative velocity VLO..VHI (sigma omega)");
  cmd->add_option("--out", a->out, "Output CSV file")->required();
  add_force_flag(*cmd, a->force);
  cmd->add_flag("--no-gravity", a->no_gravity, "Drop gravity");
  cmd->add_option("--initial-phase", a->initial_phase, "Launch phase (rad), default 0")->check(finite_real());
  cmd->add_option("--initial-velocity", a->initial_velocity,
                  "Launch velocity relative to the bottom plate (sigma omega), default 0.3")->check(positive_real());
  cmd->add_option("--transient", a->attractor.transient_periods, "Transient in drive periods (default 400)")
      ->check(CLI::Range(0, 10000000));
  cmd->add_option("--max-period", a->attractor.max_period, "Longest period sought, in T (default 16)")->check(CLI::Range(1, 1000));
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->callback([&run, a] {
    run = [a] {
      check_output_file(a->out, ".csv", a->force);
      const Scene scene = a->scene.load();
      const int sp = species_or_throw(scene, a->species);
      const bool gravity = !a->no_gravity && scene.drive.gravity;
      if (a->threads > 0) omp_set_num_threads(a->threads);
      if (a->basins.empty() && (a->params.empty() || a->params.size() > 2))
        throw BadInput("--param: expected one or two axes KEY=FROM:TO:COUNT (or --basins)");
      if (!a->basins.empty() && !a->params.empty())
        throw BadInput("--basins scans launch phase x velocity at the scene's values: no --param with it");
      std::vector<maps::ScanAxis> axes;
      for (const auto& p : a->params) axes.push_back(parse_scan_axis(p));
      if (axes.size() == 2 && axes[0].key == axes[1].key)
        throw BadInput("--param " + axes[0].key + " twice: the two axes must be different keys");
      const MpiRanks& ranks = mpi_ranks();
      Progress progress(ranks.size() > 1 ? "scan (rank 0's block)" : "scan");
      auto report = [&](long done, long total) {
        if (ranks.root()) progress(done, total);
      };
      std::vector<maps::Attractor> cells;
      long begin = 0;
      std::ostringstream csv;
      std::vector<std::string> first, second;
      if (!a->basins.empty()) {
        long phases = 0, velocities = 0;
        double lo = 0, hi = 0;
        const std::vector<std::string> f = split_fields(a->basins, ':');
        // Every field read whole (sscanf's %d wraps 4294967297 to 1), the counts 1 .. 100000.
        auto real = [](const std::string& t, double& x) {
          const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
          return !t.empty() && ec == std::errc() && end == t.data() + t.size();
        };
        if (f.size() != 4 || !parse_integer(f[0], phases) || !parse_integer(f[3], velocities) || !real(f[1], lo) ||
            !real(f[2], hi) || phases < 1 || velocities < 1 ||
            phases > 100000 || velocities > 100000 || !(lo > 0) || !(hi >= lo) || !std::isfinite(hi))
          throw BadInput("--basins " + a->basins +
                         ": expected NPHASE:VLO:VHI:NVEL with 0 < VLO <= VHI and 1 <= NPHASE, NVEL <= 100000, e.g. 200:0.01:1:200");
        const int np = static_cast<int>(phases), nv = static_cast<int>(velocities);
        const maps::SingleGrainModel model = maps::single_grain_model(scene, sp, gravity);
        const auto [b, e] = ranks.block(static_cast<long>(np) * nv);
        begin = b;
        cells = maps::basin_scan(model, np, lo, hi, nv, a->attractor, report, {b, e});
        csv << "launch_phase[rad],launch_relative_velocity[sigma*omega],";
        for (int i = 0; i < np; ++i)
          for (int j = 0; j < nv; ++j) {
            first.push_back(number_text(-pi + 2.0 * pi * (i + 0.5) / np));
            second.push_back(number_text(nv == 1 ? lo : lo + (hi - lo) * j / (nv - 1)));
          }
      } else {
        const auto [b, e] = ranks.block(static_cast<long>(axes[0].count) * (axes.size() > 1 ? axes[1].count : 1));
        begin = b;
        cells = maps::stability_scan(scene, sp, gravity, axes[0], axes.size() > 1 ? std::optional(axes[1]) : std::nullopt,
                                     {a->initial_phase, a->initial_velocity, maps::Plate::bottom}, a->attractor, report,
                                     {b, e}, a->scene.path);
        csv << axes[0].key << "," << (axes.size() > 1 ? axes[1].key + "," : "");
        const int n2 = axes.size() > 1 ? axes[1].count : 1;
        for (int i = 0; i < axes[0].count; ++i)
          for (int j = 0; j < n2; ++j) {
            first.push_back(number_text(axes[0].value(i)));
            if (axes.size() > 1) second.push_back(number_text(axes[1].value(j)));
          }
      }
      csv << "status,period[T],sequence,vertical_energy[m_L*(sigma*omega)^2],bottom_impact_phase[rad],"
             "bottom_impact_velocity[sigma*omega]\n";
      std::ostringstream rows;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const auto& c = cells[i];
        const std::size_t k = static_cast<std::size_t>(begin) + i;
        rows << first[k] << "," << (second.empty() ? "" : second[k] + ",") << maps::to_string(c.status) << "," << c.period
            << "," << c.sequence << "," << number_text(c.vertical_energy) << "," << number_text(c.bottom_impact_phase) << ","
            << number_text(c.bottom_impact_velocity) << "\n";
      }
      // Rank 0 gathers every rank's rows (rank order = cell order) and writes the one file.
      csv << ranks.gather(rows.str());
      long periodic = 0;
      for (const auto& c : cells) periodic += c.status == maps::AttractorStatus::periodic;
      periodic = ranks.sum(periodic);
      if (!ranks.root()) return exit_ok;
      const std::filesystem::path out(a->out);
      write_file_atomically(out, csv.str());
      Scene resolved = scene;
      if (!resolved.maps) resolved.maps = MapsSettings{};
      std::filesystem::path spath = out;
      write_file_atomically(spath.replace_extension(".scene.toml"), to_toml(resolved));
      if (a->json)
        std::cout << nlohmann::json{{"cells", first.size()}, {"periodic", periodic}, {"out", a->out}, {"scene", spath.string()}}.dump(2)
                  << "\n";
      else
        std::printf("%zu cells (%ld periodic); written: %s, %s\n", first.size(), periodic, a->out.c_str(), spath.c_str());
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
