#include "shallowbox/core/collision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace shallowbox;

namespace {

constexpr double R = 0.5;

Vec3 random_vector(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> N(0.0, scale);
  return {N(rng), N(rng), N(rng)};
}

ContactCoefficients random_coefficients(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  ContactCoefficients c;
  c.normal_restitution = 0.05 + 0.95 * U(rng);
  c.tangential_restitution = -1.0 + 2.0 * U(rng);
  c.static_friction = 0.6 * U(rng);
  c.dynamic_friction = c.static_friction * U(rng);
  return c;
}

struct PairCase {
  ContactCoefficients c;
  double mi, mj;
  GrainMotion i, j;
  Vec3 n;
};

// A random approaching pair (g.n < 0).
PairCase random_pair(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  PairCase p;
  p.c = random_coefficients(rng);
  p.mi = std::pow(10.0, 3.0 * U(rng) - 1.0);
  p.mj = std::pow(10.0, 3.0 * U(rng) - 1.0);
  p.n = random_vector(rng, 1.0).normalized();
  do {
    p.i = {random_vector(rng, 1.0), random_vector(rng, 2.0)};
    p.j = {random_vector(rng, 1.0), random_vector(rng, 2.0)};
  } while (pair_contact_velocity(p.i, p.j, p.n).dot(p.n) >= 0.0);
  return p;
}

Vec3 angular_momentum_about(const Vec3& point, const Vec3& r, double m, const GrainMotion& g) {
  return m * (r - point).cross(g.velocity) + 0.4 * m * R * R * g.spin;
}

}  // namespace

TEST(CollisionLaw, PairCollisionsConserveMomentum) {
  std::mt19937_64 rng(1);
  for (int k = 0; k < 20000; ++k) {
    PairCase p = random_pair(rng);
    const Vec3 before = p.mi * p.i.velocity + p.mj * p.j.velocity;
    collide_pair(p.c, p.mi, p.mj, p.i, p.j, p.n);
    const Vec3 after = p.mi * p.i.velocity + p.mj * p.j.velocity;
    ASSERT_LE((after - before).norm(), 1e-12 * (1.0 + before.norm()));
  }
}

TEST(CollisionLaw, PairCollisionsConserveAngularMomentumAboutTheContactPoint) {
  std::mt19937_64 rng(2);
  for (int k = 0; k < 20000; ++k) {
    PairCase p = random_pair(rng);
    const Vec3 ri = R * p.n, rj = -R * p.n, contact = Vec3::Zero();
    const Vec3 before = angular_momentum_about(contact, ri, p.mi, p.i) + angular_momentum_about(contact, rj, p.mj, p.j);
    collide_pair(p.c, p.mi, p.mj, p.i, p.j, p.n);
    const Vec3 after = angular_momentum_about(contact, ri, p.mi, p.i) + angular_momentum_about(contact, rj, p.mj, p.j);
    ASSERT_LE((after - before).norm(), 1e-11 * (1.0 + before.norm()));
  }
}

TEST(CollisionLaw, KineticEnergyNeverIncreasesInPairOrWallCollisions) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < 20000; ++k) {
    PairCase p = random_pair(rng);
    const double before = kinetic_energy(p.mi, p.i) + kinetic_energy(p.mj, p.j);
    collide_pair(p.c, p.mi, p.mj, p.i, p.j, p.n);
    const double after = kinetic_energy(p.mi, p.i) + kinetic_energy(p.mj, p.j);
    ASSERT_LE(after, before * (1.0 + 1e-13)) << "pair " << k;

    // Wall: energy in the wall's frame (the wall is infinitely heavy).
    GrainMotion g{random_vector(rng, 1.0), random_vector(rng, 2.0)};
    const Vec3 wall_v(0.0, 0.0, 0.3 * (2.0 * (k % 2) - 1.0));
    const Vec3 n = random_vector(rng, 1.0).normalized();
    if (wall_contact_velocity(g, wall_v, n).dot(n) >= 0.0) continue;
    auto frame_energy = [&](const GrainMotion& m) {
      GrainMotion rel{m.velocity - wall_v, m.spin};
      return kinetic_energy(p.mi, rel);
    };
    const double wb = frame_energy(g);
    collide_with_wall(p.c, p.mi, g, wall_v, n);
    ASSERT_LE(frame_energy(g), wb * (1.0 + 1e-13)) << "wall " << k;
  }
}

