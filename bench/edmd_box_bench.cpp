// The simulator on the paper's scenes: events per second on one core for S1 and S2 (after a
// warm-up that lets the grains settle from the random start), and resident memory per
// grain of the engine.
#include <benchmark/benchmark.h>

#include "resident_memory.hpp"

#include "shallowbox/edmd/simulation.hpp"

using namespace shallowbox;
using namespace shallowbox::edmd;

namespace {

void BM_Scene(benchmark::State& state, const char* file, int warmup) {
  const Scene s = load_scene(std::string(SHALLOWBOX_MODELS_DIR) + "/" + file);
  Simulation sim(s, 1);
  for (int k = 0; k < warmup; ++k) sim.run_period();
  const std::int64_t e0 = sim.events();
  for (auto _ : state) sim.run_period();
  state.counters["grains"] = static_cast<double>(s.grain_count());
  state.counters["events_per_second"] = benchmark::Counter(static_cast<double>(sim.events() - e0), benchmark::Counter::kIsRate);
  state.counters["events_per_period"] = static_cast<double>(sim.events() - e0) / static_cast<double>(state.iterations());
}

// The same frictionless flat-bottom S2 on the variant made for it and on the general one
// (rough grains, bowl possible): what static specialisation saves.
void BM_SmoothFlatS2(benchmark::State& state, bool general) {
  const Scene s = load_scene(std::string(SHALLOWBOX_MODELS_DIR) + "/S2_A0.062.toml",
                             {"box.bottom=flat", "species.heavy.static_friction=0", "species.heavy.dynamic_friction=0",
                              "species.light.static_friction=0", "species.light.dynamic_friction=0"});
  SimulationOptions o;
  o.general_engine = general;
  Simulation sim(s, 1, o);
  for (int k = 0; k < 300; ++k) sim.run_period();
  const std::int64_t e0 = sim.events();
  for (auto _ : state) sim.run_period();
  state.SetLabel(sim.engine_variant());
  state.counters["events_per_second"] = benchmark::Counter(static_cast<double>(sim.events() - e0), benchmark::Counter::kIsRate);
}


void BM_MemoryPerGrain(benchmark::State& state) {
  const Scene s = load_scene(std::string(SHALLOWBOX_MODELS_DIR) + "/S1.toml",
                             {"box.length_x=330", "box.length_y=330", "species.light.count=50000", "species.heavy.count=50000"});
  for (auto _ : state) {
    const double before = resident_bytes();
    Simulation sim(s, 1);
    state.counters["bytes_per_grain"] = (resident_bytes() - before) / static_cast<double>(s.grain_count());
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_Scene, S2_A0_062, "S2_A0.062.toml", 2000)->MinTime(3.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Scene, S2_A0_055, "S2_A0.055.toml", 2000)->MinTime(3.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Scene, S1, "S1.toml", 200)->MinTime(3.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SmoothFlatS2, specialised, false)->MinTime(3.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SmoothFlatS2, general, true)->MinTime(3.0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MemoryPerGrain)->Iterations(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
