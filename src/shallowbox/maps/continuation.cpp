#include "shallowbox/maps/continuation.hpp"

#include <map>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "shallowbox/maps/closed_form.hpp"

namespace shallowbox::maps {

std::string to_string(SpecialPointType t) {
  switch (t) {
    case SpecialPointType::fold: return "fold";
    case SpecialPointType::flip: return "flip";
    case SpecialPointType::neimark_sacker: return "neimark_sacker";
    case SpecialPointType::branch_point: return "branch_point";
    case SpecialPointType::grazing: return "grazing";
    case SpecialPointType::border_collision: return "border_collision";
    case SpecialPointType::stick_slip: return "stick_slip";
  }
  return "?";
}

std::optional<SpecialPointType> special_point_type(std::string_view name) {
  for (auto t : {SpecialPointType::fold, SpecialPointType::flip, SpecialPointType::neimark_sacker,
                 SpecialPointType::branch_point, SpecialPointType::grazing, SpecialPointType::border_collision,
                 SpecialPointType::stick_slip})
    if (to_string(t) == name) return t;
  return std::nullopt;
}

namespace {

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();
using Eigen::MatrixXd;
using Eigen::VectorXd;

std::optional<MatrixXd> jacobian_of(const CurveEngine& e, const VectorXd& y) {
  if (e.jacobian) return e.jacobian(y);
  const auto f0 = e.residual(y);
  if (!f0) return std::nullopt;
  MatrixXd J(f0->size(), y.size());
  for (int k = 0; k < y.size(); ++k) {
    const double h = 1e-7 * std::max(1.0, std::abs(y(k)));
    VectorXd yp = y, ym = y;
    yp(k) += h;
    ym(k) -= h;
    const auto fp = e.residual(yp), fm = e.residual(ym);
    if (!fp || !fm) return std::nullopt;
    J.col(k) = (*fp - *fm) / (2.0 * h);
  }
  return J;
}

// Unit null vector of the n x (n+1) matrix J, oriented along `previous`.
VectorXd tangent_of(const MatrixXd& J, const VectorXd& previous) {
  MatrixXd A(J.rows() + 1, J.cols());
  A.topRows(J.rows()) = J;
  A.bottomRows(1) = previous.transpose();
  VectorXd rhs = VectorXd::Zero(J.rows() + 1);
  rhs(J.rows()) = 1.0;
  VectorXd t = A.fullPivLu().solve(rhs);
  if (!t.allFinite() || t.norm() == 0.0) {  // fall back on the SVD null vector
    Eigen::JacobiSVD<MatrixXd> svd(J, Eigen::ComputeFullV);
    t = svd.matrixV().col(J.cols() - 1);
  }
  t.normalize();
  if (t.dot(previous) < 0.0) t = -t;
  return t;
}

// Newton on [F(y); tangent . (y - y_pred)] = 0.
std::optional<VectorXd> correct(const CurveEngine& e, const VectorXd& y_pred, const VectorXd& tangent,
                                const ContinuationOptions& o, int* iterations = nullptr) {
  VectorXd y = y_pred;
  for (int it = 0; it <= o.max_corrector_iterations; ++it) {
    const auto f = e.residual(y);
    if (!f || !f->allFinite()) return std::nullopt;
    if (f->norm() <= o.tolerance * (1.0 + y.norm())) {
      if (iterations) *iterations = it;
      return y;
    }
    if (it == o.max_corrector_iterations) break;
    const auto J = jacobian_of(e, y);
    if (!J) return std::nullopt;
    MatrixXd A(J->rows() + 1, J->cols());
    A.topRows(J->rows()) = *J;
    A.bottomRows(1) = tangent.transpose();
    VectorXd r(J->rows() + 1);
    r.head(J->rows()) = *f;
    r(J->rows()) = tangent.dot(y - y_pred);
    const VectorXd dy = A.fullPivLu().solve(r);
    if (!dy.allFinite()) return std::nullopt;
    y -= dy;
  }
  return std::nullopt;
}

}  // namespace

std::vector<CurveStep> continue_curve(const CurveEngine& engine, const VectorXd& y0, double direction,
                                      const std::function<bool(const CurveStep&)>& accept,
                                      const ContinuationOptions& o, std::string& stop_reason) {
  std::vector<CurveStep> steps;
  const auto J0 = jacobian_of(engine, y0);
  if (!J0) {
    stop_reason = "no Jacobian at the start";
    return steps;
  }
  VectorXd guide = VectorXd::Zero(y0.size());
  guide(y0.size() - 1) = direction >= 0.0 ? 1.0 : -1.0;
  CurveStep current{y0, tangent_of(*J0, guide), 0.0};
  steps.push_back(current);
  if (!accept(current)) {
    stop_reason = "stopped at the start";
    return steps;
  }
  double h = o.initial_step;
  // A branch that creeps -- every step under 1000 x min_step for 100 points -- has met a point
  // the corrector cannot pass (a grazing impact, where the map's derivative diverges as the
  // square root of the distance): it ends there instead of spending max_points on it.
  int creeping = 0;
  while (static_cast<int>(steps.size()) < o.max_points) {
    int iterations = 0;
    const auto y = correct(engine, current.y + h * current.tangent, current.tangent, o, &iterations);
    if (!y) {
      h *= 0.5;
      if (h < o.min_step) {
        stop_reason = "corrector failed at the minimum step (the branch may end: grazing or no impact)";
        return steps;
      }
      continue;
    }
    const auto J = jacobian_of(engine, *y);
    if (!J) {
      stop_reason = "no Jacobian on the branch";
      return steps;
    }
    CurveStep next{*y, tangent_of(*J, current.tangent), current.arclength + (*y - current.y).norm()};
    steps.push_back(next);
    if (!accept(next)) return steps;
    current = next;
    creeping = h < 1e3 * o.min_step ? creeping + 1 : 0;
    if (creeping >= 100) {
      stop_reason = "the step stayed below 1000 x min_step for 100 points (a singular point, e.g. a grazing impact, "
                    "where the map's derivative diverges)";
      return steps;
    }
    if (iterations <= 3) h = std::min(o.max_step, 1.5 * h);
  }
  stop_reason = "max_points reached";
  return steps;
}

namespace {

// The orbit problem in y = (t0, v0, p).
struct OrbitProblem {
  SingleGrainModel model;
  const ModelParameter* param;
  std::string sequence;
  int period;
  ContinuationOptions options;

