#pragma once
// The inner loop of the gas engine's pair prediction (periodic_hard_spheres.cpp): for
// sphere i and each candidate k of its neighbour cells, with dr = r_i - r_k (k's position advanced to `now`, i's seen from k's periodic image) and
// dv = v_i - v_k,
//   gap = |dr|^2 - 1,   bb = dr . dv,   disc = bb^2 - |dv|^2 gap,
// and whether the pair can collide within `horizon` of now (approaching, bb < 0; not
// missing, disc >= 0; and dt = gap / (-bb + sqrt(disc)) < horizon, decided without the root
// as gap + horizon bb < horizon sqrt(disc)).  The caller takes the roots of the few that can.
//
// Two implementations of the same operations: AVX2, four candidates at a time (chosen at
// run time where the CPU has it), and a baseline one for any x86-64, one at a time.  Both
// are IEEE additions, multiplications and comparisons in the same order, with no fused
// multiply-add (the project builds with -ffp-contract=off), so they give bitwise the same
// results: a run does not depend on the machine it ran on.
// (tests/edmd/collision_candidates_test.cpp checks this, down to a whole gas run.)

#include <cstdint>

namespace shallowbox::edmd {

// A candidate is stored as (its sphere << image_bits | the row of seen_from it is seen
// from): one 32-bit word, so that the engine gathers a cell's three inline slots with one
// store (sphere indices below 2^26).
constexpr int image_bits = 5;

struct CandidateBlock {
  const double* bodies;            // 8 doubles per sphere: [x, y, z, t, vx, vy, vz, (unused)]
  const std::int32_t* candidate;   // candidate s, packed as above
  const double (*seen_from)[4];    // i's position minus each neighbour cell's image shift
  int count;                       // candidates; the arrays hold whole blocks of 4 beyond it
  double now;
  const double* vi;                // v_i
  double horizon;                  // only pairs colliding within it (may be +inf)
};

// Fills gap[s], bb[s], disc[s] for every s of the padded blocks and writes the candidates
// that can collide within the horizon (their s, ascending) to hit[0 .. returned count);
// hit needs 4 places beyond the count.  Entries past `count` (padding) are never hits.
int filter_collision_candidates(const CandidateBlock& in, double* gap, double* bb, double* disc, std::int32_t* hit);

// Which implementation filter_collision_candidates uses: the best this CPU has (the
// default) or the baseline one, for the test that a whole run does not depend on it and
// for the benchmark of what a CPU without AVX2 gets.  Set it between runs, not during one.
enum class PairFilterPath { automatic, baseline };
void set_pair_filter_path(PairFilterPath path);

// The two implementations behind it (for the test that they agree).
bool cpu_has_avx2();
int filter_collision_candidates_avx2(const CandidateBlock& in, double* gap, double* bb, double* disc,
                                     std::int32_t* hit);  // only where cpu_has_avx2()
int filter_collision_candidates_baseline(const CandidateBlock& in, double* gap, double* bb, double* disc,
                                         std::int32_t* hit);

}  // namespace shallowbox::edmd
