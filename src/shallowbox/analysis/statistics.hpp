#pragma once
// Statistics of event sequences and distributions:
//  - inter-event intervals: mean, coefficient of variation CV = sd/mean (1 for a Poisson
//    process, 0 for a periodic one), local variation Lv = 3/(n-1) sum ((I_i - I_{i+1}) /
//    (I_i + I_{i+1}))^2 (Shinomoto et al. 2003; 1 for Poisson, 0 periodic), Fano factor of
//    event counts in windows (1 Poisson, -> 0 periodic);
//  - a continuous power-law fit p(s) ~ s^-alpha for s >= s_min by maximum likelihood
//    (Clauset, Shalizi & Newman 2009: alpha = 1 + n / sum ln(s/s_min), s_min by least
//    Kolmogorov-Smirnov distance), with its KS distance and a bootstrap p-value;
//  - a segregation index of a two-species configuration.
// Units: times in the caller's unit (periods T for runs).

#include <Eigen/Core>
#include <cstdint>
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

// Segregation of species A (flag true) among neighbours closer than `contact` (sigma) in
// the horizontal plane: (f - f0) / (1 - f0) with f the fraction of like neighbours and f0
// its value for random mixing (x_A^2 + x_B^2); 0 mixed, 1 fully segregated.  Periodic
// images when `periodic`.
double segregation_index(const std::vector<Eigen::Vector3d>& positions, const std::vector<std::uint8_t>& is_a, double length_x,
                         double length_y, bool periodic, double contact = 1.3);

}  // namespace shallowbox::analysis
