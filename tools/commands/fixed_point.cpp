// shallowbox fixed-point SCENE --species NAME: every periodic orbit of one grain.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "../cli_common.hpp"
#include "../progress.hpp"
#include "maps_common.hpp"
#include "shallowbox/maps/bowl_drift.hpp"
#include "shallowbox/maps/closed_form.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"

namespace shallowbox::cli {

namespace {

nlohmann::json complex_list(const std::array<std::complex<double>, 2>& z) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : z) out.push_back({c.real(), c.imag()});
  return out;
}

nlohmann::json eigenvector_list(const Eigen::Matrix2cd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (int k = 0; k < 2; ++k)
    out.push_back({{v(0, k).real(), v(0, k).imag()}, {v(1, k).real(), v(1, k).imag()}});
  return out;
}

}  // namespace

nlohmann::json orbit_json(const maps::PeriodicOrbit& o) {
  nlohmann::json impacts = nlohmann::json::array();
  for (std::size_t k = 0; k < o.impacts.size(); ++k)
    impacts.push_back({{"plate", std::string(1, maps::plate_letter(o.impacts[k].plate))},
                       {"phase", maps::wrap_phase(o.impacts[k].time)},
                       {"time", o.impacts[k].time},
                       {"velocity_after", o.impacts[k].velocity}});
  return {{"sequence", o.sequence},
          {"period", o.period},
          {"bottom_impact_phase", o.bottom_impact_phase()},
          {"bottom_impact_velocity", o.impacts[0].velocity},
          {"vertical_energy", o.vertical_energy},
          {"multipliers", complex_list(o.vertical.multipliers)},
          {"eigenvectors", eigenvector_list(o.vertical.eigenvectors)},
          {"transverse_multipliers", complex_list(o.transverse.multipliers)},
          {"transverse_eigenvectors", eigenvector_list(o.transverse.eigenvectors)},
          {"stable", o.stable()},
          {"classification", maps::to_string(o.vertical.type)},
          {"transverse_classification", maps::to_string(o.transverse.type)},
          {"stick_radius", std::isfinite(o.stick_radius) ? nlohmann::json(o.stick_radius) : nlohmann::json(nullptr)},
          {"impacts", impacts}};
}


