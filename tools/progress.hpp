#pragma once
// The one progress reporter of the commands: progress and ETA on standard error.  On a terminal
// one line, rewritten at most every 0.5 s and ended at the end; in a log (not a terminal) a line
// every `log_every` seconds (0: never), so that a long run says where it is in its log too.
// Counts start at `first` (a resumed run): the rate and the ETA are over what this process did.
// Nothing is said before `delay` seconds (work that ends sooner needs no progress line).
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace shallowbox::cli {

class Progress {
 public:
  explicit Progress(std::string what, double log_every = 0, double first = 0, bool quiet = false, double delay = 0)
      : what_(std::move(what)), start_(clock::now()), tty_(!quiet && ::isatty(2) != 0), quiet_(quiet),
        log_every_(log_every), first_(first), delay_(delay) {}
  ~Progress() {
    if (tty_ && shown_ && !ended_) std::fprintf(stderr, "\n");
  }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // `done` of `total`; `detail` (e.g. "2.1e+06 events/s") follows the rate.
  void operator()(double done, double total, const std::string& detail = "") {
    if (quiet_) return;
    const double s = std::chrono::duration<double>(clock::now() - start_).count();
    const bool last = done >= total;
    if (s < delay_ && !(last && shown_)) return;
    if (tty_ ? (!last && s - shown_at_ < 0.5 && shown_) : (log_every_ <= 0 || last || s - shown_at_ < log_every_)) return;
    shown_at_ = s;
    shown_ = true;
    const double rate = s > 0.0 ? (done - first_) / s : 0.0;
    const double eta = rate > 0.0 ? (total - done) / rate : 0.0;
    ended_ = tty_ && last;  // the terminal's line ends with the work
    std::fprintf(stderr, "%s%s: %.6g/%.6g (%.1f%%), %.3g/s%s%s, ETA %s%s", tty_ ? "\r" : "", what_.c_str(), done, total,
                 total > 0 ? 100.0 * done / total : 100.0, rate, detail.empty() ? "" : ", ", detail.c_str(),
                 duration(eta).c_str(), !tty_ || last ? "\n" : "   ");
  }
  // Whole counts (periods, cells, evaluations).
  template <std::integral I>
  void operator()(I done, I total) {
    (*this)(static_cast<double>(done), static_cast<double>(total));
  }
  bool terminal() const { return tty_; }

  static std::string duration(double s) {
    char buf[32];
    if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
    else if (s < 3600) std::snprintf(buf, sizeof buf, "%.0fm%02.0fs", std::floor(s / 60), std::fmod(s, 60));
    else std::snprintf(buf, sizeof buf, "%.0fh%02.0fm", std::floor(s / 3600), std::fmod(s / 60, 60));
    return buf;
  }

 private:
  using clock = std::chrono::steady_clock;
  std::string what_;
  clock::time_point start_;
  bool tty_, quiet_;
  double log_every_, first_, delay_;
  double shown_at_ = 0;
  bool shown_ = false, ended_ = false;
};

}  // namespace shallowbox::cli