TEST(CollisionLaw, ElasticSmoothLimitConservesEnergyAndLeavesTangentialMotionAlone) {
  std::mt19937_64 rng(4);
  const ContactCoefficients elastic_smooth{1.0, 0.7, 0.0, 0.0};
  for (int k = 0; k < 5000; ++k) {
    PairCase p = random_pair(rng);
    const double before = kinetic_energy(p.mi, p.i) + kinetic_energy(p.mj, p.j);
    const Vec3 gt_before = [&] {
      const Vec3 g = pair_contact_velocity(p.i, p.j, p.n);
      return Vec3(g - g.dot(p.n) * p.n);
    }();
    const Vec3 wi = p.i.spin, wj = p.j.spin;
    const CollisionImpulse J = collide_pair(elastic_smooth, p.mi, p.mj, p.i, p.j, p.n);
    const double after = kinetic_energy(p.mi, p.i) + kinetic_energy(p.mj, p.j);
    ASSERT_NEAR(after, before, 1e-12 * before);
    ASSERT_EQ(J.tangential, Vec3::Zero());
    ASSERT_EQ(p.i.spin, wi);
    ASSERT_EQ(p.j.spin, wj);
    const Vec3 g = pair_contact_velocity(p.i, p.j, p.n);
    ASSERT_LE((g - g.dot(p.n) * p.n - gt_before).norm(), 1e-12 * (1.0 + gt_before.norm()));
  }
}

TEST(CollisionLaw, BetaMinusOneGivesNoTangentialImpulseWhateverTheFriction) {
  std::mt19937_64 rng(5);
  for (int k = 0; k < 5000; ++k) {
    PairCase p = random_pair(rng);
    p.c.tangential_restitution = -1.0;
    const CollisionImpulse J = collide_pair(p.c, p.mi, p.mj, p.i, p.j, p.n);
    ASSERT_EQ(J.tangential, Vec3::Zero());
  }
}

TEST(CollisionLaw, NormalVelocityIsReversedTimesAlphaAndStickingReversesTangentialTimesBeta) {
  std::mt19937_64 rng(6);
  int sticks = 0;
  for (int k = 0; k < 20000; ++k) {
    PairCase p = random_pair(rng);
    const Vec3 g0 = pair_contact_velocity(p.i, p.j, p.n);
    const double gn0 = g0.dot(p.n);
    const Vec3 gt0 = g0 - gn0 * p.n;
    const CollisionImpulse J = collide_pair(p.c, p.mi, p.mj, p.i, p.j, p.n);
    const Vec3 g1 = pair_contact_velocity(p.i, p.j, p.n);
    const double gn1 = g1.dot(p.n);
    const Vec3 gt1 = g1 - gn1 * p.n;
    ASSERT_NEAR(gn1, -p.c.normal_restitution * gn0, 1e-12 * (1.0 + std::abs(gn0)));
    if (J.sticking) {
      ++sticks;
      ASSERT_LE((gt1 + p.c.tangential_restitution * gt0).norm(), 1e-11 * (1.0 + gt0.norm()));
    } else {
      // Sliding: g_t changes by (7/2) J_t / mu along -g_t (spheres: 1/mu + R^2/I_i + R^2/I_j
      // = 7/(2 mu)), which may reverse the slip when beta0 > 0 (Walton's rule), but never
      // lengthens it.
      const Vec3 expected = gt0 - 3.5 * p.c.dynamic_friction * (1.0 + p.c.normal_restitution) *
                                      std::abs(gn0) * gt0.normalized();
      ASSERT_LE((gt1 - expected).norm(), 1e-11 * (1.0 + gt0.norm()));
      ASSERT_LE(gt1.norm(), gt0.norm() * (1.0 + 1e-12));
    }
  }
  EXPECT_GT(sticks, 1000);
  EXPECT_LT(sticks, 19000);
}

