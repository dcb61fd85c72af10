#include "shallowbox/lattice/chain_reaction.hpp"

#include <gtest/gtest.h>

#include "shallowbox/core/errors.hpp"

#include <cmath>
#include <cstring>

#include "shallowbox/analysis/events.hpp"
#include "shallowbox/analysis/statistics.hpp"
#include "shallowbox/lattice/lattice_scene.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"

#include <complex>

using namespace shallowbox;
using namespace shallowbox::lattice;

namespace {
// CV and count of the bursts of a run (the analysis library's detection, default levels).
analysis::IntervalStatistics burst_statistics(ChainReaction& m, long periods) {
  std::vector<LatticeObservables> rows;
  m.run(periods, &rows);
  std::vector<double> e;
  for (const auto& r : rows) e.push_back(r.E_Hh);
  std::vector<double> t;
  for (const auto& b : analysis::detect_bursts(e).bursts) t.push_back(static_cast<double>(b.peak));
  return analysis::interval_statistics(t);
}
ChainReactionParameters quasi_periodic() {
  ChainReactionParameters p;
  p.impurity_fraction = 0.0;
  p.edge_trigger = 1e-3;
  p.compaction_width = 0.01;
  p.quiescent_energy = 0.01 * p.excitation_energy;
  return p;
}
// Does a single front started at the left end reach the right end?
bool single_front_spans(double impurities, long sites, std::uint64_t seed) {
  ChainReactionParameters p;
  p.sites = sites;
  p.impurity_fraction = impurities;
  p.edge_trigger = p.impurity_trigger = 0.0;
  p.propagation = 1.0;
  p.impurity_damping = 0.0;
  p.compaction_threshold = 0.0;  // fully compact: every heavy neighbour is passed the front
  p.expansion = 0.0;
  p.relaxation_rate = 0.0;
  p.seed = seed;
  ChainReaction m(p);
  m.seed_front_at_left();
  m.run(4 * static_cast<long>(std::sqrt(static_cast<double>(sites))) + 50);
  return m.front_spanned();
}
}  // namespace

TEST(ChainReaction, WithoutImpuritiesAndPromptTriggersBurstsAreQuasiPeriodicAndFrontsSpan) {
  ChainReaction m(quasi_periodic());
  const auto s = burst_statistics(m, 100000);
  EXPECT_GT(s.events, 200);
  EXPECT_LT(s.cv, 0.35);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) EXPECT_TRUE(single_front_spans(0.0, 2000, seed));
}

TEST(ChainReaction, RareTriggersMakeBurstsPoissonLike) {
  ChainReactionParameters p = quasi_periodic();
  p.edge_trigger = 1e-5;
  ChainReaction m(p);
  const auto s = burst_statistics(m, 400000);
  EXPECT_GT(s.events, 30);
  EXPECT_GT(s.cv, 0.8);
}

TEST(ChainReaction, ImpuritiesAboveTheSitePercolationThresholdStopEveryFront) {
  // Triangular-lattice site percolation threshold: 1/2.  Heavy share 0.4: no spanning front;
  // heavy share 0.85: fronts span.
  int spanned_low = 0, spanned_high = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    spanned_low += single_front_spans(0.6, 2000, seed);
    spanned_high += single_front_spans(0.15, 2000, seed);
  }
  EXPECT_EQ(spanned_low, 0);
  EXPECT_GE(spanned_high, 15);
}

TEST(ChainReaction, StatisticsConvergeAsRunsLengthen) {
  // The spread of the CV over independent seeds falls roughly as 1/sqrt(length).
  auto spread = [](long periods) {
    std::vector<double> cv;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      ChainReactionParameters p;
      p.seed = seed;
      p.quiescent_energy = 0.01 * p.excitation_energy;
      ChainReaction m(p);
      cv.push_back(burst_statistics(m, periods).cv);
    }
    double mean = 0, var = 0;
    for (double c : cv) mean += c / 8.0;
    for (double c : cv) var += (c - mean) * (c - mean) / 7.0;
    return std::sqrt(var);
  };
  const double short_run = spread(20000), long_run = spread(160000);
  EXPECT_LT(long_run, 0.6 * short_run) << short_run << " -> " << long_run;
}

