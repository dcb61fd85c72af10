#include "shallowbox/core/waveform.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace shallowbox;

namespace {
// The biparabolic waveform exactly as physics.md writes it, with T = 2 pi.
double physics_md_biparabolic(double A, double t) {
  const double T = 2.0 * pi;
  const double s = std::fmod(t, T);
  if (s < T / 2) return A * (1.0 - std::pow(4.0 * s / T - 1.0, 2));
  return -A * (1.0 - std::pow(4.0 * s / T - 3.0, 2));
}
}  // namespace

TEST(BiparabolicDrive, MatchesTheFormulaOfPhysicsMd) {
  const BiparabolicDrive d(0.062);
  for (int k = 0; k < 1000; ++k) {
    const double t = 0.0137 * k;
    EXPECT_NEAR(d.position(t), physics_md_biparabolic(0.062, t), 1e-15) << "t = " << t;
  }
}

TEST(BiparabolicDrive, PositionAndVelocityAreContinuousAtEveryHalfPeriod) {
  const BiparabolicDrive d(0.15);
  for (long k = 1; k < 40; ++k) {
    const double t = static_cast<double>(k) * pi;
    const DriveParabola before = d.half_period(k - 1), after = d.half_period(k);
    const double s = t - before.start;  // evaluate the old piece at its end
    const double z_before = before.c0 + s * (before.c1 + s * before.c2);
    const double v_before = before.c1 + 2.0 * before.c2 * s;
    EXPECT_NEAR(z_before, after.c0, 1e-14) << "half period " << k;
    EXPECT_NEAR(v_before, after.c1, 1e-14) << "half period " << k;
  }
}

TEST(BiparabolicDrive, AccelerationAndPeakVelocityAreThoseOfPhysicsMd) {
  const double A = 0.062;
  const BiparabolicDrive d(A);
  EXPECT_NEAR(d.acceleration(0.3), -8.0 * A / (pi * pi), 1e-15);
  EXPECT_NEAR(d.acceleration(pi + 0.3), 8.0 * A / (pi * pi), 1e-15);
  EXPECT_NEAR(d.velocity(0.0), 4.0 * A / pi, 1e-15);
  EXPECT_NEAR(d.position(pi / 2), A, 1e-15);
  EXPECT_NEAR(d.position(1.5 * pi), -A, 1e-15);
  EXPECT_DOUBLE_EQ(d.max_abs_velocity(), 4.0 * A / pi);
}

TEST(Drives, VelocityAndAccelerationAreDerivativesOfPosition) {
  const Waveform drives[] = {SineDrive(0.1), BiparabolicDrive(0.1)};
  for (const Waveform& w : drives) {
    for (int k = 0; k < 200; ++k) {
      const double t = 0.05 + 0.031 * k;
      if (std::abs(std::remainder(t, pi)) < 1e-3) continue;  // acceleration jumps there
      const double e = 1e-5;
      EXPECT_NEAR(velocity(w, t), (position(w, t + e) - position(w, t - e)) / (2 * e), 1e-9);
      EXPECT_NEAR(acceleration(w, t), (velocity(w, t + e) - velocity(w, t - e)) / (2 * e), 1e-8);
    }
  }
}
