#pragma once
// Pseudo-arclength continuation of periodic orbits of the impact map, with detection and
// location of their bifurcations and of the non-smooth events impact maps have.
//
// Unknowns y = (t0, v0, p): the orbit's first bottom impact and one scene parameter p
// (ModelParameter).  F(y) = P_seq(t0, v0; p) - (t0 + 2 pi n, v0) = 0.  dF/d(t0, v0) is the
// analytic monodromy minus I; dF/dp is a central difference.  Predictor along the unit
// tangent (null vector of DF), corrector: Newton on [F; tangent . (y - y_pred)] = 0, with
// step halving on failure and growth on easy steps.
//
// Test functions, evaluated at every point; a sign change between two points is located
// by bisection on the arclength (each trial point corrected onto the branch):
//   fold            dp/ds (the tangent's p component)
//   flip            det(M + I)                 (a multiplier crosses -1)
//   neimark_sacker  det(M) - 1 with complex multipliers (|lambda| = 1; impossible for
//                   alpha < 1 since det M = alpha^(2m), kept for alpha = 1 scenes)
//   branch_point    det [DF; tangent]           (changes sign at a branch point, not at a fold)
// Non-smooth events (the prescribed-sequence map stays smooth through them; the physics
// does not):
//   grazing           the orbit stops being valid (a flight touches a plate it should miss)
//                     or an impact's relative velocity reaches 0: located, branch ends
//   border_collision  biparabolic drive: an impact crosses a half-period switch, where
//                     Zddot jumps: located, branch goes on
//   stick_slip        the stick radius mu_s (1 + alpha)|w-| / ((2/7)(1 + beta0)) reaches 0:
//                     on a fixed point slip is zero, so this happens only at mu_s = 0 or a
//                     grazing impact; located when the parameter reaches it
//
// The same engine continues any F: R^(n+1) -> R^n (continue_curve), which the
// two-parameter fold and flip curves use.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "shallowbox/maps/periodic_orbit.hpp"

