#include "shallowbox/edmd/collision_candidates.hpp"
#include "shallowbox/edmd/periodic_hard_spheres.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <utility>
#include <vector>

using namespace shallowbox::edmd;

namespace {

// A sphere at the origin moving with vi among `bodies` spheres of a 3-sigma neighbourhood,
// seen from 27 periodic images, with positions last updated at random times before now.
struct Scene {
  std::vector<double> bodies;
  std::vector<std::int32_t> candidate;  // packed: sphere << image_bits | row
  double seen_from[27][4];
  double vi[3];
  double now = 7.25;
  int count;

  Scene(int candidates, std::uint64_t seed) : count(candidates) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> pos(-1.6, 1.6), age(0.0, 0.5), cell(0.0, 27.0);
    std::normal_distribution<double> vel(0.0, 1.0);
    const int spheres = 40;
    for (int k = 0; k < spheres; ++k) {
      const double t = now - age(rng);
      const double v[3] = {vel(rng), vel(rng), vel(rng)};
      double r[3];
      for (int d = 0; d < 3; ++d) r[d] = pos(rng) - v[d] * (now - t);  // at now: within the neighbourhood
      bodies.insert(bodies.end(), {r[0], r[1], r[2], t, v[0], v[1], v[2], 0.0});
    }
    for (int c = 0; c < 27; ++c) {
      const int o[3] = {c % 3 - 1, c / 3 % 3 - 1, c / 9 - 1};
      for (int d = 0; d < 3; ++d) seen_from[c][d] = o[d] == 0 ? 0.0 : -o[d] * 20.0;  // i at 0, images 20 sigma apart
      seen_from[c][3] = 0.0;
    }
    // Most candidates seen from the central image (the near ones), some from far images.
    for (int s = 0; s < count; ++s) {
      const auto sphere = static_cast<std::int32_t>(rng() % spheres);
      candidate.push_back(sphere << image_bits | (rng() % 4 == 0 ? static_cast<int>(cell(rng)) : 13));
    }
    for (int s = count; s < ((count + 3) & ~3); ++s) candidate.push_back(13);
    for (double& v : vi) v = vel(rng);
  }
  CandidateBlock block(double horizon) const {
    return {bodies.data(), candidate.data(), seen_from, count, now, vi, horizon};
  }
};

struct Filtered {
  std::vector<double> gap, bb, disc;
  std::vector<std::int32_t> hit;
};

template <class Filter>
Filtered run(const Scene& s, double horizon, Filter filter) {
  const std::size_t padded = s.candidate.size();
  Filtered f{std::vector<double>(padded), std::vector<double>(padded), std::vector<double>(padded),
             std::vector<std::int32_t>(padded + 4)};
  const int m = filter(s.block(horizon), f.gap.data(), f.bb.data(), f.disc.data(), f.hit.data());
  f.hit.resize(static_cast<std::size_t>(m));
  return f;
}

// The same quantities one candidate at a time, written from the header's definitions.
Filtered reference(const Scene& s, double D) {
  Filtered f;
  for (int k = 0; k < s.count; ++k) {
    const double* b = &s.bodies[8 * static_cast<std::size_t>(s.candidate[k] >> image_bits)];
    const double* from = s.seen_from[s.candidate[k] % (1 << image_bits)];
    const double dt = s.now - b[3];
    double dr[3], dv[3];
    for (int d = 0; d < 3; ++d) dr[d] = from[d] - (b[d] + b[4 + d] * dt), dv[d] = s.vi[d] - b[4 + d];
    const double bb = (dr[0] * dv[0] + dr[1] * dv[1]) + dr[2] * dv[2];
    const double gap = ((dr[0] * dr[0] + dr[1] * dr[1]) + dr[2] * dr[2]) - 1.0;
    const double disc = bb * bb - ((dv[0] * dv[0] + dv[1] * dv[1]) + dv[2] * dv[2]) * gap;
    const double lhs = gap + D * bb;
    f.gap.push_back(gap), f.bb.push_back(bb), f.disc.push_back(disc);
    if (bb < 0.0 && disc >= 0.0 && (gap <= 0.0 || lhs < 0.0 || lhs * lhs < D * D * disc)) f.hit.push_back(k);
  }
  return f;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_equal(const Filtered& a, const Filtered& b, int count) {
  for (int s = 0; s < count; ++s) {
    EXPECT_TRUE(same_bits(a.gap[s], b.gap[s])) << "gap of candidate " << s;
    EXPECT_TRUE(same_bits(a.bb[s], b.bb[s])) << "bb of candidate " << s;
    EXPECT_TRUE(same_bits(a.disc[s], b.disc[s])) << "disc of candidate " << s;
  }
  EXPECT_EQ(a.hit, b.hit);
}

constexpr double no_horizon = std::numeric_limits<double>::infinity();

}  // namespace