  SingleGrainModel at(double p) const {
    SingleGrainModel m = model;
    param->set(m, p);
    return m;
  }
  // Evaluated a little past the parameter's range too, so that continuation can step over
  // a range end (mu_s = 0, alpha = 1) and then solve exactly on it.
  std::optional<OrbitResidual> residual(const VectorXd& y) const {
    const auto [lo, hi] = param->range();
    const double margin = 0.05 * (std::isfinite(hi - lo) ? hi - lo : 1.0);
    if (!(y(2) >= lo - margin && y(2) <= hi + margin)) return std::nullopt;
    return orbit_residual(at(y(2)), sequence, period, {y(0), y(1), Plate::bottom}, options.orbit.flight);
  }
  CurveEngine engine() const {
    CurveEngine e;
    e.residual = [this](const VectorXd& y) -> std::optional<VectorXd> {
      const auto r = residual(y);
      if (!r) return std::nullopt;
      return VectorXd(r->residual);
    };
    e.jacobian = [this](const VectorXd& y) -> std::optional<MatrixXd> {
      const auto r = residual(y);
      if (!r) return std::nullopt;
      const double h = options.parameter_fd_step * std::max(1e-3, std::abs(y(2)));
      VectorXd yp = y, ym = y;
      yp(2) += h;
      ym(2) -= h;
      const auto rp = residual(yp), rm = residual(ym);
      MatrixXd J(2, 3);
      J.leftCols(2) = r->monodromy - Eigen::Matrix2d::Identity();
      if (rp && rm) J.col(2) = (rp->residual - rm->residual) / (2.0 * h);
      else if (rp) J.col(2) = (rp->residual - r->residual) / h;  // one-sided at the range's edge
      else if (rm) J.col(2) = (r->residual - rm->residual) / h;
      else return std::nullopt;
      return J;
    };
    return e;
  }
  // The orbit at a corrected point, judged converged at the corrector's tolerance.
  PeriodicOrbit orbit(const VectorXd& y) const {
    OrbitOptions o = options.orbit;
    o.tolerance = std::max(o.tolerance, 10.0 * options.tolerance);
    return evaluate_orbit(at(y(2)), sequence, period, {y(0), y(1), Plate::bottom}, o);
  }
};

// Test functions of one point (NaN: not defined there).
struct Tests {
  double fold = nan_value, flip = nan_value, neimark_sacker = nan_value, branch_point = nan_value;
  bool valid = false;
  std::vector<long> half_periods;  // biparabolic: half period index of each impact
  double stick_radius = nan_value;
};

Tests tests_at(const OrbitProblem& pb, const CurveEngine& e, const CurveStep& s, const PeriodicOrbit& o) {
  Tests t;
  t.fold = s.tangent(2);
  const Eigen::Matrix2d& M = o.monodromy;
  t.flip = (M + Eigen::Matrix2d::Identity()).determinant();
  const double tr = M.trace(), det = M.determinant();
  if (tr * tr < 4.0 * det) t.neimark_sacker = det - 1.0;
  if (const auto J = jacobian_of(e, s.y)) {
    Eigen::Matrix3d A;
    A.topRows(2) = *J;
    A.row(2) = s.tangent.transpose();
    t.branch_point = A.determinant();
  }
  t.valid = o.status == OrbitStatus::converged;  // no plate crossed, no grazing impact
  if (pb.model.waveform == WaveformKind::biparabolic)
    for (const auto& p : o.impacts) t.half_periods.push_back(BiparabolicDrive::half_period_index(p.time));
  t.stick_radius = std::isfinite(o.stick_radius) ? o.stick_radius : nan_value;
  return t;
}

bool sign_change(double a, double b) { return std::isfinite(a) && std::isfinite(b) && (a < 0.0) != (b < 0.0); }

}  // namespace

Branch continue_orbit(const SingleGrainModel& model, const ModelParameter& param, const PeriodicOrbit& start, double to,
                      const ContinuationOptions& options) {
  const double p0 = param.get(model);
  return continue_orbit(model, param, start, BranchWindow{std::min(p0, to), std::max(p0, to), to >= p0 ? 1.0 : -1.0},
                        options);
}

Branch continue_orbit(const SingleGrainModel& model, const ModelParameter& param, const PeriodicOrbit& start,
                      const BranchWindow& window, const ContinuationOptions& options) {
  Branch branch;
  branch.sequence = start.sequence;
  branch.period = start.period;
  if (start.status != OrbitStatus::converged || start.impacts.empty()) {
    branch.stop_reason = "the starting orbit is not a converged orbit";
    return branch;
  }
  OrbitProblem pb{model, &param, start.sequence, start.period, options};
  const CurveEngine engine = pb.engine();
  const double p0 = param.get(model);
  const VectorXd y0 = Eigen::Vector3d(start.impacts[0].time, start.impacts[0].velocity, p0);

  std::optional<CurveStep> prev;
  std::optional<Tests> prev_tests;
  auto add_point = [&](const CurveStep& s, const PeriodicOrbit& o) {
    branch.points.push_back({s.y(2), o, s.arclength, -1});
  };
  auto add_special = [&](SpecialPointType type, const CurveStep& s, const PeriodicOrbit& o) {
    branch.special_points.push_back({type, s.y(2), o, s.tangent, {}});
    branch.points.push_back({s.y(2), o, s.arclength, static_cast<int>(branch.special_points.size()) - 1});
  };
  // The point at arclength fraction `frac` of the step prev -> next, corrected onto the branch.
  auto point_between = [&](const CurveStep& a, double step, double frac) -> std::optional<CurveStep> {
    const auto y = correct(engine, a.y + frac * step * a.tangent, a.tangent, options);
    if (!y) return std::nullopt;
    const auto J = jacobian_of(engine, *y);
    if (!J) return std::nullopt;
    return CurveStep{*y, tangent_of(*J, a.tangent), a.arclength + frac * step};
  };
  // Bisection on the step for the sign change of `f` (or a change of a discrete quantity).
  auto locate = [&](const CurveStep& a, const CurveStep& b, const std::function<double(const CurveStep&)>& f)
      -> std::optional<CurveStep> {
    const double step = a.tangent.dot(b.y - a.y);
    double lo = 0.0, hi = 1.0;
    const bool neg_lo = f(a) < 0.0;
    std::optional<CurveStep> best = b;
    for (int it = 0; it < 200 && (hi - lo) * std::abs(step) > options.location_tolerance; ++it) {
      const double mid = 0.5 * (lo + hi);
      const auto m = point_between(a, step, mid);
      if (!m) break;
      const double v = f(*m);
      if (!std::isfinite(v)) break;
      if ((v < 0.0) == neg_lo) lo = mid;
      else {
        hi = mid;
        best = m;
      }
    }
    return best;
  };
  auto orbit_of = [&](const CurveStep& s) { return pb.orbit(s.y); };

  bool done = false;
  auto accept = [&](const CurveStep& s) -> bool {
    PeriodicOrbit o = orbit_of(s);
    const Tests t = tests_at(pb, engine, s, o);
    if (!prev) {
      add_point(s, o);
      prev = s;
      prev_tests = t;
      return true;
    }
    const CurveStep& a = *prev;
    const Tests& ta = *prev_tests;
    // Leaving the window at either end (the branch may turn at a fold and come back): finish
    // exactly at that end and stop.
    const double lo = std::max(window.lo, param.range().first);
    const double hi = std::min(window.hi, param.range().second);
    const double end_value = s.y(2) > hi ? hi : lo;
    const bool passed = (s.y(2) > hi || s.y(2) < lo) && a.y(2) != s.y(2);
    // Smooth bifurcations, in the order they occur along the step.
    struct Found { SpecialPointType type; CurveStep at; };
    std::vector<Found> found;
    auto check = [&](SpecialPointType type, double va, double vb, const std::function<double(const CurveStep&)>& f) {
      if (sign_change(va, vb))
        if (auto p = locate(a, s, f)) found.push_back({type, *p});
    };
    check(SpecialPointType::fold, ta.fold, t.fold, [](const CurveStep& c) { return c.tangent(2); });
    check(SpecialPointType::flip, ta.flip, t.flip, [&](const CurveStep& c) {
      const auto r = pb.residual(c.y);
      return r ? (r->monodromy + Eigen::Matrix2d::Identity()).determinant() : nan_value;
    });
    check(SpecialPointType::neimark_sacker, ta.neimark_sacker, t.neimark_sacker, [&](const CurveStep& c) {
      const auto r = pb.residual(c.y);
      return r ? r->monodromy.determinant() - 1.0 : nan_value;
    });
    check(SpecialPointType::branch_point, ta.branch_point, t.branch_point, [&](const CurveStep& c) {
      const auto J = jacobian_of(engine, c.y);
      if (!J) return nan_value;
      Eigen::Matrix3d A;
      A.topRows(2) = *J;
      A.row(2) = c.tangent.transpose();
      return A.determinant();
    });
    if (ta.half_periods != t.half_periods && !ta.half_periods.empty() && ta.half_periods.size() == t.half_periods.size()) {
      // Located on the impact whose half period changed: distance to that switch.
      std::size_t k = 0;
      while (ta.half_periods[k] == t.half_periods[k]) ++k;
      const double sw = static_cast<double>(std::max(ta.half_periods[k], t.half_periods[k])) * pi;
      auto dist = [&, k, sw](const CurveStep& c) {
        const PeriodicOrbit oc = orbit_of(c);
        return k < oc.impacts.size() ? oc.impacts[k].time - sw : nan_value;
      };
      if (auto p = locate(a, s, dist)) found.push_back({SpecialPointType::border_collision, *p});
    }
    if (std::isfinite(ta.stick_radius) && ta.stick_radius > 0.0 && std::isfinite(t.stick_radius) && t.stick_radius <= 0.0)
      found.push_back({SpecialPointType::stick_slip, s});
    std::sort(found.begin(), found.end(), [](const Found& x, const Found& y) { return x.at.arclength < y.at.arclength; });
    // Grazing (the orbit stops being valid) ends the branch at the located point.
    std::optional<CurveStep> graze;
    if (ta.valid && !t.valid) {
      graze = locate(a, s, [&](const CurveStep& c) { return orbit_of(c).status == OrbitStatus::converged ? -1.0 : 1.0; });
    }
    for (const Found& f : found) {
      // A bifurcation at the start itself (a restart from a fold or flip) is the start, not one met.
      if (f.at.arclength <= 1e3 * options.location_tolerance) continue;
      if (graze && f.at.arclength > graze->arclength) break;
      if (passed && (f.at.y(2) - end_value) * (a.y(2) - end_value) < 0.0) break;
      add_special(f.type, f.at, orbit_of(f.at));
    }
    if (graze) {
      // The last valid point before the graze: step back onto the valid side.
      add_special(SpecialPointType::grazing, *graze, orbit_of(*graze));
      branch.stop_reason = "grazing: the orbit stops being valid";
      done = true;
      return false;
    }
    if (passed) {
      // Solve at exactly p = end_value: the corrector with the constraint y(2) = end_value.
      const double frac = (end_value - a.y(2)) / (s.y(2) - a.y(2));
      VectorXd guess = a.y + frac * (s.y - a.y);
      guess(2) = end_value;
      if (const auto y = correct(engine, guess, Eigen::Vector3d(0.0, 0.0, 1.0), options)) {
        const auto J = jacobian_of(engine, *y);
        const CurveStep end{*y, J ? tangent_of(*J, a.tangent) : a.tangent, a.arclength + (*y - a.y).norm()};
        const PeriodicOrbit oe = orbit_of(end);
        const Tests te = tests_at(pb, engine, end, oe);
        if (std::isfinite(ta.stick_radius) && ta.stick_radius > 0.0 && te.stick_radius == 0.0)
          add_special(SpecialPointType::stick_slip, end, oe);
        else
          add_point(end, oe);
      }
      branch.stop_reason = "reached the end of the range";
      done = true;
      return false;
    }
    add_point(s, o);
    prev = s;
    prev_tests = t;
    return true;
  };
  std::string reason;
  continue_curve(engine, y0, window.direction, accept, options, reason);
  if (!done) branch.stop_reason = reason;
  return branch;
}

std::optional<Branch> switch_at_flip(const SingleGrainModel& model, const ModelParameter& param, const SpecialPoint& flip,
                                     double lo, double hi, const ContinuationOptions& options) {
  const PeriodicOrbit& o = flip.orbit;
  if (o.impacts.empty()) return std::nullopt;
  int k = std::abs(o.vertical.multipliers[0] + 1.0) < std::abs(o.vertical.multipliers[1] + 1.0) ? 0 : 1;
  const Eigen::Vector2d e = o.vertical.eigenvectors.col(k).real().normalized();
  const std::string doubled = o.sequence + o.sequence;
  // The doubled orbit exists on one side of the flip: try both, and continue it away from the
  // flip (towards the flip it only merges into the period-n orbit, doubled).
  for (double dp : {1e-5, 1e-4, 1e-3})
    for (double side : {1.0, -1.0}) {
      SingleGrainModel m = model;
      const double p = flip.param + side * dp * std::max(1e-2, std::abs(flip.param));
      if (!param.allowed(p) || p < lo || p > hi) continue;
      param.set(m, p);
      for (double eps : {1e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1})
        for (double sign : {1.0, -1.0}) {
          const ImpactPoint guess{o.impacts[0].time + sign * eps * e(0), o.impacts[0].velocity + sign * eps * e(1),
                                  Plate::bottom};
          PeriodicOrbit d = find_periodic_orbit(m, doubled, 2 * o.period, guess, options.orbit);
          if (d.status != OrbitStatus::converged) continue;
          // Not the period-n orbit again: its second bottom impact differs from its first.
          const ImpactPoint& half = d.impacts[o.sequence.size()];
          if (std::abs(wrap_phase(half.time - d.impacts[0].time)) < 1e-6 && std::abs(half.velocity - d.impacts[0].velocity) < 1e-6)
            continue;
          return continue_orbit(m, param, d, BranchWindow{lo, hi, side}, options);
        }
    }
  return std::nullopt;
}

std::vector<Branch> switch_at_branch_point(const SingleGrainModel& model, const ModelParameter& param,
                                           const SpecialPoint& bp, double lo, double hi,
                                           const ContinuationOptions& options) {
  std::vector<Branch> out;
  if (bp.orbit.impacts.empty()) return out;
  OrbitProblem pb{model, &param, bp.orbit.sequence, bp.orbit.period, options};
  const CurveEngine engine = pb.engine();
  const VectorXd y = Eigen::Vector3d(bp.orbit.impacts[0].time, bp.orbit.impacts[0].velocity, bp.param);
  const auto J = jacobian_of(engine, y);
  if (!J) return out;
  Eigen::JacobiSVD<MatrixXd> svd(*J, Eigen::ComputeFullV);
  // The null space is spanned by V's last two columns; take the direction orthogonal to
  // the branch we came along.
  VectorXd d = svd.matrixV().col(1);
  const VectorXd d2 = svd.matrixV().col(2);
  if (std::abs(d2.dot(bp.tangent)) < std::abs(d.dot(bp.tangent))) d = d2;
  d -= d.dot(bp.tangent) * bp.tangent;
  if (d.norm() < 1e-12) return out;
  d.normalize();
  for (double way : {1.0, -1.0})
    for (double h : {1e-3, 3e-3, 1e-2}) {
      const VectorXd dir = way * d;
      const auto y1 = correct(engine, y + h * dir, dir, options);
      if (!y1 || (*y1)(2) < lo || (*y1)(2) > hi) continue;
      SingleGrainModel m = model;
      param.set(m, (*y1)(2));
      PeriodicOrbit start = pb.orbit(*y1);
      if (start.status != OrbitStatus::converged) continue;
      // Away from the branch point: the parameter moves as the direction does (or, where the
      // second branch is vertical in the parameter, either way).
      out.push_back(continue_orbit(m, param, start, BranchWindow{lo, hi, dir(2) >= 0.0 ? 1.0 : -1.0}, options));
      break;
    }
  return out;
}

std::optional<SpecialPoint> special_point_at(const SingleGrainModel& model, const ModelParameter& param,
                                             const std::string& sequence, int period, const ImpactPoint& guess,
                                             SpecialPointType type, const ContinuationOptions& options) {
  OrbitProblem pb{model, &param, sequence, period, options};
  const CurveEngine engine = pb.engine();
  const double p = param.get(model);
  const VectorXd y0 = Eigen::Vector3d(guess.time, guess.velocity, p);
  const auto J0 = jacobian_of(engine, y0);
  if (!J0) return std::nullopt;
  const VectorXd t0 = tangent_of(*J0, Eigen::Vector3d(0.0, 0.0, 1.0));
  const auto y = correct(engine, y0, t0, options);
  if (!y || std::abs((*y)(2) - p) > 1e-8 * std::max(1.0, std::abs(p))) return std::nullopt;
  SpecialPoint s;
  s.type = type;
  s.param = (*y)(2);
  s.orbit = pb.orbit(*y);
  if (s.orbit.status != OrbitStatus::converged) return std::nullopt;
  if (const auto J = jacobian_of(engine, *y)) s.tangent = tangent_of(*J, t0);
  return s;
}

Curve continue_special_point(const SingleGrainModel& model, const ModelParameter& param, const ModelParameter& param2,
                             const SpecialPoint& point, double p2_from, double p2_to, const ContinuationOptions& options) {
  Curve curve;
  curve.type = point.type;
  if (point.type != SpecialPointType::fold && point.type != SpecialPointType::flip) {
    curve.stop_reason = "only fold and flip points are continued in two parameters";
    return curve;
  }
  const double sign = point.type == SpecialPointType::fold ? -1.0 : 1.0;  // det(M - I) or det(M + I)
  const std::string seq = point.orbit.sequence;
  const int period = point.orbit.period;
  auto model_at = [&](double p1, double p2) {
    SingleGrainModel m = model;
    param.set(m, p1);
    param2.set(m, p2);
    return m;
  };
  CurveEngine e;
  e.residual = [&](const VectorXd& y) -> std::optional<VectorXd> {
    if (!param.allowed(y(2)) || !param2.allowed(y(3))) return std::nullopt;
    const auto r = orbit_residual(model_at(y(2), y(3)), seq, period, {y(0), y(1), Plate::bottom}, options.orbit.flight);
    if (!r) return std::nullopt;
    VectorXd f(3);
    f.head(2) = r->residual;
    f(2) = (r->monodromy + sign * Eigen::Matrix2d::Identity()).determinant();
    return f;
  };
  const double p2_start = param2.get(model);
  VectorXd y0(4);
  y0 << point.orbit.impacts[0].time, point.orbit.impacts[0].velocity, point.param, p2_start;
  // Refine the start onto the augmented system (the located point solves it to the location tolerance).
  if (auto y = correct(e, y0, Eigen::Vector4d(0, 0, 0, 1), options)) y0 = *y;
  const double lo = std::min(p2_from, p2_to), hi = std::max(p2_from, p2_to);
  auto accept = [&](const CurveStep& s) {
    if (s.y(3) < lo || s.y(3) > hi) {
      curve.stop_reason = "reached the end of the second parameter's range";
      return false;
    }
    OrbitOptions oo = options.orbit;
    oo.tolerance = std::max(oo.tolerance, 10.0 * options.tolerance);  // points are corrected to this
    const PeriodicOrbit o = evaluate_orbit(model_at(s.y(2), s.y(3)), seq, period, {s.y(0), s.y(1), Plate::bottom}, oo);
    if (o.status != OrbitStatus::converged) {
      curve.stop_reason = "the orbit stops being valid (" + o.message + ")";
      return false;
    }
    curve.points.push_back({s.y(2), s.y(3), o});
    return true;
  };
  std::string reason;
  for (double direction : {1.0, -1.0}) {  // both ways from the start, so the curve spans the range
    if ((direction > 0 && p2_start >= hi) || (direction < 0 && p2_start <= lo)) continue;
    std::vector<CurvePoint> before = std::move(curve.points);
    curve.points.clear();
    continue_curve(e, y0, direction, accept, options, reason);
    if (direction < 0) {
      std::reverse(curve.points.begin(), curve.points.end());
      curve.points.insert(curve.points.end(), before.begin() + (before.empty() ? 0 : 1), before.end());
    }
  }
  if (curve.stop_reason.empty()) curve.stop_reason = reason;
  return curve;
}

namespace {
bool on_branch(const Branch& b, double p, const PeriodicOrbit& o) {
  for (const auto& pt : b.points)
    if (std::abs(pt.param - p) < 1e-9 && std::abs(wrap_phase(pt.orbit.impacts[0].time - o.impacts[0].time)) < 1e-6 &&
        std::abs(pt.orbit.impacts[0].velocity - o.impacts[0].velocity) < 1e-6)
      return true;
  return false;
}
}  // namespace

std::string to_string(Direction d) {
  switch (d) {
    case Direction::toward_to: return "toward_to";
    case Direction::up: return "up";
    case Direction::down: return "down";
    case Direction::both: return "both";
  }
  return "?";
}

namespace {

// Whether `b` is (a stretch of) `known`: same sequence and period, and each of b's points lies on
// known's polyline in (t0, v0) at its parameter value, up to a tolerance that allows for the
// polyline's chords.  An orbit of period 2n and the same orbit started at its second bottom
// impact are one orbit: every bottom impact of b's point is tried.
bool same_branch(const Branch& b, const Branch& known) {
  if (b.sequence.size() != known.sequence.size() || b.period != known.period || b.points.empty() || known.points.size() < 2)
    return false;
  auto lies_on = [&](const BranchPoint& q) {
    for (std::size_t i = 0; i + 1 < known.points.size(); ++i) {
      const BranchPoint &u = known.points[i], &w = known.points[i + 1];
      const double lo = std::min(u.param, w.param), hi = std::max(u.param, w.param);
      const double slack = 1e-9 * std::max(1.0, std::abs(q.param));
      if (q.param < lo - slack || q.param > hi + slack) continue;
      const double f = hi > lo ? (q.param - u.param) / (w.param - u.param) : 0.0;
      const double t = u.orbit.impacts[0].time + f * wrap_phase(w.orbit.impacts[0].time - u.orbit.impacts[0].time);
      const double v = u.orbit.impacts[0].velocity + f * (w.orbit.impacts[0].velocity - u.orbit.impacts[0].velocity);
      const double chord = std::hypot(wrap_phase(w.orbit.impacts[0].time - u.orbit.impacts[0].time),
                                      w.orbit.impacts[0].velocity - u.orbit.impacts[0].velocity);
      const double tol = 1e-6 + 0.05 * chord;
      for (std::size_t k = 0; k < q.orbit.impacts.size(); ++k) {
        if (q.orbit.impacts[k].plate != Plate::bottom) continue;
        if (std::hypot(wrap_phase(q.orbit.impacts[k].time - t), q.orbit.impacts[k].velocity - v) < tol) return true;
      }
    }
    return false;
  };
  // Three interior points (a switched branch that is a known one retraced lies on it all along;
  // one that only touches it at a bifurcation, where both have kinks, does not).
  const std::size_t n = b.points.size();
  for (std::size_t i : {n / 4, n / 2, (3 * n) / 4})
    if (!lies_on(b.points[i])) return false;
  return true;
}

// A branch of at most two points at one parameter value: it left the window at its start.
bool left_at_start(const Branch& b) {
  return b.points.size() <= 2 && (b.points.size() < 2 || b.points.front().param == b.points.back().param);
}

}  // namespace

Diagram bifurcation_diagram(const SingleGrainModel& model, const ModelParameter& param, const DiagramRequest& request,
                            const ContinuationOptions& options) {
  Diagram d;
  const double start = param.get(model);
  const double from = request.from.value_or(start);
  const double lo = std::min(from, request.to), hi = std::max(from, request.to);
  std::vector<double> ways;
  switch (request.direction) {
    case Direction::toward_to: ways = {request.to >= start ? 1.0 : -1.0}; break;
    case Direction::up: ways = {1.0}; break;
    case Direction::down: ways = {-1.0}; break;
    case Direction::both: ways = {1.0, -1.0}; break;
  }
  auto add = [&](Branch b) {
    if (left_at_start(b)) {
      if (request.direction != Direction::both)  // both: the other way went in
        d.notes.push_back("a branch (" + b.sequence + ", period " + std::to_string(b.period) +
                        ") left the window at its start: direction " + to_string(request.direction));
      return false;
    }
    for (const auto& known : d.branches)
      if (same_branch(b, known)) return false;
    if (static_cast<int>(d.branches.size()) >= request.max_branches) {
      d.notes.push_back("a branch (" + b.sequence + ", period " + std::to_string(b.period) + ") left out: at most " +
                        std::to_string(request.max_branches) + " branches");
      return false;
    }
    d.branches.push_back(std::move(b));
    return true;
  };
  if (request.restart) {
    SingleGrainModel m = model;
    param.set(m, request.restart->param);
    for (double way : ways) add(continue_orbit(m, param, request.restart->orbit, BranchWindow{lo, hi, way}, options));
  } else {
    for (const auto& o : find_periodic_orbits(model, request.period, options.orbit, request.sequences)) {
      bool known = false;
      for (const auto& b : d.branches) known = known || on_branch(b, start, o);
      if (known) continue;
      for (double way : ways) add(continue_orbit(model, param, o, BranchWindow{lo, hi, way}, options));
    }
  }
  if (request.switch_branches) {
    // Every flip and branch point met, on the branches switched to as well (a period-doubling
    // cascade is followed until max_branches); a restart at a flip or branch point switches there.
    auto switch_at = [&](const SpecialPoint& s, const std::string& where) {
      if (s.type == SpecialPointType::flip) {
        if (auto b = switch_at_flip(model, param, s, lo, hi, options)) add(std::move(*b));
        else d.notes.push_back(where + ": no period-doubled orbit found next to it");
      }
      if (s.type == SpecialPointType::branch_point)
        for (auto& b : switch_at_branch_point(model, param, s, lo, hi, options)) add(std::move(b));
    };
    if (request.restart) switch_at(*request.restart, "the restart point");
    for (std::size_t k = 0; k < d.branches.size(); ++k)
      for (const auto& s : std::vector<SpecialPoint>(d.branches[k].special_points))
        switch_at(s, "a " + to_string(s.type) + " of branch " + std::to_string(k) + " at " + std::to_string(s.param));
  }
  // Labels: each type numbered from 1 over the diagram's branches, in the order met.
  std::map<std::string, int> count;
  for (auto& b : d.branches)
    for (auto& s : b.special_points) s.label = to_string(s.type) + std::to_string(++count[to_string(s.type)]);
  if (request.param2) {
    std::vector<SpecialPoint> points;
    if (request.restart) points.push_back(*request.restart);
    for (const auto& b : d.branches)
      for (const auto& s : b.special_points) points.push_back(s);
    for (const auto& s : points)
      if (s.type == SpecialPointType::fold || s.type == SpecialPointType::flip) {
        SingleGrainModel m = model;
        param.set(m, s.param);
        d.curves.push_back(continue_special_point(m, param, *request.param2, s, request.p2_from, request.p2_to, options));
      }
  }
  return d;
}

ContinuationOptions continuation_options(const Scene& scene) {
  const MapsSettings m = scene.maps.value_or(MapsSettings{});
  ContinuationOptions o;
  o.initial_step = m.initial_step;
  o.min_step = m.min_step;
  o.max_step = m.max_step;
  o.max_points = m.max_points;
  o.orbit = orbit_options(scene);
  return o;
}

}  // namespace shallowbox::maps
