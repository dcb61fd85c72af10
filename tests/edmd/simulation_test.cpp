#include "shallowbox/edmd/simulation.hpp"

#include <gtest/gtest.h>

#include "shallowbox/core/errors.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

using namespace shallowbox;
using namespace shallowbox::edmd;

namespace {

Scene s2() { return load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml"); }

bool same_rows(const std::vector<PeriodObservables>& a, const std::vector<PeriodObservables>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(&a[k], &b[k], sizeof(PeriodObservables)) != 0) return false;
  return true;
}

}  // namespace

TEST(Simulation, RandomMixtureHasTheScenesGrainsAndNoOverlap) {
  const Scene s = s2();
  Simulation sim(s, 1);
  EXPECT_EQ(static_cast<long>(sim.grains().size()), s.grain_count());
  long heavy = 0;
  for (const Grain& g : sim.grains()) heavy += g.species == s.species_index("heavy");
  EXPECT_EQ(heavy, 170);
  EXPECT_EQ(sim.overlaps(), 0);
}

TEST(Simulation, ObservablesAreFiniteAndPhysical) {
  const Scene s = s2();
  Simulation sim(s, 2);
  for (int k = 0; k < 20; ++k) sim.run_period();
  ASSERT_EQ(sim.periods(), 20);
  for (const PeriodObservables& r : sim.observables()) {
    for (double x : {r.E_Hh, r.E_Hv, r.E_Lh, r.E_Lv, r.E_rot, r.delta, r.sigma_Hz, r.impulse_H, r.impulse_L}) {
      EXPECT_TRUE(std::isfinite(x));
    }
    EXPECT_GE(r.E_Hh, 0.0);
    EXPECT_GT(r.E_Hv, 0.0);
    EXPECT_GT(r.delta, 1.0);   // 170 grains spread over a 33 x 33 box
    EXPECT_LT(r.delta, 33.0);
    EXPECT_GT(r.plate_collisions, 0);
    // Over a period the plates push the grains up on balance against gravity: m g T per grain.
  }
  EXPECT_EQ(sim.overlaps(), 0);
  // Plate impulse over many periods balances the grains' weight: N m g T on average.
  double impulse = 0;
  for (const auto& r : sim.observables()) impulse += r.impulse_H + r.impulse_L;
  const double weight = (170 * 7.8 + 291 * 1.0) * s.drive.gravity_acceleration() * drive_period * 20;
  EXPECT_NEAR(impulse / weight, 1.0, 0.25);
}

TEST(Simulation, SameSeedSameRunAndResumeEqualsAnUninterruptedRun) {
  const Scene s = s2();
  SimulationOptions o;
  o.checkpoint_every = 10;
  Simulation straight(s, 3, o);
  for (int k = 0; k < 25; ++k) straight.run_period();

  const auto dir = std::filesystem::temp_directory_path() / "shallowbox_simulation_test";
  std::filesystem::create_directories(dir);
  // A checkpoint at any period boundary, due or not, resumes bitwise.
  for (int at : {10, 13}) {
    Simulation first(s, 3, o);
    for (int k = 0; k < at; ++k) first.run_period();
    first.write_checkpoint(dir / "checkpoint.bin");
    Simulation resumed(s, dir / "checkpoint.bin", o);
    EXPECT_EQ(resumed.periods(), at);
    EXPECT_EQ(resumed.seed(), 3u);
    for (int k = at; k < 25; ++k) resumed.run_period();
    EXPECT_TRUE(same_rows(straight.observables(), resumed.observables())) << "resumed at " << at;
    EXPECT_EQ(straight.events(), resumed.events());
  }

  Simulation again(s, 3, o);
  for (int k = 0; k < 25; ++k) again.run_period();
  EXPECT_TRUE(same_rows(straight.observables(), again.observables()));
  std::filesystem::remove_all(dir);
}

TEST(Simulation, WritingCheckpointsNeverChangesTheRun) {
  // The checkpoint cadence is I/O only: runs that write one every 3, 7 or no period agree bitwise.
  const Scene s = s2();
  const auto path = std::filesystem::temp_directory_path() / "shallowbox_cadence_checkpoint.bin";
  std::vector<std::vector<PeriodObservables>> runs;
  for (int every : {3, 7, 1000}) {
    SimulationOptions o;
    o.checkpoint_every = every;
    Simulation sim(s, 5, o);
    for (int k = 0; k < 22; ++k) {
      sim.run_period();
      if (sim.checkpoint_due()) sim.write_checkpoint(path);
    }
    runs.push_back(sim.observables());
  }
  EXPECT_TRUE(same_rows(runs[0], runs[1]));
  EXPECT_TRUE(same_rows(runs[0], runs[2]));
  std::filesystem::remove(path);
}

