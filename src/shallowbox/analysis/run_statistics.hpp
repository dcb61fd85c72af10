#pragma once
// The bursts of one run and what goes with them, from its per-period series (simulator or any
// source with the same observables): when they come and how regularly (rate, intervals,
// spectra), what the heavy grains do between and in them (E_Hv against the fixed point,
// sigma_Hz), what precedes them (the light grains' horizontal energy against the heavy
// grains', the cluster), and whether they wait for the cluster to re-compact
// (recompression-limited) or for a trigger after it has (trigger-limited).
//
// Definitions (docs/analysis.md):
//  - bursts: analysis::detect_bursts on E_Hh; rate = bursts / periods; intervals between peaks.
//  - spectra: Welch PSD of E_Hh and of delta, the peak searched in [peak.min_frequency,
//    peak.max_frequency] (find_peak), significant when its AR(1) p-value < 0.05.
//  - "before" a burst: the `before_window` periods before its start (clipped at the previous
//    burst's end and the series start).  sigma_Hz_jump: max sigma_Hz within the burst over its
//    mean before it, averaged over bursts.
//  - re-compaction: after burst k's peak, the first period where delta has fallen back to
//    delta_before + recompaction_level (delta_max - delta_before), delta_max being the largest
//    delta from the burst's start until the next burst; recompaction_time = that period - the
//    peak; wait_after = the next burst's start - that period (0 and counted in
//    bursts_before_recompaction when the next burst came first).  Only bursts followed by
//    another one count.
//  - trigger hazard (runs with the cluster columns): over the quiet periods (from the series'
//    start to the first burst, from `hazard_settle` after a burst's end to the next burst's start,
//    and after the last burst to the end), while the largest heavy cluster holds at
//    least `hazard_min_cluster_share` of the heavy grains (of `heavy_count`), the periods spent
//    in each bin of its area fraction and the bursts that start from each bin (the bin of the
//    period before the start).  hazard = bursts / periods: the rate at which a gathered cluster
//    is triggered, per period, as a function of how closed it is.
//  - hazard after a burst (any run, the lattice's too): the quiet periods spent at each time
//    since the last burst's end (bins of `after_burst_edges`; the stretch after the last burst
//    counted without an event) and the bursts that start there; with the cluster columns also
//    the gathered cluster's mean trapped light grains and area fraction there.
//  - chain-reaction attempts (any run): the excursions of E_Hh above `attempt_share` x the
//    burst threshold's level (maximal runs of periods above it) that start after at least
//    `attempt_quiet` periods below it (so a burst's flickering tail is not counted), and how
//    many of them grow to the threshold itself; with the cluster columns also by the gathered
//    cluster's area fraction in the period before the attempt (the trigger hazard's bins and
//    cluster share) and, for those that started from a loose gathered cluster (area fraction in
//    `light_inside_area`), by the light grains trapped in it then (`light_inside_edges`); and by
//    the time since the last burst's end (`after_burst_edges`), with the trapped light grains
//    of those `light_inside_settled` after it.  At the default 0.1 and a threshold of 1 % of the heavy fixed
//    point's energy, an attempt is about one heavy grain's worth of horizontal energy in the
//    cluster, a grown one a chain reaction of several.  Defined when the attempt level is above
//    3x E_Hh's median (the quiet level), so that quiet noise is not counted.
// Units: times in samples (periods T), energies and lengths as the series.

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "shallowbox/analysis/events.hpp"
#include "shallowbox/analysis/spectrum.hpp"
#include "shallowbox/analysis/statistics.hpp"

