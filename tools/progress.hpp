#pragma once
// Progress and ETA on standard error, only when it is a terminal (never in logs or pipes).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace shallowbox::cli {

class Progress {
 public:
  explicit Progress(std::string what) : what_(std::move(what)), start_(clock::now()), tty_(::isatty(2) != 0) {}
  void operator()(long done, long total) {
    if (!tty_) return;
    const double s = std::chrono::duration<double>(clock::now() - start_).count();
    const double rate = s > 0.0 ? static_cast<double>(done) / s : 0.0;
    const double eta = rate > 0.0 ? static_cast<double>(total - done) / rate : 0.0;
    std::fprintf(stderr, "\r%s: %ld/%ld (%.1f%%), %.0f/s, ETA %s   ", what_.c_str(), done, total,
                 100.0 * static_cast<double>(done) / static_cast<double>(total), rate, duration(eta).c_str());
    if (done == total) std::fprintf(stderr, "\n");
  }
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
  bool tty_;
};

}  // namespace shallowbox::cli