TEST(Simulation, CheckpointsOfAnotherRunOrCorruptOnesAreRefusedWithTheReason) {
  const Scene s = s2();
  const auto path = std::filesystem::temp_directory_path() / "shallowbox_identity_checkpoint.bin";
  Simulation sim(s, 2);
  sim.run_period();
  sim.write_checkpoint(path);
  auto refusal = [&](const Scene& scene) {
    try {
      Simulation resumed(scene, path);
    } catch (const CheckpointError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  Scene other = s;
  other.drive.amplitude = 0.055;
  EXPECT_NE(refusal(other).find("written for another scene: 'amplitude = 0.062"), std::string::npos) << refusal(other);
  Scene fewer = s;
  fewer.species[0].count -= 1;
  EXPECT_NE(refusal(fewer).find("grains"), std::string::npos) << refusal(fewer);
  // One flipped byte in the middle, then a truncation: the CRC-32 catches both.
  std::string bytes(static_cast<std::size_t>(std::filesystem::file_size(path)), '\0');
  std::ifstream(path, std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  for (const std::string& bad : {std::string(bytes).replace(bytes.size() / 2, 1, 1, static_cast<char>(bytes[bytes.size() / 2] ^ 1)),
                                 bytes.substr(0, bytes.size() - 9), bytes + "trailing"}) {
    { std::ofstream(path, std::ios::binary) << bad; }
    EXPECT_NE(refusal(s).find("corrupt checkpoint"), std::string::npos) << refusal(s);
  }
  std::filesystem::remove(path);
}

TEST(Simulation, BadCheckpointsAreNamed) {
  const Scene s = s2();
  const auto path = std::filesystem::temp_directory_path() / "shallowbox_bad_checkpoint.bin";
  { std::ofstream(path) << "not a checkpoint"; }
  try {
    Simulation sim(s, path);
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("not a shallowbox checkpoint"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

namespace {
// A run of `periods` that must end sound: finite observables, no overlap.
void expect_sound_run(const Scene& s, int periods) {
  Simulation sim(s, 9);
  for (int k = 0; k < periods; ++k) sim.run_period();
  for (const PeriodObservables& r : sim.observables())
    for (double x : {r.E_Hh, r.E_Hv, r.E_Lh, r.E_Lv, r.E_rot, r.delta, r.sigma_Hz, r.impulse_H, r.impulse_L})
      ASSERT_TRUE(std::isfinite(x));
  EXPECT_EQ(sim.overlaps(), 0);
  for (const Grain& g : sim.grains()) {
    EXPECT_GE(g.position.z(), 0.5 - 1e-9);  // at a period start the bottom is at Z = 0
    EXPECT_LE(g.position.z(), s.box.height - 0.5 + 1e-9);
  }
}
}  // namespace

TEST(SimulationExtremes, BoxOnlyOnePercentTallerThanAGrainRunsSoundly) {
  // L_z = 1.01 sigma: a gap of 0.01 sigma, ~100 plate impacts per horizontal diameter.
  expect_sound_run(load_scene(SHALLOWBOX_MODELS_DIR "/S1.toml", {"box.height=1.01", "species.light.count=300",
                                                                 "species.heavy.count=150"}),
                   20);
}

TEST(SimulationExtremes, MassRatioOfAThousandRunsSoundly) {
  expect_sound_run(load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"species.heavy.mass=1000"}), 20);
}

TEST(SimulationVariants, EachSceneGetsTheEngineThatDoesOnlyWhatItDeclares) {
  EXPECT_EQ(Simulation(s2(), 1).engine_variant(), "biparabolic, rough, bowl");
  const std::vector<std::string> smooth_flat{"box.bottom=flat", "species.heavy.static_friction=0",
                                             "species.heavy.dynamic_friction=0", "species.light.static_friction=0",
                                             "species.light.dynamic_friction=0"};
  const Scene sf = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", smooth_flat);
  EXPECT_EQ(Simulation(sf, 1).engine_variant(), "biparabolic, smooth, flat");
  EXPECT_EQ(Simulation(load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"box.bottom=flat"}), 1).engine_variant(),
            "biparabolic, rough, flat");
  SimulationOptions general;
  general.general_engine = true;
  EXPECT_EQ(Simulation(sf, 1, general).engine_variant(), "biparabolic, rough, bowl");
  // Rough variants refuse nothing; the smooth one refuses friction.
  EXPECT_THROW((ShallowBox<BiparabolicDrive, false, true>(s2(), {})), InputError);
  EXPECT_THROW((ShallowBox<BiparabolicDrive, true, false>(s2(), {})), InputError);  // S2 has a bowl
}

TEST(SimulationVariants, SmoothFlatEngineRunsTheSamePhysicsAsTheGeneralOne) {
  // Same scene, same seed: the specialised and the general engine agree until round-off
  // differences (1e-16 per collision) are amplified by the dynamics; over the first
  // period they agree to 1e-9.
  const Scene sf = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml",
                              {"box.bottom=flat", "species.heavy.static_friction=0", "species.heavy.dynamic_friction=0",
                               "species.light.static_friction=0", "species.light.dynamic_friction=0"});
  SimulationOptions general;
  general.general_engine = true;
  Simulation fast(sf, 4), slow(sf, 4, general);
  fast.run_period();
  slow.run_period();
  const PeriodObservables &a = fast.observables()[0], &b = slow.observables()[0];
  EXPECT_NEAR(a.E_Hv, b.E_Hv, 1e-9 * b.E_Hv);
  EXPECT_NEAR(a.E_Lh, b.E_Lh, 1e-9 * b.E_Lh);
  EXPECT_NEAR(a.impulse_H, b.impulse_H, 1e-9 * std::abs(b.impulse_H));
  EXPECT_EQ(a.pair_collisions, b.pair_collisions);
  EXPECT_EQ(a.E_rot, 0.0);
  EXPECT_EQ(b.E_rot, 0.0);
}

// A run started from another run's grains at a period boundary continues that run: the engine
// re-predicts every event from the positions and velocities alone, so the next period agrees
// to round-off (and the two then drift apart as a chaotic system does, which is what makes
// branching several runs off one slightly perturbed state useful).
TEST(Simulation, StartedFromAnotherRunsGrainsItContinuesThatRun) {
  const Scene s = s2();
  Simulation parent(s, 4);
  for (int k = 0; k < 12; ++k) parent.run_period();
  Simulation branch(s, parent.grains(), 9, "the parent at period 12");
  EXPECT_EQ(branch.periods(), 0);
  EXPECT_EQ(branch.seed(), 9u);
  EXPECT_EQ(branch.overlaps(), 0);
  parent.run_period();
  branch.run_period();
  const PeriodObservables &p = parent.observables().back(), &b = branch.observables().front();
  for (auto [x, y] : {std::pair{p.E_Hh, b.E_Hh}, {p.E_Hv, b.E_Hv}, {p.E_Lh, b.E_Lh}, {p.E_Lv, b.E_Lv}, {p.E_rot, b.E_rot},
                      {p.delta, b.delta}, {p.sigma_Hz, b.sigma_Hz}, {p.impulse_H, b.impulse_H}})
    EXPECT_NEAR(y, x, 1e-9 * std::abs(x)) << "period 13";
  EXPECT_EQ(b.plate_collisions, p.plate_collisions);
  EXPECT_EQ(b.cluster_size, p.cluster_size);
  for (std::size_t i = 0; i < parent.grains().size(); ++i)
    EXPECT_LT((branch.grains()[i].position - parent.grains()[i].position).norm(), 1e-9) << "grain " << i;
}

TEST(Simulation, GrainsThatAreNotAStateOfTheScenesBoxAreRefusedSayingWhy) {
  const Scene s = s2();
  Simulation parent(s, 4);
  parent.run_period();
  const std::vector<Grain> good = parent.grains();
  auto refused = [&](std::vector<Grain> gs, const std::string& part) {
    try {
      Simulation sim(s, std::move(gs), 1, "state.h5");
      ADD_FAILURE() << "accepted; expected: " << part;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("state.h5: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  auto fewer = good;
  fewer.pop_back();
  refused(fewer, "grains of species");
  auto overlapping = good;
  overlapping[1].position = overlapping[0].position + Vec3(0.5, 0, 0);
  refused(overlapping, "overlapping grains");
  auto below = good;
  below[0].position.z() = -0.2;  // through the bottom
  refused(below, "not between the plates");
  auto outside = good;
  outside[0].position.x() = s.box.length_x + 1.0;
  refused(outside, "outside the box");
  auto nan = good;
  nan[0].velocity.y() = std::nan("");
  refused(nan, "not a finite number");
  auto unknown = good;
  unknown[0].species = 5;
  refused(unknown, "species index 5");
}
