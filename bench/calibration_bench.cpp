// Calibration and prediction costs: one objective evaluation (2 S2-sized targets x 4
// replicates of 10^5 T: what calibrate pays per trial parameter set) on 1 and 2 threads,
// and one burst prediction of the bundled calibrated S2 scene (8 x 10^5 T).
#include <benchmark/benchmark.h>
#include <omp.h>

#include "shallowbox/calibration/lattice_calibration.hpp"
#include "shallowbox/calibration/prediction.hpp"
#include "shallowbox/lattice/lattice_scene.hpp"

using namespace shallowbox;
using namespace shallowbox::calibration;

namespace {

Scene s2() { return load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml"); }

// A target made by the lattice itself (the cost does not depend on where the bursts came from).
CalibrationTarget target(std::uint64_t seed) {
  CalibrationTarget t;
  t.name = "lattice seed " + std::to_string(seed);
  t.scene = s2();
  lattice::ChainReactionParameters p = lattice::lattice_parameters(t.scene).parameters;
  p.seed = seed;
  lattice::ChainReaction m(p);
  std::vector<lattice::LatticeObservables> rows;
  m.run(100000, &rows);
  std::vector<double> e, d;
  for (const auto& r : rows) e.push_back(r.E_Hh), d.push_back(r.delta);
  BurstStatisticsOptions o;
  o.bursts.threshold = 100, o.bursts.hysteresis = 10, o.bursts.min_gap = 500;
  t.samples = burst_samples(e, d, o);
  t.baseline = p.quiescent_energy;
  finish_target(t);
  return t;
}

void BM_ObjectiveEvaluation(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  ObjectiveOptions oo;
  oo.statistics.bursts.threshold = 100, oo.statistics.bursts.hysteresis = 10, oo.statistics.bursts.min_gap = 500;
  const LatticeObjective objective({target(101), target(102)}, default_free_parameters(), oo);
  const std::vector<double> u = objective.to_unit({9.43e-6, 5.03e-4, 1.0, 0.506, 0.362});
  for (auto _ : state) benchmark::DoNotOptimize(objective.evaluate_unit(u).chi2);
  state.counters["lattice_periods"] = 2 * 4 * 1e5;
}
BENCHMARK(BM_ObjectiveEvaluation)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PredictBursts(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const Scene scene = s2();
  for (auto _ : state) benchmark::DoNotOptimize(predict_bursts(scene).value.mean_period());
}
BENCHMARK(BM_PredictBursts)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