void register_fixed_point(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "fixed-point",
      "Find every periodic orbit of one grain of a species between the moving plates (the\n"
      "single-grain impact map, flat plates): by default the period-1 orbits, i.e. the\n"
      "fixed points; --period N for N drive periods. Each orbit: impact sequence (b = bottom,\n"
      "t = lid), bottom impact phase (rad, plate phase in (-pi, pi]), velocity just after it\n"
      "(sigma omega), time-averaged vertical kinetic energy (m_L (sigma omega)^2), vertical\n"
      "and transverse (horizontal/spin) multipliers, eigenvectors, classification. Prints to\n"
      "standard output (a table, or JSON with --json); writes no file.");
  struct Args {
    SceneArguments scene;
    std::string species;
    bool no_gravity = false;
    int period = 1;
    std::vector<std::string> sequences;
    std::string guess;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  a->scene.add_to(*cmd);
  cmd->add_option("--species", a->species, "Species name in the scene (e.g. heavy)")->required();
  cmd->add_flag("--no-gravity", a->no_gravity, "Drop gravity (the paper's approximation; adds the closed form)");
  cmd->add_option("--period", a->period, "Drive periods of the orbits sought (default 1)")->check(CLI::Range(1, 16));
  cmd->add_option("--sequence", a->sequences,
                  "Only these impact sequences (e.g. bt, bbt); default: all with up to 2N impacts")
      ->take_all();
  cmd->add_option("--guess", a->guess,
                  "Newton from this state only, PHASE:VELOCITY just after a bottom impact (rad, sigma omega,\n"
                  "lab frame), for each --sequence (default bt), instead of the scan");
  cmd->add_flag("--json", a->json, "Print one JSON object {\"fixed_points\": [...]}");
  cmd->callback([&run, a] {
    run = [a] {
      for (const auto& s : a->sequences)
        if (s.empty() || s[0] != 'b' || s.find_first_not_of("bt") != std::string::npos)
          throw BadInput("--sequence " + s + ": expected letters b (bottom) and t (lid), starting with b");
      const Scene scene = a->scene.load();
      const int sp = species_or_throw(scene, a->species);
      const maps::SingleGrainModel model = maps::single_grain_model(scene, sp, !a->no_gravity && scene.drive.gravity);
      std::vector<maps::PeriodicOrbit> orbits;
      if (a->guess.empty()) {
        // The cost, stated before the search and measured while it runs: the default search of
        // period N tries every impact sequence of up to 2N impacts (their number quadruples with
        // each period) from every starting point.
        const maps::OrbitOptions options = maps::orbit_options(scene);
        const double sequences = a->sequences.empty() ? maps::canonical_sequence_count(2 * a->period)
                                                      : static_cast<double>(a->sequences.size());
        const double solves = sequences * options.phase_samples * options.velocity_samples;
        if (solves > 2e4)
          std::fprintf(stderr,
                       "fixed-point: period %d: %.3g impact sequences (up to %d impacts) x %d starting points = %.3g Newton "
                       "solves; progress and ETA follow (on a terminal; in a log every minute)\n",
                       a->period, sequences, 2 * a->period, options.phase_samples * options.velocity_samples, solves);
        // Work counted in impacts (later sequences are longer); said after 2 s, in a log every minute.
        Progress progress("fixed-point: search (impacts tried)", 60.0, 0.0, false, 2.0);
        orbits = maps::find_periodic_orbits(model, a->period, options, a->sequences,
                                            [&](double done, double total) { progress(done, total); });
      } else {
        double phase = 0.0, v = 0.0;
        char tail = 0;
        if (std::sscanf(a->guess.c_str(), "%lf:%lf%c", &phase, &v, &tail) != 2 || !std::isfinite(phase) || !std::isfinite(v))
          throw BadInput("--guess " + a->guess + ": expected PHASE:VELOCITY, e.g. -1.4:0.3");
        for (const auto& seq : a->sequences.empty() ? std::vector<std::string>{"bt"} : a->sequences) {
          maps::PeriodicOrbit o = maps::find_periodic_orbit(model, seq, a->period, {phase, v, maps::Plate::bottom},
                                                           maps::orbit_options(scene));
          if (o.status == maps::OrbitStatus::converged) orbits.push_back(std::move(o));
          else std::fprintf(stderr, "%s from the guess: %s (%s)\n", seq.c_str(), maps::to_string(o.status).c_str(),
                            o.message.c_str());
        }
      }
      const bool bowl = scene.box.bottom == BottomShape::bowl;
      const double curvature = scene.box.bowl().curvature;
      if (a->json) {
        nlohmann::json out = {{"scene", a->scene.path}, {"species", a->species}, {"gravity", model.gravity > 0.0},
                              {"units", {{"phase", "rad"}, {"velocity", "sigma omega"}, {"energy", "m_L (sigma omega)^2"},
                                         {"time", "1/omega"}}}};
        out["fixed_points"] = nlohmann::json::array();
        for (const auto& o : orbits) {
          nlohmann::json j = orbit_json(o);
          if (bowl && o.sequence == "bt" && o.period == 1) {
            const maps::BowlDrift d = maps::bowl_drift(model, o, curvature);
            j["bowl_drift"] = d.ok ? nlohmann::json{{"rate", d.rate},
                                                    {"e_folding", d.e_folding_periods()},
                                                    {"inward_velocity_per_slope", d.inward_velocity_per_slope},
                                                    {"after_bottom_per_slope", d.after_bottom_per_slope},
                                                    {"after_lid_per_slope", d.after_lid_per_slope},
                                                    {"note", "dr/dt = -rate r for a grain on this orbit in the scene's bowl; "
                                                             "rate in 1/T, e_folding in T, velocities per unit slope in sigma omega"}}
                                   : nlohmann::json{{"note", d.message}};
          }
          out["fixed_points"].push_back(std::move(j));
        }
        if (model.gravity == 0.0 && a->period == 1) {
          nlohmann::json cf = nlohmann::json::array();
          for (const auto& c : maps::zero_gravity_fixed_points(model))
          {
            // The closed form knows nothing of the plates' paths between impacts: check it on the map.
            const maps::PeriodicOrbit check = maps::evaluate_orbit(model, "bt", 1, {c.bottom_impact_phase, c.speed, maps::Plate::bottom});
            cf.push_back({{"bottom_impact_phase", c.bottom_impact_phase}, {"speed", c.speed},
                          {"vertical_energy", c.vertical_energy}, {"valid", check.status == maps::OrbitStatus::converged},
                          {"status", check.message}});
          }
          out["closed_form"] = cf;
        }
        std::cout << out.dump(2) << "\n";
        return exit_ok;
      }
      std::printf("# %s, species %s (m = %g m_L), %s, %s drive, period %d: %zu orbit(s)\n", a->scene.path.c_str(),
                  a->species.c_str(), model.mass, model.gravity > 0.0 ? "gravity" : "no gravity",
                  std::string(to_string(model.waveform)).c_str(), a->period, orbits.size());
      std::printf("%-8s %12s %12s %12s  %-26s %-13s %-26s %s\n", "sequence", "phase_rad", "v_after", "E_v", "multipliers",
                  "class", "transverse |mult|", "stable");
      for (const auto& o : orbits) {
        char mult[64], trans[64];
        std::snprintf(mult, sizeof mult, "%.4g%+.4gi, %.4g%+.4gi", o.vertical.multipliers[0].real(),
                      o.vertical.multipliers[0].imag(), o.vertical.multipliers[1].real(), o.vertical.multipliers[1].imag());
        std::snprintf(trans, sizeof trans, "%.4g, %.4g", std::abs(o.transverse.multipliers[0]),
                      std::abs(o.transverse.multipliers[1]));
        std::printf("%-8s %12.8f %12.8f %12.8f  %-26s %-13s %-26s %d\n", o.sequence.c_str(), o.bottom_impact_phase(),
                    o.impacts[0].velocity, o.vertical_energy, mult, maps::to_string(o.vertical.type).c_str(), trans,
                    o.stable() ? 1 : 0);
      }
      if (orbits.empty()) std::printf("# no periodic orbit of period %d found\n", a->period);
      if (bowl)
        for (const auto& o : orbits)
          if (o.sequence == "bt" && o.period == 1 && o.stable()) {
            const maps::BowlDrift d = maps::bowl_drift(model, o, curvature);
            if (d.ok)
              std::printf("# the bowl gathers a grain on the stable bt orbit as dr/dt = -r / (%.3g T) (maps::bowl_drift)\n",
                          d.e_folding_periods());
          }
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
