#pragma once
// Calibration of the lattice model (issue 7; docs/calibration.md): its free [lattice]
// parameters are fitted to burst statistics measured on simulator runs by minimising
//   chi2(theta) = sum over runs r, statistics k of
//                 ((model_rk(theta) - target_rk) / sqrt(se_rk^2 + (floor target_rk)^2))^2,
// model_rk from `replicates` lattice runs of the run's own scene (so scene-dependent parts,
// derived from the maps tier, follow each run) pooled, with the same seeds at every theta
// (common random numbers: the objective is a deterministic function of theta).  Parameters
// are searched in the unit cube (linear or logarithmic in each bound interval) with NLopt:
// BOBYQA or Nelder-Mead (local), CRS2 or DIRECT-L (global, optionally polished by
// Nelder-Mead).  Uncertainty: Gauss-Newton covariance (J^T J)^-1 of the weighted residuals
// (central differences), and optionally a bootstrap: the targets' bursts resampled, fresh
// common random numbers, the local method restarted from the optimum.

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "shallowbox/calibration/burst_statistics.hpp"
#include "shallowbox/core/scene.hpp"

namespace shallowbox::calibration {

// A [lattice] key to fit within [lower, upper]; log_scale searches log(value).
struct FreeParameter {
  std::string key;  // without "lattice.", e.g. "recompression_rate"
  double lower = 0, upper = 1;
  bool log_scale = false;
};

// Every [lattice] key calibrate can fit (without "lattice."): real keys of the scene's
// (core's scene_keys, whose loader checks the bounds a fit is given).
const std::vector<std::string>& fittable_keys();
// The keys calibrate fits unless told otherwise, with their bounds.
std::vector<FreeParameter> default_free_parameters();
// Read / write a fittable key of LatticeSettings; InputError naming the allowed
// keys for any other.
double lattice_value(const LatticeSettings& l, const std::string& key);
void set_lattice_value(LatticeSettings& l, const std::string& key, double value);

// One simulator run to match: its scene (from the run directory) and its bursts.
struct CalibrationTarget {
  std::string name;      // the run directory
  Scene scene;
  BurstSamples samples;  // after the transient
  long skip = 0;         // periods of the run left out (the transient)
  double baseline = 0;   // median E_Hh of the run (the lattice's quiescent level is set to it)
  double detection_baseline = 0;  // what bursts of the run and of the model are measured against:
                                  // the median, or the heavy fixed point's E_v (for_scene)
  StatisticVector value{}, error{};
};
// Fills value and error from samples (bootstrap).
void finish_target(CalibrationTarget& target);

// Runs the objective's independent lattice runs (jobs 0..n-1: targets x replicates) and
// returns every job's bursts, in job order, wherever the caller is.  The default runs them
// all here with OpenMP; tools/mpi_ranks supplies one that splits them across MPI ranks.
using JobRunner = std::function<std::vector<BurstSamples>(long jobs, const std::function<BurstSamples(long)>& job)>;
std::vector<BurstSamples> run_jobs_here(long jobs, const std::function<BurstSamples(long)>& job);

struct ObjectiveOptions {
  int replicates = 4;                  // lattice runs per target and evaluation
  long periods = 0;                    // per replicate; 0: as long as the target's analysed run
  std::uint64_t seed = 1;              // replicate r uses seed + r (common random numbers)
  // The first six by default; attempt_growth when asked for (--statistics).
  std::array<bool, statistic_count> use{true, true, true, true, true, true, false};
  double relative_floor = 0.05;        // error floor, relative to the target value
  double undefined_penalty = 3.0;      // residual of a statistic the model leaves undefined
  BurstStatisticsOptions statistics;   // the same detection as the targets'
  JobRunner runner = run_jobs_here;
};

struct Evaluation {
  double chi2 = 0;
  std::vector<StatisticVector> model;  // per target
  Eigen::VectorXd residuals;           // weighted, targets x used statistics
  std::vector<long> model_bursts;      // per target, pooled over replicates
};

class LatticeObjective {
 public:
  // Throws InputError for an unknown key, bounds outside the key's range, no
  // target, or a target scene whose lattice parameters cannot be derived.
  LatticeObjective(std::vector<CalibrationTarget> targets, std::vector<FreeParameter> free, ObjectiveOptions options);
  int dimension() const { return static_cast<int>(free_.size()); }
  const std::vector<FreeParameter>& free() const { return free_; }
  const std::vector<CalibrationTarget>& targets() const { return targets_; }
  const ObjectiveOptions& options() const { return options_; }
  // Unit-cube coordinates <-> parameter values.
  std::vector<double> to_values(const std::vector<double>& u) const;
  std::vector<double> to_unit(const std::vector<double>& values) const;
  // Parallel over targets x replicates (OpenMP); the result does not depend on the threads.
  Evaluation evaluate_unit(const std::vector<double>& u) const;
  // The scene of target t with the given parameter values (and its quiescent level).
  Scene scene_with(std::size_t t, const std::vector<double>& values) const;
  // Copy with other targets (bootstrap) or another seed.
  LatticeObjective with(std::vector<CalibrationTarget> targets, std::uint64_t seed) const;

