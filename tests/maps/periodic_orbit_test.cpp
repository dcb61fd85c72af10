#include "shallowbox/maps/periodic_orbit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shallowbox/maps/closed_form.hpp"

using namespace shallowbox;
using namespace shallowbox::maps;

namespace {

const std::string models = SHALLOWBOX_MODELS_DIR;

SingleGrainModel s2_heavy(bool gravity, double amplitude = 0.062) {
  Scene s = load_scene(models + "/S2_A0.062.toml", {"drive.amplitude=" + std::to_string(amplitude)});
  return single_grain_model(s, s.species_index("heavy"), gravity);
}

bool all_finite(const PeriodicOrbit& o) {
  bool ok = std::isfinite(o.vertical_energy) && std::isfinite(o.residual) && o.monodromy.allFinite() &&
            o.transverse_monodromy.allFinite();
  for (const auto& z : o.vertical.multipliers) ok = ok && std::isfinite(z.real()) && std::isfinite(z.imag());
  for (const auto& z : o.transverse.multipliers) ok = ok && std::isfinite(z.real()) && std::isfinite(z.imag());
  for (const auto& p : o.impacts) ok = ok && std::isfinite(p.time) && std::isfinite(p.velocity);
  return ok;
}

std::vector<PeriodicOrbit> bottom_lid_orbits(const SingleGrainModel& m) {
  return find_periodic_orbits(m, 1, {}, {"bt"});
}

// Every closed-form orbit is found by Newton at the same phase and speed, and no other.
void expect_newton_matches_closed_form(const SingleGrainModel& m) {
  const auto closed = zero_gravity_fixed_points(m);
  const auto newton = bottom_lid_orbits(m);
  ASSERT_EQ(newton.size(), closed.size()) << "A = " << m.amplitude << " alpha = " << m.wall.normal_restitution;
  for (const auto& c : closed) {
    bool found = false;
    for (const auto& o : newton)
      if (std::abs(o.bottom_impact_phase() - c.bottom_impact_phase) < 1e-9) {
        found = true;
        EXPECT_NEAR(o.impacts[0].velocity, c.speed, 1e-10);
        EXPECT_NEAR(o.vertical_energy, c.vertical_energy, 1e-10);
        EXPECT_TRUE(all_finite(o));
      }
    EXPECT_TRUE(found) << "closed-form phase " << c.bottom_impact_phase;
  }
}

}  // namespace

TEST(FixedPoint, ReproducesThePapersEnergyForS2HeavyGrainsWithoutGravity) {
  // Rivas et al.: "a resulting vertical energy for the heavy particles in the simulations
  // of 0.32 m_L (sigma omega)^2".
  const auto orbits = bottom_lid_orbits(s2_heavy(false));
  int stable = 0;
  for (const auto& o : orbits)
    if (o.stable()) {
      ++stable;
      EXPECT_NEAR(o.vertical_energy, 0.32, 0.005);
      EXPECT_EQ(o.vertical.type, StabilityType::stable_focus);
    }
  EXPECT_EQ(stable, 1);
  // With gravity (w = 11) the value barely moves: the paper's approximation is good.
  for (const auto& o : bottom_lid_orbits(s2_heavy(true)))
    if (o.stable()) {
      EXPECT_NEAR(o.vertical_energy, 0.32, 0.005);
    }
}

TEST(FixedPoint, PeriodMapDeterminantIsAlphaToThePowerTwiceTheImpacts) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int orbits_checked = 0;
  for (int n = 0; n < 40; ++n) {
    SingleGrainModel m;
    m.waveform = n % 2 ? WaveformKind::sine : WaveformKind::biparabolic;
    m.amplitude = 0.03 + 0.2 * U(rng);
    m.gravity = n % 3 == 0 ? 0.0 : 1.0 / std::pow(4.0 + 20.0 * U(rng), 2);
    m.box_height = 1.2 + 0.7 * U(rng);
    m.wall = {0.5 + 0.49 * U(rng), 0.5, 0.1, 0.05};
    OrbitOptions o;
    o.phase_samples = 16;
    o.velocity_samples = 3;
    for (const auto& orbit : find_periodic_orbits(m, 1, o)) {
      const double expected = std::pow(m.wall.normal_restitution, 2.0 * static_cast<double>(orbit.sequence.size()));
      EXPECT_NEAR(orbit.monodromy.determinant(), expected, 1e-9 * expected) << orbit.sequence;
      ++orbits_checked;
    }
  }
  EXPECT_GT(orbits_checked, 30);
}

