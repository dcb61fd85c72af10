#include "shallowbox/analysis/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace shallowbox::analysis;

TEST(IntervalStatistics, PoissonEventsHaveCvLvAndFanoNearOne) {
  std::mt19937_64 rng(6);
  std::exponential_distribution<double> gap(1.0 / 50.0);
  std::vector<double> t{0.0};
  for (int k = 0; k < 20000; ++k) t.push_back(t.back() + gap(rng));
  const IntervalStatistics s = interval_statistics(t);
  EXPECT_NEAR(s.mean, 50.0, 1.5);
  EXPECT_NEAR(s.cv, 1.0, 0.03);
  EXPECT_NEAR(s.lv, 1.0, 0.05);
  EXPECT_NEAR(s.fano, 1.0, 0.1);
}

TEST(IntervalStatistics, PeriodicEventsHaveCvLvAndFanoNearZero) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  std::vector<double> t;
  for (int k = 0; k < 2000; ++k) t.push_back(400.0 * k + jitter(rng));
  const IntervalStatistics s = interval_statistics(t);
  EXPECT_NEAR(s.mean, 400.0, 0.01);
  EXPECT_LT(s.cv, 0.002);
  EXPECT_LT(s.lv, 1e-5);
  EXPECT_LT(s.fano, 0.1);  // window edges make counts 10 or 11: small, not 0 (Poisson: 1)
  EXPECT_EQ(interval_statistics({1.0, 2.0}).cv, 0.0);  // too few events: nothing claimed
}

TEST(PowerLawFit, RecoversAKnownExponentAndAcceptsTheModel) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> s;
  for (int k = 0; k < 5000; ++k) s.push_back(2.0 * std::pow(1.0 - U(rng), -1.0 / 1.5));  // alpha = 2.5, s_min = 2
  for (int k = 0; k < 1000; ++k) s.push_back(2.0 * U(rng));                             // a body below s_min
  const PowerLawFit f = fit_power_law(s, 0, 50, 9);
  ASSERT_TRUE(f.fitted);
  EXPECT_NEAR(f.alpha, 2.5, 0.1);
  EXPECT_NEAR(f.s_min, 2.0, 0.5);
  EXPECT_GT(f.p_value, 0.05);
  const PowerLawFit fixed = fit_power_law(s, 2.0, 0);
  EXPECT_NEAR(fixed.alpha, 2.5, 3 * fixed.alpha_error);
}

TEST(PowerLawFit, ExponentialSamplesAreRejectedAsAPowerLaw) {
  std::mt19937_64 rng(10);
  std::exponential_distribution<double> e(1.0);
  std::vector<double> s;
  for (int k = 0; k < 3000; ++k) s.push_back(1.0 + e(rng));
  const PowerLawFit f = fit_power_law(s, 1.0, 50, 11);
  ASSERT_TRUE(f.fitted);
  EXPECT_LT(f.p_value, 0.05);
}

TEST(SegregationIndex, IsOneForSeparatedHalvesAndNearZeroForRandomMixing) {
  std::vector<Eigen::Vector3d> r;
  std::vector<std::uint8_t> a, mixed;
  std::mt19937_64 rng(12);
  std::bernoulli_distribution coin(0.5);
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) {
      r.emplace_back(i + 0.5, j + 0.5, 0.5);
      a.push_back(i < 15);
      mixed.push_back(coin(rng));
    }
  EXPECT_GT(segregation_index(r, a, 30, 30, false), 0.9);
  EXPECT_NEAR(segregation_index(r, mixed, 30, 30, true), 0.0, 0.05);
}

TEST(QuietStatistics, ARenewalProcessForgetsItsLastWaitAndAnExponentialOneIsSkewedByTwo) {
  // Exponential waits of mean 100 T: a renewal (Poisson) process.  Serial correlation 0,
  // skewness 2, quantiles -100 ln(1 - p).
  std::mt19937_64 rng(11);
  std::exponential_distribution<double> gap(1.0 / 100.0);
  QuietSeries run;
  for (int k = 0; k < 20000; ++k) {
    run.quiet.push_back(gap(rng));
    run.expansion.push_back(0.5), run.duration.push_back(20.0), run.size.push_back(1.0);
  }
  const QuietStatistics s = quiet_statistics({run});
  EXPECT_EQ(s.stretches, 20000);
  EXPECT_EQ(s.serial_pairs, 19999);
  EXPECT_NEAR(s.mean, 100.0, 3.0);
  EXPECT_NEAR(s.sd, 100.0, 4.0);
  EXPECT_NEAR(s.skewness, 2.0, 0.2);
  for (std::size_t k = 0; k < s.quantiles.size(); ++k)
    EXPECT_NEAR(s.quantiles[k], -100.0 * std::log(1.0 - QuietStatistics::quantile_levels[k]),
                0.06 * 100.0 * std::log(1.0 / (1.0 - QuietStatistics::quantile_levels[k])) + 1.0);
  EXPECT_LT(std::abs(s.serial_correlation), 3.0 * s.serial_correlation_se);
  EXPECT_NEAR(s.serial_correlation_se, 1.0 / std::sqrt(19998.0), 1e-4);
  // Every burst expands alike: no spread, no correlation defined.
  EXPECT_NEAR(s.expansion_sd, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(s.expansion_correlation));
  EXPECT_TRUE(std::isnan(s.expansion_slope));
  EXPECT_NEAR(s.duration_mean, 20.0, 1e-12);
  EXPECT_NEAR(s.size_cv, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(s.expansion_size_correlation));
}