TEST(ChainReaction, SameSeedSameRun) {
  auto run = [] {
    ChainReaction m(ChainReactionParameters{});
    std::vector<LatticeObservables> rows;
    m.run(20000, &rows);
    return rows;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(std::memcmp(&a[k], &b[k], sizeof(LatticeObservables)), 0) << k;
  ChainReactionParameters other;
  other.seed = 2;
  ChainReaction m(other);
  std::vector<LatticeObservables> c;
  m.run(20000, &c);
  double diff = 0;
  for (std::size_t k = 0; k < c.size(); ++k) diff += std::abs(c[k].E_Hh - a[k].E_Hh);
  EXPECT_GT(diff, 0.0);
}

TEST(ChainReaction, BadParametersAreNamed) {
  ChainReactionParameters p;
  p.impurity_fraction = 0.7;
  p.hole_fraction = 0.4;
  try {
    ChainReaction m(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lattice.impurity_fraction = 0.7"), std::string::npos) << e.what();
  }
  p = {};
  p.propagation = 1.5;
  EXPECT_THROW(ChainReaction{p}, InputError);
}

TEST(LatticeScene, UnsetParametersComeFromTheScenesHeavyFixedPoint) {
  Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  s.lattice.reset();  // every default
  const DerivedParameters d = lattice_parameters(s);
  EXPECT_EQ(d.parameters.sites, 170);
  EXPECT_NEAR(d.parameters.excitation_energy, 0.322, 1e-3);  // the maps tier's E_v
  // The transverse multipliers are a complex pair of modulus beta0 = 0.45: 1 - |multiplier|.
  EXPECT_NEAR(d.parameters.relaxation_rate, 0.55, 1e-6);
  EXPECT_NEAR(d.parameters.quiescent_energy, 0.01 * d.parameters.excitation_energy, 1e-15);
  // The calibrated shares scale what the maps tier gives.
  s.lattice = LatticeSettings{};
  s.lattice->excitation_share = 0.25;
  s.lattice->quiescent_share = 1e-3;
  const DerivedParameters shared = lattice_parameters(s);
  EXPECT_NEAR(shared.parameters.excitation_energy, 0.25 * d.parameters.excitation_energy, 1e-15);
  EXPECT_NEAR(shared.parameters.quiescent_energy, 1e-3 * shared.parameters.excitation_energy, 1e-18);
  EXPECT_NE(shared.excitation_energy_source.find("excitation_share"), std::string::npos);
  const Scene only = load_scene(SHALLOWBOX_MODELS_DIR "/lattice/cluster_only.toml");
  const DerivedParameters e = lattice_parameters(only);
  EXPECT_EQ(e.excitation_energy_source, "scene");
  EXPECT_EQ(e.relaxation_source, "scene");
  EXPECT_EQ(e.parameters.sites, *only.lattice->sites);
}

// The bowl's gathering: a site expanded to c = 1 - e grows as c exp(2 K t) (the cluster's
// radius shrinks as exp(-K t)) and is compact again after ln(1 / (1 - e)) / (2 K) periods;
// without a bowl and without recompression it never is (a flat bottom has no net drift).
TEST(ChainReaction, TheBowlGathersAnExpandedSiteBackInTheDriftTime) {
  for (const double K : {0.0, 1.0 / 1561, 1.0 / 300}) {
    ChainReactionParameters p;
    p.sites = 61;
    p.impurity_fraction = 0.0;
    p.edge_trigger = p.impurity_trigger = 0.0;
    p.propagation = 0.0;  // the seeded grain alone
    p.expansion = 0.45;
    p.relaxation_rate = 1.0;  // back on the fixed point one period later
    p.recompression_rate = 0.0;
    p.gathering_rate = K;
    ChainReaction m(p);
    m.seed_front_at_left();
    const double n = static_cast<double>(m.heavy_sites());
    auto site = [&] { return n * m.last().mean_compaction - (n - 1.0); };  // the one site not at 1
    m.step();  // relaxes (checked from the step after its excitation), then grows once
    long t = 1;
    double previous = site();
    EXPECT_NEAR(previous, (1.0 - p.expansion) * std::exp(2.0 * K), 1e-12);
    while (site() < 1.0 - 1e-12 && t < 100000) {
      m.step(), ++t;
      if (site() < 1.0 - 1e-12) {
        EXPECT_NEAR(site() / previous, std::exp(2.0 * K), 1e-9);
        previous = site();
      }
    }
    if (K == 0.0) {
      EXPECT_EQ(t, 100000);
      EXPECT_NEAR(site(), 1.0 - p.expansion, 1e-12);
    } else {
      EXPECT_NEAR(static_cast<double>(t), std::log(1.0 / (1.0 - p.expansion)) / (2.0 * K), 1.0);
    }
  }
}

TEST(LatticeScene, TheBowlsGatheringIsTheHeavyFixedPointsBowlDrift) {
  Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  const DerivedParameters d = lattice_parameters(s);
  // docs/REGIME.md: the maps tier's bowl drift e-folds in 1561 T on the bundled S2.
  EXPECT_NEAR(1.0 / d.single_grain_drift, 1561.0, 1.0);
  EXPECT_DOUBLE_EQ(d.parameters.gathering_rate, s.lattice->gathering_share * d.single_grain_drift);
  EXPECT_NE(d.gathering_source.find("bowl drift"), std::string::npos) << d.gathering_source;
  // The drift follows the curvature: a 6 % bowl gathers 1.5 times faster than a 4 % one.
  Scene stronger = s;
  stronger.box.bowl_drop = 0.06;
  EXPECT_NEAR(lattice_parameters(stronger).parameters.gathering_rate / d.parameters.gathering_rate, 1.5, 1e-9);
  s.lattice->gathering_share = 0.5;
  EXPECT_DOUBLE_EQ(lattice_parameters(s).parameters.gathering_rate, 0.5 * d.single_grain_drift);
  Scene flat = s;
  flat.box.bottom = BottomShape::flat;
  const DerivedParameters f = lattice_parameters(flat);
  EXPECT_EQ(f.parameters.gathering_rate, 0.0);
  EXPECT_NE(f.gathering_source.find("flat bottom"), std::string::npos);
  s.lattice->gathering_rate = 0.01;
  EXPECT_EQ(lattice_parameters(s).parameters.gathering_rate, 0.01);
  EXPECT_EQ(lattice_parameters(s).gathering_source, "scene");
}

TEST(LatticeScene, TheEdgeTriggerFollowsTheLightGrainDensity) {
  Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  ASSERT_TRUE(s.lattice->light_trigger);
  const DerivedParameters d = lattice_parameters(s);
  // 291 light grains in the 33 x 33 box less 170 close-packed heavy discs (sqrt(3)/2 each).
  const double n_L = 291.0 / (33.0 * 33.0 - 170.0 * std::sqrt(3.0) / 2.0);
  EXPECT_NEAR(d.light_density, n_L, 1e-12);
  EXPECT_NEAR(d.parameters.edge_trigger, *s.lattice->light_trigger * n_L, 1e-15);
  s.species[static_cast<std::size_t>(s.light_species())].count = 200;
  EXPECT_NEAR(lattice_parameters(s).parameters.edge_trigger / d.parameters.edge_trigger, 200.0 / 291.0, 1e-12);
  // No light species: nothing to derive the trigger from.
  Scene heavy_only = s;
  heavy_only.species.erase(heavy_only.species.begin() + heavy_only.light_species());
  try {
    lattice_parameters(heavy_only);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lattice.light_trigger"), std::string::npos) << e.what();
  }
}

TEST(LatticeScene, TheBurstsExpansionFollowsTheMassRatio) {
  Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  LatticeSettings& l = *s.lattice;
  l.expansion = 0.2;
  l.light_kick_expansion = 2.5;
  const int heavy = s.heavy_species();
  auto expansion_at = [&](double m_H) {
    s.species[static_cast<std::size_t>(heavy)].mass = m_H;
    return lattice_parameters(s);
  };
  // 1 - e = (1 - expansion) exp(-light_kick_expansion m_L / (m_L + m_H)), m_L = 1.
  for (double m_H : {4.0, 7.8, 10.0}) {
    const DerivedParameters d = expansion_at(m_H);
    EXPECT_NEAR(d.kick_share, 1.0 / (1.0 + m_H), 1e-15);
    EXPECT_NEAR(d.parameters.expansion, 1.0 - 0.8 * std::exp(-2.5 / (1.0 + m_H)), 1e-14);
  }
  // Lighter heavy grains are kicked further: the burst expands the cluster more ...
  EXPECT_GT(expansion_at(4.0).parameters.expansion, expansion_at(10.0).parameters.expansion);
  // ... and the bowl takes longer to gather it: the period grows by the gathering time of the
  // extra expansion, ln((1 - e_10) / (1 - e_4)) / (2K) (the gathering law; the wait after
  // recompaction is the same trigger race in both; within 25 %: a front does not reach every site).
  auto period = [&](double m_H) {
    ChainReactionParameters p = expansion_at(m_H).parameters;
    ChainReaction m(p);
    return burst_statistics(m, 100000).mean;
  };
  const DerivedParameters light = expansion_at(4.0), heavy10 = expansion_at(10.0);
  const double extra = std::log((1.0 - heavy10.parameters.expansion) / (1.0 - light.parameters.expansion)) /
                       (2.0 * light.parameters.gathering_rate);
  EXPECT_GT(extra, 50.0);
  EXPECT_NEAR(period(4.0) - period(10.0), extra, 0.25 * extra);  // not every site is reached by every front
  // Without the kick term the masses do not enter the expansion.
  l.light_kick_expansion = 0.0;
  EXPECT_EQ(expansion_at(4.0).parameters.expansion, 0.2);
  EXPECT_EQ(expansion_at(10.0).parameters.expansion, 0.2);
  // A scene without light grains has nothing to kick: named, not guessed.
  l.light_kick_expansion = 2.5;
  s.species.erase(s.species.begin() + s.light_species());
  l.light_trigger.reset();
  l.edge_trigger = 1e-4;
  try {
    lattice_parameters(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lattice.light_kick_expansion"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no light species"), std::string::npos) << e.what();
  }
}

// Dephasing (docs/lattice.md, "Dephasing"): the fronts' passing probability 1 - 1/sqrt(1 + 2V).
namespace {
ChainReactionParameters compact_no_triggers() {
  ChainReactionParameters p;
  p.impurity_fraction = 0.0;
  p.edge_trigger = p.impurity_trigger = 0.0;
  p.propagation = 1.0;
  p.impurity_damping = 0.0;
  p.compaction_threshold = 0.0;  // compact everywhere: the gate is open
  p.compaction_width = 0.01;
  p.expansion = 0.0;
  p.relaxation_rate = 0.0;
  return p;
}
}  // namespace

TEST(ChainReaction, ACompactClusterLetsItsTrappedLightGrainsGoAtTheReleaseRate) {
  ChainReactionParameters p = compact_no_triggers();
  p.sites = 2000;
  p.trap_intake = 0.1;
  p.trap_release = 0.01;
  ChainReaction m(p);
  m.step();
  const double start = static_cast<double>(m.last().trapped_light);
  // The compact start holds what a burst would leave: binomial(2000, 0.1), within 4 sigma.
  EXPECT_NEAR(start, 200.0, 4.0 * std::sqrt(2000 * 0.1 * 0.9));
  m.run(100);
  // Each leaves with probability 0.01 per period: (1 - 0.01)^100 of them stay (within 4 sigma).
  const double kept = std::pow(0.99, 100), expected = start * kept;
  EXPECT_NEAR(static_cast<double>(m.last().trapped_light), expected, 4.0 * std::sqrt(start * kept * (1 - kept)));
  // A cluster that is not compact keeps them: with the threshold at 1 even a full compaction
  // has its gate at 1/2, not above.
  p.compaction_threshold = 1.0;
  ChainReaction loose(p);
  loose.step();
  const long before = loose.last().trapped_light;
  loose.run(100);
  EXPECT_EQ(loose.last().trapped_light, before);
  // A front that crosses the cluster leaves trap_intake of its sites holding one, whatever
  // they held: with intake 0.5 and every site reached, about half.
  p = compact_no_triggers();
  p.sites = 2000;
  p.trap_intake = 0.5;
  ChainReaction burst(p);
  burst.seed_front_at_left();
  burst.run(250);
  ASSERT_TRUE(burst.front_spanned());
  EXPECT_NEAR(static_cast<double>(burst.last().trapped_light), 1000.0, 4.0 * std::sqrt(2000 * 0.25));
  // With edge_keeps_trapped only the interior lets its grains go: after 2000 periods at release
  // 0.01 (e^-20 of the interior's stay) what is left sits on the edge, about trap_intake of it.
  p = compact_no_triggers();
  p.sites = 2000;
  p.trap_intake = 0.1;
  p.trap_release = 0.01;
  p.edge_keeps_trapped = true;
  ChainReaction edge(p);
  edge.run(2000);
  const double rim = static_cast<double>(edge.edge_sites());
  EXPECT_NEAR(static_cast<double>(edge.last().trapped_light), 0.1 * rim, 4.0 * std::sqrt(rim * 0.1 * 0.9));
  p.edge_keeps_trapped = false;
  ChainReaction all(p);
  all.run(2000);
  EXPECT_LE(all.last().trapped_light, 2);
  // Without intake there are none.
  p.trap_intake = 0.0;
  p.trap_release = 0.5;
  ChainReaction none(p);
  none.run(10);
  EXPECT_EQ(none.last().trapped_light, 0);
}

// The readiness gate (docs/lattice.md, "Readiness gate"): every trigger times G(N_t), the probe's
// burst share at the trapped count, linear from (0, 0) through the table and held beyond it.
TEST(ChainReaction, TheReadinessGateScalesTheTriggersByTheShareAtTheTrappedCount) {
  ChainReactionParameters p = compact_no_triggers();
  p.sites = 2000;
  p.propagation = 0.0;      // no fronts: every excitation is a trigger
  p.relaxation_rate = 1.0;  // an excited grain is back the step after
  p.edge_trigger = 0.2;
  p.trap_intake = 1.0;  // every site holds a trapped light grain, before and after its trigger: N_t = 2000
  auto triggers = [](const ChainReactionParameters& q) {
    ChainReaction m(q);
    std::int64_t n = 0;
    for (int t = 0; t < 400; ++t) m.step(), n += m.last().newly_excited;
    EXPECT_EQ(m.last().trapped_light, 2000);
    return static_cast<double>(n);
  };
  const double plain = triggers(p);
  ASSERT_GT(plain, 5000.0);  // ~ 0.2 x the edge sites x 400 / (1 + 0.2): enough for a 5 % check
  // N_t = 2000 between table points (0, 0) and (10000, 0.5): G = 0.1.
  p.readiness_trapped = {10000.0};
  p.readiness_share = {0.5};
  EXPECT_NEAR(triggers(p) / plain, 0.1, 0.1 * 4.0 / std::sqrt(0.1 * plain));
  // Between two points, (1000, 0.2) and (3000, 0.6): G = 0.4.
  p.readiness_trapped = {1000.0, 3000.0};
  p.readiness_share = {0.2, 0.6};
  EXPECT_NEAR(triggers(p) / plain, 0.4, 0.4 * 4.0 / std::sqrt(0.4 * plain));
  // Beyond the table the last share holds; a share of 1 is the plain model, draw for draw.
  p.readiness_trapped = {5.0, 15.0};
  p.readiness_share = {0.3, 1.0};
  EXPECT_EQ(triggers(p), plain);
  p.readiness_share = {0.3, 0.0};
  EXPECT_EQ(triggers(p), 0.0);
  // The gate reads the trapped count, which needs an intake; tables must match and rise.
  p.trap_intake = 0.0;
  EXPECT_THROW(ChainReaction{p}, InputError);
  p.trap_intake = 1.0;
  p.readiness_share = {0.3};
  EXPECT_THROW(ChainReaction{p}, InputError);
  p.readiness_trapped = {15.0, 5.0};
  p.readiness_share = {0.3, 0.4};
  EXPECT_THROW(ChainReaction{p}, InputError);
}

// The closing gate (docs/lattice.md, "Closing gate"): every trigger times G(psi), linear in the
// growth table and held beyond it, psi = closing_ready + closing_amplitude ln(1 + tau /
// closing_time) with tau the periods since the cluster became compact; off, the plain model.
TEST(ChainReaction, TheClosingGateScalesTheTriggersByTheGrowthAtTheClosingAreaFraction) {
  ChainReactionParameters p = compact_no_triggers();  // compact throughout: tau counts from the start
  p.sites = 2000;
  p.propagation = 0.0;      // no fronts: every excitation is a trigger
  p.relaxation_rate = 1.0;  // an excited grain is back the step after
  p.edge_trigger = 0.2;
  auto triggers = [](const ChainReactionParameters& q) {
    ChainReaction m(q);
    std::int64_t n = 0;
    for (int t = 0; t < 400; ++t) m.step(), n += m.last().newly_excited;
    return static_cast<double>(n);
  };
  const double plain = triggers(p);
  ASSERT_GT(plain, 5000.0);
  p.growth_area_fraction = {0.4, 0.6};
  p.growth_share = {0.8, 0.2};
  p.closing_amplitude = 0.0;  // psi stays at closing_ready
  EXPECT_EQ(triggers(p), plain);  // closing_ready 0: off, draw for draw
  p.closing_ready = 0.5;  // halfway: G = 0.5
  EXPECT_NEAR(triggers(p) / plain, 0.5, 0.5 * 4.0 / std::sqrt(0.5 * plain));
  p.closing_ready = 0.3;  // below the table: its first share
  EXPECT_NEAR(triggers(p) / plain, 0.8, 0.8 * 4.0 / std::sqrt(0.8 * plain));
  p.closing_ready = 0.7;  // above: its last
  EXPECT_NEAR(triggers(p) / plain, 0.2, 0.2 * 4.0 / std::sqrt(0.2 * plain));
  // The closing: psi(tau) exactly, and the triggers of a closing cluster fall with it.
  p.closing_ready = 0.4;
  p.closing_amplitude = 0.1;
  p.closing_time = 50.0;
  ChainReaction m(p);
  for (int t = 1; t <= 300; ++t) {
    m.step();
    ASSERT_DOUBLE_EQ(m.closing_area_fraction(), 0.4 + 0.1 * std::log1p(t / 50.0)) << t;
  }
  // Mean G over the 400 periods: psi reaches 0.6 at tau = 50 (e^2 - 1) = 319, beyond which it holds 0.2.
  double mean = 0;
  for (int t = 1; t <= 400; ++t) {
    const double psi = 0.4 + 0.1 * std::log1p(t / 50.0);
    mean += (psi >= 0.6 ? 0.2 : 0.8 - 3.0 * (psi - 0.4)) / 400.0;
  }
  EXPECT_NEAR(triggers(p) / plain, mean, mean * 4.0 / std::sqrt(mean * plain));
  // The tables must match, rise and lie in (0, 1); psi's start below 1; the time positive.
  p.growth_share = {0.8};
  EXPECT_THROW(ChainReaction{p}, InputError);
  p.growth_share = {0.8, 0.2};
  p.growth_area_fraction = {0.6, 0.4};
  EXPECT_THROW(ChainReaction{p}, InputError);
  p.growth_area_fraction = {0.4, 0.6};
  p.closing_time = 0.0;
  EXPECT_THROW(ChainReaction{p}, InputError);
  p.closing_time = 50.0;
  p.closing_ready = 1.0;
  EXPECT_THROW(ChainReaction{p}, InputError);
  p.closing_ready = 0.5;
  p.growth_area_fraction.clear(), p.growth_share.clear();
  EXPECT_THROW(ChainReaction{p}, InputError);  // a gate needs its table
}

// The closing's clock restarts when the cluster is compact again after a burst has expanded it:
// psi is closing_ready at that step, and the gate is 1 while the cluster is loose.
TEST(ChainReaction, TheClosingClockRestartsWhenTheClusterIsCompactAgain) {
  ChainReactionParameters p = compact_no_triggers();
  p.sites = 400;
  p.compaction_threshold = 0.8;
  p.expansion = 0.5;
  p.relaxation_rate = 0.5;
  p.gathering_rate = 0.002;
  p.closing_ready = 0.45;
  p.closing_amplitude = 0.05;
  p.closing_time = 100.0;
  p.growth_area_fraction = {0.5};
  p.growth_share = {1.0};
  ChainReaction m(p);
  m.run(200);
  EXPECT_GT(m.closing_area_fraction(), 0.45);  // compact from the start: closing since
  m.seed_front_at_left();
  bool loose = false, again = false;
  for (int t = 0; t < 5000 && !again; ++t) {
    m.step();
    if (m.last().mean_compaction <= 0.8) {
      loose = true;
      EXPECT_EQ(m.closing_area_fraction(), 0.45);  // no clock while loose
    } else if (loose) {
      again = true;
      EXPECT_EQ(m.closing_area_fraction(), 0.45);  // tau = 0 at the step it is compact again
    }
  }
  EXPECT_TRUE(loose);
  EXPECT_TRUE(again);
  m.step();
  EXPECT_DOUBLE_EQ(m.closing_area_fraction(), 0.45 + 0.05 * std::log1p(1.0 / 100.0));
}

// The closed cluster's own bursts: with readiness_hazard a compact cluster is excited at one
// random heavy site with probability h(N_t) per period, and not at all where it is loose.
TEST(ChainReaction, TheReadinessHazardExcitesACompactClusterAtTheProbesRate) {
  ChainReactionParameters p = compact_no_triggers();  // no edge or impurity triggers
  p.sites = 500;
  p.propagation = 0.0;
  p.relaxation_rate = 1.0;
  p.trap_intake = 1.0;  // N_t = 500
  p.readiness_trapped = {1000.0};
  p.readiness_share = {1.0};
  p.readiness_hazard = {0.2};  // h(500) = 0.1 per period
  ChainReaction m(p);
  std::int64_t n = 0;
  const int periods = 20000;
  for (int t = 0; t < periods; ++t) m.step(), n += m.last().newly_excited;
  EXPECT_NEAR(static_cast<double>(n), 0.1 * periods, 4.0 * std::sqrt(0.1 * periods));
  p.compaction_threshold = 1.0;  // full compaction has its gate at 1/2: loose everywhere
  ChainReaction loose(p);
  loose.run(2000);
  EXPECT_EQ(loose.last().excited_fraction, 0.0);
  p.readiness_hazard = {0.2, 0.3};  // one per trapped count
  EXPECT_THROW(ChainReaction{p}, InputError);
}

TEST(ChainReaction, AFrontSpansAClusterOutOfPhaseAndDiesInASynchronisedOne) {
  // V = front_noise x (trapped + gas_exposure + excited_weight x excited) / heavy grains; the
  // front passes times 1 - 1/sqrt(1 + 2V).  On a triangular lattice a one-shot front spans
  // when its passing probability is well above bond percolation's 2 sin(pi/18) = 0.347.
  auto spans = [](double noise, double gas, double weight, int seeds) {
    int n = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      ChainReactionParameters p = compact_no_triggers();
      p.sites = 2000;
      p.front_noise = noise;
      p.gas_exposure = gas;
      p.excited_weight = weight;
      p.seed = static_cast<std::uint64_t>(seed);
      ChainReaction m(p);
      m.seed_front_at_left();
      m.run(250);
      n += m.front_spanned() ? 1 : 0;
    }
    return n;
  };
  // No trapped grains, no gas, no weight: V = 0, nothing passes.
  EXPECT_EQ(spans(1.0, 0.0, 0.0, 5), 0);
  // gas_exposure 2000 and front_noise 20: V = 20, passing 1 - 1/sqrt(41) = 0.84: spans.
  EXPECT_EQ(spans(20.0, 2000.0, 0.0, 10), 10);
  // V = 0.2: passing 0.087, far below the threshold: dies.
  EXPECT_EQ(spans(0.2, 2000.0, 0.0, 10), 0);
  // The same weak dephasing, but each excited grain counts as many light grains: the front
  // dephases the cluster it crosses and carries itself.  With 2 x 10^4 per excited grain one
  // is enough (V = 2.2 from the first step: passing 0.6); with 10^3 the first steps pass 0.23
  // and most single fronts die before they have dephased the cluster (a nucleation barrier).
  EXPECT_EQ(spans(0.2, 2000.0, 20000.0, 10), 10);
  const int weak = spans(0.2, 2000.0, 1000.0, 10);
  EXPECT_LT(weak, 10);
  EXPECT_GT(weak, spans(0.2, 2000.0, 0.0, 10));
  // Trapped light grains dephase as the gas does: 2000 of them (one at every site) with
  // front_noise 20 are V = 20, and the front spans as with the gas's 2000 above.
  {
    int n = 0;
    for (int seed = 1; seed <= 10; ++seed) {
      ChainReactionParameters p = compact_no_triggers();
      p.sites = 2000;
      p.front_noise = 20.0;
      p.trap_intake = 1.0;  // every site holds one: 2000 trapped
      p.seed = static_cast<std::uint64_t>(seed);
      ChainReaction m(p);
      m.seed_front_at_left();
      m.run(250);
      n += m.front_spanned() ? 1 : 0;
    }
    EXPECT_EQ(n, 10);
  }
  // Dephasing off (front_noise 0): fronts do not see the phase, whatever the rest.
  EXPECT_EQ(spans(0.0, 0.0, 0.0, 5), 5);
}

