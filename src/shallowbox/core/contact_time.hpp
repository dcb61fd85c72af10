#pragma once
// First contact of a grain in free flight with a moving plate (physics.md, "Waveforms").
//
// Between collisions a grain's centre follows z(t) = z0 + vz (t - t0) - g (t - t0)^2 / 2
// and moves horizontally on a straight line.  Its distance to a plate's contact surface
// (the surface its centre touches) is the *gap function*
//
//     f(t) = p0 + p1 u + p2 u^2 + s Z(t),     u = t - t0 >= 0,  s = -1 (bottom), +1 (lid),
//
// positive in flight.  The first contact is the first u >= 0 where f reaches 0 while the
// grain approaches (f' <= 0).  Two solvers, chosen statically by the drive type:
//
// * BiparabolicDrive: on each half period Z is a quadratic, so f is too; the contact is
//   the entering root of that quadratic (GSL's cancellation-free formula), half period
//   after half period.  Exact to rounding; a grazing (double) root counts as contact when
//   the rounded discriminant is >= 0.
// * SineDrive: conservative advancement.  With M = sup(-f'') = A - 2 p2 (because
//   |Z''| <= A), Taylor's theorem gives f(t + u) >= L(u) = f + f' u - M u^2 / 2, so f has
//   no root before the entering root of the quadratic L.  Stepping to that root can
//   never pass the first contact, grazing ones included; it converges quadratically at
//   a transversal root (the residual after a step is O(step^2)) and linearly at a
//   tangency, where it stops once the gap is below `gap_tolerance`.  A near miss (gap
//   minimum above the tolerance) is stepped over once f' turns positive.
//
// Contract of both: a contact at u = 0 is reported only when the grain already touches
// (f <= gap_tolerance) and does not separate (f' < 0, or f' = 0 with f'' < 0); a grain
// just reflected (f ~ 0, f' > 0) is searched for its *next* contact.  The returned gap at
// a sine contact lies in [0, gap_tolerance] up to rounding, so contacts never overlap.
// Times are in 1/omega and should be kept local (within a few periods of 0): callers that
// run long count whole periods separately.

#include <algorithm>
#include <cmath>
#include <limits>

#include <gsl/gsl_poly.h>

#include "shallowbox/core/waveform.hpp"

namespace shallowbox {

struct PlateGap {
  double t0 = 0.0;          // time origin of u, 1/omega
  double p0 = 0.0, p1 = 0.0, p2 = 0.0;  // sigma, sigma*omega, sigma*omega^2
  double drive_sign = -1.0;             // -1: bottom plate, +1: lid