TEST(FixedPoint, ClosedFormAgreesWithNewtonWithoutGravityForBothWaveforms) {
  for (WaveformKind w : {WaveformKind::sine, WaveformKind::biparabolic})
    for (double A : {0.03, 0.062, 0.15})
      for (double alpha : {0.5, 0.8, 0.94}) {
        SingleGrainModel m = s2_heavy(false, A);
        m.waveform = w;
        m.wall.normal_restitution = alpha;
        expect_newton_matches_closed_form(m);
      }
}

TEST(FixedPoint, NoOrbitBelowTheFoldAndTwoJustAboveIt) {
  for (WaveformKind w : {WaveformKind::sine, WaveformKind::biparabolic}) {
    SingleGrainModel m = s2_heavy(false);
    m.waveform = w;
    const double fold = zero_gravity_fold_amplitude(w, m.gap(), m.wall.normal_restitution);
    m.amplitude = 0.999 * fold;
    EXPECT_TRUE(zero_gravity_fixed_points(m).empty());
    EXPECT_TRUE(bottom_lid_orbits(m).empty()) << to_string(w);
    m.amplitude = 1.001 * fold;
    EXPECT_EQ(zero_gravity_fixed_points(m).size(), 2u);
    expect_newton_matches_closed_form(m);
  }
}

TEST(FixedPoint, TransverseMultipliersComeFromTheStickingLaw) {
  // Each sticking impact acts on (v_x, omega_y) with eigenvalues 1 (angular momentum about
  // the contact point) and -beta0 (the slip), so over m impacts det = (-beta0)^m; for the
  // symmetric bottom-lid orbit both multipliers have modulus beta0.
  const SingleGrainModel m = s2_heavy(true);
  const double beta = m.wall.tangential_restitution;
  for (const auto& o : find_periodic_orbits(m, 1)) {
    const double expected = std::pow(-beta, static_cast<double>(o.sequence.size()));
    EXPECT_NEAR(o.transverse_monodromy.determinant(), expected, 1e-9) << o.sequence;
    if (o.sequence == "bt") {
      EXPECT_NEAR(std::abs(o.transverse.multipliers[0]), beta, 1e-9);
      EXPECT_NEAR(std::abs(o.transverse.multipliers[1]), beta, 1e-9);
    }
  }
  // Without friction there is no tangential impulse: marginal, multipliers exactly 1.
  SingleGrainModel smooth = m;
  smooth.wall.static_friction = smooth.wall.dynamic_friction = 0.0;
  for (const auto& o : bottom_lid_orbits(smooth)) {
    EXPECT_EQ(o.transverse.type, StabilityType::marginal);
    EXPECT_FALSE(o.stable());
  }
}

TEST(FixedPoint, FullMapDampsHorizontalMotionAtTheTransverseRate) {
  // Cross-check of the transverse multipliers against the full rough-sphere map: a small
  // horizontal kick at the stable fixed point decays like |lambda_t|^k.
  const SingleGrainModel m = s2_heavy(true);
  PeriodicOrbit stable;
  for (const auto& o : bottom_lid_orbits(m))
    if (o.stable()) stable = o;
  ASSERT_EQ(stable.status, OrbitStatus::converged);
  FullState s;
  s.vertical = stable.impacts[0];
  s.horizontal_velocity = {1e-7, 0.0};
  const double start = 1e-7;
  const int periods = 200;
  for (int k = 0; k < 2 * periods; ++k) {
    const FullFlight f = next_impact_full(m, s);
    ASSERT_EQ(f.status, FlightStatus::ok);
    ASSERT_TRUE(f.next.sticking);
    s = f.next;
  }
  const double amplitude = std::hypot(s.horizontal_velocity.norm(), grain_radius * s.spin.norm());
  const double rate = std::pow(amplitude / start, 1.0 / periods);
  EXPECT_NEAR(rate, std::abs(stable.transverse.multipliers[0]), 0.01);
}

