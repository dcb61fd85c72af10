// shallowbox ladder SCENE: every tier on the same questions, with its cost and its error.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../cli_common.hpp"
#include "shallowbox/calibration/run_targets.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/edmd/simulation.hpp"
#include "shallowbox/calibration/prediction.hpp"
#include "shallowbox/maps/closed_form.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"
#include "shallowbox/maps/soft_contact.hpp"

namespace shallowbox::cli {

namespace {
namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

struct Rung {
  Rung(std::string q, std::string t, std::string name) : question(std::move(q)), tier(std::move(t)), answer_name(std::move(name)) {}
  std::string question, tier, answer_name;
  double answer = std::nan(""), wall = 0, error = std::nan("");
  std::string note;
};

template <class F>
double timed(F&& f) {
  const auto start = clock_type::now();
  f();
  return std::chrono::duration<double>(clock_type::now() - start).count();
}

double stable_energy(const maps::SingleGrainModel& m, const maps::OrbitOptions& options) {
  for (const auto& o : maps::find_periodic_orbits(m, 1, options, {"bt"}))
    if (o.stable()) return o.vertical_energy;
  return std::nan("");
}
}  // namespace

void register_ladder(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "ladder",
      "The speed/accuracy ladder: every tier on the same questions, with its wall time and its\n"
      "error against the reference tier. (1) The fixed-point vertical energy of one grain of\n"
      "--species (m_L (sigma omega)^2): closed form (no gravity), impact map without and with\n"
      "gravity (the reference), soft-contact grains (spring-dashpot matched to alpha) with\n"
      "SUNDIALS CVODE and Boost.Odeint at several stiffnesses, one grain in the event-driven\n"
      "simulator. (2) Burst regularity (mean period in T and CV, bursts found with the scene's\n"
      "[analysis] levels): the lattice model (the scene's [lattice], calibrated or not) at several\n"
      "run lengths on the scene of a simulator run given with --against RUN_DIR, against that\n"
      "run. Prints a table; --out FILE.csv writes it (units in the header), --json prints JSON.");
  struct Args {
    SceneArguments scene;
    std::string species = "heavy", out, against;
    bool json = false, force = false;
    long skip = 1000;
  };
  auto a = std::make_shared<Args>();
  a->scene.add_to(*cmd);
  cmd->add_option("--species", a->species, "Species of the fixed-point question (default heavy)");
  cmd->add_option("--against", a->against, "A simulate run directory (regularity reference; its bursts are measured here)");
  cmd->add_option("--skip", a->skip, "Periods of the --against run left out (default 1000)")->check(period_offset());
  cmd->add_option("--out", a->out, "CSV file for the table");
  add_force_flag(*cmd, a->force);
  cmd->add_flag("--json", a->json, "Print JSON");
  cmd->callback([&run, a] {
    run = [a] {
      if (!a->out.empty()) check_output_file(a->out, ".csv", a->force);
      const Scene scene = a->scene.load();
      const int sp = species_or_throw(scene, a->species);
      std::vector<Rung> rungs;
      const std::string q1 = "fixed-point energy of " + a->species;
      // Reference first: the impact map with gravity.
      const maps::SingleGrainModel with_g = maps::single_grain_model(scene, sp, scene.drive.gravity);
      const maps::SingleGrainModel no_g = maps::single_grain_model(scene, sp, false);
      double reference = 0;
      Rung ref{q1, scene.drive.gravity ? "impact map, gravity (reference)" : "impact map (reference)", "E_v"};
      ref.wall = timed([&] { reference = stable_energy(with_g, maps::orbit_options(scene)); });
      ref.answer = reference;
      ref.error = 0;
      if (!std::isfinite(reference)) throw BadInput("--species " + a->species + ": no stable period-1 fixed point here; the ladder needs one");
      Rung closed{q1, "closed form, no gravity", "E_v"};
      closed.wall = timed([&] {
        double best = std::nan("");
        for (const auto& c : maps::zero_gravity_fixed_points(no_g))
          if (!(best >= c.vertical_energy)) best = c.vertical_energy;  // the upper branch
        closed.answer = best;
      });
      closed.note = "upper branch";
      Rung map0{q1, "impact map, no gravity", "E_v"};
      map0.wall = timed([&] { map0.answer = stable_energy(no_g, maps::orbit_options(scene)); });
      rungs.push_back(closed);
      rungs.push_back(map0);
      rungs.push_back(ref);
      for (auto integrator : {maps::SoftIntegrator::odeint, maps::SoftIntegrator::cvode})
        for (double K : {1e4, 1e5, 1e6}) {
          maps::SoftContactOptions o;
          o.orbit = maps::orbit_options(scene);
          o.stiffness = K;
          o.transient_periods = 60;
          o.average_periods = 10;
          o.integrator = integrator;
          const maps::SoftContactResult r = maps::soft_contact_energy(with_g, o);
          Rung s{q1, std::string("soft contact, ") + (integrator == maps::SoftIntegrator::cvode ? "CVODE" : "Odeint") +
                         ", K = " + number_text(K),
                 "E_v"};
          s.answer = r.ok ? r.vertical_energy : std::nan("");
          s.wall = r.wall_seconds;
          s.note = r.ok ? "t_c = " + number_text(r.contact_duration) + ", " + std::to_string(r.rhs_evaluations) + " RHS calls"
                        : r.message;
          rungs.push_back(s);
        }
      {
        // One grain of the species alone in the full simulator (the scene's box, bowl, friction).
        Rung sim{q1, "event-driven simulator, one grain", "E_v"};
        sim.wall = timed([&] { sim.answer = edmd::lone_grain_vertical_energy(scene, sp, 300, 100); });
        sim.note = "at the box centre; 300 T transient, exact average over 100 T";
        rungs.push_back(sim);
      }
      for (auto& r : rungs)
        if (std::isfinite(r.answer)) r.error = (r.answer - reference) / reference;

      // Question 2: regularity, measured with the scene's [analysis] levels on both sides.
      const calibration::BurstStatisticsOptions so = calibration::burst_statistics_options(scene);
      double ref_period = std::nan(""), ref_cv = std::nan("");
      std::string ref_note = "no --against run: errors not computed";
      Scene lattice_scene = scene;
      if (!a->against.empty()) {
        const calibration::RunBursts r = calibration::load_run_bursts(a->against, a->skip, so);
        const calibration::StatisticVector v = calibration::summarize(r.samples);
        if (r.samples.bursts() >= 3) ref_period = v.mean_period(), ref_cv = v.cv();
        Rung s{"burst regularity", "event-driven simulator (" + a->against + ")", "mean period [T]"};
        s.answer = ref_period;
        s.wall = r.wall_seconds;
        s.error = 0;
        s.note = "CV " + (std::isfinite(ref_cv) ? number_text(ref_cv) : std::string("-")) + ", " +
                 std::to_string(r.samples.bursts()) + " bursts in " + std::to_string(r.samples.periods) + " T";
        rungs.push_back(s);
        ref_note = "reference: " + a->against;
        // The lattice on the run's own scene with this scene's [lattice] and [analysis].
        lattice_scene = calibration::with_calibration(r.scene, scene);
      }
      const LatticeSettings ls = scene.lattice.value_or(LatticeSettings{});
      for (long periods : {10000L, 100000L, 1000000L}) {
        Rung l{"burst regularity", "lattice model, " + std::to_string(periods) + " T", "mean period [T]"};
        const calibration::BurstPrediction p = calibration::predict_bursts(lattice_scene, {periods, 1});
        l.wall = p.wall_seconds;
        l.answer = p.bursts >= 3 ? p.value.mean_period() : std::nan("");
        l.note = "CV " + (std::isfinite(p.value.cv()) ? number_text(p.value.cv()) : std::string("-")) + ", " + std::to_string(p.bursts) +
                 " bursts; " + (ls.calibration.empty() ? "parameters not calibrated" : "calibrated [lattice]");
        if (std::isfinite(ref_period) && std::isfinite(l.answer)) l.error = (l.answer - ref_period) / ref_period;
        rungs.push_back(l);
      }

      std::ostringstream csv;
      csv << "# shallowbox ladder " << a->scene.path << ": energies in m_L (sigma omega)^2, periods in T, wall in s; "
          << "relative_error against the reference tier of each question (" << ref_note << ")\n";
      csv << "question,tier,quantity,answer,wall_seconds,relative_error,note\n";
      nlohmann::json js = nlohmann::json::array();
      for (const auto& r : rungs) {
        csv << r.question << ",\"" << r.tier << "\"," << r.answer_name << "," << (std::isfinite(r.answer) ? number_text(r.answer) : "")
            << "," << number_text(r.wall) << "," << (std::isfinite(r.error) ? number_text(r.error) : "") << ",\"" << r.note << "\"\n";
        js.push_back({{"question", r.question}, {"tier", r.tier}, {"quantity", r.answer_name},
                      {"answer", std::isfinite(r.answer) ? nlohmann::json(r.answer) : nlohmann::json(nullptr)},
                      {"wall_seconds", r.wall},
                      {"relative_error", std::isfinite(r.error) ? nlohmann::json(r.error) : nlohmann::json(nullptr)},
                      {"note", r.note}});
      }
      if (!a->out.empty()) write_file_atomically(a->out, csv.str());
      if (a->json) {
        std::cout << nlohmann::json{{"scene", a->scene.path}, {"rungs", js}}.dump(2) << "\n";
        return exit_ok;
      }
      std::printf("%-18s %-52s %14s %10s %12s  %s\n", "question", "tier", "answer", "wall [s]", "rel. error", "note");
      for (const auto& r : rungs)
        std::printf("%-18s %-52s %14s %10.3g %12s  %s\n", r.question.substr(0, 18).c_str(), r.tier.substr(0, 52).c_str(),
                    std::isfinite(r.answer) ? number_text(r.answer).c_str() : "-", r.wall,
                    std::isfinite(r.error) ? number_text(r.error).c_str() : "-", r.note.c_str());
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
