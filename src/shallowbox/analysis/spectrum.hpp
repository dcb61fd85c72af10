#pragma once
// Power spectral density by Welch's method (GSL's mixed-radix real FFT) and its dominant
// peak: period, quality factor Q = f0 / FWHM, and significance against AR(1) surrogates
// (red noise with the series' own lag-1 autocorrelation and variance).
//
// Units: the series is sampled every `sample_interval` (1 for one row per period T);
// frequencies in cycles per sample_interval unit, power in x^2 per frequency unit.
// Normalisation (one-sided): sum_k P_k df = variance of the detrended segments, so
// Parseval holds for the window-corrected average.

#include <cstdint>
#include <string>
#include <vector>

namespace shallowbox::analysis {

enum class Window { hann, rectangular };

struct WelchOptions {
  long segment = 4096;     // samples per segment (shortened to the series if longer)
  double overlap = 0.5;    // fraction of a segment shared with the next, [0, 1)
  Window window = Window::hann;
};

// The segment for a series of `length` samples: the asked one, but no longer than a quarter of
// the series (so at least ~7 half-overlapping segments average) and at least 8 samples.  The
// one rule every tier's spectrum uses.
WelchOptions welch_options_for(WelchOptions asked, long length);

struct Spectrum {
  std::vector<double> frequency;  // k / (segment * dt), k = 0 .. segment/2
  std::vector<double> power;
  long segment = 0, segments = 0;
  double resolution() const { return frequency.size() > 1 ? frequency[1] - frequency[0] : 0.0; }
};

// Throws InputError if the series has fewer than 8 samples.
Spectrum welch_psd(const std::vector<double>& x, double sample_interval, const WelchOptions& options = {});

struct SpectralPeak {
  bool found = false;
  double frequency = 0, period = 0, power = 0;
  double q = 0;              // f0 / full width at half maximum
  double surrogate_p = 1;    // fraction of AR(1) surrogates with at least this power at f0
  double surrogate_95 = 0;   // their 95th percentile at f0
  int surrogates = 0;
  std::string message;
};

struct PeakOptions {
  double min_frequency = 0;   // ignore lower frequencies (default: the second bin)
  double max_frequency = 0;   // ignore higher frequencies (default: none; e.g. 1/burst duration)
  int surrogates = 200;
  std::uint64_t seed = 1;
};

// The highest bin in [min_frequency, max_frequency], its Q from the half-power crossings
// (linear interpolation), and its significance against AR(1) surrogates of x at that bin.
// A regular relaxation oscillation (bursts every ~P, small CV) puts the highest bin near 1/P
// above red noise; Poisson-like bursts give a red spectrum whose highest bin is the lowest
// one searched, with p ~ U(0, 1) there.  A band that leaves out what cannot be the answer
// (periods shorter than a burst lasts) keeps the many high-frequency bins out of the search.
SpectralPeak find_peak(const Spectrum& s, const std::vector<double>& x, double sample_interval,
                       const WelchOptions& welch, const PeakOptions& options = {});

// Normalised cross-correlation r(lag) = corr(x_t, y_{t+lag}) for lag = -max_lag .. max_lag.
std::vector<double> cross_correlation(const std::vector<double>& x, const std::vector<double>& y, long max_lag);

}  // namespace shallowbox::analysis
