#include "shallowbox/analysis/statistics.hpp"

#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <tuple>

namespace shallowbox::analysis {

IntervalStatistics interval_statistics(const std::vector<double>& t, double window) {
  IntervalStatistics s;
  s.events = static_cast<long>(t.size());
  if (t.size() < 3) return s;
  std::vector<double> I;
  for (std::size_t k = 1; k < t.size(); ++k) I.push_back(t[k] - t[k - 1]);
  const double n = static_cast<double>(I.size());
  s.mean = std::accumulate(I.begin(), I.end(), 0.0) / n;
  double var = 0;
  for (double i : I) var += (i - s.mean) * (i - s.mean);
  var /= n - 1.0;
  s.cv = s.mean > 0 ? std::sqrt(var) / s.mean : 0.0;
  double lv = 0;
  for (std::size_t k = 0; k + 1 < I.size(); ++k) {
    const double q = (I[k] - I[k + 1]) / (I[k] + I[k + 1]);
    lv += q * q;
  }
  s.lv = I.size() > 1 ? 3.0 * lv / (n - 1.0) : 0.0;
  s.fano_window = window > 0 ? window : 10.0 * s.mean;
  const double span = t.back() - t.front();
  const long windows = static_cast<long>(std::floor(span / s.fano_window));
  if (windows >= 2) {
    std::vector<double> counts(windows, 0.0);
    for (double x : t) {
      const long w = static_cast<long>(std::floor((x - t.front()) / s.fano_window));
      if (w < windows) counts[w] += 1.0;
    }
    const double m = std::accumulate(counts.begin(), counts.end(), 0.0) / static_cast<double>(windows);
    double v = 0;
    for (double c : counts) v += (c - m) * (c - m);
    v /= static_cast<double>(windows - 1);
    s.fano = m > 0 ? v / m : 0.0;
  }
  return s;
}

namespace {
// Pearson's r of (x, y) with its large-sample standard error; NaN with fewer than 4 pairs or
// without spread.
std::pair<double, double> correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (x.size() < 4) return {nan, nan};
  if (gsl_stats_variance(x.data(), 1, x.size()) <= 0 || gsl_stats_variance(y.data(), 1, y.size()) <= 0) return {nan, nan};
  const double r = gsl_stats_correlation(x.data(), 1, y.data(), 1, x.size());
  return {r, (1.0 - r * r) / std::sqrt(static_cast<double>(x.size()) - 1.0)};
}
}  // namespace

