#include "shallowbox/analysis/run_statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "shallowbox/core/errors.hpp"

namespace shallowbox::analysis {
namespace {

// A relaxation oscillation drawn by hand: every 500 T a burst (E_Hh 100x its quiet level for
// 20 T, peak 10 T in; sigma_Hz 20x), delta jumping to 9 sigma and relaxing linearly back to
// 6.5 sigma over 400 T, then waiting.  E_Lh twice E_Hh while quiet.
RunSeries sawtooth(long n = 6000, long period = 500) {
  RunSeries s;
  for (long t = 0; t < n; ++t) {
    const long k = t % period, start = 250;
    const long since = k - start;
    const bool burst = since >= 0 && since < 20;
    s.E_Hh.push_back(burst ? (since == 10 ? 2e-3 : 1e-3) : 1e-5);
    s.E_Lh.push_back(burst ? 5e-4 : 2e-5);
    s.E_Hv.push_back(burst ? 0.25 : 0.32);
    s.sigma_Hz.push_back(burst ? 0.2 : 0.01);
    double d = 6.5;
    if (since >= 0 && since < 10) d = 6.5 + 2.5 * static_cast<double>(since + 1) / 10.0;
    if (since >= 10 && since < 410) d = 9.0 - 2.5 * static_cast<double>(since - 10) / 400.0;
    if (k < start && t >= period) {  // the tail of the previous cycle
      const long prev = k + period - start;
      if (prev < 410) d = 9.0 - 2.5 * static_cast<double>(prev - 10) / 400.0;
    }
    s.delta.push_back(d);
  }
  return s;
}

RunStatisticsOptions levels() {
  RunStatisticsOptions o;
  o.bursts.threshold = 20.0;  // x the median E_Hh (1e-5)
  o.bursts.hysteresis = 5.0;
  o.peak.surrogates = 0;
  return o;
}

TEST(RunStatistics, RecompactionAndWaitOfAHandDrawnRelaxationOscillation) {
  const RunStatistics r = run_statistics(sawtooth(), levels());
  ASSERT_EQ(r.detection.bursts.size(), 12u);
  EXPECT_NEAR(r.intervals.mean, 500.0, 1e-9);
  EXPECT_NEAR(r.intervals.cv, 0.0, 1e-12);
  // Back within 10 % of the jump (delta <= 6.75) 360 T after the peak; the next burst 130 T later.
  EXPECT_NEAR(r.recompaction_time, 360.0, 1.0);
  EXPECT_NEAR(r.wait_after_recompaction, 130.0, 1.0);
  EXPECT_EQ(r.bursts_before_recompaction, 0);
  // delta goes from 6.5 before a burst to 9.0: the cluster's area grows by (9/6.5)^2.
  EXPECT_NEAR(r.burst_expansion, 2.0 * std::log(9.0 / 6.5), 1e-12);
  EXPECT_NEAR(r.sigma_Hz_jump, 20.0, 1e-9);
  EXPECT_NEAR(r.E_Lh_before / r.E_Hh_before, 2.0, 1e-9);
  EXPECT_NEAR(r.E_Hv_between, 0.32, 1e-12);
  // Eleven quiet stretches between the twelve bursts, each the period less the burst, each after
  // a burst that expanded the cluster alike.
  ASSERT_EQ(r.quiet.quiet.size(), 11u);
  for (std::size_t k = 0; k < r.quiet.quiet.size(); ++k) {
    const Burst& b = r.detection.bursts[k];
    EXPECT_EQ(r.quiet.duration[k], static_cast<double>(b.end - b.start));
    EXPECT_EQ(r.quiet.quiet[k] + r.quiet.duration[k], 500.0);
    EXPECT_NEAR(r.quiet.expansion[k], 2.0 * std::log(9.0 / 6.5), 1e-12);
    EXPECT_EQ(r.quiet.size[k], b.size);
  }
  EXPECT_GT(r.quiet.duration[0], 15.0);
  EXPECT_LT(r.quiet.duration[0], 25.0);
}

TEST(RunStatistics, RecompactionIsNeverNegativeWhenDeltaSettlesBeforeTheEnergyPeaks) {
  // delta spikes at the burst's start and is back before E_Hh peaks (a burst of the light gas
  // that the heavy grains only feel late): the re-compaction time is then zero, not negative.
  RunSeries s = sawtooth();
  for (std::size_t t = 0; t < s.delta.size(); ++t) {
    const long since = static_cast<long>(t % 500) - 250;
    s.delta[t] = since == 0 ? 9.0 : 6.5;
    if (since >= 0 && since < 20) s.E_Hh[t] = since == 15 ? 2e-3 : 1e-3;
  }
  const RunStatistics r = run_statistics(s, levels());
  ASSERT_GE(r.detection.bursts.size(), 10u);
  EXPECT_GE(r.recompaction_time, 0.0);
  EXPECT_NEAR(r.recompaction_time, 0.0, 1e-9);
}

TEST(RunStatistics, TheHazardsCountQuietPeriodsAndBurstsByAreaFractionAndByTimeSinceABurst) {
  // The sawtooth's bursts start at 250 T into each 500 T cycle and end at 270 T.  The cluster
  // holds all 170 heavy grains at area fraction 0.5, closing to 0.6 in the 100 T before a
  // burst, except 30 T early in the quiet phase (370-399 T) where it holds only 100 (below 85 %).
  // Counted from 100 T after a burst's end (370 T) to the next start: per cycle 250 T at 0.5
  // (the 30 T of a broken-up cluster left out), 100 T at 0.6, and the burst starts from 0.6;
  // also the 250 T before the first burst (150 at 0.5, 100 at 0.6) and the 100 T at 0.5 after
  // the last one's settling, which ends the series without a burst.
  RunSeries s = sawtooth();
  for (std::size_t t = 0; t < s.delta.size(); ++t) {
    const long k = static_cast<long>(t % 500);
    s.cluster_area_fraction.push_back(k >= 150 && k < 250 ? 0.6 : 0.5);
    s.cluster_size.push_back(k >= 370 && k < 400 ? 100.0 : 170.0);
    s.cluster_offset.push_back(0.0);
    s.cluster_light_inside.push_back(3.0);
  }
  RunStatisticsOptions o = levels();
  o.heavy_count = 170;
  const RunStatistics r = run_statistics(s, o);
  ASSERT_EQ(r.detection.bursts.size(), 12u);
  ASSERT_EQ(r.detection.bursts[0].end - r.detection.bursts[0].start, 20);
  ASSERT_EQ(r.trigger_hazard.size(), 5u);  // below 0.45, [0.45, 0.55), [0.55, 0.65), [0.65, 0.72), above
  const long gaps = 11;
  EXPECT_EQ(r.trigger_hazard[0].periods, 0);
  EXPECT_EQ(r.trigger_hazard[1].periods, 250 * gaps + 150 + 100);
  EXPECT_EQ(r.trigger_hazard[1].bursts, 0);
  EXPECT_EQ(r.trigger_hazard[2].periods, 100 * (gaps + 1));
  EXPECT_EQ(r.trigger_hazard[2].bursts, gaps + 1);
  EXPECT_NEAR(r.trigger_hazard[2].hazard(), 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(r.trigger_hazard[2].lo, 0.55);
  EXPECT_DOUBLE_EQ(r.trigger_hazard[4].hi, 1.0);
  EXPECT_TRUE(std::isnan(r.trigger_hazard[4].hazard()));
  // By the time since a burst's end: eleven quiet stretches of 480 T ended by a burst (at 479 T,
  // in the bin 400-600) and the last one's 230 T, ended by the series' end.
  const auto& after = r.hazard_after_burst;
  ASSERT_EQ(after.size(), 12u);
  EXPECT_EQ(after[0].periods, 12 * 100);  // 0-100
  EXPECT_EQ(after[2].periods, 11 * 100 + 30);  // 200-300
  EXPECT_EQ(after[4].periods, 11 * 80);  // 400-600
  EXPECT_EQ(after[4].bursts, 11);
  long bursts = 0;
  for (const auto& b : after) bursts += b.bursts;
  EXPECT_EQ(bursts, 11);
  EXPECT_EQ(after[5].periods, 0);
  EXPECT_TRUE(std::isinf(after.back().hi));
  // The gathered cluster by the time since a burst's end (the same bins): 0-100 T is 270-369 T
  // into a cycle (area fraction 0.5) in all twelve stretches; 100-200 T loses the 30 T of the
  // broken-up cluster; 400-600 T is 670-749 T, i.e. 170-249 T into the next cycle (0.6), in the
  // eleven stretches that reach it.
  const auto& cluster = r.cluster_after_burst;
  ASSERT_EQ(cluster.size(), 12u);
  EXPECT_EQ(cluster[0].periods, 12 * 100);
  EXPECT_DOUBLE_EQ(cluster[0].mean_light_inside(), 3.0);
  EXPECT_DOUBLE_EQ(cluster[0].mean_area_fraction(), 0.5);
  EXPECT_EQ(cluster[1].periods, 12 * 70);
  EXPECT_EQ(cluster[4].periods, 11 * 80);
  EXPECT_NEAR(cluster[4].mean_area_fraction(), 0.6, 1e-12);
  EXPECT_TRUE(std::isnan(cluster.back().mean_light_inside()));
  // Without the heavy count (or the cluster columns) there is no hazard by area fraction.
  EXPECT_TRUE(run_statistics(s, levels()).trigger_hazard.empty());
  EXPECT_TRUE(run_statistics(s, levels()).cluster_after_burst.empty());
  EXPECT_EQ(run_statistics(s, levels()).hazard_after_burst.size(), 12u);
  o.hazard_edges = {0.5, 0.4};
  EXPECT_THROW(run_statistics(s, o), InputError);
}

// The gas after a burst: the sawtooth's light grains cold (1e-5) for 100 T after each burst's end
// (270 T into a cycle), warm (4e-5) after; E_Hh 1e-5 throughout the quiet phase.  The bins are
// the hazard's quiet periods; without attempts (no excursions) the rate is 0, without the light
// column E_Lh is undefined.
TEST(RunStatistics, TheGasAfterABurstAveragesTheQuietPeriodsByTheTimeSinceIt) {
  RunSeries s = sawtooth();
  for (std::size_t t = 0; t < s.E_Lh.size(); ++t) {
    const long k = static_cast<long>(t % 500);
    if (k >= 270 && k < 370) s.E_Lh[t] = 1e-5;
    else if (!(k >= 250 && k < 270)) s.E_Lh[t] = 4e-5;
  }
  const RunStatistics r = run_statistics(s, levels());
  const auto& gas = r.gas_after_burst;
  ASSERT_EQ(gas.size(), 12u);
  for (std::size_t k = 0; k < gas.size(); ++k) EXPECT_EQ(gas[k].periods, r.hazard_after_burst[k].periods) << k;
  EXPECT_NEAR(gas[0].mean_E_Lh(), 1e-5, 1e-15);
  EXPECT_NEAR(gas[1].mean_E_Lh(), 4e-5, 1e-15);
  EXPECT_NEAR(gas[4].mean_E_Lh(), 4e-5, 1e-15);
  EXPECT_NEAR(gas[0].mean_E_Hh(), 1e-5, 1e-15);
  EXPECT_EQ(gas[0].attempt_rate(), 0.0);
  EXPECT_TRUE(std::isnan(gas[5].mean_E_Lh()));  // 600-800 T: no quiet period there
  EXPECT_TRUE(std::isnan(gas[5].attempt_rate()));
  s.E_Lh.clear();  // a run without light grains (the lattice's)
  const RunStatistics bare = run_statistics(s, levels());
  ASSERT_EQ(bare.gas_after_burst.size(), 12u);
  EXPECT_TRUE(std::isnan(bare.gas_after_burst[0].mean_E_Lh()));
  EXPECT_NEAR(bare.gas_after_burst[0].mean_E_Hh(), 1e-5, 1e-15);
  s.E_Hh.assign(s.E_Hh.size(), 1e-5);  // no bursts, no bins
  EXPECT_TRUE(run_statistics(s, levels()).gas_after_burst.empty());
}

TEST(RunStatistics, ChainReactionAttemptsAreTheQuietStartedExcursionsAndTheGrownOnesReachTheBurstLevel) {
  // Each 500 T cycle of the sawtooth gets a failed attempt (E_Hh 1e-4 for 5 T at 100 T, above
  // the attempt level and below the burst's), a second one 15 T after it (too soon: fewer than 20
  // quiet periods before it), the burst (1e-3, grown) and a one-period flicker 2 T after the
  // burst's end (its tail: not counted).  So two attempts per cycle, one of which grew.
  RunSeries s = sawtooth();
  for (std::size_t t = 0; t < s.E_Hh.size(); ++t) {
    const long k = static_cast<long>(t % 500);
    if ((k >= 100 && k < 105) || (k >= 120 && k < 123) || k == 272) s.E_Hh[t] = 1e-4;
  }
  RunStatisticsOptions o = levels();
  o.bursts.threshold = 50.0;  // bursts above 5e-4, attempts above 5e-5 = 5x the median
  const RunStatistics r = run_statistics(s, o);
  ASSERT_EQ(r.detection.bursts.size(), 12u);
  ASSERT_TRUE(r.attempts_defined());
  EXPECT_NEAR(r.attempt_level, 5e-5, 1e-18);
  EXPECT_EQ(r.attempts, 24);
  EXPECT_EQ(r.grown_attempts, 12);
  EXPECT_TRUE(r.attempts_by_area_fraction.empty());  // no cluster columns
  // With a gathered cluster at area fraction 0.5 until 200 T into each cycle and 0.6 after:
  // every fizzle starts from the 0.45-0.55 bin, every burst from 0.55-0.65.
  RunSeries c = s;
  for (std::size_t t = 0; t < c.E_Hh.size(); ++t) {
    c.cluster_area_fraction.push_back(t % 500 < 200 ? 0.5 : 0.6);
    c.cluster_size.push_back(170.0), c.cluster_offset.push_back(0.0);
    c.cluster_light_inside.push_back(t % 500 < 200 ? 12.0 : 22.0);  // light grains trapped: 12, then 22
  }
  RunStatisticsOptions oc = o;
  oc.heavy_count = 170;
  const RunStatistics rc = run_statistics(c, oc);
  ASSERT_EQ(rc.attempts_by_area_fraction.size(), 5u);
  EXPECT_EQ(rc.attempts_by_area_fraction[1].attempts, 12);
  EXPECT_EQ(rc.attempts_by_area_fraction[1].grown, 0);
  EXPECT_EQ(rc.attempts_by_area_fraction[2].attempts, 12);
  EXPECT_DOUBLE_EQ(rc.attempts_by_area_fraction[2].growth(), 1.0);
  EXPECT_TRUE(std::isnan(rc.attempts_by_area_fraction[4].growth()));
  // Both bins lie in the loose range 0.45-0.65: by trapped light grains the fizzles are in
  // 10-15, the bursts in 20-25.
  ASSERT_EQ(rc.attempts_by_light_inside.size(), 5u);
  EXPECT_EQ(rc.attempts_by_light_inside[1].attempts, 12);
  EXPECT_EQ(rc.attempts_by_light_inside[1].grown, 0);
  EXPECT_EQ(rc.attempts_by_light_inside[3].attempts, 12);
  EXPECT_EQ(rc.attempts_by_light_inside[3].grown, 12);
  EXPECT_TRUE(std::isinf(rc.attempts_by_light_inside.back().hi));
  EXPECT_DOUBLE_EQ(rc.attempts_by_area_fraction.back().hi, 1.0);
  // By the time since the last burst's end (the burst ends 270 T into each cycle): each fizzle
  // comes 330 T after it (300-400), each burst's attempt 480 T after (400-600); the first
  // cycle's two come before any burst and are left out.
  for (const RunStatistics* x : {&r, &rc}) {
    ASSERT_EQ(x->attempts_after_burst.size(), 12u);
    EXPECT_EQ(x->attempts_after_burst[3].attempts, 11);
    EXPECT_EQ(x->attempts_after_burst[3].grown, 0);
    EXPECT_EQ(x->attempts_after_burst[4].attempts, 11);
    EXPECT_EQ(x->attempts_after_burst[4].grown, 11);
    EXPECT_EQ(x->attempts_after_burst[0].attempts, 0);
    // The gas bins count the same attempts over their quiet periods: 11 in the 11 x 100 T of
    // 300-400 T (a stretch is 480 T long, the last one 230 T).
    ASSERT_EQ(x->gas_after_burst.size(), 12u);
    for (std::size_t k = 0; k < 12; ++k) EXPECT_EQ(x->gas_after_burst[k].attempts, x->attempts_after_burst[k].attempts);
    EXPECT_EQ(x->gas_after_burst[3].periods, 11 * 100);
    EXPECT_NEAR(x->gas_after_burst[3].attempt_rate(), 11.0 / 1100.0, 1e-15);
  }
  EXPECT_TRUE(r.attempts_by_light_inside_settled.empty());  // no cluster columns
  // Settled (300-600 T after a burst): both kinds, by their trapped light grains.
  ASSERT_EQ(rc.attempts_by_light_inside_settled.size(), 5u);
  EXPECT_EQ(rc.attempts_by_light_inside_settled[1].attempts, 11);
  EXPECT_EQ(rc.attempts_by_light_inside_settled[1].grown, 0);
  EXPECT_EQ(rc.attempts_by_light_inside_settled[3].attempts, 11);
  EXPECT_EQ(rc.attempts_by_light_inside_settled[3].grown, 11);
  RunStatisticsOptions late = oc;
  late.light_inside_settled = {400, 600};  // the fizzles, 330 T after, are out of the window
  const RunStatistics rl = run_statistics(c, late);
  EXPECT_EQ(rl.attempts_by_light_inside_settled[1].attempts, 0);
  EXPECT_EQ(rl.attempts_by_light_inside_settled[3].attempts, 11);
  // With a longer quiet requirement the attempt 145 T after the fizzle still counts, with a
  // shorter one the second fizzle and the flicker count too.
  o.attempt_quiet = 100;
  EXPECT_EQ(run_statistics(s, o).attempts, 24);
  o.attempt_quiet = 2;
  EXPECT_EQ(run_statistics(s, o).attempts, 48);
  EXPECT_EQ(run_statistics(s, o).grown_attempts, 12);
  // At the default threshold (20x the median) the attempt level is only 2x the quiet level:
  // not counted, rather than counting noise.
  const RunStatistics low = run_statistics(s, levels());
  EXPECT_FALSE(low.attempts_defined());
  EXPECT_EQ(low.attempts, 0);
  o.attempt_share = 1.0;
  EXPECT_THROW(run_statistics(s, o), InputError);
}

TEST(RunStatistics, UnequalLengthsAreRefused) {
  RunSeries s = sawtooth(100);
  s.delta.pop_back();
  EXPECT_THROW(run_statistics(s, levels()), InputError);
}

}  // namespace
}  // namespace shallowbox::analysis