TEST(FixedPoint, AnOrbitThroughAPlateIsReportedInvalid) {
  // A "bottom only" orbit at a velocity that would carry the grain into the lid.
  const SingleGrainModel m = s2_heavy(true);
  const PeriodicOrbit o = evaluate_orbit(m, "bb", 1, {0.0, 0.5, Plate::bottom});
  EXPECT_EQ(o.status, OrbitStatus::invalid) << o.message;
  EXPECT_NE(o.message.find("meets the lid"), std::string::npos) << o.message;
}

TEST(FixedPointExtremes, RestitutionNearOneAndNearZero) {
  SingleGrainModel m = s2_heavy(true);
  m.wall.normal_restitution = 0.999999;
  auto orbits = bottom_lid_orbits(m);
  ASSERT_FALSE(orbits.empty());
  for (const auto& o : orbits) {
    EXPECT_TRUE(all_finite(o));
    EXPECT_NEAR(o.monodromy.determinant(), std::pow(0.999999, 4), 1e-9);
  }
  m.wall.normal_restitution = 0.05;  // kappa = 0.9: the fold is far above A = 0.062
  EXPECT_TRUE(bottom_lid_orbits(m).empty());
  // At A = 0.5 the closed form has an orbit, but the bottom, accelerating upwards,
  // catches the grain again before it reaches the lid: the status says so.
  m.amplitude = 0.5;
  m.gravity = 0.0;
  const auto closed = zero_gravity_fixed_points(m);
  ASSERT_FALSE(closed.empty());
  const PeriodicOrbit o = evaluate_orbit(m, "bt", 1, {closed[0].bottom_impact_phase, closed[0].speed, Plate::bottom});
  EXPECT_EQ(o.status, OrbitStatus::invalid);
  EXPECT_NE(o.message.find("meets the bottom"), std::string::npos) << o.message;
  EXPECT_TRUE(bottom_lid_orbits(m).empty());
  // With a wider gap and A = 0.25 both orbits are valid.
  m.amplitude = 0.25;
  m.box_height = 1.95;
  orbits = bottom_lid_orbits(m);
  EXPECT_EQ(orbits.size(), 2u);
  for (const auto& orbit : orbits) EXPECT_TRUE(all_finite(orbit));
}

TEST(FixedPointExtremes, TinyGap) {
  // (A 1% bowl would close the corners of a 0.01 gap, so the scene's bowl_drop goes too.)
  Scene s = load_scene(models + "/S2_A0.062.toml", {"box.height=1.01", "box.bowl_drop=0.001"});
  SingleGrainModel m = single_grain_model(s, s.species_index("heavy"), false);
  // At A = 0.062 the plates move faster than the closed-form speed u: the closed form has an
  // orbit, the map has none, and evaluating the closed form says why.
  const auto closed = zero_gravity_fixed_points(m);
  ASSERT_FALSE(closed.empty());
  const PeriodicOrbit o = evaluate_orbit(m, "bt", 1, {closed[0].bottom_impact_phase, closed[0].speed, Plate::bottom});
  EXPECT_NE(o.status, OrbitStatus::converged);
  EXPECT_NE(o.message.find("not an orbit of the map"), std::string::npos) << o.message;
  EXPECT_TRUE(bottom_lid_orbits(m).empty());
  // A smaller drive fits the gap: closed form and Newton agree again, with and without gravity.
  m.amplitude = 0.001;
  expect_newton_matches_closed_form(m);
  m.gravity = s.drive.gravity_acceleration();
  for (const auto& orbit : bottom_lid_orbits(m)) EXPECT_TRUE(all_finite(orbit));
}

