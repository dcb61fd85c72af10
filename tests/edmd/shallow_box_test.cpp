#include "shallowbox/edmd/shallow_box.hpp"
#include "shallowbox/edmd/simulation.hpp"

#include <gtest/gtest.h>

#include "shallowbox/core/errors.hpp"

#include <cmath>
#include <random>

#include "shallowbox/maps/closed_form.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"
#include "long_run_check.hpp"

using namespace shallowbox;
using namespace shallowbox::edmd;

namespace {

// S2 with periodic sides and a flat bottom (what the engine handles so far).
Scene s2_periodic(const std::string& waveform, double side = 33.0) {
  return load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml",
                    {"box.boundaries=periodic", "box.bottom=flat", "drive.waveform=" + waveform,
                     "box.length_x=" + std::to_string(side)});
}

template <class Drive>
void expect_single_grain_settles_on_the_fixed_point(const std::string& waveform) {
  const Scene s = s2_periodic(waveform);
  const int heavy = s.species_index("heavy");
  const maps::PeriodicOrbit fixed = long_run::stable_bottom_lid_orbit(s, heavy);
  ASSERT_EQ(fixed.status, maps::OrbitStatus::converged);
  // One heavy grain, launched off the fixed point with a horizontal kick.
  PlateImpactRecord last_bottom;
  auto box = long_run::launch_single_grain<Drive>(s, heavy, 5.0, 5.0, 0.01, last_bottom);
  box.run_until(600.0 * drive_period);
  EXPECT_NEAR(last_bottom.velocity_after, fixed.impacts[0].velocity, 1e-6) << waveform;
  EXPECT_NEAR(maps::wrap_phase(last_bottom.local_time), fixed.bottom_impact_phase(), 1e-6) << waveform;
  // Friction has killed the horizontal kick (transverse multipliers 0.94 per period).
  EXPECT_LT(std::abs(box.grains()[0].velocity.x()), 1e-10);
}

}  // namespace

TEST(ShallowBox, SingleGrainSettlesOnTheFixedPointOfTheMapsTier) {
  expect_single_grain_settles_on_the_fixed_point<BiparabolicDrive>("biparabolic");
  expect_single_grain_settles_on_the_fixed_point<SineDrive>("sine");
}

TEST(ShallowBox, ManyGrainsStayInsideAndNeverOverlapAndTheSameStartGivesTheSameRun) {
  const Scene s = s2_periodic("biparabolic", 12.0);
  auto run = [&] {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::vector<Grain> grains;
    for (int x = 0; x < 8; ++x)
      for (int y = 0; y < 8; ++y) {
        Grain g;
        g.species = (x + y) % 3 == 0 ? s.species_index("heavy") : s.species_index("light");
        g.position = Vec3(0.75 + 1.5 * x, 0.75 + 1.5 * y, 0.6 + 0.6 * U(rng));
        g.velocity = Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5);
        grains.push_back(g);
      }
    ShallowBox<BiparabolicDrive> box(s, grains);
    box.run_until(30.0 * drive_period);
    return std::make_tuple(box.grains(), box.pair_collisions(), box.plate_collisions(), box.overlaps());
  };
  const auto [a, pairs, plates, overlaps] = run();
  EXPECT_GT(pairs, 100);
  EXPECT_GT(plates, 1000);
  EXPECT_EQ(overlaps, 0);
  const BiparabolicDrive drive(s.drive.amplitude);
  for (const Grain& g : a) {
    const double Z = drive.position(30.0 * drive_period);
    EXPECT_GE(g.position.z(), Z + 0.5 - 1e-9);
    EXPECT_LE(g.position.z(), Z + s.box.height - 0.5 + 1e-9);
  }
  const auto [b, pairs_b, plates_b, overlaps_b] = run();
  EXPECT_EQ(pairs, pairs_b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].position, b[i].position);
}

