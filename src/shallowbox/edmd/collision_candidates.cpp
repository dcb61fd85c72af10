#include "shallowbox/edmd/collision_candidates.hpp"

#include <atomic>
#include <cstring>

namespace shallowbox::edmd {

namespace {

// GCC's vector extension, compiled for AVX2 (every function that takes or returns one is):
// elementwise IEEE operations, the same results as the scalar baseline path's.
using d4 = double __attribute__((vector_size(32)));
using m4 = long long __attribute__((vector_size(32)));
using i4 = std::int32_t __attribute__((vector_size(16)));

// For each 4-bit mask, its set lanes packed to the front, and how many there are.
constexpr std::int32_t packed_lanes[16][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0},
                                              {2, 0, 0, 0}, {0, 2, 0, 0}, {1, 2, 0, 0}, {0, 1, 2, 0},
                                              {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0},
                                              {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};
constexpr int lanes_set[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};

[[gnu::always_inline, gnu::target("avx2")]] inline d4 load4(const double* p) {
  d4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// Four rows [a b c d] as columns a, b, c (and d: `fourth`).
[[gnu::always_inline, gnu::target("avx2")]] inline void columns(d4 r0, d4 r1, d4 r2, d4 r3, d4& a, d4& b, d4& c) {
  const d4 t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6), t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);
  const d4 t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6), t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);
  a = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  b = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  c = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
}
[[gnu::always_inline, gnu::target("avx2")]] inline d4 fourth(d4 r0, d4 r1, d4 r2, d4 r3) {
  const d4 t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7), t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);
  return __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

[[gnu::always_inline, gnu::target("avx2")]] inline int filter_blocks(const CandidateBlock& in, double* gap_of,
                                                                     double* bb_of, double* disc_of,
                                                                     std::int32_t* hit) {
  const double D = in.horizon;
  int m = 0;
  for (int s = 0; s < in.count; s += 4) {
    const double* b[4];
    const double* f[4];
    for (int lane = 0; lane < 4; ++lane) {
      const std::int32_t c = in.candidate[s + lane];
      b[lane] = in.bodies + 8 * static_cast<std::ptrdiff_t>(c >> image_bits);
      f[lane] = in.seen_from[c & ((1 << image_bits) - 1)];
    }
    d4 rx, ry, rz, vx, vy, vz, fx, fy, fz;
    const d4 r0 = load4(b[0]), r1 = load4(b[1]), r2 = load4(b[2]), r3 = load4(b[3]);
    columns(r0, r1, r2, r3, rx, ry, rz);
    const d4 t = fourth(r0, r1, r2, r3);
    columns(load4(b[0] + 4), load4(b[1] + 4), load4(b[2] + 4), load4(b[3] + 4), vx, vy, vz);
    columns(load4(f[0]), load4(f[1]), load4(f[2]), load4(f[3]), fx, fy, fz);
    const d4 dt = in.now - t;
    const d4 dx = fx - (rx + vx * dt), dy = fy - (ry + vy * dt), dz = fz - (rz + vz * dt);
    const d4 ux = in.vi[0] - vx, uy = in.vi[1] - vy, uz = in.vi[2] - vz;
    const d4 bb = (dx * ux + dy * uy) + dz * uz;
    const d4 gap = ((dx * dx + dy * dy) + dz * dz) - 1.0;
    const d4 disc = bb * bb - ((ux * ux + uy * uy) + uz * uz) * gap;
    const d4 lhs = gap + D * bb;
    const m4 can = (bb < 0.0) & (disc >= 0.0) & ((gap <= 0.0) | (lhs < 0.0) | (lhs * lhs < D * D * disc));
    std::memcpy(gap_of + s, &gap, sizeof gap);
    std::memcpy(bb_of + s, &bb, sizeof bb);
    std::memcpy(disc_of + s, &disc, sizeof disc);
    // Append the lanes that can without a chain of dependent stores: the table packs them,
    // the count advances by how many.
    const m4 in_range = m4{0, 1, 2, 3} < static_cast<long long>(in.count - s);
    const m4 bit = can & in_range & m4{1, 2, 4, 8};
    const auto mask = static_cast<int>((bit[0] | bit[1]) | (bit[2] | bit[3]));
    i4 lanes;
    std::memcpy(&lanes, packed_lanes[mask], sizeof lanes);
    lanes += s;
    std::memcpy(hit + m, &lanes, sizeof lanes);
    m += lanes_set[mask];
  }
  return m;
}

}  // namespace

bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

// Four candidates at a time.
[[gnu::target("avx2")]] int filter_collision_candidates_avx2(const CandidateBlock& in, double* gap, double* bb,
                                                             double* disc, std::int32_t* hit) {
  return filter_blocks(in, gap, bb, disc, hit);
}

// One candidate at a time: the same operations in the same order as filter_blocks (so
// bitwise the same values), written as scalars because g++ 12 compiles the 4-wide vectors
// for baseline x86-64 into code twice as slow as this (PERFORMANCE.md).
int filter_collision_candidates_baseline(const CandidateBlock& in, double* gap_of, double* bb_of, double* disc_of,
                                         std::int32_t* hit) {
  const double D = in.horizon;
  int m = 0;
  for (int s = 0; s < in.count; ++s) {
    const std::int32_t c = in.candidate[s];
    const double* b = in.bodies + 8 * static_cast<std::ptrdiff_t>(c >> image_bits);
    const double* f = in.seen_from[c & ((1 << image_bits) - 1)];
    const double dt = in.now - b[3];
    const double dx = f[0] - (b[0] + b[4] * dt), dy = f[1] - (b[1] + b[5] * dt), dz = f[2] - (b[2] + b[6] * dt);
    const double ux = in.vi[0] - b[4], uy = in.vi[1] - b[5], uz = in.vi[2] - b[6];
    const double bb = (dx * ux + dy * uy) + dz * uz;
    const double gap = ((dx * dx + dy * dy) + dz * dz) - 1.0;
    const double disc = bb * bb - ((ux * ux + uy * uy) + uz * uz) * gap;
    const double lhs = gap + D * bb;
    const unsigned can = static_cast<unsigned>(bb < 0.0) & static_cast<unsigned>(disc >= 0.0) &
                         (static_cast<unsigned>(gap <= 0.0) | static_cast<unsigned>(lhs < 0.0) |
                          static_cast<unsigned>(lhs * lhs < D * D * disc));
    gap_of[s] = gap, bb_of[s] = bb, disc_of[s] = disc;
    hit[m] = s;
    m += static_cast<int>(can);
  }
  return m;
}

namespace {
std::atomic<bool> baseline_only{false};
}  // namespace

void set_pair_filter_path(PairFilterPath path) { baseline_only.store(path == PairFilterPath::baseline); }

int filter_collision_candidates(const CandidateBlock& in, double* gap, double* bb, double* disc, std::int32_t* hit) {
  if (cpu_has_avx2() && !baseline_only.load(std::memory_order_relaxed)) return filter_collision_candidates_avx2(in, gap, bb, disc, hit);
  return filter_collision_candidates_baseline(in, gap, bb, disc, hit);
}

}  // namespace shallowbox::edmd
