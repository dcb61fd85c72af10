#pragma once
// A soft-contact grain: the maps tier's single grain with plates that push back through a
// linear spring-dashpot instead of an instantaneous impact (issue 7's speed/accuracy
// ladder).  Vertical motion only (the fixed point has none other):
//   z'' = -g + [delta_b > 0] (K delta_b + C delta_b')  -  [delta_l > 0] (K delta_l + C delta_l'),
//   delta_b = Z(t) + 1/2 - z,  delta_l = z - (Z(t) + L_z - 1/2),
// per unit mass, K = stiffness (omega^2), C = 2 zeta sqrt(K) with zeta chosen so that a
// free contact restitutes exactly alpha: alpha = exp(-pi zeta / sqrt(1 - zeta^2)).  As
// K -> infinity the contact lasts t_c = pi / sqrt(K (1 - zeta^2)) -> 0 and the orbit tends to
// the hard-sphere fixed point; the energy's error is first order in t_c, i.e. ~ K^(-1/2)
// (tested).
//
// Two integrators of the same equations: SUNDIALS CVODE (Adams, fixed-point iteration,
// root finding on delta_b and delta_l with a restart at each contact start and end, where
// the right-hand side jumps) and Boost.Odeint (Dormand-Prince 5(4) with step control,
// the jumps left to the error control).  The grain starts at the hard fixed point, runs
// `transient_periods`, then averages m v^2 / 2 over `average_periods`.
//
// Units: sigma, m_L, 1/omega.

#include <string>

#include "shallowbox/maps/periodic_orbit.hpp"
#include "shallowbox/maps/single_grain.hpp"

namespace shallowbox::maps {

enum class SoftIntegrator { cvode, odeint };

struct SoftContactOptions {
  double stiffness = 1e6;  // K, omega^2 (per unit mass)
  double relative_tolerance = 1e-10, absolute_tolerance = 1e-12;
  int transient_periods = 100, average_periods = 20;
  SoftIntegrator integrator = SoftIntegrator::cvode;
  OrbitOptions orbit;  // the hard-contact fixed point it starts from (orbit_options(scene) for a scene's)
};

struct SoftContactResult {
  bool ok = false;
  std::string message;
  double vertical_energy = 0;   // time average of m v^2 / 2, m_L (sigma omega)^2
  double contact_duration = 0;  // t_c of a free contact, 1/omega
  long rhs_evaluations = 0;
  double wall_seconds = 0;
};

// The soft grain's time-averaged vertical energy on its periodic orbit near the hard
// fixed point of `model` (found with the maps tier first; not ok if there is none).
SoftContactResult soft_contact_energy(const SingleGrainModel& model, const SoftContactOptions& options = {});

}  // namespace shallowbox::maps