TEST(ShallowBox, SingleGrainAtTheCentreOfTheRealS2BoxSettlesOnTheFixedPointToo) {
  // Walls and the 1% bowl: at the centre the bowl is flat, so the maps tier's orbit holds.
  const Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  const int heavy = s.species_index("heavy");
  const maps::PeriodicOrbit fixed = long_run::stable_bottom_lid_orbit(s, heavy);
  PlateImpactRecord last_bottom;
  auto box = long_run::launch_single_grain<BiparabolicDrive>(s, heavy, 16.5, 16.5, 0.0, last_bottom);
  box.run_until(600.0 * drive_period);
  EXPECT_NEAR(last_bottom.velocity_after, fixed.impacts[0].velocity, 1e-6);
}

TEST(ShallowBox, S2WithWallsAndBowlKeepsEveryGrainInsideAndApart) {
  const Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Grain> grains;
  for (int x = 0; x < 20; ++x)
    for (int y = 0; y < 20; ++y) {
      Grain g;
      g.species = (x * 20 + y) % 3 == 0 ? s.species_index("heavy") : s.species_index("light");
      g.position = Vec3(1.0 + 1.6 * x, 1.0 + 1.6 * y, 0.9);
      g.velocity = Vec3(U(rng) - 0.5, U(rng) - 0.5, 0.6 * (U(rng) - 0.5));
      grains.push_back(g);
    }
  ShallowBox<BiparabolicDrive> box(s, grains);
  const double t_end = 20.0 * drive_period;
  box.run_until(t_end);
  EXPECT_GT(box.wall_collisions(), 10);
  EXPECT_GT(box.pair_collisions(), 1000);
  EXPECT_EQ(box.overlaps(), 0);
  const BiparabolicDrive drive(s.drive.amplitude);
  const BowlShape bowl = s.box.bowl();
  for (const Grain& g : box.grains()) {
    EXPECT_GE(g.position.x(), 0.5 - 1e-9);
    EXPECT_LE(g.position.x(), 33.0 - 0.5 + 1e-9);
    EXPECT_GE(g.position.y(), 0.5 - 1e-9);
    EXPECT_LE(g.position.y(), 33.0 - 0.5 + 1e-9);
    const double dx = g.position.x() - bowl.centre_x, dy = g.position.y() - bowl.centre_y;
    EXPECT_GE(g.position.z(), drive.position(t_end) + 0.5 + bowl.curvature * (dx * dx + dy * dy) - 1e-9);
    EXPECT_LE(g.position.z(), drive.position(t_end) + s.box.height - 0.5 + 1e-9);
  }
}

TEST(ShallowBox, RejectsGrainsOutsideTheBox) {
  const Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  Grain above;
  above.position = Vec3(5, 5, 5.0);
  EXPECT_THROW(ShallowBox<BiparabolicDrive>(s, {above}), InputError);
  Grain beyond_wall;
  beyond_wall.position = Vec3(0.2, 5, 0.9);
  EXPECT_THROW(ShallowBox<BiparabolicDrive>(s, {beyond_wall}), InputError);
}

TEST(ShallowBox, FrictionalGrainsInAStaticBoxNeverGainEnergy) {
  // A = 1e-12 sigma and no gravity: the plates are still to rounding; rough grains
  // (mu = 0.3, beta0 = 0.8) with spins must only lose kinetic energy, rotation included.
  const Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S1.toml",
                             {"drive.amplitude=1e-12", "drive.gravity=false", "box.length_x=10", "box.length_y=10",
                              "species.light.count=18", "species.heavy.count=18"});
  std::mt19937_64 rng(11);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<Grain> grains;
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y) {
      Grain g;
      g.species = (x + y) % 2;
      g.position = Vec3(0.8 + 1.6 * x, 0.8 + 1.6 * y, 0.91 + 0.2 * (x % 2));
      g.velocity = Vec3(N(rng), N(rng), 0.3 * N(rng));
      g.spin = Vec3(N(rng), N(rng), N(rng));
      grains.push_back(g);
    }
  ShallowBox<BiparabolicDrive> box(s, grains);
  auto energy = [&] {
    double e = 0.0;
    for (const Grain& g : box.grains()) e += kinetic_energy(s.species[g.species].mass, GrainMotion{g.velocity, g.spin});
    return e;
  };
  double e = energy();
  for (int k = 1; k <= 50; ++k) {
    box.run_until(0.2 * k);
    const double now = energy();
    EXPECT_LE(now, e * (1.0 + 1e-12)) << "step " << k;
    e = now;
  }
  EXPECT_GT(box.pair_collisions() + box.plate_collisions(), 200);
  EXPECT_EQ(box.overlaps(), 0);
}