 private:
  std::vector<CalibrationTarget> targets_;
  std::vector<FreeParameter> free_;
  ObjectiveOptions options_;
};

enum class Method { bobyqa, nelder_mead, crs2, direct };
// "bobyqa", "neldermead", "crs2", "direct"; InputError otherwise.
Method method_from_string(const std::string& name);
std::string to_string(Method m);

struct CalibrationOptions {
  Method method = Method::bobyqa;
  int max_evaluations = 200;
  double relative_tolerance = 1e-3;  // on the unit-cube coordinates
  int restarts = 3;                  // of a local method from its best point (within max_evaluations)
  bool polish = true;                // a global method's result refined by Nelder-Mead
  int polish_evaluations = 80;
  double difference_step = 0.03;     // unit-cube step of the Gauss-Newton differences
  int bootstrap = 0;                 // resampled refits (0: none)
  int bootstrap_evaluations = 60;    // Nelder-Mead evaluations per refit
  std::vector<double> start;         // parameter values; empty: the first target's scene values
};

struct ParameterEstimate {
  std::string key;
  double value = 0, lower = 0, upper = 0;
  double standard_error = 0;         // Gauss-Newton; infinite when the data do not fix it
  double bootstrap_low = 0, bootstrap_high = 0;  // 16th and 84th percentiles (bootstrap > 0)
};

struct CalibrationResult {
  std::vector<ParameterEstimate> parameters;
  Evaluation best;
  double chi2_start = 0;
  int evaluations = 0, degrees_of_freedom = 0;
  std::string status, message;       // NLopt's result code and what it means
  Eigen::MatrixXd correlation;       // of the parameters (Gauss-Newton)
  int bootstrap_done = 0;
  double wall_seconds = 0;
};

// Progress callback: evaluations so far, best chi2 so far.
using CalibrationProgress = std::function<void(int, double)>;
CalibrationResult calibrate(const LatticeObjective& objective, const CalibrationOptions& options,
                            const CalibrationProgress& progress = {});

// The calibrated scene, as `shallowbox calibrate` writes it: `scene` with the free keys at
// their fitted values; quiescent_share the median over the targets of their quiet E_Hh over
// the excitation energy (unless quiescent_energy is set); `calibration` = `provenance`;
// [analysis] with the detection levels the statistics were matched with (so predictions
// measure bursts as the fit did); the expected errors unset (only a held-out validation sets
// them).  Throws SceneError if the result would not load.
Scene calibrated_scene(const Scene& scene, const LatticeObjective& objective, const CalibrationResult& result,
                       const std::string& provenance);

}  // namespace shallowbox::calibration
