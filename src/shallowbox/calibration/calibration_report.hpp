#pragma once
// The fit report `shallowbox calibrate` writes as DIR/calibration.json (docs/calibration.md):
// a library function, so that what a calibration reports is built once, next to the fit.

#include <string>
#include <nlohmann/json.hpp>

#include "shallowbox/calibration/lattice_calibration.hpp"

namespace shallowbox::calibration {

// The command's own inputs the report names (not in the objective or the result).
struct CalibrationRun {
  std::string scene_path;  // the scene file calibrated
  std::string method;      // as given: "bobyqa", "neldermead", "crs2", "direct"
  long skip = 0;           // periods of each run left out as asked (< 0: runs::default_skip)
};

// Status, chi2 (start and best) and degrees of freedom; each free parameter with its value,
// bounds, scale, standard error ("unbounded" when the data do not fix it) and bootstrap range;
// their correlation; per target its bursts and, for every statistic, the run's value, its
// error, the model's value, whether it was matched and its units (null where undefined); the
// options the objective ran with.  Units: times in T, energies in m_L (sigma omega)^2.
nlohmann::json calibration_report_json(const LatticeObjective& objective, const CalibrationResult& result,
                                       const CalibrationRun& run);

}  // namespace shallowbox::calibration
