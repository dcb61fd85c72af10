#pragma once
// Statistics of event sequences and distributions:
//  - inter-event intervals: mean, coefficient of variation CV = sd/mean (1 for a Poisson
//    process, 0 for a periodic one), local variation Lv = 3/(n-1) sum ((I_i - I_{i+1}) /
//    (I_i + I_{i+1}))^2 (Shinomoto et al. 2003; 1 for Poisson, 0 periodic), Fano factor of
//    event counts in windows (1 Poisson, -> 0 periodic);
//  - a continuous power-law fit p(s) ~ s^-alpha for s >= s_min by maximum likelihood
//    (Clauset, Shalizi & Newman 2009: alpha = 1 + n / sum ln(s/s_min), s_min by least
//    Kolmogorov-Smirnov distance), with its KS distance and a bootstrap p-value;
//  - the shape of the quiet stretches between bursts: their quantiles and skewness, the
//    correlation of successive stretches (0 for a renewal process, whose every wait forgets
//    the last; < 0 when a long wait is made up by a short one, > 0 when a slow variable carries
//    over), and their correlation with the expansion of the burst each follows;
//  - a segregation index of a two-species configuration.
// Units: times in the caller's unit (periods T for runs).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace shallowbox::analysis {

struct IntervalStatistics {
  long events = 0;
  double mean = 0, cv = 0, lv = 0, fano = 0;
  double fano_window = 0;  // window of the Fano factor (10 mean intervals unless given)
};

// event_times ascending.  Fewer than 3 events: mean/cv/lv/fano stay 0.
IntervalStatistics interval_statistics(const std::vector<double>& event_times, double fano_window = 0);

struct PowerLawFit {
  bool fitted = false;
  double alpha = 0, alpha_error = 0;  // (alpha - 1) / sqrt(n)
  double s_min = 0;
  long tail = 0;         // samples >= s_min
  double ks = 0;         // KS distance of the tail from the fit
  double p_value = 0;    // fraction of synthetic power-law sets with a larger KS distance
  int bootstrap = 0;
};

// s_min: if > 0 it is fixed, else chosen among the samples (at least `min_tail` above it).
PowerLawFit fit_power_law(std::vector<double> samples, double s_min = 0, int bootstrap = 100, std::uint64_t seed = 1,
                          long min_tail = 10);

// One run's quiet stretches: stretch k from the end of burst k to the start of burst k + 1 (T),
// with burst k's expansion (ln(delta_max^2 / delta_before^2); NaN where it is not measured), its
// duration (end - start, T) and its size (the burst detection's).  All four the same length.
struct QuietSeries {
  std::vector<double> quiet, expansion, duration, size;
};

struct QuietStatistics {
  static constexpr double undefined = std::numeric_limits<double>::quiet_NaN();
  long stretches = 0;  // pooled over the runs
  double mean = undefined, sd = undefined, skewness = undefined;  // T, T, 1 (>= 3 stretches)
  std::array<double, 5> quantiles{undefined, undefined, undefined, undefined, undefined};  // quantile_levels
  static constexpr std::array<double, 5> quantile_levels{0.05, 0.25, 0.5, 0.75, 0.95};
  // Pearson correlation of stretch k with stretch k + 1 (pairs within each run), with its
  // large-sample standard error (1 - r^2) / sqrt(n - 1); NaN with fewer than 4 pairs.
  long serial_pairs = 0;
  double serial_correlation = undefined, serial_correlation_se = undefined;
  // Burst k's expansion against the stretch after it, and the expansions' spread.
  long expansion_pairs = 0;
  double expansion_mean = undefined, expansion_sd = undefined;
  double expansion_correlation = undefined, expansion_correlation_se = undefined;
  // The least-squares slope of the stretch on the expansion before it: T per unit of ln(area)
  // (the lattice's bowl law regathers an expansion in 1/(2K) per unit; NaN as the correlation).
  double expansion_slope = undefined;
  double duration_mean = undefined, duration_sd = undefined;  // of the bursts that start a stretch, T
  // Their sizes' coefficient of variation, and the expansion against the size (the pairs above).
  double size_cv = undefined;
  double expansion_size_correlation = undefined, expansion_size_correlation_se = undefined;
};

// Pooled over the runs (each run's series as run_statistics gives it).
QuietStatistics quiet_statistics(const std::vector<QuietSeries>& runs);

// Segregation of species A (flag true) among neighbours closer than `contact` (sigma) in
// the horizontal plane: (f - f0) / (1 - f0) with f the fraction of like neighbours and f0
// its value for random mixing (x_A^2 + x_B^2); 0 mixed, 1 fully segregated.  Periodic
// images when `periodic`.
double segregation_index(const std::vector<Eigen::Vector3d>& positions, const std::vector<std::uint8_t>& is_a, double length_x,
                         double length_y, bool periodic, double contact = 1.3);

}  // namespace shallowbox::analysis
