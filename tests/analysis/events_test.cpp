#include "shallowbox/analysis/events.hpp"

#include <gtest/gtest.h>

#include "shallowbox/core/errors.hpp"

#include <random>

using namespace shallowbox::analysis;

TEST(BurstDetection, FindsEverySyntheticBurstWithItsStartPeakAndEnd) {
  // A noisy baseline near 1 with bursts of height 20-40 decaying over 30 samples.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0.8, 1.2);
  std::vector<double> x(20000);
  for (double& v : x) v = U(rng);
  std::vector<long> starts;
  for (long s = 300; s + 100 < 20000; s += 250 + static_cast<long>(U(rng) * 200)) starts.push_back(s);
  for (long s : starts) {
    const double height = 20.0 + 20.0 * U(rng);
    for (long k = 0; k < 30; ++k) x[s + k] += height * std::exp(-static_cast<double>(k) / 8.0);
  }
  const BurstDetection d = detect_bursts(x);
  EXPECT_NEAR(d.baseline, 1.0, 0.05);
  ASSERT_EQ(d.bursts.size(), starts.size());
  for (std::size_t b = 0; b < starts.size(); ++b) {
    EXPECT_EQ(d.bursts[b].start, starts[b]) << "previous sample " << x[starts[b] - 1];
    EXPECT_EQ(d.bursts[b].peak, starts[b]);
    EXPECT_GT(d.bursts[b].end, starts[b] + 5);
    EXPECT_LE(d.bursts[b].end, starts[b] + 30);
    EXPECT_GT(d.bursts[b].size, 20.0);
    EXPECT_FALSE(d.quiescent[starts[b] + 1]);
  }
  EXPECT_TRUE(d.quiescent[10]);
}

TEST(BurstDetection, QuietSeriesHasNoBurstsAndBadLevelsAreRejected) {
  const std::vector<double> flat(1000, 2.0);
  EXPECT_TRUE(detect_bursts(flat).bursts.empty());
  BurstOptions o;
  o.threshold = 1.5;
  o.hysteresis = 2.0;
  EXPECT_THROW(detect_bursts(flat, o), shallowbox::InputError);
}

TEST(BurstDetection, AMostlyZeroSeriesUsesItsQuietestNonzeroLevel) {
  std::vector<double> x(1000, 0.0);
  for (int k = 100; k < 900; k += 2) x[k] = 1e-8;  // a locked cluster's round-off agitation
  for (int k = 0; k < 10; ++k) x[500 + k] = 1e-3;  // one burst
  const BurstDetection d = detect_bursts(x);
  EXPECT_EQ(d.baseline, 1e-8);
  ASSERT_EQ(d.bursts.size(), 1u);
  EXPECT_EQ(d.bursts[0].start, 500);
  EXPECT_TRUE(detect_bursts(std::vector<double>(50, 0.0)).bursts.empty());
}

TEST(BurstDetection, AGivenBaselineReplacesTheMedian) {
  // Mostly excited (median high): against its own median nothing stands out, against the
  // quiet level 1e-3 the whole excited stretch is one burst.
  std::vector<double> x(100, 0.5);
  for (int t = 0; t < 20; ++t) x[static_cast<std::size_t>(t)] = 1e-3;
  EXPECT_TRUE(detect_bursts(x).bursts.empty());
  BurstOptions o;
  o.baseline = 1e-3;
  const auto d = detect_bursts(x, o);
  EXPECT_EQ(d.baseline, 1e-3);
  ASSERT_EQ(d.bursts.size(), 1u);
  EXPECT_EQ(d.bursts[0].start, 20);
  EXPECT_EQ(d.bursts[0].end, 100);
}

TEST(BurstDetection, AScaleBaselineMeasuresSizesAboveTheQuietLevel) {
  // Levels as fractions of a fixed point's energy (baseline 0.3): the bursts are found by it,
  // their sizes are integrals above the series' quiet level (1e-5), not above 0.3.
  std::vector<double> x(1000, 1e-5);
  for (int t = 100; t < 110; ++t) x[static_cast<std::size_t>(t)] = 0.01;
  BurstOptions o;
  o.baseline = 0.3;
  o.threshold = 0.01;
  o.hysteresis = 0.003;
  o.size_above_median = true;
  const BurstDetection d = detect_bursts(x, o);
  ASSERT_EQ(d.bursts.size(), 1u);
  EXPECT_NEAR(d.bursts[0].size, 10 * (0.01 - 1e-5), 1e-12);
  o.size_above_median = false;
  EXPECT_LT(detect_bursts(x, o).bursts[0].size, 0.0);  // above the scale: meaningless, negative
}