TEST(ChainReaction, DephasingOffIsThePlainModelDrawForDraw) {
  // front_noise 0 (the default) draws nothing more: gas_exposure, excited_weight and a release
  // rate without intake change nothing.
  ChainReactionParameters p = quasi_periodic();
  ChainReaction plain(p);
  p.gas_exposure = 10.0, p.excited_weight = 5.0, p.trap_release = 0.01;
  ChainReaction off(p);
  std::vector<LatticeObservables> a, b;
  plain.run(5000, &a);
  off.run(5000, &b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k].E_Hh, b[k].E_Hh) << k;
  p.front_noise = -1.0;
  EXPECT_THROW(ChainReaction{p}, InputError);
  p.front_noise = 1.0, p.gas_exposure = std::nan("");
  EXPECT_THROW(ChainReaction{p}, InputError);
}

TEST(LatticeScene, TheDephasingFollowsTheKickResponseTheMassRatioAndTheLightGas) {
  Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  LatticeSettings& l = *s.lattice;
  l.dephasing = 50.0;
  const int heavy = s.heavy_species(), light = s.light_species();
  const DerivedParameters d = lattice_parameters(s);
  const double m_H = s.species[static_cast<std::size_t>(heavy)].mass, q = 1.0 / (1.0 + m_H);
  // front_noise = dephasing x R_v x (m_L/(m_L+m_H))^2, m_L = 1.
  EXPECT_NEAR(d.parameters.front_noise, 50.0 * d.kick_response * q * q, 1e-12);
  // R_v = sum_n ((M^n e_v)_v)^2 in closed form from the multipliers and eigenvectors: with
  // e_v = sum_k c_k v_k and a_k = c_k (v_k)_v, (M^n e_v)_v = sum_k a_k lambda_k^n and the sum is
  // sum_{k,l} a_k a_l / (1 - lambda_k lambda_l).
  const auto fp = maps::stable_fixed_point(s, heavy, true);
  ASSERT_TRUE(fp);
  const Eigen::Matrix2cd& V = fp->vertical.eigenvectors;
  const Eigen::Vector2cd c = V.inverse() * Eigen::Vector2cd(0.0, 1.0);
  std::complex<double> exact = 0.0;
  for (int k = 0; k < 2; ++k)
    for (int m = 0; m < 2; ++m)
      exact += c[k] * V(1, k) * c[m] * V(1, m) / (1.0 - fp->vertical.multipliers[k] * fp->vertical.multipliers[m]);
  EXPECT_NEAR(exact.imag(), 0.0, 1e-9);
  EXPECT_NEAR(d.kick_response, exact.real(), 1e-9 * exact.real());
  // A springier heavy grain returns more slowly: a larger response.
  Scene springy = s;
  springy.species[static_cast<std::size_t>(heavy)].coefficients.normal_restitution = 0.96;
  EXPECT_GT(lattice_parameters(springy).kick_response, d.kick_response);
  // The gas at the edge: n_L sigma^2 per edge site.
  const double area = s.box.length_x * s.box.length_y, cluster = 170 * std::sqrt(3.0) / 2;
  const double n_L = static_cast<double>(s.species[static_cast<std::size_t>(light)].count) / (area - cluster);
  EXPECT_NEAR(d.parameters.gas_exposure, n_L * static_cast<double>(ChainReaction(d.parameters).edge_sites()), 1e-9);
  // An excited grain's kicks over a trapped light grain's: (1/4)(2 eps/m_H) / (q^2 2 E_L/m_L).
  EXPECT_NEAR(d.parameters.excited_weight, 0.25 * (2 * d.parameters.excitation_energy / m_H) / (q * q * 2 * d.light_energy),
              1e-9);
  EXPECT_GT(d.light_energy, 0.0);
  // A heavier heavy species is dephased less by each light kick.
  Scene heavier = s;
  heavier.species[static_cast<std::size_t>(heavy)].mass = 10.0;
  EXPECT_NEAR(lattice_parameters(heavier).parameters.front_noise / d.parameters.front_noise,
              std::pow((1.0 / 11.0) / q, 2), 1e-12);
  // Off: nothing derived.
  l.dephasing = 0.0;
  EXPECT_EQ(lattice_parameters(s).parameters.front_noise, 0.0);
  // A scene without light grains: named.
  l.dephasing = 50.0;
  l.light_kick_expansion = 0.0;
  l.light_trigger.reset();
  s.species.erase(s.species.begin() + light);
  try {
    lattice_parameters(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lattice.dephasing"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no light species"), std::string::npos) << e.what();
  }
}

