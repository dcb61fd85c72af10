// Maps tier costs: one fixed-point solve (Newton from the zero-gravity closed form, gravity
// on, each waveform), the full fixed-point search of the fixed-point command, continuation
// points per second, and stability-scan cells per second (one thread).
#include <benchmark/benchmark.h>

#include "shallowbox/maps/closed_form.hpp"
#include "shallowbox/maps/continuation.hpp"
#include "shallowbox/maps/scan.hpp"

using namespace shallowbox;
using namespace shallowbox::maps;

namespace {

Scene s2(WaveformKind w) {
  return load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {std::string("drive.waveform=") + std::string(to_string(w))});
}

void BM_FixedPointSolve(benchmark::State& state, WaveformKind w) {
  const Scene s = s2(w);
  const SingleGrainModel m = single_grain_model(s, s.species_index("heavy"), true);
  const ClosedFormOrbit guess = zero_gravity_fixed_points(m).at(0);
  int iterations = 0;
  for (auto _ : state) {
    const PeriodicOrbit o = find_periodic_orbit(m, "bt", 1, {guess.bottom_impact_phase, guess.speed, Plate::bottom});
    if (o.status != OrbitStatus::converged) state.SkipWithError("no convergence");
    iterations = o.iterations;
    benchmark::DoNotOptimize(o.vertical_energy);
  }
  state.counters["newton_iterations"] = iterations;
}

void BM_AllFixedPoints(benchmark::State& state, WaveformKind w) {
  const Scene s = s2(w);
  const SingleGrainModel m = single_grain_model(s, s.species_index("heavy"), true);
  std::size_t n = 0;
  for (auto _ : state) n = find_periodic_orbits(m, 1).size();
  state.counters["orbits"] = static_cast<double>(n);
}

void BM_ContinuationPoints(benchmark::State& state, WaveformKind w) {
  const Scene s = s2(w);
  const int heavy = s.species_index("heavy");
  const SingleGrainModel m = single_grain_model(s, heavy, true);
  const ModelParameter A("drive.amplitude", s, heavy);
  const PeriodicOrbit start = find_periodic_orbits(m, 1, {}, {"bt"}).at(0);
  long points = 0;
  for (auto _ : state) points += static_cast<long>(continue_orbit(m, A, start, 0.3).points.size());
  state.counters["points_per_second"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
}

void BM_ScanCells(benchmark::State& state, WaveformKind w) {
  const Scene s = s2(w);
  const int heavy = s.species_index("heavy");
  const ScanAxis A{"drive.amplitude", 0.005, 0.2, 10}, alpha{"species.heavy.restitution", 0.5, 0.99, 10};
  long cells = 0;
  for (auto _ : state) cells += static_cast<long>(stability_scan(s, heavy, true, A, alpha, {0.0, 0.3, Plate::bottom}, {}).size());
  state.counters["cells_per_second"] = benchmark::Counter(static_cast<double>(cells), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(BM_FixedPointSolve, biparabolic, WaveformKind::biparabolic)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FixedPointSolve, sine, WaveformKind::sine)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_AllFixedPoints, biparabolic, WaveformKind::biparabolic)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AllFixedPoints, sine, WaveformKind::sine)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ContinuationPoints, biparabolic, WaveformKind::biparabolic)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ContinuationPoints, sine, WaveformKind::sine)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScanCells, biparabolic, WaveformKind::biparabolic)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScanCells, sine, WaveformKind::sine)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
