#pragma once
// The speed/accuracy ladder (docs/calibration.md; `shallowbox ladder`): every tier on the same
// questions, with its wall time and its error against the question's reference tier.
// (1) The fixed-point vertical energy of one grain of a species, m_L (sigma omega)^2: closed form
// (no gravity), impact map without and with gravity (the reference), soft-contact grains
// (spring-dashpot matched to alpha) with SUNDIALS CVODE and Boost.Odeint at stiffnesses 1e4-1e6,
// one grain in the event-driven simulator.  (2) Burst regularity, mean period in T (bursts found
// with the scene's [analysis] levels): a simulator run (the reference) and the lattice model on
// that run's scene at 10^4, 10^5 and 10^6 T.
#include <cmath>
#include <string>
#include <vector>

#include "shallowbox/core/scene.hpp"

namespace shallowbox::calibration {

struct LadderRung {
  LadderRung(std::string q, std::string t, std::string name)
      : question(std::move(q)), tier(std::move(t)), answer_name(std::move(name)) {}
  std::string question, tier, answer_name;  // answer_name: the quantity and its unit
  double answer = std::nan(""), wall = 0, error = std::nan("");  // wall in s; error relative to the reference
  std::string note;
};
struct LadderReport {
  std::vector<LadderRung> rungs;
  std::string reference_note;  // the regularity question's reference
};

// `against`: a simulator run directory (empty: the lattice rungs have no error); its first `skip`
// periods are left out.  InputError when the species has no stable period-1 fixed point, or
// for a directory that is not a run.
LadderReport speed_accuracy_ladder(const Scene& scene, int species, const std::string& against = {}, long skip = 1000);

}  // namespace shallowbox::calibration
