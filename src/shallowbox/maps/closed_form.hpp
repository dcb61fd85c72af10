#pragma once
// Zero-gravity fixed points in closed form (physics.md): the fastest tier, a starting guess
// for Newton and a cross-check of it.
//
// Without gravity a bottom-lid orbit of period T is symmetric: speed u both ways, plate
// velocity +kappa u at the bottom impact (phase phi) and -kappa u at the lid half a period
// later, kappa = (1 - alpha)/(1 + alpha), and u pi = h - 2 Z(phi) (h = L_z - sigma).
//   sine:        phi = atan(2 kappa/pi) -+ acos(kappa h / (A sqrt(pi^2 + 4 kappa^2))),
//                a smooth fold at A = kappa h / sqrt(pi^2 + 4 kappa^2);
//   biparabolic: on each half period kappa (h - 2 Z)/pi = Zdot is a quadratic in phi; one
//                root in each half for A > kappa h / 4, and the two branches meet at the
//                half-period switch (phase 0) when A = kappa h / 4: a border-collision fold.
// Each orbit's vertical energy is m u^2 / 2 (constant speed), in m_L (sigma omega)^2.

#include <vector>

#include "shallowbox/maps/single_grain.hpp"

namespace shallowbox::maps {

struct ClosedFormOrbit {
  double bottom_impact_phase = 0.0;  // rad, in (-pi, pi]
  double speed = 0.0;                // u, sigma omega
  double vertical_energy = 0.0;      // m u^2 / 2
};

// Both branches where they exist (empty below the fold); gravity in `model` is ignored.
std::vector<ClosedFormOrbit> zero_gravity_fixed_points(const SingleGrainModel& model);

// The amplitude A/sigma below which no zero-gravity bottom-lid orbit exists.
double zero_gravity_fold_amplitude(WaveformKind waveform, double gap, double restitution);

// Phase reduced to (-pi, pi].
double wrap_phase(double phase);

}  // namespace shallowbox::maps
