#include "shallowbox/core/collision.hpp"

#include <cmath>

#include "shallowbox/core/units.hpp"

namespace shallowbox {

namespace {
constexpr double moment_of_inertia_factor = 0.4;  // I = (2/5) m R^2
double moment_of_inertia(double mass) {
  return moment_of_inertia_factor * mass * grain_radius * grain_radius;
}
}  // namespace

Vec3 pair_contact_velocity(const GrainMotion& i, const GrainMotion& j, const Vec3& normal) {
  return i.velocity - j.velocity - grain_radius * (i.spin + j.spin).cross(normal);
}

Vec3 wall_contact_velocity(const GrainMotion& grain, const Vec3& wall_velocity,
                           const Vec3& normal) {
  return grain.velocity - grain_radius * grain.spin.cross(normal) - wall_velocity;
}

CollisionImpulse collision_impulse(const ContactCoefficients& c, double reduced_mass,
                                   const Vec3& contact_velocity, const Vec3& normal) {
  CollisionImpulse out;
  const double gn = contact_velocity.dot(normal);
  if (!(gn < 0.0)) return out;
  const double alpha = c.normal_restitution;
  out.normal = -(1.0 + alpha) * reduced_mass * gn * normal;
  const Vec3 gt = contact_velocity - gn * normal;
  const double gt_norm = gt.norm();
  const double stick_factor = (2.0 / 7.0) * (1.0 + c.tangential_restitution);
  if (stick_factor * gt_norm <= c.static_friction * (1.0 + alpha) * std::abs(gn) || gt_norm == 0.0) {
    // (No slip means no sliding direction: an impact without slip sticks, even where an
    // out-of-range mu_s < 0 would fail the test, instead of dividing by zero.)
    out.tangential = -stick_factor * reduced_mass * gt;
    out.sticking = true;
  } else {
    out.tangential = -(c.dynamic_friction * (1.0 + alpha) * reduced_mass * std::abs(gn) / gt_norm) * gt;
    out.sticking = false;
  }
  return out;
}

CollisionImpulse collide_pair(const ContactCoefficients& c, double mass_i, double mass_j,
                              GrainMotion& i, GrainMotion& j, const Vec3& normal) {
  const double mu = mass_i * mass_j / (mass_i + mass_j);
  const CollisionImpulse J = collision_impulse(c, mu, pair_contact_velocity(i, j, normal), normal);
  const Vec3 total = J.normal + J.tangential;
  i.velocity += total / mass_i;
  j.velocity -= total / mass_j;
  // Both spheres feel the torque -R n x J_t (i at r_i - R n with J, j at r_j + R n with -J).
  const Vec3 torque = -grain_radius * normal.cross(J.tangential);
  i.spin += torque / moment_of_inertia(mass_i);
  j.spin += torque / moment_of_inertia(mass_j);
  return J;
}

CollisionImpulse collide_with_wall(const ContactCoefficients& c, double mass, GrainMotion& grain,
                                   const Vec3& wall_velocity, const Vec3& normal) {
  const CollisionImpulse J =
      collision_impulse(c, mass, wall_contact_velocity(grain, wall_velocity, normal), normal);
  grain.velocity += (J.normal + J.tangential) / mass;
  grain.spin += -grain_radius * normal.cross(J.tangential) / moment_of_inertia(mass);
  return J;
}

Vec3 collide_pair_smooth(double alpha, double mass_i, double mass_j, Vec3& vi, Vec3& vj, const Vec3& normal) {
  const double gn = (vi - vj).dot(normal);
  if (!(gn < 0.0)) return Vec3::Zero();
  const Vec3 J = -(1.0 + alpha) * (mass_i * mass_j / (mass_i + mass_j)) * gn * normal;
  vi += J / mass_i;
  vj -= J / mass_j;
  return J;
}

Vec3 collide_with_wall_smooth(double alpha, double mass, Vec3& v, const Vec3& wall_velocity, const Vec3& normal) {
  const double gn = (v - wall_velocity).dot(normal);
  if (!(gn < 0.0)) return Vec3::Zero();
  const Vec3 J = -(1.0 + alpha) * mass * gn * normal;
  v += J / mass;
  return J;
}

double kinetic_energy(double mass, const GrainMotion& grain) {
  return 0.5 * mass * grain.velocity.squaredNorm() +
         0.5 * moment_of_inertia(mass) * grain.spin.squaredNorm();
}

}  // namespace shallowbox
