#pragma once
// Instantaneous collision law for rough spheres (physics.md, "Collision law") [assumed:
// Walton-type rule].  Spheres of diameter sigma = 1, R = 1/2, I = (2/5) m R^2.
//
// With n the unit normal pointing into sphere i, g the contact relative velocity,
// g_n = g.n < 0 at impact, g_t = g - g_n n and mu the reduced mass (m for a wall):
//   normal impulse on i      J_n = -(1 + alpha) mu g_n n            (g_n' = -alpha g_n)
//   stick if (2/7)(1 + beta0)|g_t| <= mu_s (1 + alpha)|g_n|:
//                            J_t = -(2/7)(1 + beta0) mu g_t          (g_t' = -beta0 g_t)
//   slide otherwise:         J_t = -mu_d (1 + alpha) mu |g_n| g_t/|g_t|
//   v_i += J/m_i, v_j -= J/m_j, and each spin changes by -R n x J_t / I.
// Invariants: momentum is conserved in pair collisions, angular momentum about the contact
// point too; kinetic energy never increases (for alpha in (0, 1], beta0 in [-1, 1],
// 0 <= mu_d <= mu_s).  Note the rule is continuous across the stick/slide boundary only
// when mu_d = mu_s: otherwise |J_t| drops by (mu_s - mu_d)(1 + alpha) mu |g_n| there.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace shallowbox {

using Vec3 = Eigen::Vector3d;

struct ContactCoefficients {
  double normal_restitution = 1.0;       // alpha, in (0, 1]
  double tangential_restitution = -1.0;  // beta0, in [-1, 1]; -1: no tangential impulse
  double static_friction = 0.0;          // mu_s >= 0
  double dynamic_friction = 0.0;         // 0 <= mu_d <= mu_s
  bool operator==(const ContactCoefficients&) const = default;
  // True when no tangential impulse can ever arise (no spin work needed).
  bool smooth() const {
    return tangential_restitution == -1.0 || (static_friction == 0.0 && dynamic_friction == 0.0);
  }
};

struct GrainMotion {
  Vec3 velocity = Vec3::Zero();  // sigma*omega
  Vec3 spin = Vec3::Zero();      // omega (angular velocity, rad per 1/omega)
};

struct CollisionImpulse {
  Vec3 normal = Vec3::Zero();      // J_n on grain i (on the grain, for a wall), m_L*sigma*omega
  Vec3 tangential = Vec3::Zero();  // J_t on grain i
  bool sticking = true;
};

// Contact point velocity of i relative to j: v_i - v_j - R (w_i + w_j) x n.
Vec3 pair_contact_velocity(const GrainMotion& i, const GrainMotion& j, const Vec3& normal);
// Contact point velocity of a grain relative to a wall moving with `wall_velocity`;
// `normal` is the wall normal pointing into the grain: v - R w x n - v_wall.
Vec3 wall_contact_velocity(const GrainMotion& grain, const Vec3& wall_velocity,
                           const Vec3& normal);

// The impulse on i for contact velocity g, unit normal n, reduced mass mu.  Requires
// g.n < 0 for a real collision; for g.n >= 0 it returns zero impulses.
CollisionImpulse collision_impulse(const ContactCoefficients& c, double reduced_mass,
                                   const Vec3& contact_velocity, const Vec3& normal);

// Apply the law to a pair (n = (r_i - r_j)/sigma) or to a grain and a wall.
CollisionImpulse collide_pair(const ContactCoefficients& c, double mass_i, double mass_j,
                              GrainMotion& i, GrainMotion& j, const Vec3& normal);
CollisionImpulse collide_with_wall(const ContactCoefficients& c, double mass, GrainMotion& grain,
                                   const Vec3& wall_velocity, const Vec3& normal);

// The smooth limit of the same law (mu_s = mu_d = 0): no tangential impulse, spins
// untouched, so only velocities are needed; returns the impulse on i (on the grain).  Equal
// to collide_pair / collide_with_wall with zero friction (tested), for engines that know
// statically that a scene is frictionless.
Vec3 collide_pair_smooth(double restitution, double mass_i, double mass_j, Vec3& velocity_i, Vec3& velocity_j,
                         const Vec3& normal);
Vec3 collide_with_wall_smooth(double restitution, double mass, Vec3& velocity, const Vec3& wall_velocity,
                              const Vec3& normal);

// Kinetic energy, translational + rotational, in m_L (sigma omega)^2.
double kinetic_energy(double mass, const GrainMotion& grain);

}  // namespace shallowbox