// The cluster's area fraction as the simulator measures its own (core/cluster_area.hpp): at
// full compaction that of the close-packed sites, and then the mean compaction times it (the
// area grows as delta^2, i.e. as 1 / c).  Light grains inside: impurities plus trapped ones.
TEST(ChainReaction, TheAreaFractionIsTheClosePackedSitesTimesTheMeanCompaction) {
  ChainReactionParameters p;
  p.sites = 7;  // a centre and its six neighbours: a unit hexagon dilated by 1/2
  p.impurity_fraction = 0.0;
  const double disc = std::acos(-1.0) / 4;
  EXPECT_NEAR(ChainReaction(p).closed_area_fraction(), 7 * disc / (1.5 * std::sqrt(3.0) + 3.0 + disc), 1e-12);
  p.impurity_fraction = 1.0 / 7;  // one light grain on a site: six heavy grains in the same hull
  EXPECT_NEAR(ChainReaction(p).closed_area_fraction(), 6 * disc / (1.5 * std::sqrt(3.0) + 3.0 + disc), 1e-12);
  // A bundled-size cluster bursting: every period, the identity and the counts.
  p = ChainReactionParameters{};
  p.trap_intake = 0.2;
  p.edge_trigger = 5e-3;
  ChainReaction m(p);
  const long impurities = p.sites - m.heavy_sites();  // no holes
  EXPECT_GT(m.closed_area_fraction(), 0.75);
  EXPECT_LT(m.closed_area_fraction(), 0.85);
  std::vector<LatticeObservables> rows;
  m.run(3000, &rows);
  double lowest = 1;
  for (const auto& r : rows) {
    EXPECT_DOUBLE_EQ(r.area_fraction, m.closed_area_fraction() * r.mean_compaction);
    EXPECT_EQ(r.light_inside, r.trapped_light + impurities);
    EXPECT_EQ(r.cluster_size, m.heavy_sites());
    lowest = std::min(lowest, r.area_fraction);
  }
  EXPECT_LT(lowest, 0.9 * m.closed_area_fraction());  // it did burst and expand
}