QuietStatistics quiet_statistics(const std::vector<QuietSeries>& runs) {
  QuietStatistics s;
  std::vector<double> all, first, second, expansion, after, duration, size, expanded_size;
  for (const QuietSeries& r : runs) {
    const std::size_t n = r.quiet.size();
    if (r.expansion.size() != n || r.duration.size() != n || r.size.size() != n)
      throw std::invalid_argument("quiet_statistics: quiet, expansion, duration and size of unequal lengths");
    all.insert(all.end(), r.quiet.begin(), r.quiet.end());
    duration.insert(duration.end(), r.duration.begin(), r.duration.end());
    size.insert(size.end(), r.size.begin(), r.size.end());
    for (std::size_t k = 0; k + 1 < n; ++k) first.push_back(r.quiet[k]), second.push_back(r.quiet[k + 1]);
    for (std::size_t k = 0; k < n; ++k)
      if (std::isfinite(r.expansion[k]))
        expansion.push_back(r.expansion[k]), after.push_back(r.quiet[k]), expanded_size.push_back(r.size[k]);
  }
  s.stretches = static_cast<long>(all.size());
  if (all.size() >= 3) {
    s.mean = gsl_stats_mean(all.data(), 1, all.size());
    s.sd = gsl_stats_sd_m(all.data(), 1, all.size(), s.mean);
    s.skewness = s.sd > 0 ? gsl_stats_skew_m_sd(all.data(), 1, all.size(), s.mean, s.sd) : 0.0;
    std::sort(all.begin(), all.end());
    for (std::size_t k = 0; k < s.quantiles.size(); ++k)
      s.quantiles[k] = gsl_stats_quantile_from_sorted_data(all.data(), 1, all.size(), QuietStatistics::quantile_levels[k]);
    s.duration_mean = gsl_stats_mean(duration.data(), 1, duration.size());
    s.duration_sd = gsl_stats_sd_m(duration.data(), 1, duration.size(), s.duration_mean);
    const double m = gsl_stats_mean(size.data(), 1, size.size());
    if (m > 0) s.size_cv = gsl_stats_sd_m(size.data(), 1, size.size(), m) / m;
  }
  s.serial_pairs = static_cast<long>(first.size());
  std::tie(s.serial_correlation, s.serial_correlation_se) = correlation(first, second);
  s.expansion_pairs = static_cast<long>(expansion.size());
  if (expansion.size() >= 3) {
    s.expansion_mean = gsl_stats_mean(expansion.data(), 1, expansion.size());
    s.expansion_sd = gsl_stats_sd_m(expansion.data(), 1, expansion.size(), s.expansion_mean);
  }
  std::tie(s.expansion_correlation, s.expansion_correlation_se) = correlation(expansion, after);
  if (std::isfinite(s.expansion_correlation))
    s.expansion_slope = gsl_stats_covariance(expansion.data(), 1, after.data(), 1, expansion.size()) /
                        gsl_stats_variance(expansion.data(), 1, expansion.size());
  std::tie(s.expansion_size_correlation, s.expansion_size_correlation_se) = correlation(expansion, expanded_size);
  return s;
}

namespace {
struct TailFit {
  double alpha, ks;
  long n;
};
// MLE exponent and KS distance of sorted[first..] above s_min.
TailFit fit_tail(const std::vector<double>& sorted, std::size_t first, double s_min) {
  const long n = static_cast<long>(sorted.size() - first);
  double logs = 0;
  for (std::size_t k = first; k < sorted.size(); ++k) logs += std::log(sorted[k] / s_min);
  const double alpha = logs > 0 ? 1.0 + static_cast<double>(n) / logs : 0.0;
  double ks = 0;
  for (std::size_t k = first; k < sorted.size(); ++k) {
    const double model = 1.0 - std::pow(sorted[k] / s_min, 1.0 - alpha);
    const double below = static_cast<double>(k - first) / static_cast<double>(n);
    const double upto = static_cast<double>(k - first + 1) / static_cast<double>(n);
    ks = std::max({ks, std::abs(model - below), std::abs(upto - model)});
  }
  return {alpha, ks, n};
}
PowerLawFit fit_sorted(const std::vector<double>& sorted, double s_min, long min_tail) {
  PowerLawFit f;
  std::size_t first = 0;
  if (s_min > 0) {
    first = static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), s_min) - sorted.begin());
    if (static_cast<long>(sorted.size() - first) < 2) return f;
    const TailFit t = fit_tail(sorted, first, s_min);
    f.alpha = t.alpha, f.ks = t.ks, f.tail = t.n, f.s_min = s_min;
  } else {
    double best = 2.0;
    for (std::size_t k = 0; k + static_cast<std::size_t>(min_tail) <= sorted.size(); ++k) {
      if (k > 0 && sorted[k] == sorted[k - 1]) continue;
      const TailFit t = fit_tail(sorted, k, sorted[k]);
      if (t.alpha > 1.0 && t.ks < best) best = t.ks, f.alpha = t.alpha, f.ks = t.ks, f.tail = t.n, f.s_min = sorted[k];
    }
    if (best >= 2.0) return f;
  }
  f.fitted = f.alpha > 1.0;
  f.alpha_error = f.fitted ? (f.alpha - 1.0) / std::sqrt(static_cast<double>(f.tail)) : 0.0;
  return f;
}
}  // namespace

