#include "shallowbox/analysis/spectrum.hpp"
#include "shallowbox/core/errors.hpp"

#include <gsl/gsl_fft_real.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include "shallowbox/core/units.hpp"

namespace shallowbox::analysis {

WelchOptions welch_options_for(WelchOptions asked, long length) {
  asked.segment = std::min<long>(asked.segment, std::max<long>(8, length / 4));
  return asked;
}

namespace {

// One-sided periodogram of each segment, averaged (GSL mixed-radix, any length).
Spectrum welch(const std::vector<double>& x, double dt, long segment, double overlap, Window window) {
  const long n = static_cast<long>(x.size());
  segment = std::min(segment, n);
  const long step = std::max<long>(1, static_cast<long>(std::floor(static_cast<double>(segment) * (1.0 - overlap))));
  std::vector<double> w(segment, 1.0);
  if (window == Window::hann)
    for (long k = 0; k < segment; ++k) w[k] = 0.5 - 0.5 * std::cos(2.0 * pi * static_cast<double>(k) / static_cast<double>(segment));
  double w2 = 0;
  for (double v : w) w2 += v * v;
  gsl_fft_real_wavetable* table = gsl_fft_real_wavetable_alloc(segment);
  gsl_fft_real_workspace* work = gsl_fft_real_workspace_alloc(segment);
  Spectrum s;
  s.segment = segment;
  const long bins = segment / 2 + 1;
  s.power.assign(bins, 0.0);
  std::vector<double> buf(segment);
  for (long start = 0; start + segment <= n; start += step) {
    double mean = 0;
    for (long k = 0; k < segment; ++k) mean += x[start + k];
    mean /= static_cast<double>(segment);
    for (long k = 0; k < segment; ++k) buf[k] = (x[start + k] - mean) * w[k];
    gsl_fft_real_transform(buf.data(), 1, segment, table, work);
    // GSL half-complex order: buf[0] = Re0, then (Re_k, Im_k) pairs, last Re for even n.
    for (long k = 0; k < bins; ++k) {
      double re, im = 0;
      if (k == 0) re = buf[0];
      else if (2 * k == segment) re = buf[segment - 1];
      else re = buf[2 * k - 1], im = buf[2 * k];
      const double two_sided = (re * re + im * im) * dt / w2;
      s.power[k] += (k == 0 || 2 * k == segment) ? two_sided : 2.0 * two_sided;
    }
    ++s.segments;
  }
  gsl_fft_real_wavetable_free(table);
  gsl_fft_real_workspace_free(work);
  for (double& p : s.power) p /= static_cast<double>(s.segments);
  for (long k = 0; k < bins; ++k) s.frequency.push_back(static_cast<double>(k) / (static_cast<double>(segment) * dt));
  return s;
}

}  // namespace

Spectrum welch_psd(const std::vector<double>& x, double dt, const WelchOptions& o) {
  if (x.size() < 8) throw InputError("welch_psd: at least 8 samples needed");
  if (!(o.overlap >= 0.0 && o.overlap < 1.0)) throw InputError("welch_psd: overlap must be in [0, 1)");
  if (o.segment < 8) throw InputError("welch_psd: segment must be at least 8 samples");
  return welch(x, dt, o.segment, o.overlap, o.window);
}

namespace {

// Red noise like x: AR(1) with x's variance and lag-1 autocorrelation.
class Ar1Surrogates {
 public:
  Ar1Surrogates(const std::vector<double>& x, std::uint64_t seed) : rng_(seed), y_(x.size()) {
    const double n = static_cast<double>(x.size());
    const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
    double var = 0, cov = 0;
    for (std::size_t t = 0; t < x.size(); ++t) {
      var += (x[t] - mean) * (x[t] - mean);
      if (t > 0) cov += (x[t] - mean) * (x[t - 1] - mean);
    }
    r_ = var > 0 ? std::clamp(cov / var, -0.999, 0.999) : 0.0;
    sd_ = std::sqrt(var / n);
    noise_ = sd_ * std::sqrt(1.0 - r_ * r_);
  }
  const std::vector<double>& next() {
    y_[0] = sd_ * gauss_(rng_);
    for (std::size_t t = 1; t < y_.size(); ++t) y_[t] = r_ * y_[t - 1] + noise_ * gauss_(rng_);
    return y_;
  }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  std::vector<double> y_;
  double r_ = 0, sd_ = 0, noise_ = 0;
};

// Q = f0 / FWHM from the half-power crossings around bin `best`, linearly interpolated.
double quality_factor(const Spectrum& s, long best) {
  const double half = 0.5 * s.power[best];
  auto crossing = [&](int dir) {
    long k = best;
    while (k + dir >= 0 && k + dir < static_cast<long>(s.power.size()) && s.power[k + dir] > half) k += dir;
    const long j = k + dir;
    if (j < 0 || j >= static_cast<long>(s.power.size())) return s.frequency[k];
    const double t = (s.power[k] - half) / (s.power[k] - s.power[j]);
    return s.frequency[k] + t * (s.frequency[j] - s.frequency[k]);
  };
  const double width = crossing(+1) - crossing(-1);
  return width > 0 ? s.frequency[best] / width : 0.0;
}

double lowest_peak_frequency(const Spectrum& s, const PeakOptions& o) {
  return o.min_frequency > 0 ? o.min_frequency : s.resolution() * 1.5;
}

}  // namespace

SpectralPeak find_peak(const Spectrum& s, const std::vector<double>& x, double dt, const WelchOptions& welch_options,
                       const PeakOptions& o) {
  SpectralPeak p;
  const double fmin = lowest_peak_frequency(s, o);
  long best = -1;
  for (long k = 1; k < static_cast<long>(s.power.size()); ++k)
    if (s.frequency[k] >= fmin && (o.max_frequency <= 0 || s.frequency[k] <= o.max_frequency) &&
        (best < 0 || s.power[k] > s.power[best]))
      best = k;
  if (best < 0 || !(s.power[best] > 0)) {
    p.message = "no spectral power above the lowest frequencies";
    return p;
  }
  p.found = true;
  p.frequency = s.frequency[best];
  p.period = 1.0 / p.frequency;
  p.power = s.power[best];
  p.q = quality_factor(s, best);
  Ar1Surrogates red(x, o.seed);
  std::vector<double> at_peak;
  for (int m = 0; m < o.surrogates; ++m)
    at_peak.push_back(welch(red.next(), dt, s.segment, welch_options.overlap, welch_options.window).power[best]);
  p.surrogates = o.surrogates;
  if (!at_peak.empty()) {
    std::sort(at_peak.begin(), at_peak.end());
    const auto above = at_peak.end() - std::lower_bound(at_peak.begin(), at_peak.end(), p.power);
    p.surrogate_p = (static_cast<double>(above) + 1.0) / (static_cast<double>(at_peak.size()) + 1.0);
    p.surrogate_95 = at_peak[std::min(at_peak.size() - 1, static_cast<std::size_t>(0.95 * static_cast<double>(at_peak.size())))];
  }
  return p;
}

std::vector<double> cross_correlation(const std::vector<double>& x, const std::vector<double>& y, long max_lag) {
  const long n = static_cast<long>(std::min(x.size(), y.size()));
  std::vector<double> r;
  if (n < 2) return r;
  const double mx = std::accumulate(x.begin(), x.begin() + n, 0.0) / static_cast<double>(n);
  const double my = std::accumulate(y.begin(), y.begin() + n, 0.0) / static_cast<double>(n);
  double sx = 0, sy = 0;
  for (long t = 0; t < n; ++t) sx += (x[t] - mx) * (x[t] - mx), sy += (y[t] - my) * (y[t] - my);
  const double norm = std::sqrt(sx * sy);
  for (long lag = -max_lag; lag <= max_lag; ++lag) {
    double c = 0;
    for (long t = std::max(0L, -lag); t < n && t + lag < n; ++t) c += (x[t] - mx) * (y[t + lag] - my);
    // (clamped: rounding can put a perfect correlation a few ulps past 1)
    r.push_back(norm > 0 ? std::clamp(c / norm, -1.0, 1.0) : 0.0);
  }
  return r;
}

}  // namespace shallowbox::analysis
