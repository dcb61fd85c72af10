#include "shallowbox/core/contact_time.hpp"

#include "shallowbox/core/units.hpp"

namespace shallowbox {

PlateGap bottom_gap(double t0, double z, double vz, double g) {
  // f = z(t) - Z(t) - R
  return {t0, z - grain_radius, vz, -0.5 * g, -1.0};
}

PlateGap bottom_gap_bowl(double t0, double x, double y, double z, double vx, double vy,
                         double vz, double g, const BowlShape& bowl) {
  // f = z(t) - Z(t) - R - c |d0 + vh u|^2
  const double dx = x - bowl.centre_x, dy = y - bowl.centre_y;
  const double c = bowl.curvature;
  return {t0, z - grain_radius - c * (dx * dx + dy * dy), vz - 2.0 * c * (dx * vx + dy * vy),
          -0.5 * g - c * (vx * vx + vy * vy), -1.0};
}

PlateGap lid_gap(double t0, double z, double vz, double g, double box_height) {
  // f = Z(t) + L_z - R - z(t)
  return {t0, box_height - grain_radius - z, -vz, 0.5 * g, +1.0};
}

}  // namespace shallowbox