TEST(QuietStatistics, AWaitMadeUpByTheNextIsAntiCorrelatedAndAnExpansionThatSetsTheWaitCorrelatesWithIt) {
  // q_{k+1} - 400 = -0.4 (q_k - 400) + noise: serial correlation -0.4.  The expansion x_k of the
  // burst before stretch k adds 500 x_k to it (x ~ N(0.5, 0.1)): corr(x, q) = 500 sd_x / sd_q.
  std::mt19937_64 rng(12);
  std::normal_distribution<double> noise(0.0, 30.0), x(0.5, 0.1);
  QuietSeries a, b;
  double q = 400.0;
  std::vector<double> base;
  for (int k = 0; k < 40000; ++k) {
    q = 400.0 - 0.4 * (q - 400.0) + noise(rng);
    base.push_back(q);
  }
  for (int k = 0; k < 40000; ++k) {
    QuietSeries& run = k < 20000 ? a : b;  // two runs: no pair across them
    run.quiet.push_back(base[k]);
    run.expansion.push_back(std::nan(""));
    run.duration.push_back(50.0 + k % 3);
    run.size.push_back(k % 2 ? 1.0 : 3.0);
  }
  QuietStatistics s = quiet_statistics({a, b});
  EXPECT_EQ(s.serial_pairs, 2 * 19999);
  EXPECT_NEAR(s.serial_correlation, -0.4, 3.0 * s.serial_correlation_se);
  EXPECT_EQ(s.expansion_pairs, 0);  // NaN expansions are left out
  EXPECT_TRUE(std::isnan(s.expansion_mean));
  EXPECT_NEAR(s.duration_mean, 51.0, 0.01);
  EXPECT_NEAR(s.size_cv, 0.5, 1e-4);  // sizes 1 and 3 alike: sd 1 (n - 1 in the variance), mean 2

  QuietSeries c;
  for (int k = 0; k < 20000; ++k) {
    const double xk = x(rng);
    c.expansion.push_back(xk);
    c.quiet.push_back(150.0 + 500.0 * xk + noise(rng));
    c.duration.push_back(50.0);
    c.size.push_back(10.0 * xk + 0.5 * noise(rng) / 30.0);  // the size sets the expansion: r = 1 / sqrt(1 + 0.25)
  }
  s = quiet_statistics({c});
  const double expected = 500.0 * 0.1 / std::sqrt(500.0 * 500.0 * 0.01 + 30.0 * 30.0);
  EXPECT_EQ(s.expansion_pairs, 20000);
  EXPECT_NEAR(s.expansion_correlation, expected, 3.0 * s.expansion_correlation_se + 0.01);
  EXPECT_NEAR(s.expansion_sd, 0.1, 0.003);
  // The stretch's slope on the expansion is the 500 T per unit it was drawn with (se 30/(0.1 sqrt(n))).
  EXPECT_NEAR(s.expansion_slope, 500.0, 3.0 * 30.0 / (0.1 * std::sqrt(20000.0)));
  EXPECT_NEAR(s.expansion_size_correlation, 1.0 / std::sqrt(1.25), 3.0 * s.expansion_size_correlation_se + 0.01);
  EXPECT_NEAR(s.size_cv, std::sqrt(1.25) / 5.0, 0.01);
  EXPECT_LT(std::abs(s.serial_correlation), 3.0 * s.serial_correlation_se);  // independent x: no memory
}

TEST(QuietStatistics, TooFewStretchesClaimNothingAndUnequalSeriesAreRefused) {
  const QuietStatistics s = quiet_statistics({QuietSeries{{100.0, 200.0}, {0.1, 0.2}, {10.0, 10.0}, {1.0, 2.0}}});
  EXPECT_EQ(s.stretches, 2);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.quantiles[2]));
  EXPECT_TRUE(std::isnan(s.serial_correlation));
  EXPECT_EQ(quiet_statistics({}).stretches, 0);
  EXPECT_THROW(quiet_statistics({QuietSeries{{100.0, 200.0}, {0.1}, {10.0, 10.0}, {1.0, 2.0}}}), std::invalid_argument);
}
