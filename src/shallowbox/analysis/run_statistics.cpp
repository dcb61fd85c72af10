#include "shallowbox/analysis/run_statistics.hpp"
#include "shallowbox/core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace shallowbox::analysis {

namespace {

double mean_where(const std::vector<double>& x, const std::vector<std::uint8_t>& mask, bool want) {
  double s = 0;
  long n = 0;
  for (std::size_t t = 0; t < x.size(); ++t)
    if ((mask[t] != 0) == want && std::isfinite(x[t])) s += x[t], ++n;
  return n > 0 ? s / static_cast<double>(n) : RunStatistics::undefined;
}

double mean_of(const std::vector<double>& x, long from, long to) {  // [from, to)
  double s = 0;
  long n = 0;
  for (long t = std::max(0L, from); t < std::min<long>(to, static_cast<long>(x.size())); ++t)
    if (std::isfinite(x[t])) s += x[t], ++n;
  return n > 0 ? s / static_cast<double>(n) : RunStatistics::undefined;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  long n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, ++n;
  return n > 0 ? s / static_cast<double>(n) : RunStatistics::undefined;
}

// Empty bins [0, e0), [e0, e1), ..., [e_last, top); InputError unless the edges increase.
std::vector<HazardBin> hazard_bins(const std::vector<double>& e, double top) {
  for (std::size_t k = 1; k < e.size(); ++k)
    if (!(e[k] > e[k - 1])) throw InputError("run_statistics: hazard bin edges must increase");
  std::vector<HazardBin> bins;
  for (std::size_t k = 0; k <= e.size(); ++k) bins.push_back({k == 0 ? 0.0 : e[k - 1], k == e.size() ? top : e[k], 0, 0});
  return bins;
}

std::vector<HazardBin> trigger_hazard(const RunSeries& x, const std::vector<Burst>& bursts, const RunStatisticsOptions& o) {
  if (o.heavy_count <= 0 || x.cluster_size.empty()) return {};
  const auto& e = o.hazard_edges;
  std::vector<HazardBin> bins = hazard_bins(e, 1.0);
  const double min_size = o.hazard_min_cluster_share * static_cast<double>(o.heavy_count);
  auto bin_of = [&](double f) {
    return static_cast<std::size_t>(std::upper_bound(e.begin(), e.end(), f) - e.begin());
  };
  // Every quiet stretch counts: before the first burst, between bursts (from the settling time
  // after one's end to the next's start, which is the event) and after the last (censored: no
  // event), so that a cluster that stays closed to the end of the run counts its time.
  const long n = static_cast<long>(x.cluster_size.size()), count = static_cast<long>(bursts.size());
  for (long k = -1; k < count; ++k) {
    const long from = k < 0 ? 0 : bursts[k].end + o.hazard_settle;
    const bool event = k + 1 < count;
    const long to = event ? bursts[k + 1].start : n;
    for (long t = from; t < to; ++t) {
      const double f = x.cluster_area_fraction[t];
      if (!(x.cluster_size[t] >= min_size) || !std::isfinite(f)) continue;
      HazardBin& b = bins[bin_of(f)];
      ++b.periods;
      if (event && t + 1 == to) ++b.bursts;
    }
  }
  return bins;
}

std::vector<HazardBin> hazard_after_burst(const std::vector<Burst>& bursts, long n, const std::vector<double>& e) {
  if (bursts.empty()) return {};
  std::vector<HazardBin> bins = hazard_bins(e, std::numeric_limits<double>::infinity());
  // From each burst's end: a stretch of L quiet periods at times 0 .. L-1, ended by the next
  // burst's start (an event in the bin of L - 1) or by the series' end (none).
  for (std::size_t k = 0; k < bursts.size(); ++k) {
    const bool event = k + 1 < bursts.size();
    const double length = static_cast<double>((event ? bursts[k + 1].start : n) - bursts[k].end);
    if (length <= 0) continue;
    for (HazardBin& b : bins) {
      b.periods += static_cast<long>(std::max(0.0, std::min(length, b.hi) - b.lo));
      if (event && length - 1 >= b.lo && length - 1 < b.hi) ++b.bursts;
    }
  }
  return bins;
}

}  // namespace

