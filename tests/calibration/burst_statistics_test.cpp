#include "shallowbox/calibration/burst_statistics.hpp"

#include <gtest/gtest.h>

#include "shallowbox/core/errors.hpp"

#include <cmath>

using namespace shallowbox::calibration;

namespace {
// A quiet series (E_Hh = 1e-3, delta = 2) with rectangular bursts of `height` lasting
// `length` periods starting at `starts`; delta rises to 2 (1 + jump) during a burst.
void series(const std::vector<long>& starts, long length, double height, double jump, long n, std::vector<double>& e,
            std::vector<double>& d) {
  e.assign(static_cast<std::size_t>(n), 1e-3);
  d.assign(static_cast<std::size_t>(n), 2.0);
  for (long s : starts)
    for (long t = s; t < s + length; ++t) e[static_cast<std::size_t>(t)] = height, d[static_cast<std::size_t>(t)] = 2.0 * (1 + jump);
}
}  // namespace

TEST(BurstStatistics, RectangularBurstsGiveTheirPeriodSizePeakAndJump) {
  std::vector<double> e, d;
  series({100, 300, 500, 700, 900}, 10, 0.05, 0.25, 1000, e, d);
  const BurstSamples s = burst_samples(e, d);
  ASSERT_EQ(s.bursts(), 5);
  const StatisticVector v = summarize(s);
  EXPECT_DOUBLE_EQ(v.mean_period(), 200.0);                  // mean period
  EXPECT_NEAR(v.cv(), 0.0, 1e-12);                  // cv: periodic
  EXPECT_NEAR(v.mean_size(), 10 * (0.05 - 1e-3), 1e-12);   // size: integral above the baseline
  EXPECT_NEAR(v.size_cv(), 0.0, 1e-12);                  // all the same size
  EXPECT_DOUBLE_EQ(v.mean_peak(), 0.05);                   // peak
  EXPECT_NEAR(v.delta_jump(), 0.25, 1e-12);                 // delta jump
}

TEST(BurstStatistics, IntervalSpreadIsTheSampleCoefficientOfVariation) {
  std::vector<double> e, d;
  series({100, 200, 400, 500, 700}, 5, 0.05, 0.1, 1000, e, d);  // intervals 100, 200, 100, 200
  const StatisticVector v = summarize(burst_samples(e, d));
  EXPECT_DOUBLE_EQ(v.mean_period(), 150.0);
  EXPECT_NEAR(v.cv(), std::sqrt(4 * 2500.0 / 3) / 150.0, 1e-12);
}

TEST(BurstStatistics, WithoutBurstsThePeriodIsARateEstimateAndTheRestUndefined) {
  std::vector<double> e, d;
  series({}, 5, 0.05, 0.1, 1000, e, d);
  const StatisticVector v = summarize(burst_samples(e, d));
  EXPECT_DOUBLE_EQ(v.mean_period(), 2000.0);  // 1000 / (0 + 1/2): longer than the run
  for (int k = 1; k < statistic_count; ++k) EXPECT_TRUE(std::isnan(v[k])) << statistic_names[k];
}

TEST(BurstStatistics, BootstrapErrorOfTheMeanPeriodIsTheStandardError) {
  // Intervals alternating 100 and 300: sd 100.5 (sample), n = 40 intervals.
  std::vector<long> starts{50};
  for (int k = 0; k < 40; ++k) starts.push_back(starts.back() + (k % 2 ? 300 : 100));
  std::vector<double> e, d;
  series(starts, 5, 0.05, 0.1, starts.back() + 100, e, d);
  const BurstSamples s = burst_samples(e, d);
  ASSERT_EQ(s.intervals.size(), 40u);
  const StatisticVector se = bootstrap_errors(s, 2000);
  const double expected = 100.0 / std::sqrt(40.0);  // population sd / sqrt(n), as the bootstrap estimates
  EXPECT_NEAR(se.mean_period(), expected, 0.1 * expected);
  EXPECT_EQ(bootstrap_errors(s, 2000)[0], se.mean_period());  // fixed seed: reproducible
}

TEST(BurstStatistics, PoolingAppendsBurstsButNotIntervalsAcrossSeries) {
  std::vector<double> e, d;
  series({100, 300, 500}, 10, 0.05, 0.1, 600, e, d);
  BurstSamples pooled = burst_samples(e, d);
  pooled.append(burst_samples(e, d));
  EXPECT_EQ(pooled.bursts(), 6);
  EXPECT_EQ(pooled.intervals.size(), 4u);
  EXPECT_EQ(pooled.periods, 1200);
}

TEST(BurstStatistics, ChainReactionAttemptsArePooledAndKeptByTheBootstrap) {
  // Against a fixed reference of 0.1 (bursts above 1e-3, attempts above 1e-4, the quiet level
  // 1e-5): three bursts and one attempt that fizzled at 2e-4.  Pooled twice: 8 attempts, 6 grown.
  std::vector<double> e, d;
  series({100, 300, 500}, 10, 0.05, 0.1, 600, e, d);
  for (double& x : e) x = x > 0.01 ? x : 1e-5;
  for (long t = 200; t < 203; ++t) e[static_cast<std::size_t>(t)] = 2e-4;
  BurstStatisticsOptions o;
  o.bursts.baseline = 0.1, o.bursts.threshold = 0.01, o.bursts.hysteresis = 0.003;
  BurstSamples pooled = burst_samples(e, d, o);
  EXPECT_EQ(pooled.attempts, 4);
  EXPECT_EQ(pooled.grown_attempts, 3);
  pooled.append(burst_samples(e, d, o));
  EXPECT_EQ(pooled.attempts, 8);
  EXPECT_EQ(pooled.attempt_periods, 1200);
  EXPECT_DOUBLE_EQ(pooled.attempt_growth(), 0.75);
  EXPECT_DOUBLE_EQ(pooled.attempt_rate(), 8.0 / 1200.0);
  EXPECT_DOUBLE_EQ(resample(pooled, 3).attempt_growth(), 0.75);
  // The seventh statistic, with a binomial error sqrt(g (1 - g) / attempts).
  EXPECT_EQ(statistic_names[6], "attempt_growth");
  EXPECT_DOUBLE_EQ(summarize(pooled).attempt_growth(), 0.75);
  EXPECT_NEAR(bootstrap_errors(pooled).attempt_growth(), std::sqrt(0.75 * 0.25 / 8.0), 1e-15);
  // Against the median (threshold 5x) the attempt level would be half the quiet level: not counted.
  const BurstSamples by_median = burst_samples(e, d);
  EXPECT_EQ(by_median.attempt_periods, 0);
  EXPECT_TRUE(std::isnan(by_median.attempt_growth()));
  EXPECT_TRUE(std::isnan(by_median.attempt_rate()));
  EXPECT_TRUE(std::isnan(bootstrap_errors(by_median).attempt_growth()));
}

TEST(BurstStatistics, UnequalSeriesAreRejected) {
  EXPECT_THROW(burst_samples(std::vector<double>(10, 1.0), std::vector<double>(9, 1.0)), shallowbox::InputError);
}