  template <class Drive>
  double value(const Drive& d, double t) const {
    const double u = t - t0;
    return p0 + u * (p1 + u * p2) + drive_sign * d.position(t);
  }
  template <class Drive>
  double rate(const Drive& d, double t) const {
    return p1 + 2.0 * p2 * (t - t0) + drive_sign * d.velocity(t);
  }
  template <class Drive>
  double curvature(const Drive& d, double t) const {
    return 2.0 * p2 + drive_sign * d.acceleration(t);
  }
};

// Bowl bottom [assumed]: the surface the grain centre touches is Z(t) + R + c r^2, with r
// the horizontal distance from (centre_x, centre_y).  Its normal is (-2c dx, -2c dy, 1)
// normalised.  (The literal plate is the offset of this paraboloid by R; the two differ
// by R (2 c r)^2 / 2, about 1e-6 sigma at the wall of S2.)
struct BowlShape {
  double centre_x = 0.0, centre_y = 0.0;
  double curvature = 0.0;  // c, 1/sigma
};

// Gap builders.  z, vz: centre height (sigma, lab frame: the bottom surface is at Z(t)) and
// vertical velocity at time t0; g: gravity (sigma*omega^2); box_height: L_z.
PlateGap bottom_gap(double t0, double z, double vz, double g);
PlateGap bottom_gap_bowl(double t0, double x, double y, double z, double vx, double vy,
                         double vz, double g, const BowlShape& bowl);
PlateGap lid_gap(double t0, double z, double vz, double g, double box_height);

enum class ContactStatus {
  contact,          // `time` is the first contact
  no_contact,       // provably none in (t0, t_end]
  iteration_limit,  // sine solver: gave up at `time`, where the gap is still > 0
};

struct ContactOptions {
  double gap_tolerance = 1e-13;  // sigma: a gap at or below this is a contact
  int max_iterations = 2000;     // sine solver only
};

struct ContactResult {
  ContactStatus status = ContactStatus::no_contact;
  double time = std::numeric_limits<double>::infinity();  // 1/omega
  int iterations = 0;
};

namespace detail {

// Does a grain that touches (gap <= tol) with gap rate `rate` and curvature `curv` stay
// in contact (approaching or pressed), rather than separate?
inline bool touching_and_not_separating(double rate, double curv) {
  return rate < 0.0 || (rate == 0.0 && curv < 0.0);
}

// Entering root u >= 0 of a + b u + c u^2 (the root where it goes from > 0 to <= 0), or
// +inf if there is none.  Assumes a > 0 or (a = 0 and separating), checked by callers.
inline double entering_root(double c, double b, double a) {
  double r0 = 0.0, r1 = 0.0;
  const int n = gsl_poly_solve_quadratic(c, b, a, &r0, &r1);
  constexpr double none = std::numeric_limits<double>::infinity();
  if (n == 0) return none;
  if (c == 0.0) return (b < 0.0 && r0 >= 0.0) ? r0 : none;  // linear: one root
  const double r = (c > 0.0) ? r0 : r1;  // convex: first root enters; concave: second
  return r >= 0.0 ? r : none;
}

}  // namespace detail

template <class Drive>
ContactResult first_plate_contact(const Drive& drive, const PlateGap& gap, double t_end,
                                  const ContactOptions& options = {}) {
  ContactResult result;
  const double tol = options.gap_tolerance;
  if constexpr (Drive::piecewise_quadratic) {
    // Half period by half period: f is the quadratic fa + fpa w + h w^2 in w = t - a.
    // Loop over half-period indices, not times: that terminates whatever t0 is (at huge t,
    // k pi + pi may round to k pi).
    if (!(t_end >= gap.t0)) return result;  // also rejects NaN
    const long last = Drive::half_period_index(t_end);
    double a = gap.t0;
    for (long k = Drive::half_period_index(gap.t0); k <= last; ++k) {
      const DriveParabola piece = drive.half_period(k);
      a = std::max(a, piece.start);
      const double b = std::min(piece.start + half_drive_period, t_end);
      const double h = gap.p2 + gap.drive_sign * piece.c2;
      const double fa = gap.value(drive, a);
      const double fpa = gap.rate(drive, a);
      ++result.iterations;
      if (fa <= tol && detail::touching_and_not_separating(fpa, 2.0 * h)) {
        result.status = ContactStatus::contact;
        result.time = a;
        return result;
      }
      // Touching (within the tolerance) and separating: the next contact is where the gap
      // closes again.  Rounding can leave fa slightly below 0, and a slow separation from
      // there may never make the quadratic positive (no root at all): measured from 0, the
      // gap's return is still found.
      const double w = detail::entering_root(h, fpa, fa <= tol ? 0.0 : fa);
      if (a + w <= b) {
        result.status = ContactStatus::contact;
        result.time = a + w;
        return result;
      }
    }
    result.status = ContactStatus::no_contact;
    return result;
  } else {
    // Conservative advancement with the global curvature bound M >= -f''.
    const double bound = drive.max_abs_acceleration() - 2.0 * gap.p2;
    double t = gap.t0;
    for (int it = 0; it < options.max_iterations; ++it) {
      result.iterations = it + 1;
      const double f = gap.value(drive, t);
      const double fp = gap.rate(drive, t);
      if (f <= tol && detail::touching_and_not_separating(fp, gap.curvature(drive, t))) {
        result.status = ContactStatus::contact;
        result.time = t;
        return result;
      }
      const double step = detail::entering_root(-0.5 * bound, fp, f <= tol ? 0.0 : f);  // as above
      if (!(step <= t_end - t)) {  // also catches step = +inf: no contact ever
        result.status = ContactStatus::no_contact;
        return result;
      }
      const double next = t + step;
      if (next == t) {  // the step is below one ulp of t: t is the root to rounding
        result.status = ContactStatus::contact;
        result.time = t;
        return result;
      }
      t = next;
    }
    result.status = ContactStatus::iteration_limit;
    result.time = t;
    return result;
  }
}

// Run-time dispatch for code that holds a Waveform.
inline ContactResult first_plate_contact(const Waveform& drive, const PlateGap& gap,
                                         double t_end, const ContactOptions& options = {}) {
  return std::visit([&](const auto& d) { return first_plate_contact(d, gap, t_end, options); },
                    drive);
}

}  // namespace shallowbox
