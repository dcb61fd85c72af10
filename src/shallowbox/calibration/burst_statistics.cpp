#include "shallowbox/calibration/burst_statistics.hpp"
#include "shallowbox/core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace shallowbox::calibration {

namespace {
double mean(const std::vector<double>& x) {
  return x.empty() ? std::nan("") : std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}
double relative_spread(const std::vector<double>& x) {
  if (x.size() < 2) return std::nan("");
  const double m = mean(x);
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1)) / m;
}
}  // namespace

void BurstSamples::append(const BurstSamples& other) {
  periods += other.periods;
  intervals.insert(intervals.end(), other.intervals.begin(), other.intervals.end());
  sizes.insert(sizes.end(), other.sizes.begin(), other.sizes.end());
  peaks.insert(peaks.end(), other.peaks.begin(), other.peaks.end());
  jumps.insert(jumps.end(), other.jumps.begin(), other.jumps.end());
  attempts += other.attempts, grown_attempts += other.grown_attempts, attempt_periods += other.attempt_periods;
}

double BurstSamples::attempt_rate() const {
  return attempt_periods > 0 ? static_cast<double>(attempts) / static_cast<double>(attempt_periods) : std::nan("");
}
double BurstSamples::attempt_growth() const {
  return attempts > 0 ? static_cast<double>(grown_attempts) / static_cast<double>(attempts) : std::nan("");
}

BurstSamples burst_samples(const std::vector<double>& E_Hh, const std::vector<double>& delta,
                           const BurstStatisticsOptions& options) {
  if (E_Hh.size() != delta.size()) throw InputError("burst_samples: E_Hh and delta of unequal length");
  if (options.jump_window < 1) throw InputError("burst_samples: jump_window must be >= 1");
  const analysis::BurstDetection d = analysis::detect_bursts(E_Hh, options.bursts);
  BurstSamples s;
  s.periods = static_cast<long>(E_Hh.size());
  const long n = s.periods, w = options.jump_window;
  for (std::size_t k = 0; k < d.bursts.size(); ++k) {
    const analysis::Burst& b = d.bursts[k];
    if (k > 0) s.intervals.push_back(static_cast<double>(b.peak - d.bursts[k - 1].peak));
    s.sizes.push_back(b.size);
    s.peaks.push_back(b.peak_value);
    const long before_start = std::max(0L, b.start - w);
    double before = 0;
    for (long t = before_start; t < b.start; ++t) before += delta[static_cast<std::size_t>(t)];
    if (b.start > before_start) before /= static_cast<double>(b.start - before_start);
    else before = delta[static_cast<std::size_t>(b.start)];
    double top = before;
    for (long t = b.start; t < std::min(n, b.end + w); ++t) top = std::max(top, delta[static_cast<std::size_t>(t)]);
    s.jumps.push_back(before > 0 ? top / before - 1.0 : 0.0);
  }
  if (d.baseline > 0) {
    const analysis::AttemptCount a = analysis::count_attempts(E_Hh, options.bursts.threshold * d.baseline,
                                                              analysis::default_attempt_share,
                                                              analysis::default_attempt_quiet, d.median);
    if (a.defined) s.attempts = a.attempts, s.grown_attempts = a.grown, s.attempt_periods = n;
  }
  return s;
}

StatisticVector summarize(const BurstSamples& s) {
  StatisticVector v;
  v[0] = s.intervals.size() >= 2 ? mean(s.intervals)
                                 : static_cast<double>(s.periods) / (static_cast<double>(s.bursts()) + 0.5);
  v[1] = s.intervals.size() >= 2 ? relative_spread(s.intervals) : std::nan("");
  v[2] = mean(s.sizes);
  v[3] = relative_spread(s.sizes);
  v[4] = mean(s.peaks);
  v[5] = mean(s.jumps);
  v[6] = s.attempt_growth();
  return v;
}

BurstSamples resample(const BurstSamples& s, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  BurstSamples r;
  r.periods = s.periods;
  r.attempts = s.attempts, r.grown_attempts = s.grown_attempts, r.attempt_periods = s.attempt_periods;
  if (!s.intervals.empty()) {
    std::uniform_int_distribution<std::size_t> pick(0, s.intervals.size() - 1);
    r.intervals.reserve(s.intervals.size());
    for (std::size_t k = 0; k < s.intervals.size(); ++k) r.intervals.push_back(s.intervals[pick(rng)]);
  }
  // Sizes, peaks and jumps of one burst stay together.
  if (!s.sizes.empty()) {
    std::uniform_int_distribution<std::size_t> pick(0, s.sizes.size() - 1);
    for (std::size_t k = 0; k < s.sizes.size(); ++k) {
      const std::size_t j = pick(rng);
      r.sizes.push_back(s.sizes[j]);
      r.peaks.push_back(s.peaks[j]);
      r.jumps.push_back(s.jumps[j]);
    }
  }
  return r;
}

StatisticVector bootstrap_errors(const BurstSamples& samples, int resamples, std::uint64_t seed) {
  StatisticVector sum{}, sum2{}, count{};
  for (int b = 0; b < resamples; ++b) {
    const StatisticVector v = summarize(resample(samples, seed + static_cast<std::uint64_t>(b)));
    for (int k = 0; k < statistic_count; ++k)
      if (std::isfinite(v[k])) sum[k] += v[k], sum2[k] += v[k] * v[k], count[k] += 1;
  }
  StatisticVector se;
  for (int k = 0; k < statistic_count; ++k)
    se[k] = count[k] >= 2 ? std::sqrt(std::max(0.0, (sum2[k] - sum[k] * sum[k] / count[k]) / (count[k] - 1)))
                          : std::nan("");
  // The attempts are not resampled: the share that grew has a binomial error, sqrt(g (1 - g) / n),
  // with g (1 - g) kept at least 1/n so that a share of 0 or 1 is not given an error of 0.
  const double g = samples.attempt_growth();
  se[6] = std::isfinite(g) ? std::sqrt(std::max(g * (1.0 - g), 1.0 / static_cast<double>(samples.attempts)) /
                                       static_cast<double>(samples.attempts))
                           : std::nan("");
  return se;
}

}  // namespace shallowbox::calibration
