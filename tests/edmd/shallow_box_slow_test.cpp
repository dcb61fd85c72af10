// Validations that take long: label "slow", outside the default test run (ctest -L slow).
#include "long_run_check.hpp"

using namespace shallowbox;
using namespace shallowbox::edmd;

TEST(ShallowBoxSlow, ImpactPhaseStaysExactOverAMillionPeriods) { long_run::expect_phase_exact_after(1000000); }

#include <chrono>
#include <cstdio>

#include "shallowbox/edmd/simulation.hpp"

TEST(ShallowBoxSlow, AHundredThousandGrainsRunSoundly) {
  // 10^5 grains (ρ = 0.72) in a 330 x 330 periodic S1 box; the 1.01 sigma start lattice
  // has 326^2 = 106276 sites.
  const Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S1.toml",
                             {"box.length_x=330", "box.length_y=330", "species.light.count=50000", "species.heavy.count=50000"});
  Simulation sim(s, 3);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < 5; ++k) sim.run_period();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("10^5 grains: 5 periods, %lld events, %.3g events/s\n", static_cast<long long>(sim.events()),
              static_cast<double>(sim.events()) / seconds);
  EXPECT_EQ(sim.overlaps(), 0);
  for (const PeriodObservables& r : sim.observables()) {
    EXPECT_TRUE(std::isfinite(r.E_Hv));
    EXPECT_GT(r.plate_collisions, 100000);
  }
}