double ClusterBin::mean_light_inside() const {
  return periods > 0 ? light_inside / static_cast<double>(periods) : RunStatistics::undefined;
}
double ClusterBin::mean_area_fraction() const {
  return periods > 0 ? area_fraction / static_cast<double>(periods) : RunStatistics::undefined;
}
double GasBin::mean_E_Lh() const {
  return periods > 0 && light ? E_Lh / static_cast<double>(periods) : RunStatistics::undefined;
}
double GasBin::mean_E_Hh() const { return periods > 0 ? E_Hh / static_cast<double>(periods) : RunStatistics::undefined; }
double GasBin::attempt_rate() const {
  return periods > 0 ? static_cast<double>(attempts) / static_cast<double>(periods) : RunStatistics::undefined;
}

double AttemptBin::growth() const {
  return attempts > 0 ? static_cast<double>(grown) / static_cast<double>(attempts) : RunStatistics::undefined;
}

double HazardBin::hazard() const {
  return periods > 0 ? static_cast<double>(bursts) / static_cast<double>(periods) : RunStatistics::undefined;
}

RunStatistics run_statistics(const RunSeries& x, const RunStatisticsOptions& o) {
  const long n = static_cast<long>(x.E_Hh.size());
  for (const auto* s : {&x.E_Hv, &x.sigma_Hz, &x.delta})
    if (static_cast<long>(s->size()) != n) throw InputError("run_statistics: series of unequal lengths");
  const bool light = !x.E_Lh.empty();
  if (light && static_cast<long>(x.E_Lh.size()) != n) throw InputError("run_statistics: E_Lh of another length");
  const bool clusters = !x.cluster_size.empty();
  if (clusters)
    for (const auto* s : {&x.cluster_area_fraction, &x.cluster_offset, &x.cluster_light_inside})
      if (static_cast<long>(s->size()) != n || static_cast<long>(x.cluster_size.size()) != n)
        throw InputError("run_statistics: cluster series of unequal lengths");
  if (n < 16) throw InputError("run_statistics: at least 16 periods are needed");

  RunStatistics r;
  r.periods = n;
  r.detection = detect_bursts(x.E_Hh, o.bursts);
  const auto& bursts = r.detection.bursts;
  for (const Burst& b : bursts) r.peak_times.push_back(static_cast<double>(b.peak));
  r.intervals = interval_statistics(r.peak_times);
  r.burst_rate = static_cast<double>(bursts.size()) / static_cast<double>(n);

  const WelchOptions w = welch_options_for(o.welch, n);
  r.psd_E_Hh = welch_psd(x.E_Hh, 1.0, w);
  r.psd_delta = welch_psd(x.delta, 1.0, w);
  r.peak_E_Hh = find_peak(r.psd_E_Hh, x.E_Hh, 1.0, w, o.peak);
  r.peak_delta = find_peak(r.psd_delta, x.delta, 1.0, w, o.peak);

  const long max_lag = std::min<long>(o.max_lag, n / 4);
  const std::vector<double> c = cross_correlation(x.E_Hh, x.sigma_Hz, max_lag);
  long best = 0;
  for (long k = 0; k < static_cast<long>(c.size()); ++k)
    if (std::abs(c[k]) > std::abs(c[best])) best = k;
  r.xcorr_lag = best - max_lag;
  r.xcorr_max = c.empty() ? 0.0 : c[best];

  const auto& quiet = r.detection.quiescent;
  r.E_Hv_between = mean_where(x.E_Hv, quiet, true);
  r.E_Hv_in = mean_where(x.E_Hv, quiet, false);
  r.sigma_Hz_between = mean_where(x.sigma_Hz, quiet, true);
  r.sigma_Hz_in = mean_where(x.sigma_Hz, quiet, false);
  r.delta_between = mean_where(x.delta, quiet, true);
  if (clusters) {
    r.cluster_size_between = mean_where(x.cluster_size, quiet, true);
    r.cluster_area_fraction_between = mean_where(x.cluster_area_fraction, quiet, true);
    r.cluster_offset_between = mean_where(x.cluster_offset, quiet, true);
    r.light_inside_between = mean_where(x.cluster_light_inside, quiet, true);
  }

  // Before each burst, and its sigma_Hz jump.
  std::vector<double> jumps, lh, hh, area, inside, recompaction, wait, expansion;
  std::vector<double> expansion_of(bursts.size(), RunStatistics::undefined);  // burst k's, where measured
  for (std::size_t k = 0; k < bursts.size(); ++k) {
    const Burst& b = bursts[k];
    const long from = std::max(b.start - o.before_window, k > 0 ? bursts[k - 1].end : 0L);
    if (from >= b.start) continue;
    if (light) lh.push_back(mean_of(x.E_Lh, from, b.start));
    hh.push_back(mean_of(x.E_Hh, from, b.start));
    const double sz_before = mean_of(x.sigma_Hz, from, b.start);
    double sz_max = 0;
    for (long t = b.start; t < b.end; ++t) sz_max = std::max(sz_max, x.sigma_Hz[t]);
    if (sz_before > 0) jumps.push_back(sz_max / sz_before);
    if (clusters) {
      area.push_back(mean_of(x.cluster_area_fraction, from, b.start));
      inside.push_back(mean_of(x.cluster_light_inside, from, b.start));
    }
    if (k + 1 == bursts.size()) continue;
    // Re-compaction after this burst, before the next one starts.
    const long next = bursts[k + 1].start;
    const double before = mean_of(x.delta, from, b.start);
    long top = b.start;
    for (long t = b.start; t < next; ++t)
      if (x.delta[t] > x.delta[top]) top = t;
    if (before > 0 && x.delta[top] > 0) {
      expansion_of[k] = 2.0 * std::log(x.delta[top] / before);
      expansion.push_back(expansion_of[k]);
    }
    const double level = before + o.recompaction_level * (x.delta[top] - before);
    // Sought from the energy's peak on (delta may settle before E_Hh peaks: then it is 0).
    long back = -1;
    for (long t = std::max(top, b.peak); t < next; ++t)
      if (x.delta[t] <= level) {
        back = t;
        break;
      }
    if (back < 0) {
      ++r.bursts_before_recompaction;
      recompaction.push_back(static_cast<double>(next - b.peak));
      wait.push_back(0.0);
    } else {
      ++r.recompactions;
      recompaction.push_back(static_cast<double>(back - b.peak));
      wait.push_back(static_cast<double>(next - back));
    }
  }
  r.sigma_Hz_jump = mean_of(jumps);
  r.E_Lh_before = mean_of(lh);
  r.E_Hh_before = mean_of(hh);
  r.cluster_area_fraction_before = mean_of(area);
  r.light_inside_before = mean_of(inside);
  r.recompaction_time = mean_of(recompaction);
  r.wait_after_recompaction = mean_of(wait);
  r.burst_expansion = mean_of(expansion);
  for (std::size_t k = 0; k + 1 < bursts.size(); ++k) {
    r.quiet.quiet.push_back(static_cast<double>(bursts[k + 1].start - bursts[k].end));
    r.quiet.expansion.push_back(expansion_of[k]);
    r.quiet.duration.push_back(static_cast<double>(bursts[k].end - bursts[k].start));
    r.quiet.size.push_back(bursts[k].size);
  }
  r.trigger_hazard = trigger_hazard(x, bursts, o);
  r.hazard_after_burst = hazard_after_burst(bursts, n, o.after_burst_edges);
  if (clusters && o.heavy_count > 0 && !bursts.empty()) {
    const auto& e = o.after_burst_edges;
    for (const HazardBin& b : hazard_bins(e, std::numeric_limits<double>::infinity()))
      r.cluster_after_burst.push_back({b.lo, b.hi, 0, 0, 0});
    const double min_size = o.hazard_min_cluster_share * static_cast<double>(o.heavy_count);
    for (std::size_t k = 0; k < bursts.size(); ++k) {
      const long to = k + 1 < bursts.size() ? bursts[k + 1].start : n;
      for (long t = bursts[k].end; t < to; ++t) {
        const double f = x.cluster_area_fraction[t], trapped = x.cluster_light_inside[t];
        if (!(x.cluster_size[t] >= min_size) || !std::isfinite(f) || !std::isfinite(trapped)) continue;
        ClusterBin& b = r.cluster_after_burst[static_cast<std::size_t>(
            std::upper_bound(e.begin(), e.end(), static_cast<double>(t - bursts[k].end)) - e.begin())];
        ++b.periods;
        b.light_inside += trapped;
        b.area_fraction += f;
      }
    }
  }

  if (!bursts.empty()) {
    const auto& e = o.after_burst_edges;
    for (const HazardBin& b : hazard_bins(e, std::numeric_limits<double>::infinity()))
      r.gas_after_burst.push_back({b.lo, b.hi, 0, 0, 0, 0, light});
    for (std::size_t k = 0; k < bursts.size(); ++k) {
      const long to = k + 1 < bursts.size() ? bursts[k + 1].start : n;
      for (long t = bursts[k].end; t < to; ++t) {
        GasBin& b = r.gas_after_burst[static_cast<std::size_t>(
            std::upper_bound(e.begin(), e.end(), static_cast<double>(t - bursts[k].end)) - e.begin())];
        ++b.periods;
        b.E_Hh += x.E_Hh[t];
        if (light) b.E_Lh += x.E_Lh[t];
      }
    }
  }

  const AttemptCount attempts = count_attempts(x.E_Hh, o.bursts.threshold * r.detection.baseline, o.attempt_share, o.attempt_quiet,
                                                r.detection.median);
  if (attempts.defined) r.attempt_level = attempts.level, r.attempts = attempts.attempts, r.grown_attempts = attempts.grown;
  auto empty_bins = [](const std::vector<double>& e) {
    std::vector<AttemptBin> bins;
    for (const HazardBin& b : hazard_bins(e, std::numeric_limits<double>::infinity())) bins.push_back({b.lo, b.hi, 0, 0});
    return bins;
  };
  auto add = [&](std::vector<AttemptBin>& bins, const std::vector<double>& e, double v, std::size_t k) {
    AttemptBin& b = bins[static_cast<std::size_t>(std::upper_bound(e.begin(), e.end(), v) - e.begin())];
    ++b.attempts;
    b.grown += attempts.grew[k];
  };
  // The time since the last burst's end before each attempt (NaN before the first burst).
  std::vector<double> since(attempts.starts.size(), std::nan(""));
  if (attempts.defined && !bursts.empty()) {
    r.attempts_after_burst = empty_bins(o.after_burst_edges);
    std::size_t j = 0;  // bursts[0, j) ended at or before the attempt's start
    for (std::size_t k = 0; k < attempts.starts.size(); ++k) {
      while (j < bursts.size() && bursts[j].end <= attempts.starts[k]) ++j;
      if (j == 0) continue;
      since[k] = static_cast<double>(attempts.starts[k] - bursts[j - 1].end);
      add(r.attempts_after_burst, o.after_burst_edges, since[k], k);
    }
    for (std::size_t k = 0; k < r.gas_after_burst.size(); ++k) r.gas_after_burst[k].attempts = r.attempts_after_burst[k].attempts;
  }
  if (attempts.defined && clusters && o.heavy_count > 0) {
    // Each attempt that started from a gathered cluster (the period before it), by that
    // period's area fraction, and, among those from a loose one, by its trapped light grains.
    r.attempts_by_area_fraction = empty_bins(o.hazard_edges);
    r.attempts_by_area_fraction.back().hi = 1.0;
    r.attempts_by_light_inside = empty_bins(o.light_inside_edges);
    r.attempts_by_light_inside_settled = empty_bins(o.light_inside_edges);
    const double min_size = o.hazard_min_cluster_share * static_cast<double>(o.heavy_count);
    for (std::size_t k = 0; k < attempts.starts.size(); ++k) {
      const long t = attempts.starts[k] - 1;  // the period before the attempt
      const double f = t < 0 ? std::nan("") : x.cluster_area_fraction[t];
      if (t < 0 || !(x.cluster_size[t] >= min_size) || !std::isfinite(f)) continue;
      add(r.attempts_by_area_fraction, o.hazard_edges, f, k);
      if (!std::isfinite(x.cluster_light_inside[t])) continue;
      if (f >= o.light_inside_area[0] && f < o.light_inside_area[1])
        add(r.attempts_by_light_inside, o.light_inside_edges, x.cluster_light_inside[t], k);
      if (since[k] >= o.light_inside_settled[0] && since[k] < o.light_inside_settled[1])
        add(r.attempts_by_light_inside_settled, o.light_inside_edges, x.cluster_light_inside[t], k);
    }
  }
  return r;
}

}  // namespace shallowbox::analysis
