#pragma once
// Multipliers and classification of a fixed point of a two-dimensional map from its
// Jacobian M (monodromy): multipliers are M's eigenvalues.
//   stable_node:  both real, |lambda| < 1        stable_focus: complex pair, |lambda| < 1
//   saddle:       real, one inside, one outside  unstable:     outside, not a saddle
//   marginal:     none outside, one on |lambda| = 1 (within tolerance)

#include <Eigen/Core>
#include <array>
#include <complex>
#include <string>

namespace shallowbox::maps {

enum class StabilityType { stable_node, stable_focus, saddle, unstable, marginal };
std::string to_string(StabilityType t);

struct Stability {
  std::array<std::complex<double>, 2> multipliers{};
  Eigen::Matrix2cd eigenvectors = Eigen::Matrix2cd::Zero();  // column k belongs to multiplier k
  StabilityType type = StabilityType::marginal;
  bool stable = false;  // both |lambda| < 1 - tolerance
};

Stability classify(const Eigen::Matrix2d& monodromy, double marginal_tolerance = 1e-9);

}  // namespace shallowbox::maps
