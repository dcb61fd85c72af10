#include "shallowbox/maps/impact_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace shallowbox;
using namespace shallowbox::maps;

namespace {

SingleGrainModel model(WaveformKind w, double A, double g, double alpha) {
  SingleGrainModel m;
  m.waveform = w;
  m.amplitude = A;
  m.gravity = g;
  m.box_height = 1.78;
  m.mass = 7.8;
  m.wall = {alpha, 0.9, 0.1, 0.05};
  return m;
}

}  // namespace

TEST(ImpactMap, AnalyticJacobianMatchesCentralFiniteDifferences) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int checked = 0;
  for (WaveformKind w : {WaveformKind::sine, WaveformKind::biparabolic}) {
    for (int n = 0; n < 300; ++n) {
      const SingleGrainModel m = model(w, 0.02 + 0.2 * U(rng), U(rng) < 0.3 ? 0.0 : 1.0 / std::pow(3.0 + 20.0 * U(rng), 2),
                                       0.3 + 0.7 * U(rng));
      const double t = 2.0 * pi * U(rng);
      const Plate p = U(rng) < 0.5 ? Plate::bottom : Plate::lid;
      const double zdot = velocity(m.drive(), t);
      const double v = zdot + (p == Plate::bottom ? 1.0 : -1.0) * (0.05 + 0.5 * U(rng));
      const ImpactPoint x{t, v, p};
      const Flight f = next_impact(m, x);
      if (f.status != FlightStatus::ok) continue;
      // Skip impacts near a biparabolic switch (the map is not differentiable across it)
      // and near-grazing ones (the Jacobian blows up): both are flagged elsewhere.
      if (w == WaveformKind::biparabolic && std::abs(std::remainder(f.next.time, pi)) < 1e-3) continue;
      if (std::abs(f.relative_impact_velocity) < 1e-2) continue;
      // Central differences at h and h/2, Richardson-extrapolated; the difference of the two
      // estimates bounds the finite-difference error, which is large near grazing.
      auto central = [&](double h, Eigen::Matrix2d& fd) {
        bool same_branch = true;
        for (int k = 0; k < 2; ++k) {
          ImpactPoint plus = x, minus = x;
          (k == 0 ? plus.time : plus.velocity) += h;
          (k == 0 ? minus.time : minus.velocity) -= h;
          const Flight fp = next_impact(m, plus), fm = next_impact(m, minus);
          same_branch = same_branch && fp.status == FlightStatus::ok && fm.status == FlightStatus::ok &&
                        fp.next.plate == f.next.plate && fm.next.plate == f.next.plate;
          fd(0, k) = (fp.next.time - fm.next.time) / (2 * h);
          fd(1, k) = (fp.next.velocity - fm.next.velocity) / (2 * h);
        }
        return same_branch;
      };
      Eigen::Matrix2d fd1, fd2;
      if (!central(2e-6, fd1) || !central(1e-6, fd2)) continue;
      const Eigen::Matrix2d richardson = (4.0 * fd2 - fd1) / 3.0;
      ++checked;
      for (int i = 0; i < 2; ++i)
        for (int k = 0; k < 2; ++k) {
          const double fd_error = std::abs(fd2(i, k) - fd1(i, k));
          ASSERT_NEAR(f.jacobian(i, k), richardson(i, k), std::max(1e-6 * (1.0 + std::abs(f.jacobian(i, k))), fd_error))
              << "entry " << i << k << " waveform " << to_string(w) << " case " << n;
        }
    }
  }
  EXPECT_GT(checked, 400);
}

TEST(ImpactMap, OneImpactDeterminantIsAlphaSquaredTimesTheRatioOfImpactVelocities) {
  const SingleGrainModel m = model(WaveformKind::sine, 0.1, 1.0 / 121.0, 0.8);
  ImpactPoint x{0.3, velocity(m.drive(), 0.3) + 0.4, Plate::bottom};
  Flight f = next_impact(m, x);
  for (int k = 0; k < 20; ++k) {
    const Flight g = next_impact(m, f.next);
    ASSERT_EQ(g.status, FlightStatus::ok);
    const double expected = 0.8 * 0.8 * f.relative_impact_velocity / g.relative_impact_velocity;
    EXPECT_NEAR(g.jacobian.determinant(), expected, 1e-10 * std::abs(expected));
    f = g;
  }
}

TEST(ImpactMap, PostImpactVelocityFollowsTheRestitutionLaw) {
  const SingleGrainModel m = model(WaveformKind::biparabolic, 0.062, 1.0 / 121.0, 0.94);
  const Flight f = next_impact(m, {0.2, velocity(m.drive(), 0.2) + 0.3, Plate::bottom});
  ASSERT_EQ(f.status, FlightStatus::ok);
  const double zdot = velocity(m.drive(), f.next.time);
  EXPECT_NEAR(f.next.velocity - zdot, -0.94 * (f.pre_impact_velocity - zdot), 1e-14);
}

TEST(ImpactMap, WrongWayStartIsAStatusNotACrash) {
  const SingleGrainModel m = model(WaveformKind::sine, 0.062, 0.0, 0.9);
  const Flight f = next_impact(m, {0.0, velocity(m.drive(), 0.0) - 0.1, Plate::bottom});
  EXPECT_EQ(f.status, FlightStatus::wrong_way);
}

TEST(FullImpactMap, VerticalPartIsTheVerticalMapAndNoHorizontalMotionStaysNone) {
  const SingleGrainModel m = model(WaveformKind::biparabolic, 0.062, 1.0 / 121.0, 0.94);
  FullState s;
  s.vertical = {0.4, velocity(m.drive(), 0.4) + 0.3, Plate::bottom};
  ImpactPoint v = s.vertical;
  for (int k = 0; k < 50; ++k) {
    const FullFlight ff = next_impact_full(m, s);
    const Flight f = next_impact(m, v);
    ASSERT_EQ(ff.status, FlightStatus::ok);
    EXPECT_EQ(ff.next.vertical.time, f.next.time);
    EXPECT_EQ(ff.next.vertical.velocity, f.next.velocity);
    EXPECT_EQ(ff.next.horizontal_velocity, Eigen::Vector2d::Zero());
    EXPECT_EQ(ff.next.spin, Vec3::Zero());
    s = ff.next;
    v = f.next;
  }
}

TEST(ImpactMap, NextBottomImpactComposesTheFlightsInBetween) {
  const SingleGrainModel m = model(WaveformKind::biparabolic, 0.062, 1.0 / 121.0, 0.94);
  const ImpactPoint start{0.3, velocity(m.drive(), 0.3) + 0.3, Plate::bottom};
  const Flight to_bottom = next_bottom_impact(m, start);
  ASSERT_EQ(to_bottom.status, FlightStatus::ok);
  EXPECT_EQ(to_bottom.next.plate, Plate::bottom);
  // The same by hand: flights until the bottom, Jacobians multiplied.
  ImpactPoint at = start;
  Eigen::Matrix2d J = Eigen::Matrix2d::Identity();
  int lid_impacts = 0;
  do {
    const Flight f = next_impact(m, at);
    ASSERT_EQ(f.status, FlightStatus::ok);
    J = f.jacobian * J;
    at = f.next;
    lid_impacts += at.plate == Plate::lid;
  } while (at.plate != Plate::bottom);
  EXPECT_GE(lid_impacts, 1);  // this launch reaches the lid first
  EXPECT_EQ(to_bottom.next.time, at.time);
  EXPECT_EQ(to_bottom.next.velocity, at.velocity);
  EXPECT_LE((to_bottom.jacobian - J).norm(), 1e-12 * J.norm());
}