TEST(CollisionLaw, TangentialImpulseIsContinuousAcrossStickSlipWhenFrictionsAreEqual) {
  // At the boundary (2/7)(1 + beta0)|g_t| = mu_s (1 + alpha)|g_n|.  With mu_d = mu_s the
  // impulse is continuous there; with mu_d < mu_s it drops by (mu_s - mu_d)(1 + alpha) mu |g_n|.
  const Vec3 n(0, 0, 1);
  const double gn = -0.8, mu = 2.0;
  for (double mu_d : {0.3, 0.15}) {
    const ContactCoefficients c{0.9, 0.6, 0.3, mu_d};
    const double gt_star = c.static_friction * (1.0 + c.normal_restitution) * std::abs(gn) /
                           ((2.0 / 7.0) * (1.0 + c.tangential_restitution));
    const double eps = 1e-9;
    const CollisionImpulse below = collision_impulse(c, mu, Vec3((1 - eps) * gt_star, 0, gn), n);
    const CollisionImpulse above = collision_impulse(c, mu, Vec3((1 + eps) * gt_star, 0, gn), n);
    ASSERT_TRUE(below.sticking);
    ASSERT_FALSE(above.sticking);
    const double jump = below.tangential.norm() - above.tangential.norm();
    const double expected = (c.static_friction - c.dynamic_friction) * (1.0 + c.normal_restitution) * mu * std::abs(gn);
    EXPECT_NEAR(jump, expected, 1e-8) << "mu_d = " << mu_d;
    EXPECT_NEAR((below.normal - above.normal).norm(), 0.0, 1e-15);
  }
}

TEST(CollisionLaw, SeparatingContactsGetNoImpulse) {
  const ContactCoefficients c{0.8, 0.8, 0.3, 0.15};
  GrainMotion i{{0, 0, 1}, {0, 0, 0}}, j{{0, 0, -1}, {0, 0, 0}};
  const CollisionImpulse J = collide_pair(c, 1.0, 10.0, i, j, Vec3(0, 0, 1));
  EXPECT_EQ(J.normal, Vec3::Zero());
  EXPECT_EQ(J.tangential, Vec3::Zero());
  EXPECT_EQ(i.velocity, Vec3(0, 0, 1));
}

TEST(CollisionLaw, WallCollisionIsThePairLawWithAnInfinitelyHeavyPartner) {
  std::mt19937_64 rng(8);
  for (int k = 0; k < 2000; ++k) {
    PairCase p = random_pair(rng);
    p.j.spin = Vec3::Zero();  // a wall does not spin
    GrainMotion grain = p.i;
    const Vec3 wall_v = p.j.velocity;
    const double heavy = 1e12;
    collide_pair(p.c, p.mi, heavy, p.i, p.j, p.n);
    collide_with_wall(p.c, p.mi, grain, wall_v, p.n);
    ASSERT_LE((grain.velocity - p.i.velocity).norm(), 1e-9 * (1.0 + grain.velocity.norm()));
    ASSERT_LE((grain.spin - p.i.spin).norm(), 1e-9 * (1.0 + grain.spin.norm()));
  }
}

TEST(CollisionLaw, SmoothLimitEqualsTheFullLawWithoutFriction) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const ContactCoefficients smooth{0.3 + 0.35 * (U(rng) + 1.0), U(rng), 0.0, 0.0};
    const Vec3 n = Vec3(U(rng), U(rng), U(rng)).normalized();
    const double mi = 1.0 + 5.0 * (U(rng) + 1.0), mj = 1.0;
    GrainMotion a{Vec3(U(rng), U(rng), U(rng)), Vec3::Zero()}, b{Vec3(U(rng), U(rng), U(rng)), Vec3::Zero()};
    Vec3 va = a.velocity, vb = b.velocity;
    const CollisionImpulse J = collide_pair(smooth, mi, mj, a, b, n);
    const Vec3 Js = collide_pair_smooth(smooth.normal_restitution, mi, mj, va, vb, n);
    EXPECT_LT((J.normal + J.tangential - Js).norm(), 1e-14);
    EXPECT_LT((a.velocity - va).norm(), 1e-14);
    EXPECT_LT((b.velocity - vb).norm(), 1e-14);
    EXPECT_EQ(a.spin, Vec3::Zero());
    const Vec3 wall(0.0, 0.0, U(rng));
    GrainMotion g{Vec3(U(rng), U(rng), U(rng)), Vec3::Zero()};
    Vec3 vg = g.velocity;
    const CollisionImpulse Jw = collide_with_wall(smooth, mi, g, wall, n);
    const Vec3 Jws = collide_with_wall_smooth(smooth.normal_restitution, mi, vg, wall, n);
    EXPECT_LT((Jw.normal + Jw.tangential - Jws).norm(), 1e-14);
    EXPECT_LT((g.velocity - vg).norm(), 1e-14);
  }
}
