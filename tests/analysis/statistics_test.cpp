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
