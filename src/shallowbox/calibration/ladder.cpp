#include "shallowbox/calibration/ladder.hpp"

#include <chrono>

#include "shallowbox/calibration/prediction.hpp"
#include "shallowbox/calibration/run_targets.hpp"
#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/edmd/simulation.hpp"
#include "shallowbox/maps/closed_form.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"
#include "shallowbox/maps/soft_contact.hpp"

namespace shallowbox::calibration {

namespace {
using clock_type = std::chrono::steady_clock;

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

LadderReport speed_accuracy_ladder(const Scene& scene, int species, const std::string& against, long skip) {
  LadderReport report;
  std::vector<LadderRung>& rungs = report.rungs;
  const std::string q1 = "fixed-point energy of " + scene.species[static_cast<std::size_t>(species)].name;
  // Reference first: the impact map with gravity.
  const maps::SingleGrainModel with_g = maps::single_grain_model(scene, species, scene.drive.gravity);
  const maps::SingleGrainModel no_g = maps::single_grain_model(scene, species, false);
  double reference = 0;
  LadderRung ref{q1, scene.drive.gravity ? "impact map, gravity (reference)" : "impact map (reference)", "E_v"};
  ref.wall = timed([&] { reference = stable_energy(with_g, maps::orbit_options(scene)); });
  ref.answer = reference;
  ref.error = 0;
  if (!std::isfinite(reference))
    throw InputError("species " + scene.species[static_cast<std::size_t>(species)].name + ": no stable period-1 fixed point here; the ladder needs one");
  LadderRung closed{q1, "closed form, no gravity", "E_v"};
  closed.wall = timed([&] {
    double best = std::nan("");
    for (const auto& c : maps::zero_gravity_fixed_points(no_g))
      if (!(best >= c.vertical_energy)) best = c.vertical_energy;  // the upper branch
    closed.answer = best;
  });
  closed.note = "upper branch";
  LadderRung map0{q1, "impact map, no gravity", "E_v"};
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
      LadderRung s{q1, std::string("soft contact, ") + (integrator == maps::SoftIntegrator::cvode ? "CVODE" : "Odeint") +
                     ", K = " + number_text(K),
             "E_v"};
      s.answer = r.ok ? r.vertical_energy : std::nan("");
      s.wall = r.wall_seconds;
      s.note = r.ok ? "t_c = " + console_number(r.contact_duration) + ", " + std::to_string(r.rhs_evaluations) + " RHS calls"
                    : r.message;
      rungs.push_back(s);
    }
  {
    // One grain of the species alone in the full simulator (the scene's box, bowl, friction).
    LadderRung sim{q1, "event-driven simulator, one grain", "E_v"};
    sim.wall = timed([&] { sim.answer = edmd::lone_grain_vertical_energy(scene, species, 300, 100); });
    sim.note = "at the box centre; 300 T transient, exact average over 100 T";
    rungs.push_back(sim);
  }
  for (auto& r : rungs)
    if (std::isfinite(r.answer)) r.error = (r.answer - reference) / reference;

  // Question 2: regularity, measured with the scene's [analysis] levels on both sides.
  const BurstStatisticsOptions so = burst_statistics_options(scene);
  double ref_period = std::nan(""), ref_cv = std::nan("");
  report.reference_note = "no --against run: errors not computed";
  Scene lattice_scene = scene;
  if (!against.empty()) {
    const RunBursts r = load_run_bursts(against, skip, so);
    const StatisticVector v = summarize(r.samples);
    if (r.samples.bursts() >= 3) ref_period = v.mean_period(), ref_cv = v.cv();
    LadderRung s{"burst regularity", "event-driven simulator (" + against + ")", "mean period [T]"};
    s.answer = ref_period;
    s.wall = r.wall_seconds;
    s.error = 0;
    s.note = "CV " + console_number(ref_cv) + ", " + counted(r.samples.bursts(), "burst") + " in " +
             std::to_string(r.samples.periods) + " T";
    rungs.push_back(s);
    report.reference_note = "reference: " + against;
    // The lattice on the run's own scene with this scene's [lattice] and [analysis].
    lattice_scene = with_calibration(r.scene, scene);
  }
  const LatticeSettings ls = scene.lattice.value_or(LatticeSettings{});
  for (long periods : {10000L, 100000L, 1000000L}) {
    LadderRung l{"burst regularity", "lattice model, " + std::to_string(periods) + " T", "mean period [T]"};
    const BurstPrediction p = predict_bursts(lattice_scene, {periods, 1});
    l.wall = p.wall_seconds;
    l.answer = p.bursts >= 3 ? p.value.mean_period() : std::nan("");
    l.note = "CV " + console_number(p.value.cv()) + ", " + counted(p.bursts, "burst") + "; " + (ls.calibration.empty() ? "parameters not calibrated" : "calibrated [lattice]");
    if (std::isfinite(ref_period) && std::isfinite(l.answer)) l.error = (l.answer - ref_period) / ref_period;
    rungs.push_back(l);
  }
  return report;
}

}  // namespace shallowbox::calibration
