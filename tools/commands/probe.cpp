// shallowbox probe SCENE: does a gathered heavy cluster with trapped light grains burst by itself?
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../cli_common.hpp"
#include "../progress.hpp"
#include "shallowbox/edmd/cluster_probe.hpp"

namespace shallowbox::cli {

void register_probe(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "probe",
      "The cluster probe (docs/simulator.md, \"Cluster probe\"): the event-driven simulator on a\n"
      "prepared cluster and nothing else in the box. The scene's heavy grains and --trapped light\n"
      "grains sit on the sites nearest the box centre of a triangular lattice of pitch --spacing\n"
      "(sigma), the light grains' sites drawn at random for each of --trials trials, every grain at\n"
      "rest horizontally on its species' vertical fixed point (a lone grain's state after --settle\n"
      "periods), no light gas. Each trial runs until the heavy grains' period-mean horizontal energy\n"
      "E_Hh exceeds --burst-level times the heavy fixed point's vertical energy (a burst), or for\n"
      "--periods periods. Prints the share of trials that burst (binomial error), the median onset\n"
      "(T) and the hazard (bursts per 10^3 T at risk, Poisson error); --json prints the whole\n"
      "record, --out FILE.csv one row per trial (units in the header). Without light grains a\n"
      "cluster never bursts; with them the lid and the amplitude set how often it does\n"
      "(docs/VALIDATION.md, \"The cluster probe\"). Trial k's draw depends on --seed and k only.");
  struct Args {
    SceneArguments scene;
    edmd::ClusterProbeOptions probe;
    double burst_level = 0.01;
    std::uint64_t seed = 1;
    std::string out;
    bool json = false, force = false, quiet = false;
  };
  auto a = std::make_shared<Args>();
  a->scene.add_to(*cmd);
  cmd->add_option("--spacing", a->probe.spacing, "Lattice pitch, sigma (default 1.05; 1 < spacing <= 2)")->check(finite_real());
  cmd->add_option("--trapped", a->probe.trapped_light, "Light grains trapped among the heavy ones (default 15; 0 .. the heavy count)");
  cmd->add_option("--trials", a->probe.trials, "Independent draws of the trapped grains' sites (default 40)");
  cmd->add_option("--periods", a->probe.periods, "Each trial's window, T (default 300)")->check(period_count());
  CLI::Option* level_option = cmd->add_option("--burst-level", a->burst_level,
                  "E_Hh over the heavy fixed point's vertical energy that counts as a burst (default: the scene's "
                  "analysis.burst_threshold when analysis.burst_reference = \"fixed_point\", else 0.01)")
      ->check(finite_real());
  cmd->add_option("--settle", a->probe.settle, "Periods a lone grain runs onto its fixed point (default 300)")->check(period_count());
  cmd->add_option("--follow", a->probe.follow,
                  "Periods a trial that burst runs on, to measure the burst's expansion ln(delta_max^2/delta_0^2) and the "
                  "largest cluster's area fraction at the end (default 0: none)")
      ->check(period_offset());
  CLI::Option* seed_option =
      cmd->add_option("--seed", a->seed, "Seed of the trapped grains' sites, 0 .. 10^15 (default: the scene's simulation.seed)")
          ->check(real_range(0, 1e15));
  cmd->add_option("--out", a->out, "CSV file, one row per trial");
  add_force_flag(*cmd, a->force);
  cmd->add_flag("--json", a->json, "Print the result as JSON");
  cmd->add_flag("--quiet", a->quiet, "No progress line");
  cmd->callback([&run, a, level_option, seed_option] {
    const bool level_given = level_option->count() > 0, seed_given = seed_option->count() > 0;
    run = [a, level_given, seed_given] {
      if (!a->out.empty()) check_output_file(a->out, ".csv", a->force);
      const Scene scene = a->scene.load();
      edmd::ClusterProbeOptions o = a->probe;
      const edmd::ClusterProbeOptions implied = edmd::probe_options_for(scene);
      o.seed = seed_given ? a->seed : implied.seed;
      o.burst_level = level_given ? a->burst_level : implied.burst_level;
      Progress progress("probe", 30, 0, a->quiet, 1.0);  // on standard error, so --json keeps it (docs/cli.md)
      const edmd::ClusterProbeResult r = edmd::probe_cluster(scene, o, [&](int done, int total) { progress(done, total); });
      if (!a->out.empty()) {
        std::ostringstream csv;
        csv << "trial,burst_period[T],peak_E_Hh_over_fixed_point_energy,expansion,area_fraction_after\n";
        auto cell = [](double x) { return std::isfinite(x) ? number_text(x) : std::string(); };
        for (std::size_t k = 0; k < r.trials.size(); ++k)
          csv << k << "," << (r.trials[k].burst_period >= 0 ? std::to_string(r.trials[k].burst_period) : "") << ","
              << number_text(r.trials[k].peak_energy) << "," << cell(r.trials[k].expansion) << ","
              << cell(r.trials[k].area_fraction_after) << "\n";
        write_file_atomically(a->out, csv.str());
      }
      if (a->json) {
        nlohmann::json trials = nlohmann::json::array();
        for (const auto& t : r.trials)
          trials.push_back({{"burst_period", t.burst_period >= 0 ? nlohmann::json(t.burst_period) : nlohmann::json(nullptr)},
                            {"peak_energy", t.peak_energy}, {"expansion", number_or_null(t.expansion)},
                            {"area_fraction_after", number_or_null(t.area_fraction_after)}});
        nlohmann::json js = {
            {"units", {{"spacing", "sigma"}, {"cluster_radius", "sigma"}, {"fixed_point_energy", "m_L*(sigma*omega)^2"},
                       {"periods", "T"}, {"median_onset", "T"}, {"hazard", "bursts per 10^3 T at risk"},
                       {"peak_energy", "period-mean E_Hh over fixed_point_energy"}, {"follow", "T"},
                       {"expansion", "ln(delta_max^2 / delta_0^2), delta the heavy grains' quadratic radius"},
                       {"mean_expansion", "ln(delta_max^2 / delta_0^2)"},
                       {"expansion_sd", "the trials' spread of ln(delta_max^2 / delta_0^2) about its mean"},
                       {"area_fraction_after", "the largest heavy cluster's area fraction, follow T after the burst"},
                       {"wall_seconds", "s"}}},
            {"spacing", o.spacing}, {"heavy", r.heavy}, {"trapped_light", r.light}, {"trials", o.trials},
            {"periods", o.periods}, {"burst_level", o.burst_level}, {"settle", o.settle}, {"seed", o.seed},
            {"cluster_radius", r.cluster_radius}, {"fixed_point_energy", r.fixed_point_energy},
            {"bursts", r.bursts}, {"burst_share", r.burst_share}, {"burst_share_error", r.burst_share_error},
            {"median_onset", r.median_onset >= 0 ? nlohmann::json(r.median_onset) : nlohmann::json(nullptr)},
            {"hazard", r.hazard}, {"hazard_error", r.hazard_error}, {"follow", o.follow},
            {"mean_expansion", number_or_null(r.mean_expansion)}, {"mean_expansion_error", number_or_null(r.mean_expansion_error)},
            {"expansion_sd", number_or_null(r.expansion_sd)},
            {"mean_area_fraction_after", number_or_null(r.mean_area_fraction_after)},
            {"mean_area_fraction_after_error", number_or_null(r.mean_area_fraction_after_error)},
            {"wall_seconds", r.wall_seconds},
            {"per_trial", trials}};
        if (!a->out.empty()) js["written"] = nlohmann::json::array({a->out});
        std::cout << js.dump(2) << "\n";
      } else {
        std::cout << "cluster probe: " << r.heavy << " heavy + " << r.light << " trapped light grains, spacing "
                  << console_number(o.spacing) << " sigma (radius " << console_number(r.cluster_radius, 3) << " sigma), "
                  << o.trials << " trials of " << o.periods << " T, burst at E_Hh > " << console_number(o.burst_level, 3)
                  << " x " << console_number(r.fixed_point_energy, 3) << " m_L (sigma omega)^2\n"
                  << "  burst within the window: " << r.bursts << "/" << o.trials << " = " << console_number(r.burst_share, 2)
                  << " +- " << console_number(r.burst_share_error, 1) << "\n"
                  << "  median onset: " << (r.median_onset >= 0 ? console_number(r.median_onset, 3) + " T" : std::string("- (none burst)"))
                  << "\n  hazard: " << console_number(r.hazard, 2) << " +- " << console_number(r.hazard_error, 1)
                  << " bursts per 10^3 T at risk\n";
        if (std::isfinite(r.mean_expansion))
          std::cout << "  burst expansion ln(delta_max^2/delta_0^2) over " << o.follow << " T: " << console_number(r.mean_expansion, 3)
                    << (std::isfinite(r.mean_expansion_error) ? " +- " + console_number(r.mean_expansion_error, 1) : std::string())
                    << (std::isfinite(r.expansion_sd) ? " (burst to burst: sd " + console_number(r.expansion_sd, 2) + ")" : std::string())
                    << "\n";
        if (std::isfinite(r.mean_area_fraction_after))
          std::cout << "  the cluster's area fraction " << o.follow << " T after the burst: "
                    << console_number(r.mean_area_fraction_after, 3)
                    << (std::isfinite(r.mean_area_fraction_after_error) ? " +- " + console_number(r.mean_area_fraction_after_error, 1)
                                                                         : std::string())
                    << "\n";
        std::cout << "  wall time: " << console_number(r.wall_seconds, 2) << " s\n";
        if (!a->out.empty()) std::cout << "written: " << a->out << "\n";
      }
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
