#include "shallowbox/edmd/cluster_probe.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "shallowbox/core/errors.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"

using namespace shallowbox;
using namespace shallowbox::edmd;

namespace {

Scene s2(const std::vector<std::string>& sets = {}) { return load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", sets); }

std::string message_of(const Scene& scene, const ClusterProbeOptions& o) {
  try {
    probe_cluster(scene, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

// The simulator's heavy cluster alone is a stable crystal (docs/VALIDATION.md, stage heavy_only):
// prepared on its fixed point with nothing trapped it keeps its horizontal energy at the
// bowl's slight push, far below a burst, and the probe's reference energy is the maps tier's
// heavy fixed point.
TEST(ClusterProbe, AHeavyClusterWithoutTrappedLightGrainsNeverBursts) {
  ClusterProbeOptions o;
  o.trapped_light = 0;
  o.trials = 2;
  const ClusterProbeResult r = probe_cluster(s2(), o);
  EXPECT_EQ(r.heavy, 170);
  EXPECT_EQ(r.light, 0);
  EXPECT_EQ(r.bursts, 0);
  EXPECT_EQ(r.burst_share, 0.0);
  EXPECT_EQ(r.median_onset, -1.0);
  for (const auto& t : r.trials) {
    EXPECT_EQ(t.burst_period, -1);
    EXPECT_LT(t.peak_energy, 1e-3);  // a tenth of the burst level
  }
  EXPECT_EQ(r.hazard, 0.0);
  EXPECT_NEAR(r.hazard_error, 1e3 / (2 * 300.0), 1e-9);  // the one-burst bound over 600 T at risk
  const auto maps_energy = maps::heavy_fixed_point_energy(s2());
  ASSERT_TRUE(maps_energy.has_value());
  EXPECT_NEAR(r.fixed_point_energy / *maps_energy, 1.0, 0.01);
}

// Light grains trapped among the heavy ones start bursts, and more of them start more: the
// probe's hazard with 25 trapped grains is well above that with 3.
TEST(ClusterProbe, TrappedLightGrainsStartBurstsTheMoreTheMoreThereAre) {
  ClusterProbeOptions few, many;
  few.trapped_light = 3;
  many.trapped_light = 25;
  few.trials = many.trials = 16;
  const ClusterProbeResult a = probe_cluster(s2(), few), b = probe_cluster(s2(), many);
  EXPECT_EQ(b.light, 25);
  EXPECT_GE(b.bursts, 6);
  EXPECT_GT(b.hazard, a.hazard + 2.0 * std::hypot(a.hazard_error, b.hazard_error));
  for (const auto& t : b.trials) {
    if (t.burst_period < 0) continue;
    EXPECT_GE(t.burst_period, 1);
    EXPECT_LE(t.burst_period, many.periods);
    EXPECT_GT(t.peak_energy, many.burst_level);
  }
  EXPECT_GE(b.median_onset, 1.0);
  EXPECT_NEAR(b.burst_share, b.bursts / 16.0, 1e-15);
}

// Trial k's trapped sites come from the seed and k alone: the first trials of a longer probe
// are the trials of a shorter one, and another seed draws other sites.
TEST(ClusterProbe, ATrialDependsOnItsSeedAndIndexOnly) {
  ClusterProbeOptions o;
  o.trials = 1;
  o.periods = 60;
  const ClusterProbeResult one = probe_cluster(s2(), o);
  o.trials = 2;
  const ClusterProbeResult two = probe_cluster(s2(), o);
  EXPECT_EQ(one.trials[0].burst_period, two.trials[0].burst_period);
  EXPECT_EQ(one.trials[0].peak_energy, two.trials[0].peak_energy);
  o.trials = 1;
  o.seed = 2;
  const ClusterProbeResult other = probe_cluster(s2(), o);
  EXPECT_NE(one.trials[0].peak_energy, other.trials[0].peak_energy);
}

// Following a trial on after its burst measures how far the burst spreads the cluster
// (ln(delta_max^2/delta_0^2), as analyze's burst_expansion) and how dense its largest cluster
// is at the end (as the runs' cluster_area_fraction), and changes nothing before it; a trial
// that did not burst has neither, nor does a probe without a follow.
TEST(ClusterProbe, AFollowedBurstMeasuresItsExpansionAndChangesNothingBefore) {
  ClusterProbeOptions o;
  o.trapped_light = 25;
  o.trials = 6;
  const ClusterProbeResult plain = probe_cluster(s2(), o);
  o.follow = 150;
  const ClusterProbeResult followed = probe_cluster(s2(), o);
  ASSERT_GE(followed.bursts, 2);  // 25 trapped grains: most trials burst within 300 T (0.84)
  int measured = 0;
  for (std::size_t k = 0; k < plain.trials.size(); ++k) {
    EXPECT_EQ(plain.trials[k].burst_period, followed.trials[k].burst_period);
    EXPECT_EQ(plain.trials[k].peak_energy, followed.trials[k].peak_energy);
    EXPECT_TRUE(std::isnan(plain.trials[k].expansion));
    if (followed.trials[k].burst_period < 0) {
      EXPECT_TRUE(std::isnan(followed.trials[k].expansion));
      continue;
    }
    // A burst turns the fixed points' vertical energy horizontal: the cluster spreads, by a
    // factor of order 1 in area (analyze measures 0.26-0.71 in the full runs), not by 100.
    EXPECT_GT(followed.trials[k].expansion, 0.1);
    EXPECT_LT(followed.trials[k].expansion, std::log(100.0));
    // At the follow's end the largest cluster is looser than the prepared one (spacing 1.05:
    // close to the closed lattice's ~0.8) and not dissolved (a gas of 170 grains in the box
    // would be below 0.15).
    EXPECT_GT(followed.trials[k].area_fraction_after, 0.3);
    EXPECT_LT(followed.trials[k].area_fraction_after, 0.75);
    EXPECT_TRUE(std::isnan(plain.trials[k].area_fraction_after));
    ++measured;
  }
  EXPECT_EQ(measured, followed.bursts);
  EXPECT_TRUE(std::isnan(plain.mean_expansion));
  EXPECT_TRUE(std::isnan(plain.mean_area_fraction_after));
  EXPECT_GT(followed.mean_expansion, 0.1);
  EXPECT_GT(followed.mean_expansion_error, 0.0);
  // The spread is the trials' sd about the mean, and the error the spread over sqrt(trials).
  double sum = 0, sum2 = 0;
  int n = 0;
  for (const auto& t : followed.trials)
    if (std::isfinite(t.expansion)) sum += t.expansion, sum2 += t.expansion * t.expansion, ++n;
  if (n >= 2) {
    const double sd = std::sqrt((sum2 - sum * sum / n) / (n - 1));
    EXPECT_NEAR(followed.expansion_sd, sd, 1e-9 * (1 + sd));
    EXPECT_NEAR(followed.mean_expansion_error, sd / std::sqrt(static_cast<double>(n)), 1e-9 * (1 + sd));
  }
  EXPECT_TRUE(std::isnan(plain.expansion_sd));
  EXPECT_GT(followed.mean_area_fraction_after_error, 0.0);
}

TEST(ClusterProbe, OptionsAndScenesItCannotUseAreNamed) {
  ClusterProbeOptions o;
  o.spacing = 1.0;
  EXPECT_NE(message_of(s2(), o).find("spacing = 1: expected 1 < spacing <= 2"), std::string::npos);
  o = {};
  o.trapped_light = 171;
  EXPECT_NE(message_of(s2(), o).find("trapped light grains = 171: expected 0 .. the heavy count, 170"), std::string::npos);
  o = {};
  o.burst_level = 0;
  EXPECT_NE(message_of(s2(), o).find("burst level = 0: expected 0 < level <= 1"), std::string::npos);
  o = {};
  o.follow = -1;
  EXPECT_NE(message_of(s2(), o).find("follow = -1: expected 0 .. 10^6 periods"), std::string::npos);
  o = {};
  o.trials = 0;
  EXPECT_NE(message_of(s2(), o).find("trials = 0"), std::string::npos);
  o = {};
  o.spacing = 2.0;  // 185 grains at pitch 2 reach 14.5 sigma: the 33-sigma box holds them, a 25-sigma one not
  EXPECT_NE(message_of(s2({"box.length_x=25", "box.length_y=25"}), o).find("does not fit the box (box.length_x, box.length_y = 25, 25"),
            std::string::npos);
  o = {};
  Scene no_light = s2();
  no_light.species.erase(no_light.species.begin() + no_light.species_index("light"));
  EXPECT_NE(message_of(no_light, o).find("trapped light grains = 15, but the scene has no light species"), std::string::npos);
  o.trapped_light = 0;
  o.trials = 1;
  o.periods = 5;
  EXPECT_EQ(message_of(no_light, o), "no error");  // a heavy cluster alone needs no light species
  Scene no_heavy = s2({"species.heavy.count=0"});
  EXPECT_NE(message_of(no_heavy, o).find("species.heavy.count = 0: the probe needs heavy grains"), std::string::npos);
}
