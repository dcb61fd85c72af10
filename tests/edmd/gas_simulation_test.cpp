#include "shallowbox/edmd/gas_simulation.hpp"

#include <gtest/gtest.h>

#include "shallowbox/core/errors.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>

using namespace shallowbox;
using namespace shallowbox::edmd;

TEST(GasSimulation, BundledGasSceneGivesTheEnskogMeanFreeTimeWithinTwoPercent) {
  const Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/validation/hard_sphere_gas.toml");
  GasSimulation sim(s, 11, 1000);
  for (int k = 0; k < 40; ++k) sim.run_period();  // ~4e5 collisions
  EXPECT_NEAR(sim.mean_free_time() / sim.enskog_mean_free_time(), 1.0, 0.02)
      << sim.mean_free_time() << " vs Enskog " << sim.enskog_mean_free_time();
  for (const GasObservables& r : sim.observables()) EXPECT_NEAR(r.temperature, 1.0, 1e-9);  // elastic: kT stays kT0
  EXPECT_EQ(sim.overlaps(), 0);
}

TEST(GasSimulation, BinaryMixtureConservesMomentumAndEnergyAndResumesBitwise) {
  Scene s = parse_scene(R"(
[box]
kind = "periodic_3d"
length_x = 12.0
[[species]]
name = "heavy"
mass = 7.8
count = 200
restitution = 1.0
[[species]]
name = "light"
mass = 1.0
count = 300
restitution = 1.0
)",
                        "mixture.toml");
  GasSimulation straight(s, 5, 5);
  const double e0 = straight.engine().kinetic_energy();
  EXPECT_LT(straight.engine().momentum().norm(), 1e-12);
  for (int k = 0; k < 10; ++k) straight.run_period();
  EXPECT_GT(straight.collisions(), 5000);
  EXPECT_LT(std::abs(straight.engine().kinetic_energy() - e0) / e0, 1e-12);
  EXPECT_LT(straight.engine().momentum().norm(), 1e-10);

  const auto path = std::filesystem::temp_directory_path() / "shallowbox_gas_checkpoint.bin";
  GasSimulation first(s, 5, 5);
  for (int k = 0; k < 5; ++k) first.run_period();
  first.write_checkpoint(path);
  GasSimulation resumed(s, path, 5);
  for (int k = 0; k < 5; ++k) resumed.run_period();
  EXPECT_EQ(resumed.events(), straight.events());
  const auto a = straight.engine().positions(), b = resumed.engine().positions();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  std::filesystem::remove(path);
}

TEST(GasSimulation, RefusesAShallowBoxScene) {
  const Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  EXPECT_THROW(GasSimulation(s, 1, 10), InputError);
}
