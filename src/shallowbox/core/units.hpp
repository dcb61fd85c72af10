#pragma once
// Units of shallowbox (physics.md, "Units").
//
// Length: the grain diameter sigma = 1.  Mass: the light-grain mass m_L = 1.
// Time: 1/omega, with omega the angular drive frequency, so omega = 1 and one drive
// period is T = 2*pi.  Velocities are in sigma*omega, energies in m_L*(sigma*omega)^2.
// Gravity enters only through the dimensionless frequency w = omega*sqrt(sigma/g):
// g = 1/w^2 in sigma*omega^2.

#include <numbers>

namespace shallowbox {

inline constexpr double pi = std::numbers::pi;
inline constexpr double drive_period = 2.0 * pi;       // T in units of 1/omega
inline constexpr double half_drive_period = pi;        // T/2
inline constexpr double grain_radius = 0.5;            // R = sigma/2

// Gravitational acceleration in sigma*omega^2 for w = omega*sqrt(sigma/g).
constexpr double gravity_from_frequency(double dimensionless_frequency) {
  return 1.0 / (dimensionless_frequency * dimensionless_frequency);
}

}  // namespace shallowbox