TEST(CollisionCandidates, BaselineFilterEqualsAOneAtATimeReferenceBitwise) {
  for (int count : {1, 3, 4, 5, 15, 26, 64}) {
    const Scene s(count, 100 + static_cast<std::uint64_t>(count));
    for (double horizon : {no_horizon, 0.3, 0.02}) {
      SCOPED_TRACE("count " + std::to_string(count) + ", horizon " + std::to_string(horizon));
      expect_equal(run(s, horizon, filter_collision_candidates_baseline), reference(s, horizon), count);
    }
  }
}

TEST(CollisionCandidates, AvxTwoPathEqualsTheBaselineBitwiseSoRunsDoNotDependOnTheMachine) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "this CPU has no AVX2: only the baseline path runs here";
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const int count = 1 + static_cast<int>(seed % 40);
    const Scene s(count, seed);
    for (double horizon : {no_horizon, 0.5, 0.05}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", horizon " + std::to_string(horizon));
      expect_equal(run(s, horizon, filter_collision_candidates_avx2), run(s, horizon, filter_collision_candidates_baseline),
                   count);
    }
  }
}

TEST(CollisionCandidates, KeepsEveryPairCollidingWithinTheHorizonAndNoOther) {
  // The decision without the root against the root itself (away from rounding ties).
  int kept = 0, dropped = 0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const Scene s(32, 1000 + seed);
    const double horizon = 0.2;
    const Filtered f = run(s, horizon, filter_collision_candidates);
    std::vector<bool> is_hit(32, false);
    for (std::int32_t h : f.hit) is_hit[static_cast<std::size_t>(h)] = true;
    for (int k = 0; k < 32; ++k) {
      const bool collides = f.bb[k] < 0.0 && f.disc[k] >= 0.0;
      const double dt = collides ? std::max(f.gap[k] / (-f.bb[k] + std::sqrt(f.disc[k])), 0.0) : no_horizon;
      if (std::abs(dt - horizon) < 1e-9) continue;
      EXPECT_EQ(is_hit[static_cast<std::size_t>(k)], dt < horizon) << "seed " << seed << ", candidate " << k << ", dt " << dt;
      (dt < horizon ? kept : dropped) += 1;
    }
  }
  EXPECT_GT(kept, 20);  // both outcomes exercised
  EXPECT_GT(dropped, 200);
}

TEST(CollisionCandidates, EntriesPastTheCountAndTheSphereItselfAreNeverHits) {
  // Every entry, padding included, is sphere 0 headed straight at i: only the five counted
  // ones may be hits.
  Scene s(5, 7);
  const double at_now[8] = {1.5, 0.0, 0.0, s.now, -1.0, 0.0, 0.0, 0.0};
  std::copy(at_now, at_now + 8, s.bodies.begin());
  s.vi[0] = s.vi[1] = s.vi[2] = 0.0;
  for (std::int32_t& c : s.candidate) c = 0 << image_bits | 13;
  ASSERT_EQ(s.candidate.size(), 8u);
  EXPECT_EQ(run(s, no_horizon, filter_collision_candidates).hit, (std::vector<std::int32_t>{0, 1, 2, 3, 4}));
  // The sphere itself (dv = 0, dr = 0: the engine pads with it) is not approaching.
  std::copy(s.vi, s.vi + 3, s.bodies.begin() + 4);
  s.bodies[0] = 0.0;
  EXPECT_TRUE(run(s, no_horizon, filter_collision_candidates).hit.empty());
}

TEST(CollisionCandidates, AWholeGasRunIsBitwiseTheSameOnEitherPath) {
  // 2 x 10^5 collisions of a gas at packing fraction 0.45 (many candidates per scan, and
  // chaotic: one differing bit would show in every sphere), once per path.
  if (!cpu_has_avx2()) GTEST_SKIP() << "this CPU has no AVX2: only the baseline path runs here";
  const GasState g = lattice_gas(10, 0.45, 3);
  auto run_gas = [&](PairFilterPath path) {
    set_pair_filter_path(path);
    PeriodicHardSpheres gas(g.box, g.positions, g.velocities);
    gas.run_collisions(200000);
    set_pair_filter_path(PairFilterPath::automatic);
    return std::pair{gas.positions(), gas.time()};
  };
  const auto [r_auto, t_auto] = run_gas(PairFilterPath::automatic);
  const auto [r_base, t_base] = run_gas(PairFilterPath::baseline);
  EXPECT_TRUE(same_bits(t_auto, t_base));
  ASSERT_EQ(r_auto.size(), r_base.size());
  int differing = 0;
  for (std::size_t k = 0; k < r_auto.size(); ++k)
    for (int d = 0; d < 3; ++d) differing += !same_bits(r_auto[k](d), r_base[k](d));
  EXPECT_EQ(differing, 0);
}
