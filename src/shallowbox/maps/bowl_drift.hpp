#pragma once
// How fast a bowl-shaped bottom gathers a grain that sits on its vertical fixed point: the
// linear theory of the drift the bowl's tilt drives (docs/REGIME.md, "Why beta0 decides").
//
// Where the bottom's contact surface is z = Z(t) + c r^2, its slope at radius r is s = 2 c r
// and its normal n ~ (-s, 0, 1) leans towards the centre.  At each bottom impact the normal
// impulse (1 + alpha) m w_n n then pushes the grain inwards by (1 + alpha) w_n s, and the
// tangential impulse acts on the slip v_x - s w_n (core's law with spin; sticking while the
// slip is small, which it is at the fixed point).  The flat lid only acts on the slip.  Per
// period the horizontal state x = (v_x, omega_y) just after the lid impact follows the
// linear map x' = L x + s d, L the transverse monodromy (its eigenvalues are the fixed
// point's transverse multipliers) and d the tilt's drive; its steady state
// x* = s (I - L)^-1 d sets the velocities after the bottom and after the lid impact, and
// the period-mean horizontal velocity
//     vbar = (v_after_bottom t_bottom_to_lid + v_after_lid t_lid_to_bottom) / T.
// With vbar = -s u and s = 2 c r:  dr/dt = -K r,  K = 2 c u  (per 1/omega; x 2 pi per T).
//
// Why beta0 decides: the tangential law reverses the slip by -beta0 at every contact.  For
// beta0 near +1 the horizontal velocity flips sign at each plate, the grain rocks back and
// forth between bottom and lid and the two halves of the period cancel (u ~ 0: the bowl
// cannot gather); for beta0 <= 0 the slip is killed or kept, the velocity keeps its sign
// and the drift adds up.  The theory is exact to first order in s for the linear (sticking)
// law; tests/maps/bowl_drift_test.cpp holds it against a lone grain in the simulator.
//
// Units: sigma, omega; rate per drive period T.

#include <string>

#include "shallowbox/maps/periodic_orbit.hpp"

namespace shallowbox::maps {

struct BowlDrift {
  bool ok = false;
  std::string message;
  double inward_velocity_per_slope = 0;  // u: period-mean inward velocity per unit slope, sigma omega
  double after_bottom_per_slope = 0;     // steady v_x after the bottom impact per unit slope (< 0: inwards)
  double after_lid_per_slope = 0;        // ... after the lid impact
  double rate = 0;                       // K in 1/T: a grain at radius r drifts as dr/dt = -K r
  double e_folding_periods() const { return rate > 0 ? 1.0 / rate : HUGE_VAL; }
};

// For a period-1 bottom-lid orbit `fixed_point` of `model` and a bowl of curvature c
// (BoxSettings::bowl().curvature, 1/sigma).  Not ok for a smooth grain (nothing damps its
// horizontal motion: the drift has no steady state) or an orbit that is not "bt".
BowlDrift bowl_drift(const SingleGrainModel& model, const PeriodicOrbit& fixed_point, double curvature);

}  // namespace shallowbox::maps