TEST(ShallowBox, ImpactPhaseStaysExactOverAHundredThousandPeriods) { long_run::expect_phase_exact_after(100000); }


TEST(ShallowBox, RestitutionPointThreeEndsInASoundRunOrAClearStopAndTheTCRuleRuns) {
  auto run = [](const std::string& model) {
    const Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml",
                               {"species.light.restitution=0.3", "species.heavy.restitution=0.3",
                                "species.light.tangential_restitution=0.3", "species.heavy.tangential_restitution=0.3",
                                "collapse.model=" + model});
    std::vector<Grain> grains;
    for (int x = 0; x < 12; ++x)
      for (int y = 0; y < 12; ++y) {
        Grain g;
        g.species = (x + y) % 2;
        g.position = Vec3(6.0 + 1.05 * x, 6.0 + 1.05 * y, 0.9);  // a dense patch
        g.velocity = Vec3(0.1 * ((x * 7 + y * 3) % 5 - 2), 0.1 * ((x * 3 + y * 5) % 5 - 2), 0.2);
        grains.push_back(g);
      }
    ShallowBox<BiparabolicDrive> box(s, grains);
    box.run_periods(5);
    EXPECT_EQ(box.overlaps(), 0);
    return box.collapse_rule_uses();
  };
  EXPECT_GT(run("tc"), 0);
  EXPECT_GT(run("restitution_cutoff"), 0);
  // Without a rule the run either completes or stops with a message that says why.
  try {
    EXPECT_EQ(run("none"), 0);
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("inelastic collapse"), std::string::npos) << e.what();
  }
}

TEST(ShallowBox, PeriodAveragedEnergiesAreExactTimeIntegrals) {
  // A few grains in the S2 box: the engine's exact integrals against a dense trapezoid rule
  // over 20000 instants of one period (error ~ (T/20000)^2 between impacts, and impacts
  // cost at most one step's energy jump each).
  Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  for (Species& sp : s.species) sp.count = 8;
  auto grains = random_mixture(s, 4);
  ShallowBox<BiparabolicDrive> box(s, grains);
  box.run_periods(20);
  box.grains();
  box.reset_energy_integrals();
  const int steps = 20000;
  std::vector<double> vertical(s.species.size(), 0.0), horizontal(s.species.size(), 0.0);
  auto sample = [&](double weight) {
    for (const Grain& g : box.grains()) {
      const double m = s.species[g.species].mass;
      vertical[g.species] += weight * 0.5 * m * g.velocity.z() * g.velocity.z();
      horizontal[g.species] += weight * 0.5 * m * (g.velocity.x() * g.velocity.x() + g.velocity.y() * g.velocity.y());
    }
  };
  const double h = drive_period / steps;
  sample(0.5 * h);
  for (int k = 1; k < steps; ++k) {
    box.run_to_local_time(k * h);
    sample(h);
  }
  box.run_periods(1);
  sample(0.5 * h);
  const auto& exact = box.energy_integrals();
  for (std::size_t sp = 0; sp < s.species.size(); ++sp) {
    EXPECT_GT(exact[sp].vertical, 0.0);
    EXPECT_NEAR(exact[sp].vertical / vertical[sp], 1.0, 2e-3) << s.species[sp].name;
    EXPECT_NEAR(exact[sp].horizontal / horizontal[sp], 1.0, 2e-3) << s.species[sp].name;
  }
}