namespace shallowbox::maps {

// Steps in the scaled arclength of (t0, v0, p); the defaults are the scene's ([maps]).
struct ContinuationOptions {
  double initial_step = MapsSettings{}.initial_step;
  double min_step = MapsSettings{}.min_step;
  double max_step = MapsSettings{}.max_step;
  int max_points = MapsSettings{}.max_points;
  double tolerance = 1e-11;    // corrector, on |F|
  int max_corrector_iterations = 10;
  double location_tolerance = 1e-11;  // special points: on the arclength step
  double parameter_fd_step = 1e-7;    // relative step of dF/dp
  OrbitOptions orbit;
};

enum class SpecialPointType { fold, flip, neimark_sacker, branch_point, grazing, border_collision, stick_slip };
std::string to_string(SpecialPointType t);
// The inverse of to_string ("fold" -> fold); nullopt for a name that is none of them.
std::optional<SpecialPointType> special_point_type(std::string_view name);

struct BranchPoint {
  double param = 0.0;
  PeriodicOrbit orbit;
  double arclength = 0.0;
  int special = -1;  // index into Branch::special_points, or -1
};

struct SpecialPoint {
  SpecialPointType type = SpecialPointType::fold;
  double param = 0.0;
  PeriodicOrbit orbit;
  Eigen::Vector3d tangent = Eigen::Vector3d::Zero();
  std::string label;  // in a Diagram: the type and its number in the order met (fold1, flip1, fold2, ...)
};

struct Branch {
  std::string sequence;
  int period = 1;
  std::vector<BranchPoint> points;
  std::vector<SpecialPoint> special_points;
  std::string stop_reason;  // why the branch ended
};

// Steps, most points and the orbits' Newton settings from the scene's [maps] section (its
// defaults when absent): the one place a Scene becomes ContinuationOptions.
ContinuationOptions continuation_options(const Scene& scene);

// Where a branch may go: it ends where the parameter leaves [lo, hi], and its first step is
// along the tangent whose parameter component has the sign of `direction` (+1 up, -1 down; at a
// fold, where that component vanishes, +1 and -1 are the branch's two halves).
struct BranchWindow {
  double lo = 0.0, hi = 0.0;
  double direction = 1.0;
};

// Continue `start` (a converged orbit at the model's current parameter value p0) in `window`
// until the parameter leaves it at either end (a branch may turn at a fold and come back), the
// branch ends (grazing, the parameter's allowed range), or max_points.  The form with `to`
// continues from p0 towards `to` in [p0, to].
Branch continue_orbit(const SingleGrainModel& model, const ModelParameter& param, const PeriodicOrbit& start,
                      const BranchWindow& window, const ContinuationOptions& options = {});
Branch continue_orbit(const SingleGrainModel& model, const ModelParameter& param, const PeriodicOrbit& start,
                      double to, const ContinuationOptions& options = {});

// Branch switching, in the window [lo, hi] of the diagram.  At a flip of a period-n orbit, the
// period-2n orbit that bifurcates (sequence doubled) is started off the flip along the
// multiplier's eigenvector, on the side of the flip where it exists (below a supercritical
// flip's parameter or above it, whichever the orbit is found on), and continued away from the
// flip.  At a branch point, the second branch is followed along the direction of the 2-d null
// space orthogonal to the first branch, both ways.
std::optional<Branch> switch_at_flip(const SingleGrainModel& model, const ModelParameter& param,
                                     const SpecialPoint& flip, double lo, double hi,
                                     const ContinuationOptions& options = {});
std::vector<Branch> switch_at_branch_point(const SingleGrainModel& model, const ModelParameter& param,
                                           const SpecialPoint& bp, double lo, double hi,
                                           const ContinuationOptions& options = {});

// A point to restart from (a row of continue's CSV, e.g. fold1): the orbit of `sequence` and
// `period` through `guess` (its first bottom impact) at the model's current parameter value,
// corrected onto its branch with the bordered (pseudo-arclength) corrector, which stays
// regular at a fold where Newton at fixed parameter does not; as a special point of `type`
// with the branch's tangent there, so that it can be continued, switched at, or followed in two
// parameters.  nullopt when the guess does not correct onto a branch within 1e-8 (relative) of
// the parameter value.
std::optional<SpecialPoint> special_point_at(const SingleGrainModel& model, const ModelParameter& param,
                                             const std::string& sequence, int period, const ImpactPoint& guess,
                                             SpecialPointType type, const ContinuationOptions& options = {});

// Two-parameter continuation of a fold or flip point in (param, param2): unknowns
// (t0, v0, p1, p2), equations F = 0 and det(M -+ I) = 0.  Points are (p1, p2) with the
// orbit there; the curve ends when p2 leaves [min(p2_from, p2_to), max(...)].
struct CurvePoint {
  double param = 0.0, param2 = 0.0;
  PeriodicOrbit orbit;
};
struct Curve {
  SpecialPointType type = SpecialPointType::fold;
  std::vector<CurvePoint> points;
  std::string stop_reason;
};
Curve continue_special_point(const SingleGrainModel& model, const ModelParameter& param, const ModelParameter& param2,
                             const SpecialPoint& point, double p2_from, double p2_to,
                             const ContinuationOptions& options = {});

// A bifurcation diagram, as `shallowbox continue` computes it, in the window between the
// model's current parameter value (or `from`, when given) and `to`: every orbit of `period` (of
// the given impact sequences, all if empty) found at the model's current value, each continued
// towards `to` (an orbit already on a branch found is not started again) -- or, with `restart`,
// that point's branch instead, in `direction`; with `switch_branches` also the period-doubled
// branch born at every flip and the second branch at every branch point met, on the branches
// found and on those switched to (a branch already in the diagram is not added twice; at most
// `max_branches`); with `param2`, every fold and flip continued in (param, param2) over
// [p2_from, p2_to].
enum class Direction { toward_to, up, down, both };
std::string to_string(Direction d);
struct DiagramRequest {
  int period = 1;
  std::vector<std::string> sequences;
  double to = 0.0;
  std::optional<double> from;
  std::optional<SpecialPoint> restart;
  Direction direction = Direction::toward_to;
  bool switch_branches = false;
  int max_branches = 64;
  const ModelParameter* param2 = nullptr;
  double p2_from = 0.0, p2_to = 0.0;
};
struct Diagram {
  std::vector<Branch> branches;
  std::vector<Curve> curves;
  std::vector<std::string> notes;  // e.g. branches left out at max_branches, switches that found nothing
};
Diagram bifurcation_diagram(const SingleGrainModel& model, const ModelParameter& param, const DiagramRequest& request,
                            const ContinuationOptions& options = {});

// The generic engine: follows F(y) = 0, F: R^(n+1) -> R^n, from y0 along the tangent whose
// last component has the sign of `direction`; `accept(y)` may stop it (returns false);
// `jacobian` may be empty (central differences).
struct CurveEngine {
  std::function<std::optional<Eigen::VectorXd>(const Eigen::VectorXd&)> residual;
  std::function<std::optional<Eigen::MatrixXd>(const Eigen::VectorXd&)> jacobian;
};
struct CurveStep {
  Eigen::VectorXd y, tangent;
  double arclength = 0.0;
};
std::vector<CurveStep> continue_curve(const CurveEngine& engine, const Eigen::VectorXd& y0, double direction,
                                      const std::function<bool(const CurveStep&)>& accept,
                                      const ContinuationOptions& options, std::string& stop_reason);

}  // namespace shallowbox::maps