TEST(FixedPointExtremes, FrequencyFromTwoToAThousand) {
  for (double w : {2.0, 5.0, 11.0, 100.0, 1000.0}) {
    Scene s = load_scene(models + "/S2_A0.062.toml", {"drive.frequency=" + std::to_string(w)});
    const SingleGrainModel m = single_grain_model(s, s.species_index("heavy"), true);
    const auto orbits = bottom_lid_orbits(m);
    for (const auto& o : orbits) EXPECT_TRUE(all_finite(o));
    if (w == 2.0) {
      // Peak acceleration 8A/pi^2 * w^2 = 0.2 g: the grain cannot leave the bottom's
      // neighbourhood and no bottom-lid orbit exists; the answer is an empty list.
      EXPECT_TRUE(orbits.empty());
    }
    if (w == 1000.0) {
      // Gravity 1e-6: the zero-gravity closed form.
      const auto closed = zero_gravity_fixed_points(m);
      ASSERT_EQ(orbits.size(), closed.size());
      for (const auto& c : closed) {
        int matches = 0;
        for (const auto& o : orbits)
          matches += std::abs(o.bottom_impact_phase() - c.bottom_impact_phase) < 1e-3 &&
                     std::abs(o.vertical_energy - c.vertical_energy) < 1e-4;
        EXPECT_EQ(matches, 1) << "closed-form phase " << c.bottom_impact_phase;
      }
    }
  }
}

TEST(FixedPointExtremes, MassRatioOneAndAThousandScaleOnlyTheEnergy) {
  SingleGrainModel m = s2_heavy(true);
  m.mass = 1.0;
  const auto light = bottom_lid_orbits(m);
  m.mass = 1000.0;
  const auto heavy = bottom_lid_orbits(m);
  ASSERT_EQ(light.size(), heavy.size());
  for (std::size_t k = 0; k < light.size(); ++k) {
    EXPECT_NEAR(heavy[k].vertical_energy, 1000.0 * light[k].vertical_energy, 1e-9 * heavy[k].vertical_energy);
    EXPECT_NEAR(heavy[k].bottom_impact_phase(), light[k].bottom_impact_phase(), 1e-12);
  }
}

TEST(Sequences, OneCanonicalSequencePerOrbitFamily) {
  const auto s = canonical_sequences(3);
  const std::vector<std::string> expected{"b", "bb", "bt", "bbb", "bbt", "btt"};
  EXPECT_EQ(s, expected);
}

// The count a search states before it starts is the count it tries (Burnside's necklaces
// less the all-lid one), and it about doubles per impact.
TEST(Sequences, TheirCountIsKnownWithoutListingThem) {
  for (int m = 1; m <= 14; ++m)
    EXPECT_EQ(canonical_sequence_count(m), static_cast<double>(canonical_sequences(m).size())) << m;
  EXPECT_NEAR(canonical_sequence_count(33) / canonical_sequence_count(32), 2.0, 0.1);
}

// The search reports its progress in impacts, monotone, ending at the total it announced.
TEST(Sequences, TheSearchReportsItsProgressToTheEnd) {
  OrbitOptions o;
  o.phase_samples = 4;
  o.velocity_samples = 1;
  std::vector<std::pair<double, double>> seen;
  const auto plain = find_periodic_orbits(s2_heavy(true), 2, o);
  const auto reported = find_periodic_orbits(s2_heavy(true), 2, o, {}, [&](double done, double total) { seen.emplace_back(done, total); });
  ASSERT_EQ(seen.size(), canonical_sequences(4).size());
  double impacts = 0;
  for (const auto& s : canonical_sequences(4)) impacts += static_cast<double>(s.size());
  for (std::size_t k = 0; k < seen.size(); ++k) {
    EXPECT_EQ(seen[k].second, impacts);
    if (k > 0) {
      EXPECT_GT(seen[k].first, seen[k - 1].first);
    }
  }
  EXPECT_EQ(seen.back().first, impacts);
  ASSERT_EQ(plain.size(), reported.size());  // reporting changes nothing found
  for (std::size_t k = 0; k < plain.size(); ++k) EXPECT_EQ(plain[k].sequence, reported[k].sequence);
}