TEST(ShallowBox, LoneGrainAtTheCentreHasTheMapsFixedPointEnergyExactly) {
  // The simulator's rung of the ladder against the impact map: two exact hard-sphere
  // computations of the same orbit (event times, exact energy integrals vs Newton).
  const Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  const int heavy = s.species_index("heavy");
  const maps::SingleGrainModel m = maps::single_grain_model(s, heavy, true);
  double map_energy = 0;
  for (const auto& o : maps::find_periodic_orbits(m, 1, {}, {"bt"}))
    if (o.stable()) map_energy = o.vertical_energy;
  ASSERT_GT(map_energy, 0.0);
  EXPECT_NEAR(lone_grain_vertical_energy(s, heavy, 300, 100) / map_energy, 1.0, 1e-9);
}

TEST(ShallowBox, AContactSearchThatGivesUpIsResumedAndNoGrainPassesAPlate) {
  // The sine drive's contact search allowed 2 steps only: most searches give up
  // (iteration_limit) before they reach the plate.  The engine must re-predict from where the
  // search stopped, never read "gave up" as "no contact".
  const Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"drive.waveform=sine", "species.light.count=60",
                                                                       "species.heavy.count=40"});
  ShallowBoxOptions starved;
  starved.contact.max_iterations = 2;
  ShallowBox<SineDrive> box(s, random_mixture(s, 4), starved), normal(s, random_mixture(s, 4));
  box.run_periods(30);
  normal.run_periods(30);
  EXPECT_GT(box.plate_collisions(), 1000);
  EXPECT_EQ(box.overlaps(), 0);  // pairs, plates and side walls
  const SineDrive drive(s.drive.amplitude);
  const BowlShape bowl = s.box.bowl();
  for (const Grain& g : box.grains()) {
    const double dx = g.position.x() - bowl.centre_x, dy = g.position.y() - bowl.centre_y;
    EXPECT_GE(g.position.z(), drive.position(0.0) + 0.5 + bowl.curvature * (dx * dx + dy * dy) - 1e-9);
    EXPECT_LE(g.position.z(), drive.position(0.0) + s.box.height - 0.5 + 1e-9);
  }
  // Giving up costs extra events (the re-predictions), not physics: the plate collisions
  // are those of the unstarved run to within the chaos of 30 periods.
  EXPECT_GT(box.events(), normal.events());
  EXPECT_NEAR(static_cast<double>(box.plate_collisions()) / static_cast<double>(normal.plate_collisions()), 1.0, 0.1);
}

TEST(ShallowBox, AStateWithAGrainReachingIntoAPlateOrAWallIsRefused) {
  // overlaps() counts grain-plate and grain-wall overlaps as well as pairs: restore uses it.
  const Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"box.bottom=flat"});
  Grain g;
  g.species = s.heavy_species();
  g.position = Vec3(10.0, 10.0, 0.9);
  ShallowBox<BiparabolicDrive> box(s, {g});
  EXPECT_EQ(box.overlaps(), 0);
  const EngineState good = box.state();
  for (auto [axis, value] : {std::pair{2, 0.2}, std::pair{2, 1.5}, std::pair{0, 0.3}}) {
    EngineState bad = good;  // below the bottom's contact surface (Z(0) + R = 0.5), above the lid's, in a wall
    bad.grains[0].position(axis) = value;
    try {
      box.restore(bad);
      ADD_FAILURE() << "restored a grain at " << value << " on axis " << axis;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("overlapping"), std::string::npos) << e.what();
    }
  }
}

TEST(ShallowBox, AGrainRestingOnAPressingPlateBouncesOffItInsteadOfCollidingEndlessly) {
  // The dense S1 mixture (found there): grains squeezed onto the bottom while it accelerates
  // upwards used to meet it infinitely often or sink into it.  The rebound floor keeps them
  // above it, at a counted cost.
  const Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S1.toml", {"box.length_x=60", "box.length_y=60",
                                                               "species.light.count=1500", "species.heavy.count=1200"});
  Simulation sim(s, 1);
  for (int k = 0; k < 12; ++k) sim.run_period();
  EXPECT_EQ(sim.overlaps(), 0);
  std::int64_t floor_uses = 0;
  for (const auto& r : sim.observables()) floor_uses += r.collapse_rule_uses;
  EXPECT_GT(floor_uses, 0);
}
