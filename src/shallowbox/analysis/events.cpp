#include "shallowbox/analysis/events.hpp"
#include "shallowbox/core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace shallowbox::analysis {

BurstDetection detect_bursts(const std::vector<double>& x, const BurstOptions& o) {
  if (!(o.hysteresis > 0.0) || o.threshold < o.hysteresis)
    throw InputError("detect_bursts: expected 0 < hysteresis <= threshold");
  BurstDetection d;
  d.quiescent.assign(x.size(), 1);
  if (x.empty()) return d;
  if (o.baseline < 0) throw InputError("detect_bursts: expected baseline >= 0");
  if (o.baseline > 0) {
    d.baseline = o.baseline;
  } else {
  std::vector<double> sorted(x);
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  d.baseline = d.median = sorted[sorted.size() / 2];
  if (!(d.baseline > 0.0)) {
    // A series that is mostly exactly zero (a perfectly locked cluster): its quietest
    // nonzero level is the baseline; without one there is nothing to detect.
    double quietest = 0.0;
    for (double v : x)
      if (v > 0.0 && (quietest == 0.0 || v < quietest)) quietest = v;
    if (quietest == 0.0) return d;
    d.baseline = quietest;
  }
  }
  const double on = o.threshold * d.baseline, off = o.hysteresis * d.baseline;
  double quiet = d.baseline;
  if (o.size_above_median) {
    std::vector<double> sorted(x);
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    quiet = d.median = sorted[sorted.size() / 2];
  }
  const long n = static_cast<long>(x.size());
  for (long t = 0; t < n;) {
    if (!(x[t] > on)) {
      ++t;
      continue;
    }
    Burst b;
    b.start = t;
    while (b.start > 0 && x[b.start - 1] > off) --b.start;  // it began where it left the off level
    long e = t;
    while (e < n && x[e] >= off) ++e;
    b.end = e;
    if (!d.bursts.empty() && b.start - d.bursts.back().end < o.min_gap) {
      b.start = d.bursts.back().start;
      d.bursts.pop_back();
    }
    b.peak = b.start;
    for (long k = b.start; k < b.end; ++k) {
      if (x[k] > x[b.peak]) b.peak = k;
      b.size += x[k] - quiet;
      d.quiescent[k] = 0;
    }
    b.peak_value = x[b.peak];
    d.bursts.push_back(b);
    t = e;
  }
  return d;
}

AttemptCount count_attempts(const std::vector<double>& x, double burst_level, double share, long quiet, double median) {
  if (!(share > 0.0 && share < 1.0) || quiet < 1)
    throw InputError("count_attempts: share " + std::to_string(share) + ", quiet " + std::to_string(quiet) +
                     ": expected a share in (0, 1) and quiet >= 1 sample");
  AttemptCount c;
  c.level = share * burst_level;
  if (x.empty()) return c;
  if (std::isnan(median)) {
    std::vector<double> sorted(x);
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    median = sorted[sorted.size() / 2];
  }
  if (!(c.level > 3.0 * median)) return c;
  c.defined = true;
  long below = quiet;
  bool above = false, counting = false, reached = false;
  for (std::size_t t = 0; t < x.size(); ++t) {
    const double v = x[t];
    if (v > c.level) {
      if (!above) {
        counting = below >= quiet;
        if (counting) ++c.attempts, reached = false, c.starts.push_back(static_cast<long>(t)), c.grew.push_back(0);
      }
      above = true;
      below = 0;
      if (counting && v > burst_level && !reached) ++c.grown, reached = true, c.grew.back() = 1;
    } else {
      above = false;
      ++below;
    }
  }
  return c;
}

}  // namespace shallowbox::analysis
