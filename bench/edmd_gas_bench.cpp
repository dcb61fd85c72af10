// Event-driven engine core on the elastic hard-sphere gas (issue 4's reference case):
// collisions and events per second, one core, N from 10^3 to 10^5.
#include <benchmark/benchmark.h>

#include "shallowbox/edmd/periodic_hard_spheres.hpp"

using namespace shallowbox::edmd;

namespace {

void BM_ElasticGas(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const double phi = static_cast<double>(state.range(1)) / 100.0;
  const GasState g = lattice_gas(side, phi, 1);
  PeriodicHardSpheres gas(g.box, g.positions, g.velocities);
  gas.run_collisions(static_cast<std::int64_t>(20) * side * side * side);  // melt the lattice first
  const std::int64_t c0 = gas.collisions(), e0 = gas.events();
  for (auto _ : state) gas.run_collisions(20000);
  const double collisions = static_cast<double>(gas.collisions() - c0), events = static_cast<double>(gas.events() - e0);
  state.counters["N"] = static_cast<double>(gas.size());
  state.counters["collisions_per_second"] = benchmark::Counter(collisions, benchmark::Counter::kIsRate);
  state.counters["events_per_second"] = benchmark::Counter(events, benchmark::Counter::kIsRate);
}

}  // namespace

// {cube side, packing fraction in %}: 4096 spheres at 0.3 and 0.45, then N = 10^3 .. 10^5 at 0.3.
BENCHMARK(BM_ElasticGas)->Args({16, 30})->Args({16, 45})->Args({10, 30})->Args({22, 30})->Args({46, 30})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
