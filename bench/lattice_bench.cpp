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

void BM_SiteUpdates(benchmark::State& state) {
  ChainReaction m(defaults(state.range(0)));
  m.run(2000);
  const std::int64_t u0 = m.site_updates();
  for (auto _ : state) m.run(1000);
  state.counters["site_updates_per_second"] =
      benchmark::Counter(static_cast<double>(m.site_updates() - u0), benchmark::Counter::kIsRate);
}

// The same with the bowl gathering the cluster (the bundled S2's derived rate, 1/1561 per
// period), the recompression law of the derived model.
void BM_SiteUpdatesGathering(benchmark::State& state) {
  ChainReactionParameters p = defaults(state.range(0));
  p.gathering_rate = 1.0 / 1561.0;
  p.recompression_rate = 0.0;
  ChainReaction m(p);
  m.run(2000);
  const std::int64_t u0 = m.site_updates();
  for (auto _ : state) m.run(1000);
  state.counters["site_updates_per_second"] =
      benchmark::Counter(static_cast<double>(m.site_updates() - u0), benchmark::Counter::kIsRate);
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
BENCHMARK(BM_TimeToCvEstimate)->Iterations(3)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
