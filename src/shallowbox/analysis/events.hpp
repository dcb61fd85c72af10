#pragma once
// Burst detection in a time series such as E_Hh (one sample per period T): a burst starts
// when x rises above threshold x baseline and ends when it falls back below hysteresis x
// baseline, the baseline being the series' median (robust to the bursts themselves).
// Units: indices are sample numbers (periods); size is the integral of (x - baseline) over
// the burst (x - the series' median with size_above_median), in x units x samples.

#include <cstdint>
#include <limits>
#include <vector>

namespace shallowbox::analysis {

struct BurstOptions {
  double threshold = 5.0;   // x > threshold * baseline starts a burst
  double hysteresis = 2.0;  // x < hysteresis * baseline ends it (hysteresis <= threshold)
  long min_gap = 0;         // bursts closer than this many samples are merged
  // > 0: this baseline instead of the series' median (e.g. a model judged against the
  // quiescent level of the run it is fitted to, whatever fraction of time it bursts).
  double baseline = 0;
  // Sizes above the series' median rather than the baseline: for a baseline that is a scale
  // (the fixed point's vertical energy) and not the quiet level, which would make them negative.
  bool size_above_median = false;
};

struct Burst {
  long start = 0, peak = 0, end = 0;  // end: first sample back below the hysteresis level
  double peak_value = 0, size = 0;
};

struct BurstDetection {
  double baseline = 0;
  // The series' median when the detection computed it (a median baseline, or sizes above the
  // median); NaN otherwise.
  double median = std::numeric_limits<double>::quiet_NaN();
  std::vector<Burst> bursts;
  // Samples outside every burst (the quiescent, fixed-point phases).
  std::vector<std::uint8_t> quiescent;  // 1 outside every burst
};

// Throws InputError for threshold < hysteresis or hysteresis <= 0.
BurstDetection detect_bursts(const std::vector<double>& x, const BurstOptions& options = {});

// Chain-reaction attempts (docs/analysis.md): the excursions of x above `share` x burst_level
// (maximal runs of samples above it) that start after at least `quiet` samples below it (so a
// burst's flickering tail starts none; the series' start counts as quiet), and how many of them
// reach burst_level.  Counted only when that level is above 3x x's median, so that the quiet
// level's noise is not taken for attempts (defined false, counts 0); `median`: x's, when the
// caller has it (BurstDetection::median), else computed here.  InputError unless 0 < share < 1
// and quiet >= 1.
inline constexpr double default_attempt_share = 0.1;
inline constexpr long default_attempt_quiet = 20;
struct AttemptCount {
  bool defined = false;
  double level = 0;  // share x burst_level, as x
  long attempts = 0, grown = 0;
  std::vector<long> starts;          // each attempt's first sample above the level
  std::vector<std::uint8_t> grew;    // 1 where it reached burst_level
};
AttemptCount count_attempts(const std::vector<double>& x, double burst_level, double share = default_attempt_share,
                            long quiet = default_attempt_quiet, double median = std::numeric_limits<double>::quiet_NaN());

}  // namespace shallowbox::analysis
