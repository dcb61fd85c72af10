// Event-driven engine core on the elastic hard-sphere gas (issue 4's reference case):
// collisions and events per second on one core, N from 10^3 to 10^5, for three event-queue
// arities (the measurement behind event_heap.hpp's choice), the pair filter's baseline
// path (no AVX2), and resident memory per sphere.
#include <benchmark/benchmark.h>

#include "resident_memory.hpp"

#include "shallowbox/edmd/collision_candidates.hpp"
#include "shallowbox/edmd/periodic_hard_spheres.hpp"

using namespace shallowbox::edmd;

namespace {

template <int Arity, PairFilterPath Path = PairFilterPath::automatic>
void BM_ElasticGas(benchmark::State& state) {
  set_pair_filter_path(Path);
  const int side = static_cast<int>(state.range(0));
  const double phi = static_cast<double>(state.range(1)) / 100.0;
  const GasState g = lattice_gas(side, phi, 1);
  BasicPeriodicHardSpheres<BasicEventHeap<Arity>> gas(g.box, g.positions, g.velocities);
  gas.run_collisions(static_cast<std::int64_t>(20) * side * side * side);  // melt the lattice first
  const std::int64_t c0 = gas.collisions(), e0 = gas.events();
  for (auto _ : state) gas.run_collisions(20000);
  const double collisions = static_cast<double>(gas.collisions() - c0), events = static_cast<double>(gas.events() - e0);
  state.counters["N"] = static_cast<double>(gas.size());
  state.counters["collisions_per_second"] = benchmark::Counter(collisions, benchmark::Counter::kIsRate);
  state.counters["ns_per_event"] =
      benchmark::Counter(events * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  set_pair_filter_path(PairFilterPath::automatic);
}


// Resident memory of the engine per sphere (the gas state's own vectors excluded: they are
// measured before the engine is built), N = 46^3 ~ 10^5 at packing fraction 0.2 (the
// loosest case, most cells per sphere).
void BM_MemoryPerSphere(benchmark::State& state) {
  const GasState g = lattice_gas(46, 0.2, 1);
  for (auto _ : state) {
    const double before = resident_bytes();
    PeriodicHardSpheres gas(g.box, g.positions, g.velocities);
    gas.run_collisions(1000);
    state.counters["bytes_per_sphere"] = (resident_bytes() - before) / static_cast<double>(gas.size());
  }
}

}  // namespace

// {cube side, packing fraction in %}: 4096 spheres at 0.3 and 0.45, then N = 10^3 .. 10^5 at 0.3.
#define SB_GAS_CASES ->Args({16, 30})->Args({16, 45})->Args({10, 30})->Args({22, 30})->Args({46, 30})->Unit(benchmark::kMillisecond)
BENCHMARK_TEMPLATE(BM_ElasticGas, 4) SB_GAS_CASES;
BENCHMARK_TEMPLATE(BM_ElasticGas, 2) SB_GAS_CASES;
BENCHMARK_TEMPLATE(BM_ElasticGas, 8) SB_GAS_CASES;
// What a CPU without AVX2 gets: the same engine with the pair filter's baseline path
// (bitwise the same run).
BENCHMARK_TEMPLATE(BM_ElasticGas, 8, PairFilterPath::baseline)->Args({16, 30})->Args({16, 45})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MemoryPerSphere)->Iterations(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
