#pragma once
// The statistics of a burst series that calibration matches (issue 7): from one or more
// time series of E_Hh and delta (one sample per period T, simulator or lattice), the bursts
// found by analysis::detect_bursts and, pooled over the series,
//   mean_period  mean interval between burst peaks [T]
//   cv           coefficient of variation of those intervals
//   mean_size    mean burst size: integral of (E_Hh - baseline) over a burst [m_L (sigma omega)^2 T]
//   size_cv      spread of the size distribution (std / mean)
//   mean_peak    mean peak E_Hh of a burst [m_L (sigma omega)^2]
//   delta_jump   mean relative jump of delta in a burst: max delta within the burst (and
//                `jump_window` periods after its end) / mean delta over the `jump_window`
//                periods before its start - 1
//   attempt_growth  share of the chain-reaction attempts that grew into a burst
//                (analysis::count_attempts; its standard error binomial, since the bootstrap
//                resamples bursts, not attempts, and not below 1/attempts)
// Standard errors by a bootstrap over the pooled bursts (fixed seed, reproducible).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "shallowbox/analysis/events.hpp"

namespace shallowbox::calibration {

inline constexpr int statistic_count = 7;
inline constexpr std::array<std::string_view, statistic_count> statistic_names = {
    "mean_period", "cv", "mean_size", "size_cv", "mean_peak", "delta_jump", "attempt_growth"};
inline constexpr std::array<std::string_view, statistic_count> statistic_units = {
    "T", "1", "m_L (sigma omega)^2 T", "1", "m_L (sigma omega)^2", "1", "1"};
// The seven statistics by name, and by index k (statistic_names' order) for the loops of the
// calibration's objective over them.  NaN: undefined (too few bursts).
struct StatisticVector {
  std::array<double, statistic_count> values{};
  double& operator[](std::size_t k) { return values[k]; }
  double operator[](std::size_t k) const { return values[k]; }
  double mean_period() const { return values[0]; }  // T
  double cv() const { return values[1]; }
  double mean_size() const { return values[2]; }  // m_L (sigma omega)^2 T
  double size_cv() const { return values[3]; }
  double mean_peak() const { return values[4]; }  // m_L (sigma omega)^2
  double delta_jump() const { return values[5]; }
  double attempt_growth() const { return values[6]; }
};

// The per-burst samples of one or more series (pooled); intervals only within a series.
struct BurstSamples {
  long periods = 0;  // analysed, summed over the series
  std::vector<double> intervals, sizes, peaks, jumps;
  // Chain-reaction attempts (analysis::count_attempts at the detection's levels), summed over the
  // series that define them, and those series' periods (not resampled by the bootstrap).
  long attempts = 0, grown_attempts = 0, attempt_periods = 0;
  double attempt_rate() const;    // per period; NaN when no series defined them
  double attempt_growth() const;  // grown / attempts; NaN without attempts
  long bursts() const { return static_cast<long>(sizes.size()); }
  void append(const BurstSamples& other);
};

struct BurstStatisticsOptions {
  analysis::BurstOptions bursts;
  long jump_window = 50;  // periods
  // Bursts measured against the heavy species' fixed-point vertical energy of each run's own
  // scene ([analysis] burst_reference = "fixed_point"; calibration::for_scene sets
  // bursts.baseline) rather than against the series' median.
  bool fixed_point_reference = false;
};

// Bursts of one series; E_Hh and delta of equal length.  Throws InputError for
// unequal lengths or bad burst options.
BurstSamples burst_samples(const std::vector<double>& E_Hh, const std::vector<double>& delta,
                           const BurstStatisticsOptions& options = {});

// The six statistics of pooled samples.  With fewer than 2 intervals mean_period is the
// rate estimate periods / (bursts + 1/2) (finite even without bursts, so an optimiser sees
// which way to go) and cv is NaN; without bursts the size statistics are NaN.
StatisticVector summarize(const BurstSamples& samples);

// Bootstrap standard errors of summarize(samples): `resamples` resamplings of the bursts.
StatisticVector bootstrap_errors(const BurstSamples& samples, int resamples = 400, std::uint64_t seed = 7);

// One bootstrap resampling of the bursts (intervals and bursts drawn with replacement).
BurstSamples resample(const BurstSamples& samples, std::uint64_t seed);

}  // namespace shallowbox::calibration
