#include "shallowbox/analysis/spectrum.hpp"

#include <gtest/gtest.h>

#include "shallowbox/core/errors.hpp"

#include <cmath>
#include <numeric>
#include <random>

using namespace shallowbox::analysis;

namespace {
constexpr double pi = 3.14159265358979323846;
std::vector<double> sine_plus_noise(long n, double period, double amplitude, double noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  std::vector<double> x(n);
  for (long t = 0; t < n; ++t) x[t] = 3.0 + amplitude * std::sin(2 * pi * static_cast<double>(t) / period) + g(rng);
  return x;
}
double variance(const std::vector<double>& x) {
  const double m = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  double v = 0;
  for (double y : x) v += (y - m) * (y - m);
  return v / static_cast<double>(x.size());
}
}  // namespace

TEST(WelchPsd, SinusoidPlusNoiseGivesItsPeriodAsASignificantNarrowPeak) {
  const auto x = sine_plus_noise(40000, 400.0, 1.0, 2.0, 1);
  WelchOptions w;
  w.segment = 4000;
  const Spectrum s = welch_psd(x, 1.0, w);
  EXPECT_EQ(s.segments, 19);  // 50% overlap
  const SpectralPeak p = find_peak(s, x, 1.0, w);
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.period, 400.0, 400.0 * 400.0 / 4000.0 / 2);  // within half a bin
  EXPECT_GT(p.q, 3.0);
  EXPECT_LT(p.surrogate_p, 0.01);
  EXPECT_GT(p.power, p.surrogate_95);
}

TEST(WelchPsd, ParsevalHoldsExactlyForOneRectangularSegmentAndOnAverageForHann) {
  const auto x = sine_plus_noise(4096, 37.0, 1.0, 1.0, 2);
  WelchOptions w;
  w.segment = 4096;
  w.window = Window::rectangular;
  Spectrum s = welch_psd(x, 0.5, w);
  double total = 0;
  for (double p : s.power) total += p * s.resolution();
  EXPECT_NEAR(total / variance(x), 1.0, 1e-12);
  w.segment = 512;
  w.window = Window::hann;
  s = welch_psd(x, 0.5, w);
  total = 0;
  for (double p : s.power) total += p * s.resolution();
  EXPECT_NEAR(total / variance(x), 1.0, 0.05);
}

TEST(WelchPsd, RedNoiseAloneHasNoSignificantPeak) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(40000);
  for (std::size_t t = 1; t < x.size(); ++t) x[t] = 0.9 * x[t - 1] + g(rng);
  WelchOptions w;
  w.segment = 4000;
  const SpectralPeak p = find_peak(welch_psd(x, 1.0, w), x, 1.0, w);
  ASSERT_TRUE(p.found);
  EXPECT_GT(p.surrogate_p, 0.01);
}

TEST(WelchPsd, BadOptionsAreRejected) {
  const std::vector<double> few(5, 1.0), enough(100, 1.0);
  EXPECT_THROW(welch_psd(few, 1.0), shallowbox::InputError);
  WelchOptions w;
  w.overlap = 1.0;
  EXPECT_THROW(welch_psd(enough, 1.0, w), shallowbox::InputError);
}

TEST(CrossCorrelation, FindsTheLagOfAShiftedCopy) {
  const auto x = sine_plus_noise(2000, 97.0, 1.0, 0.5, 4);
  std::vector<double> y(x.size(), 3.0);
  for (std::size_t t = 7; t < x.size(); ++t) y[t] = x[t - 7];
  const auto r = cross_correlation(x, y, 20);
  ASSERT_EQ(r.size(), 41u);
  EXPECT_EQ(std::max_element(r.begin(), r.end()) - r.begin() - 20, 7);
  const auto self = cross_correlation(x, x, 3);
  EXPECT_NEAR(self[3], 1.0, 1e-12);
}

namespace {
// A relaxation oscillation like delta between bursts: a jump of 1 at each event, then an
// exponential decay over `tau`, events `period` apart with a relative jitter `cv` (uniform),
// on top of AR(1) noise.  cv = 1 with exponential waits is a Poisson sawtooth.
std::vector<double> sawtooth(long n, double period, double cv, double tau, bool poisson, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::exponential_distribution<double> wait(1.0 / period);
  std::normal_distribution<double> g(0.0, 0.01);
  std::vector<double> x(n);
  double next = period, level = 0, noise = 0;
  for (long t = 0; t < n; ++t) {
    if (static_cast<double>(t) >= next) {
      level += 1.0;
      next += poisson ? wait(rng) : period * (1.0 + cv * std::sqrt(3.0) * u(rng));
    }
    level *= std::exp(-1.0 / tau);
    noise = 0.99 * noise + g(rng);
    x[t] = 5.0 + level + noise;
  }
  return x;
}
}  // namespace

TEST(SpectralPeakInABand, QuasiRegularBurstsGiveASignificantPeakAtTheirPeriod) {
  const auto x = sawtooth(40000, 400.0, 0.25, 150.0, false, 3);
  WelchOptions w;
  w.segment = 4096;
  const Spectrum s = welch_psd(x, 1.0, w);
  PeakOptions band;
  band.max_frequency = 1.0 / 100.0;  // no burst period is shorter than a burst lasts
  const SpectralPeak p = find_peak(s, x, 1.0, w, band);
  ASSERT_TRUE(p.found);
  EXPECT_GT(p.period, 330.0);
  EXPECT_LT(p.period, 480.0);
  EXPECT_GT(p.power, p.surrogate_95);
  EXPECT_LT(p.surrogate_p, 0.01);
}

TEST(SpectralPeakInABand, PoissonBurstsAndRedNoiseGiveNoSignificantPeak) {
  WelchOptions w;
  w.segment = 4096;
  PeakOptions band;
  band.max_frequency = 1.0 / 100.0;
  int significant = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto x = sawtooth(40000, 400.0, 1.0, 150.0, true, seed);
    const SpectralPeak p = find_peak(welch_psd(x, 1.0, w), x, 1.0, w, band);
    ASSERT_TRUE(p.found);
    significant += p.surrogate_p < 0.05;
  }
  // A global 5% test: about one in twenty; at most two of ten here (fixed seeds).
  EXPECT_LE(significant, 2);
}
