#include "shallowbox/maps/soft_contact.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <array>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>

#include "shallowbox/core/units.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"

namespace shallowbox::maps {

namespace {

struct Equations {
  Waveform drive;
  double g, lid_offset, K, C;
  mutable long evaluations = 0;
  // y = (z, v, integral of v^2)
  void operator()(const std::array<double, 3>& y, std::array<double, 3>& dy, double t) const {
    ++evaluations;
    const double Z = position(drive, t), Zd = velocity(drive, t);
    double a = -g;
    const double db = Z + 0.5 - y[0];
    if (db > 0.0) a += K * db + C * (Zd - y[1]);
    const double dl = y[0] - (Z + lid_offset);
    if (dl > 0.0) a -= K * dl + C * (y[1] - Zd);
    dy = {y[1], a, y[1] * y[1]};
  }
  std::array<double, 2> gaps(const std::array<double, 3>& y, double t) const {
    const double Z = position(drive, t);
    return {Z + 0.5 - y[0], y[0] - (Z + lid_offset)};
  }
};

int cvode_rhs(double t, N_Vector y, N_Vector dy, void* data) {
  const auto& e = *static_cast<const Equations*>(data);
  std::array<double, 3> in{NV_Ith_S(y, 0), NV_Ith_S(y, 1), NV_Ith_S(y, 2)}, out{};
  e(in, out, t);
  for (int k = 0; k < 3; ++k) NV_Ith_S(dy, k) = out[k];
  return 0;
}

int cvode_roots(double t, N_Vector y, double* g, void* data) {
  const auto& e = *static_cast<const Equations*>(data);
  const auto gaps = e.gaps({NV_Ith_S(y, 0), NV_Ith_S(y, 1), NV_Ith_S(y, 2)}, t);
  g[0] = gaps[0];
  g[1] = gaps[1];
  return 0;
}

// Integrates from t0 to t1; y updated.  Returns an error message or "".
std::string integrate_cvode(const Equations& eq, std::array<double, 3>& y, double t0, double t1, const SoftContactOptions& o,
                            double max_step) {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) return "SUNContext_Create failed";
  N_Vector v = N_VNew_Serial(3, ctx);
  for (int k = 0; k < 3; ++k) NV_Ith_S(v, k) = y[k];
  void* mem = CVodeCreate(CV_ADAMS, ctx);
  SUNNonlinearSolver nls = SUNNonlinSol_FixedPoint(v, 0, ctx);
  std::string error;
  if (CVodeInit(mem, cvode_rhs, t0, v) != CV_SUCCESS || CVodeSStolerances(mem, o.relative_tolerance, o.absolute_tolerance) != CV_SUCCESS ||
      CVodeSetUserData(mem, const_cast<Equations*>(&eq)) != CV_SUCCESS || CVodeSetNonlinearSolver(mem, nls) != CV_SUCCESS ||
      CVodeRootInit(mem, 2, cvode_roots) != CV_SUCCESS || CVodeSetMaxNumSteps(mem, 10000000) != CV_SUCCESS ||
      CVodeSetMaxStep(mem, max_step) != CV_SUCCESS)
    error = "CVODE setup failed";
  double t = t0;
  while (error.empty() && t < t1) {
    const int flag = CVode(mem, t1, v, &t, CV_NORMAL);
    if (flag == CV_ROOT_RETURN) {
      // A contact starts or ends: the right-hand side jumps (the dashpot), restart there.
      if (CVodeReInit(mem, t, v) != CV_SUCCESS) error = "CVodeReInit failed";
    } else if (flag < 0) {
      error = "CVODE failed with flag " + std::to_string(flag) + " at t = " + std::to_string(t);
    }
  }
  for (int k = 0; k < 3; ++k) y[k] = NV_Ith_S(v, k);
  SUNNonlinSolFree(nls);
  CVodeFree(&mem);
  N_VDestroy(v);
  SUNContext_Free(&ctx);
  return error;
}

void integrate_odeint(const Equations& eq, std::array<double, 3>& y, double t0, double t1, const SoftContactOptions& o,
                      double max_step) {
  namespace odeint = boost::numeric::odeint;
  using State = std::array<double, 3>;
  // Steps never longer than a tenth of a contact, so that no contact is stepped over.
  auto stepper = odeint::make_controlled(o.absolute_tolerance, o.relative_tolerance, max_step,
                                         odeint::runge_kutta_dopri5<State>());
  odeint::integrate_adaptive(stepper, std::cref(eq), y, t0, t1, max_step);
}

}  // namespace

SoftContactResult soft_contact_energy(const SingleGrainModel& model, const SoftContactOptions& o) {
  SoftContactResult r;
  const auto start = std::chrono::steady_clock::now();
  if (!(o.stiffness > 0) || o.transient_periods < 0 || o.average_periods < 1) {
    r.message = "stiffness must be > 0, average_periods >= 1";
    return r;
  }
  PeriodicOrbit hard;
  bool found = false;
  for (auto& orbit : find_periodic_orbits(model, 1, o.orbit, {"bt"}))
    if (orbit.stable()) {
      hard = orbit;
      found = true;
      break;
    }
  if (!found) {
    r.message = "no stable period-1 fixed point to start from";
    return r;
  }
  const double alpha = model.wall.normal_restitution;
  const double la = std::log(alpha);
  const double zeta = alpha < 1.0 ? -la / std::sqrt(pi * pi + la * la) : 0.0;
  Equations eq{model.drive(), model.gravity, model.box_height - 0.5, o.stiffness, 2.0 * zeta * std::sqrt(o.stiffness)};
  r.contact_duration = pi / std::sqrt(o.stiffness * (1.0 - zeta * zeta));
  const double max_step = 0.1 * r.contact_duration;
  const double t0 = hard.impacts[0].time;
  std::array<double, 3> y{position(eq.drive, t0) + 0.5, hard.impacts[0].velocity, 0.0};
  const double t1 = t0 + o.transient_periods * drive_period, t2 = t1 + o.average_periods * drive_period;
  std::string error;
  if (o.integrator == SoftIntegrator::cvode) {
    error = integrate_cvode(eq, y, t0, t1, o, max_step);
    y[2] = 0.0;
    if (error.empty()) error = integrate_cvode(eq, y, t1, t2, o, max_step);
  } else {
    integrate_odeint(eq, y, t0, t1, o, max_step);
    y[2] = 0.0;
    integrate_odeint(eq, y, t1, t2, o, max_step);
  }
  r.rhs_evaluations = eq.evaluations;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!error.empty() || !std::isfinite(y[2])) {
    r.message = error.empty() ? "non-finite result" : error;
    return r;
  }
  r.vertical_energy = 0.5 * model.mass * y[2] / (t2 - t1);
  r.ok = true;
  return r;
}

}  // namespace shallowbox::maps
