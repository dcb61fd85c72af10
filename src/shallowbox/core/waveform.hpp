#pragma once
// Vertical drive of the box, Z(t), in sigma with t in 1/omega (physics.md, "Waveforms").
//
// SineDrive:        Z = A sin t.
// BiparabolicDrive: two C^1 parabolic arches per period, in phase with the sinusoid
//                   [assumed shape]:  Z = A [1 - (2t/pi - 1)^2] on [0, pi),
//                                     Z = -A [1 - (2t/pi - 3)^2] on [pi, 2 pi),
//                   so Z'' = -/+ 8A/pi^2 on each half period and max |Z'| = 4A/pi.
//
// Each drive is a small value type with the same members; code that must not pay for a
// run-time switch is templated on the drive type (see contact_time.hpp).  `Waveform` is
// the run-time choice, a std::variant of the two.

#include <cmath>
#include <string_view>
#include <variant>

#include "shallowbox/core/units.hpp"

namespace shallowbox {

enum class WaveformKind { sine, biparabolic };
std::string_view to_string(WaveformKind kind);

class SineDrive {
 public:
  static constexpr bool piecewise_quadratic = false;
  explicit SineDrive(double amplitude) : amplitude_(amplitude) {}
  double amplitude() const { return amplitude_; }
  double position(double t) const { return amplitude_ * std::sin(t); }
  double velocity(double t) const { return amplitude_ * std::cos(t); }
  double acceleration(double t) const { return -amplitude_ * std::sin(t); }
  double max_abs_acceleration() const { return amplitude_; }
  double max_abs_velocity() const { return amplitude_; }

 private:
  double amplitude_;
};

// Z(t) = c0 + c1 (t - start) + c2 (t - start)^2 on one half period [start, start + pi).
struct DriveParabola {
  double start = 0.0;
  double c0 = 0.0, c1 = 0.0, c2 = 0.0;
};

class BiparabolicDrive {
 public:
  static constexpr bool piecewise_quadratic = true;
  explicit BiparabolicDrive(double amplitude) : amplitude_(amplitude) {}
  double amplitude() const { return amplitude_; }

  // Index k of the half period [k pi, (k+1) pi) that holds t.
  static long half_period_index(double t) { return static_cast<long>(std::floor(t / pi)); }
  // The quadratic of half period k: c0 = 0, c1 = +-4A/pi, c2 = -+4A/pi^2 (even k: +, -).
  DriveParabola half_period(long k) const {
    const double sign = (k % 2 == 0) ? 1.0 : -1.0;
    return {static_cast<double>(k) * pi, 0.0, sign * 4.0 * amplitude_ / pi,
            -sign * 4.0 * amplitude_ / (pi * pi)};
  }
  double position(double t) const {
    const DriveParabola p = half_period(half_period_index(t));
    const double s = t - p.start;
    return p.c0 + s * (p.c1 + s * p.c2);
  }
  double velocity(double t) const {
    const DriveParabola p = half_period(half_period_index(t));
    return p.c1 + 2.0 * p.c2 * (t - p.start);
  }
  double acceleration(double t) const { return 2.0 * half_period(half_period_index(t)).c2; }
  double max_abs_acceleration() const { return 8.0 * amplitude_ / (pi * pi); }
  double max_abs_velocity() const { return 4.0 * amplitude_ / pi; }

 private:
  double amplitude_;
};

using Waveform = std::variant<SineDrive, BiparabolicDrive>;

Waveform make_waveform(WaveformKind kind, double amplitude);
inline double position(const Waveform& w, double t) {
  return std::visit([t](const auto& d) { return d.position(t); }, w);
}
inline double velocity(const Waveform& w, double t) {
  return std::visit([t](const auto& d) { return d.velocity(t); }, w);
}
inline double acceleration(const Waveform& w, double t) {
  return std::visit([t](const auto& d) { return d.acceleration(t); }, w);
}

}  // namespace shallowbox
