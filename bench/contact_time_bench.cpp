// Contact-time solver throughput: calls per second for each waveform on the flights a grain
// of the paper's scenes makes (just off the bottom, towards the lid), and the same with the
// bowl bottom.  Flights are drawn once, with a fixed seed, so every run times the same work.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "shallowbox/core/contact_time.hpp"

using namespace shallowbox;

namespace {

struct SceneLike {
  double amplitude, gravity, height;
};
constexpr SceneLike s2{0.062, 1.0 / 121.0, 1.78};  // S2: A = 0.062, w = 11
constexpr SceneLike s1{0.15, 1.0 / 49.0, 1.82};    // S1: A = 0.15, w = 7

struct Flight {
  PlateGap lid, bottom;
};

template <class Drive>
std::vector<Flight> flights(const Drive& drive, const SceneLike& s, bool bowl) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const BowlShape shape{16.5, 16.5, bowl ? 0.01 * s.height / (16.5 * 16.5) : 0.0};
  std::vector<Flight> out(4096);
  for (Flight& f : out) {
    const double t0 = 2.0 * pi * U(rng);
    const double x = 33.0 * U(rng), y = 33.0 * U(rng), vx = 0.2 * (U(rng) - 0.5), vy = 0.2 * (U(rng) - 0.5);
    const double dx = x - 16.5, dy = y - 16.5;
    const double z = drive.position(t0) + 0.5 + shape.curvature * (dx * dx + dy * dy);
    const double vz = drive.velocity(t0) + 0.05 + 0.55 * U(rng);  // leaving the bottom
    f.lid = lid_gap(t0, z, vz, s.gravity, s.height);
    f.bottom = bowl ? bottom_gap_bowl(t0, x, y, z, vx, vy, vz, s.gravity, shape) : bottom_gap(t0, z, vz, s.gravity);
  }
  return out;
}

template <class Drive>
void BM_FirstContact(benchmark::State& state, const SceneLike& s, bool bowl, bool lid) {
  const Drive drive(s.amplitude);
  const std::vector<Flight> fs = flights(drive, s, bowl);
  std::size_t k = 0;
  long iterations = 0, calls = 0;
  for (auto _ : state) {
    const Flight& f = fs[k++ & (fs.size() - 1)];
    const PlateGap& gap = lid ? f.lid : f.bottom;
    const ContactResult r = first_plate_contact(drive, gap, gap.t0 + 4.0 * drive_period);
    benchmark::DoNotOptimize(r.time);
    iterations += r.iterations;
    ++calls;
  }
  state.SetItemsProcessed(calls);
  state.counters["solver_steps_per_call"] = static_cast<double>(iterations) / static_cast<double>(calls);
}

// BENCHMARK_CAPTURE takes no template arguments: one named function per waveform.
void BM_Biparabolic(benchmark::State& state, const SceneLike& s, bool bowl, bool lid) {
  BM_FirstContact<BiparabolicDrive>(state, s, bowl, lid);
}
void BM_Sine(benchmark::State& state, const SceneLike& s, bool bowl, bool lid) {
  BM_FirstContact<SineDrive>(state, s, bowl, lid);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Biparabolic, S2_lid, s2, false, true);
BENCHMARK_CAPTURE(BM_Sine, S2_lid, s2, false, true);
BENCHMARK_CAPTURE(BM_Biparabolic, S2_bowl_bottom, s2, true, false);
BENCHMARK_CAPTURE(BM_Sine, S2_bowl_bottom, s2, true, false);
BENCHMARK_CAPTURE(BM_Biparabolic, S1_lid, s1, false, true);
BENCHMARK_CAPTURE(BM_Sine, S1_lid, s1, false, true);
BENCHMARK_CAPTURE(BM_Biparabolic, S1_flat_bottom, s1, false, false);
BENCHMARK_CAPTURE(BM_Sine, S1_flat_bottom, s1, false, false);

BENCHMARK_MAIN();
