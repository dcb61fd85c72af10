// The lattice model: site updates per second on one core (10^4-site cluster) and the time to
// a burst-regularity prediction: CV to +-0.05 for an S2-size cluster (170 sites).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>

#include "shallowbox/analysis/events.hpp"
#include "shallowbox/analysis/statistics.hpp"
#include "shallowbox/lattice/chain_reaction.hpp"

using namespace shallowbox;
using namespace shallowbox::lattice;

namespace {

ChainReactionParameters defaults(long sites) {
  ChainReactionParameters p;
  p.sites = sites;
  p.quiescent_energy = 0.01 * p.excitation_energy;
  return p;
}

// Site updates per second of a model warmed up for 2000 periods, 1000 periods per iteration.
void measure_site_updates(benchmark::State& state, const ChainReactionParameters& p) {
  ChainReaction m(p);
  m.run(2000);
  const std::int64_t u0 = m.site_updates();
  for (auto _ : state) m.run(1000);
  state.counters["site_updates_per_second"] =
      benchmark::Counter(static_cast<double>(m.site_updates() - u0), benchmark::Counter::kIsRate);
}

void BM_SiteUpdates(benchmark::State& state) { measure_site_updates(state, defaults(state.range(0))); }

// The same with the bowl gathering the cluster (the bundled S2's derived rate, 1/1561 per
// period), the recompression law of the derived model.
ChainReactionParameters gathering(long sites) {
  ChainReactionParameters p = defaults(sites);
  p.gathering_rate = 1.0 / 1561.0;
  p.recompression_rate = 0.0;
  return p;
}
void BM_SiteUpdatesGathering(benchmark::State& state) { measure_site_updates(state, gathering(state.range(0))); }

// The same with the fronts' dephasing (docs/lattice.md, "Dephasing") at the values the fit of
// tools/validation_dephasing.sh gives the bundled S2 (front_noise 9.0, the gas's 14.8 light
// grains' worth per 170 sites, an excited grain 6 of them, the trapped grains' measured intake
// and release): one more pass over the trapped sites per period.
void BM_SiteUpdatesDephasing(benchmark::State& state) {
  ChainReactionParameters p = gathering(state.range(0));
  p.front_noise = 9.0, p.gas_exposure = 14.8 * static_cast<double>(state.range(0)) / 170.0, p.excited_weight = 6.0;
  p.trap_intake = 0.106, p.trap_release = 7.8e-4;
  measure_site_updates(state, p);
}

// Run in chunks until the CV's standard error (from 10 batches of bursts) is below 0.05.
void BM_TimeToCvEstimate(benchmark::State& state) {
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    ChainReaction m(defaults(170));
    std::vector<LatticeObservables> rows;
    double se = 1, cv = 0;
    long bursts = 0;
    while (se > 0.05 && m.periods() < 10000000) {
      m.run(20000, &rows);
      std::vector<double> e;
      for (const auto& r : rows) e.push_back(r.E_Hh);
      std::vector<double> t;
      for (const auto& b : analysis::detect_bursts(e).bursts) t.push_back(static_cast<double>(b.peak));
      bursts = static_cast<long>(t.size());
      if (t.size() < 100) continue;
      cv = analysis::interval_statistics(t).cv;
      std::vector<double> batch;
      const std::size_t per = t.size() / 10;
      for (int k = 0; k < 10; ++k)
        batch.push_back(analysis::interval_statistics(std::vector<double>(t.begin() + k * per, t.begin() + (k + 1) * per)).cv);
      double mean = 0, var = 0;
      for (double b : batch) mean += b / 10;
      for (double b : batch) var += (b - mean) * (b - mean) / 9;
      se = std::sqrt(var / 10);
    }
    state.counters["seconds_to_cv"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.counters["periods"] = static_cast<double>(m.periods());
    state.counters["bursts"] = static_cast<double>(bursts);
    state.counters["cv"] = cv;
    state.counters["cv_standard_error"] = se;
  }
}

}  // namespace

BENCHMARK(BM_SiteUpdates)->Arg(10000)->Arg(170)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SiteUpdatesGathering)->Arg(10000)->Arg(170)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SiteUpdatesDephasing)->Arg(10000)->Arg(170)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimeToCvEstimate)->Iterations(3)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
