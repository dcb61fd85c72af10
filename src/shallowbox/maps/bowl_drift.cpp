#include "shallowbox/maps/bowl_drift.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace shallowbox::maps {

BowlDrift bowl_drift(const SingleGrainModel& model, const PeriodicOrbit& fp, double curvature) {
  BowlDrift d;
  if (fp.sequence != "bt" || fp.period != 1 || fp.impacts.size() != 2) {
    d.message = "needs a period-1 bottom-lid orbit";
    return d;
  }
  if (model.wall.smooth()) {
    d.message = "smooth grain: nothing damps its horizontal motion, a bowl's drift has no steady state";
    return d;
  }
  // The orbit's two flights: bottom -> lid (pre-impact velocity at the lid), lid -> bottom.
  const Flight up = next_impact(model, fp.impacts[0], Plate::lid), down = next_impact(model, up.next, Plate::bottom);
  if (up.status != FlightStatus::ok || down.status != FlightStatus::ok) {
    d.message = "the orbit's flights could not be followed";
    return d;
  }
  const Waveform drive = model.drive();
  const double t_bottom = fp.impacts[0].time, t_lid = up.next.time;
  const Vec3 bottom_wall(0.0, 0.0, velocity(drive, t_bottom)), lid_wall(0.0, 0.0, velocity(drive, t_lid));
  // A slope small enough that every impact sticks (the slips it causes are ~ s w_n).
  const double wn = std::abs(down.relative_impact_velocity);
  const double s = 1e-3 * std::min(1.0, fp.stick_radius / std::max(wn, 1e-12));
  const Vec3 tilted = Vec3(-s, 0.0, 1.0).normalized(), lid_normal(0.0, 0.0, -1.0);
  // One period of the horizontal state (v_x, omega_y) just after the lid impact, with the
  // velocity after the bottom impact on the way.
  auto period = [&](const Eigen::Vector2d& x, double slope_on, double* after_bottom) {
    GrainMotion g{Vec3(x(0), 0.0, down.pre_impact_velocity), Vec3(0.0, x(1), 0.0)};
    collide_with_wall(model.wall, model.mass, g, bottom_wall, slope_on > 0 ? tilted : Vec3(0.0, 0.0, 1.0));
    if (after_bottom) *after_bottom = g.velocity.x();
    g.velocity.z() = up.pre_impact_velocity;  // the orbit's vertical motion (unchanged to first order in s)
    collide_with_wall(model.wall, model.mass, g, lid_wall, lid_normal);
    return Eigen::Vector2d(g.velocity.x(), g.spin.y());
  };
  // L from two small flat-bottom responses (linear while sticking), d from the tilt alone.
  const double eps = 1e-3 * fp.stick_radius / (1.0 + grain_radius);
  Eigen::Matrix2d L;
  for (int k = 0; k < 2; ++k) L.col(k) = period(Eigen::Vector2d::Unit(k) * eps, 0.0, nullptr) / eps;
  const Eigen::Vector2d drive_by_tilt = period(Eigen::Vector2d::Zero(), 1.0, nullptr);
  const Eigen::Matrix2d I_minus_L = Eigen::Matrix2d::Identity() - L;
  if (std::abs(I_minus_L.determinant()) < 1e-14) {
    d.message = "a transverse multiplier is 1: the horizontal motion is not damped";
    return d;
  }
  const Eigen::Vector2d steady = I_minus_L.fullPivLu().solve(drive_by_tilt);
  double after_bottom = 0;
  const Eigen::Vector2d after_lid = period(steady, 1.0, &after_bottom);
  const double t_up = up.flight_time, t_down = down.flight_time;
  d.after_bottom_per_slope = after_bottom / s;
  d.after_lid_per_slope = after_lid(0) / s;
  d.inward_velocity_per_slope = -(after_bottom * t_up + after_lid(0) * t_down) / ((t_up + t_down) * s);
  d.rate = 2.0 * curvature * d.inward_velocity_per_slope * drive_period;
  d.ok = true;
  return d;
}

}  // namespace shallowbox::maps