PowerLawFit fit_power_law(std::vector<double> samples, double s_min, int bootstrap, std::uint64_t seed, long min_tail) {
  samples.erase(std::remove_if(samples.begin(), samples.end(), [](double s) { return !(s > 0.0) || !std::isfinite(s); }),
                samples.end());
  std::sort(samples.begin(), samples.end());
  PowerLawFit f = fit_sorted(samples, s_min, min_tail);
  if (!f.fitted) return f;
  // Semi-parametric bootstrap (Clauset et al.): synthetic sets of the same size, the body
  // resampled from the data below s_min, the tail drawn from the fitted power law.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const std::size_t n = samples.size(), body = n - static_cast<std::size_t>(f.tail);
  int larger = 0;
  for (int b = 0; b < bootstrap; ++b) {
    std::vector<double> synthetic;
    for (std::size_t k = 0; k < n; ++k) {
      if (body > 0 && U(rng) < static_cast<double>(body) / static_cast<double>(n))
        synthetic.push_back(samples[static_cast<std::size_t>(U(rng) * static_cast<double>(body)) % body]);
      else
        synthetic.push_back(f.s_min * std::pow(1.0 - U(rng), -1.0 / (f.alpha - 1.0)));
    }
    std::sort(synthetic.begin(), synthetic.end());
    const PowerLawFit g = fit_sorted(synthetic, s_min, min_tail);
    if (g.fitted && g.ks >= f.ks) ++larger;
  }
  f.bootstrap = bootstrap;
  f.p_value = bootstrap > 0 ? static_cast<double>(larger) / bootstrap : 0.0;
  return f;
}

double segregation_index(const std::vector<Eigen::Vector3d>& r, const std::vector<std::uint8_t>& a, double lx, double ly,
                         bool periodic, double contact) {
  const std::size_t n = r.size();
  double na = 0;
  for (std::uint8_t x : a) na += x ? 1.0 : 0.0;
  if (n < 2 || na == 0 || na == static_cast<double>(n)) return 0.0;
  const double xa = na / static_cast<double>(n), f0 = xa * xa + (1 - xa) * (1 - xa);
  // Cell grid of side >= contact.
  const int cx = std::max(1, static_cast<int>(lx / contact)), cy = std::max(1, static_cast<int>(ly / contact));
  std::vector<std::vector<int>> cell(static_cast<std::size_t>(cx) * cy);
  auto index = [&](double x, double y) {
    const int i = std::clamp(static_cast<int>(x / lx * cx), 0, cx - 1), j = std::clamp(static_cast<int>(y / ly * cy), 0, cy - 1);
    return std::pair{i, j};
  };
  for (std::size_t k = 0; k < n; ++k) {
    auto [i, j] = index(r[k].x(), r[k].y());
    cell[static_cast<std::size_t>(j) * cx + i].push_back(static_cast<int>(k));
  }
  double like = 0, pairs = 0;
  for (std::size_t k = 0; k < n; ++k) {
    auto [i, j] = index(r[k].x(), r[k].y());
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        int ii = i + di, jj = j + dj;
        if (periodic) ii = (ii + cx) % cx, jj = (jj + cy) % cy;
        else if (ii < 0 || jj < 0 || ii >= cx || jj >= cy) continue;
        if ((cx < 3 && di != 0) || (cy < 3 && dj != 0)) continue;  // a tiny grid would count cells twice
        for (int m : cell[static_cast<std::size_t>(jj) * cx + ii]) {
          if (m <= static_cast<int>(k)) continue;
          double dx = r[k].x() - r[m].x(), dy = r[k].y() - r[m].y();
          if (periodic) dx -= lx * std::round(dx / lx), dy -= ly * std::round(dy / ly);
          if (dx * dx + dy * dy > contact * contact) continue;
          pairs += 1;
          like += a[k] == a[m] ? 1.0 : 0.0;
        }
      }
  }
  if (pairs == 0) return 0.0;
  return (like / pairs - f0) / (1.0 - f0);
}

}  // namespace shallowbox::analysis
