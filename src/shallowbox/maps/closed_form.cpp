#include "shallowbox/maps/closed_form.hpp"

#include <cmath>
#include <gsl/gsl_poly.h>

namespace shallowbox::maps {

double wrap_phase(double phase) {
  double p = std::remainder(phase, 2.0 * pi);  // in [-pi, pi]
  if (p <= -pi) p += 2.0 * pi;
  return p;
}

double zero_gravity_fold_amplitude(WaveformKind waveform, double gap, double restitution) {
  const double kappa = (1.0 - restitution) / (1.0 + restitution);
  if (waveform == WaveformKind::sine) return kappa * gap / std::sqrt(pi * pi + 4.0 * kappa * kappa);
  return kappa * gap / 4.0;
}

std::vector<ClosedFormOrbit> zero_gravity_fixed_points(const SingleGrainModel& m) {
  std::vector<ClosedFormOrbit> out;
  const double alpha = m.wall.normal_restitution, A = m.amplitude, h = m.gap();
  const double kappa = (1.0 - alpha) / (1.0 + alpha);
  auto add = [&](double phase, double Z) {
    const double u = (h - 2.0 * Z) / pi;
    if (u > 0.0) out.push_back({wrap_phase(phase), u, 0.5 * m.mass * u * u});
  };
  if (m.waveform == WaveformKind::sine) {
    const double c = kappa * h / (A * std::sqrt(pi * pi + 4.0 * kappa * kappa));
    if (c > 1.0) return out;
    const double delta = std::atan(2.0 * kappa / pi), spread = std::acos(c);
    for (double phase : {delta - spread, delta + spread}) add(phase, A * std::sin(phase));
    return out;
  }
  // Biparabolic, x = phase/pi in a half period: first half Z = A(4x - 4x^2), second half
  // Z = -A(4x' - 4x'^2) with x' = phase/pi - 1.
  double r[2];
  if (A < kappa * h / 4.0) return out;
  const int n_second = gsl_poly_solve_quadratic(8.0 * kappa * A, 8.0 * A * (1.0 - kappa), -(kappa * h + 4.0 * A), &r[0], &r[1]);
  for (int k = 0; k < n_second; ++k)
    if (r[k] >= 0.0 && r[k] < 1.0) add(pi * (1.0 + r[k]), -A * (4.0 * r[k] - 4.0 * r[k] * r[k]));
  const int n_first = gsl_poly_solve_quadratic(8.0 * kappa * A, 8.0 * A * (1.0 - kappa), kappa * h - 4.0 * A, &r[0], &r[1]);
  for (int k = 0; k < n_first; ++k)
    if (r[k] >= 0.0 && r[k] < 1.0) add(pi * r[k], A * (4.0 * r[k] - 4.0 * r[k] * r[k]));
  return out;
}

}  // namespace shallowbox::maps
