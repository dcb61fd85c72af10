#include "shallowbox/maps/stability.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace shallowbox::maps {

std::string to_string(StabilityType t) {
  switch (t) {
    case StabilityType::stable_node: return "stable_node";
    case StabilityType::stable_focus: return "stable_focus";
    case StabilityType::saddle: return "saddle";
    case StabilityType::unstable: return "unstable";
    case StabilityType::marginal: return "marginal";
  }
  return "?";
}

Stability classify(const Eigen::Matrix2d& M, double tol) {
  Stability s;
  Eigen::EigenSolver<Eigen::Matrix2d> es(M);
  const auto values = es.eigenvalues();
  s.eigenvectors = es.eigenvectors();
  s.multipliers = {values(0), values(1)};
  const double m0 = std::abs(values(0)), m1 = std::abs(values(1));
  const bool complex_pair = std::abs(values(0).imag()) > 0.0;
  const int outside = (m0 > 1.0 + tol) + (m1 > 1.0 + tol);
  const int on_circle = (std::abs(m0 - 1.0) <= tol) + (std::abs(m1 - 1.0) <= tol);
  if (outside == 1 && !complex_pair && on_circle == 0) s.type = StabilityType::saddle;
  else if (outside > 0) s.type = StabilityType::unstable;
  else if (on_circle > 0) s.type = StabilityType::marginal;
  else s.type = complex_pair ? StabilityType::stable_focus : StabilityType::stable_node;
  s.stable = s.type == StabilityType::stable_node || s.type == StabilityType::stable_focus;
  return s;
}

}  // namespace shallowbox::maps