namespace shallowbox::analysis {

struct RunSeries {
  std::vector<double> E_Hh, E_Hv, sigma_Hz, delta;  // required, equal lengths
  std::vector<double> E_Lh;  // empty for a model without light grains (the lattice)
  // Largest heavy cluster (edmd/heavy_cluster.hpp); empty for a run without them.
  std::vector<double> cluster_size, cluster_area_fraction, cluster_offset, cluster_light_inside;
};

struct RunStatisticsOptions {
  BurstOptions bursts;
  WelchOptions welch;       // segment shortened to a quarter of the series at most
  PeakOptions peak;
  long max_lag = 200;       // periods, cross-correlation E_Hh - sigma_Hz
  long before_window = 20;  // periods
  double recompaction_level = 0.1;
  // Trigger hazard: bin edges of the cluster's area fraction (bins below the first, between
  // edges and above the last), the settling time after a burst's end, the cluster's share of
  // the heavy grains, and that count (0: no hazard).
  std::vector<double> hazard_edges = {0.45, 0.55, 0.65, 0.72};
  long hazard_settle = 100;
  double hazard_min_cluster_share = 0.85;
  long heavy_count = 0;
  // Hazard after a burst: bin edges of the time since the last burst's end [T] (bins from 0 to
  // the first edge, between edges, and above the last).
  std::vector<double> after_burst_edges = {100, 200, 300, 400, 600, 800, 1000, 1500, 2000, 3000, 5000};
  // Chain-reaction attempts: their level, as a share of the burst threshold's, in (0, 1).
  double attempt_share = default_attempt_share;
  long attempt_quiet = default_attempt_quiet;  // periods below the attempt level before an attempt
  std::vector<double> light_inside_edges = {10, 15, 20, 25};
  std::array<double, 2> light_inside_area = {0.45, 0.65};
  // attempts_by_light_inside_settled: the attempts this long after the last burst's end (T),
  // when the cluster has recompacted and not yet closed, by the light grains trapped in it.
  std::array<double, 2> light_inside_settled = {300, 600};
};

// The quiet periods spent in one bin [lo, hi) (of the gathered cluster's area fraction, or of the
// time since the last burst's end), and the bursts that started from there.
struct HazardBin {
  double lo = 0, hi = 0;
  long periods = 0, bursts = 0;
  double hazard() const;  // bursts / periods per period; NaN without periods
};

// The gathered cluster in one bin [lo, hi) of the time since the last burst's end: the quiet
// periods spent there while it held the trigger hazard's share of the heavy grains, and the sums
// of its trapped light grains and area fraction over them.
struct ClusterBin {
  double lo = 0, hi = 0;
  long periods = 0;
  double light_inside = 0, area_fraction = 0;  // sums over the periods
  double mean_light_inside() const;    // NaN without periods
  double mean_area_fraction() const;   // NaN without periods
};

// The gas and the cluster's horizontal energy in the quiet periods of one bin [lo, hi) of the
// time since the last burst's end, with the attempts that started there (any run with bursts;
// E_Lh only where the run has the light grains' column).
struct GasBin {
  double lo = 0, hi = 0;
  long periods = 0, attempts = 0;
  double E_Lh = 0, E_Hh = 0;  // sums over the periods
  double mean_E_Lh() const;   // NaN without periods or without the light column
  double mean_E_Hh() const;   // NaN without periods
  double attempt_rate() const;  // attempts / periods, 1/T; NaN without periods
  bool light = false;
};

// Chain-reaction attempts that started from one bin [lo, hi) of the gathered cluster's area
// fraction (or of the light grains trapped in it), and those that grew into bursts.
struct AttemptBin {
  double lo = 0, hi = 0;
  long attempts = 0, grown = 0;
  double growth() const;  // grown / attempts; NaN without attempts
};

struct RunStatistics {
  static constexpr double undefined = std::numeric_limits<double>::quiet_NaN();
  long periods = 0;
  BurstDetection detection;
  std::vector<double> peak_times;  // samples
  IntervalStatistics intervals;    // of the peaks (>= 3 bursts for mean, cv)
  double burst_rate = 0;           // per period
  Spectrum psd_E_Hh, psd_delta;
  SpectralPeak peak_E_Hh, peak_delta;
  long xcorr_lag = 0;              // corr(E_Hh(t), sigma_Hz(t + lag)) largest in |r| here
  double xcorr_max = 0;
  double E_Hv_between = undefined, E_Hv_in = undefined, sigma_Hz_between = undefined, sigma_Hz_in = undefined,
         delta_between = undefined;
  double sigma_Hz_jump = undefined, E_Lh_before = undefined, E_Hh_before = undefined;
  double cluster_size_between = undefined, cluster_area_fraction_between = undefined, cluster_offset_between = undefined,
         light_inside_between = undefined, cluster_area_fraction_before = undefined, light_inside_before = undefined;
  double recompaction_time = undefined, wait_after_recompaction = undefined;  // means over bursts, periods
  // A burst's expansion of the cluster: ln(delta_max^2 / delta_before^2), the log of its area's
  // growth (delta_max: the largest delta before the next burst), mean over bursts.
  double burst_expansion = undefined;
  // The quiet stretches between bursts, with the expansion and duration of the burst each
  // follows (quiet_statistics gives their shape; an ensemble pools its runs').
  QuietSeries quiet;
  long bursts_before_recompaction = 0, recompactions = 0;
  std::vector<HazardBin> trigger_hazard;  // empty without cluster columns or heavy_count
  std::vector<HazardBin> hazard_after_burst;  // lo, hi in T (the last bin's hi is infinite); empty without bursts
  // Chain-reaction attempts: the level (as E_Hh; NaN when it is not above 3x E_Hh's median, and
  // then no counts), the excursions above it and those that reached the burst threshold.
  double attempt_level = undefined;
  long attempts = 0, grown_attempts = 0;
  std::vector<AttemptBin> attempts_by_area_fraction;  // empty without cluster columns, heavy_count or attempts
  std::vector<AttemptBin> attempts_by_light_inside;   // lo, hi: trapped light grains (the last hi infinite); as above
  // By the time since the last burst's end (after_burst_edges; T; any run with bursts, the
  // lattice's too; attempts before the first burst left out), and, with the cluster columns,
  // those light_inside_settled after it from a gathered cluster, by its trapped light grains:
  // the trapped count rises while the cluster recompacts, so attempts_by_light_inside mixes
  // the two.
  std::vector<AttemptBin> attempts_after_burst, attempts_by_light_inside_settled;
  // The gathered cluster by the time since the last burst's end (after_burst_edges; T): how its
  // trapped light grains and its closure evolve between bursts.  Empty without cluster columns,
  // heavy_count or bursts.
  std::vector<ClusterBin> cluster_after_burst;
  // The light gas's and the heavy grains' horizontal energy and the attempt rate by the time
  // since the last burst's end (after_burst_edges; T): how fast the gas recovers from a burst.
  // Empty without bursts; attempts 0 where the attempts are not defined.
  std::vector<GasBin> gas_after_burst;
  bool attempts_defined() const { return !std::isnan(attempt_level); }
  bool cv_defined() const { return intervals.events >= 3; }
  bool psd_delta_significant() const { return peak_delta.found && peak_delta.surrogate_p < 0.05; }
};

// Throws InputError for series of unequal lengths, fewer than 16 samples, or bad
// burst or Welch options.
RunStatistics run_statistics(const RunSeries& series, const RunStatisticsOptions& options = {});

}  // namespace shallowbox::analysis
