#include "shallowbox/runs/run_directory.hpp"
#include "shallowbox/runs/run_analysis.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/lattice/lattice_scene.hpp"
#include "run_fixtures.hpp"

using namespace shallowbox;
namespace fs = std::filesystem;

using test_runs::fresh_dir;

namespace {
Scene small_s2() {
  return load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"species.heavy.count=30", "species.light.count=50"});
}
}  // namespace

TEST(RunDirectory, ASimulatorRunsObservablesReadBackAsTheRowsItWrote) {
  const Scene scene = small_s2();
  edmd::Simulation sim(scene, 3);
  for (int k = 0; k < 40; ++k) sim.run_period();
  const runs::RunDirectory run{fresh_dir("simulator_run")};
  write_resolved_scene(run.dir, scene);
  runs::write_observables(run, scene, sim.observables());
  ASSERT_TRUE(run.readable());
  const analysis::RunSeries read = runs::read_series(run, 5);
  const analysis::RunSeries direct = runs::series(sim.observables(), 5);
  ASSERT_EQ(read.E_Hh.size(), 35u);
  EXPECT_EQ(read.E_Hh, direct.E_Hh);
  EXPECT_EQ(read.E_Hv, direct.E_Hv);
  EXPECT_EQ(read.E_Lh, direct.E_Lh);
  EXPECT_EQ(read.delta, direct.delta);
  EXPECT_EQ(read.sigma_Hz, direct.sigma_Hz);
  EXPECT_EQ(read.cluster_size, direct.cluster_size);
  EXPECT_EQ(read.cluster_light_inside, direct.cluster_light_inside);
  EXPECT_EQ(read.E_Hh.front(), sim.observables()[5].E_Hh);  // the skip drops the first rows
}

TEST(RunDirectory, EveryObservableColumnStatesItsUnitsAndMeaning) {
  edmd::Simulation sim(small_s2(), 1);
  sim.run_period();
  for (const runs::Column& c : runs::observables_columns(sim.observables())) {
    EXPECT_FALSE(c.units.empty()) << c.name;
    EXPECT_FALSE(c.meaning.empty()) << c.name;
    EXPECT_EQ(c.real.size() + c.count.size(), 1u) << c.name;
  }
}

TEST(RunDirectory, ALatticeRunIsReadByTheSameReaderWithTheClusterColumnsButNoLightGrainEnergy) {
  Scene scene = small_s2();
  scene.lattice = LatticeSettings{};
  const test_runs::LatticeRun l = test_runs::lattice_run("lattice_run", scene, 100);
  const auto& rows = l.rows;
  const analysis::RunSeries s = runs::read_series(l.run, 0);
  ASSERT_EQ(s.E_Hh.size(), 100u);
  for (std::size_t t = 0; t < rows.size(); ++t) EXPECT_EQ(s.E_Hh[t], rows[t].E_Hh);
  EXPECT_TRUE(s.E_Lh.empty());
  // The simulator's cluster columns, so that the analysis bins the lattice's density too.
  ASSERT_EQ(s.cluster_area_fraction.size(), 100u);
  for (std::size_t t = 0; t < rows.size(); ++t) {
    EXPECT_EQ(s.cluster_area_fraction[t], rows[t].area_fraction);
    EXPECT_EQ(s.cluster_size[t], static_cast<double>(rows[t].cluster_size));
    EXPECT_EQ(s.cluster_light_inside[t], static_cast<double>(rows[t].light_inside));
    EXPECT_EQ(s.cluster_offset[t], 0.0);
  }
}

// A long table is stored deflated (chunked, shuffled) and reads back value for value; the
// lattice's constant columns then cost almost nothing, so the file is far below plain storage.
TEST(RunDirectory, ALongTableIsStoredDeflatedAndReadsBackExactly) {
  Scene scene = small_s2();
  scene.lattice = LatticeSettings{};
  const test_runs::LatticeRun l = test_runs::lattice_run("lattice_long_run", scene, 20000);
  const analysis::RunSeries s = runs::read_series(l.run, 0);
  ASSERT_EQ(s.delta.size(), 20000u);
  for (std::size_t t = 0; t < l.rows.size(); ++t) {
    ASSERT_EQ(s.delta[t], l.rows[t].delta) << t;
    ASSERT_EQ(s.cluster_area_fraction[t], l.rows[t].area_fraction) << t;
    ASSERT_EQ(s.cluster_size[t], static_cast<double>(l.rows[t].cluster_size)) << t;
  }
  const std::size_t plain = runs::observables_columns(l.rows).size() * 20000 * 8;
  EXPECT_LT(fs::file_size(l.run.observables()), plain / 2);
}

TEST(RunDirectory, ASkipThatLeavesTooFewPeriodsIsBadInputSayingSo) {
  edmd::Simulation sim(small_s2(), 1);
  for (int k = 0; k < 20; ++k) sim.run_period();
  const runs::RunDirectory run{fresh_dir("short_run")};
  runs::write_observables(run, small_s2(), sim.observables());
  try {
    runs::read_series(run, 10);
    ADD_FAILURE() << "a skip of 10 in a 20-period run was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--skip 10: the run has 20 periods"), std::string::npos) << e.what();
  }
  EXPECT_THROW(runs::series(sim.observables(), 10), InputError);
}

TEST(RunDirectory, AMissingOrDamagedSummaryReadsAsEmpty) {
  const runs::RunDirectory run{fresh_dir("summaries")};
  EXPECT_TRUE(runs::read_summary(run).empty());
  std::ofstream(run.summary()) << "{\"periods\": 12";  // cut short by a kill
  EXPECT_TRUE(runs::read_summary(run).empty());
  std::ofstream(run.summary()) << "{\"periods\": 12, \"wall_seconds\": 1.5}\n";
  EXPECT_EQ(runs::read_summary(run).value("periods", 0L), 12);
}

// A run directory analysed as `analyze` reports it: the statistics of its series with the
// scene's levels, the burst sizes' power law once there are 20 bursts, the snapshots'
// segregation; what is not a run, or has no bursts to analyse, is refused by name.
TEST(RunReport, ARunDirectoryIsAnalysedWithItsScenesLevels) {
  const test_runs::LatticeRun l = test_runs::lattice_run("report_run", load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml"), 30000);
  const runs::RunReport r = runs::analyze_run(l.run, 1000);
  EXPECT_EQ(r.statistics.periods, 29000);
  EXPECT_EQ(r.setup.reference, BurstReference::fixed_point);  // the bundled scene's [analysis]
  EXPECT_GE(r.statistics.detection.bursts.size(), 20u);
  ASSERT_TRUE(r.size_power_law.has_value());
  EXPECT_TRUE(r.segregation.empty());  // no snapshots
  const nlohmann::json j = runs::run_report_json(r);
  EXPECT_EQ(j["bursts"].get<long>(), static_cast<long>(r.statistics.detection.bursts.size()));
  EXPECT_EQ(j["skipped_periods"].get<long>(), 1000);
  EXPECT_TRUE(j.contains("burst_size_power_law") && j.contains("segregation"));
  EXPECT_NE(runs::spectrum_csv(r.statistics).find("frequency[1/T],power[(m_L*(sigma*omega)^2)^2*T],power_delta[sigma^2*T]\n"), std::string::npos);

  const runs::RunDirectory empty{fresh_dir("report_empty")};
  try {
    runs::analyze_run(empty, 0);
    ADD_FAILURE() << "an empty directory was analysed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no observables.h5"), std::string::npos) << e.what();
  }
}

// One scene for an ensemble: the seed, the length, the file cadence, the description and the
// other tiers' settings may differ between its runs; the physics and [analysis] may not.
TEST(RunDirectory, AnEnsemblesRunsAreOneSceneWhateverTheirSeedsAndTheOtherTiersSettings) {
  const Scene a = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  const Scene b = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml",
                             {"simulation.seed=7", "simulation.periods=50", "simulation.snapshot_every=10",
                              "lattice.light_trigger=0.5", "maps.max_points=20", "description=another text"});
  EXPECT_TRUE(runs::same_simulated_scene(a, b));
  EXPECT_FALSE(runs::same_simulated_scene(a, load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"box.height=1.75"})));
  EXPECT_FALSE(runs::same_simulated_scene(a, load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"analysis.burst_min_gap=10"})));
}

// A snapshot read back gives the grains it was taken of; one of another box or species is
// refused, naming the file and what differs.
TEST(RunDirectory, ASnapshotsGrainsAreTheScenesOrRefusedNamingWhatDiffers) {
  const Scene scene = small_s2();
  edmd::Simulation sim(scene, 3);
  for (int k = 0; k < 3; ++k) sim.run_period();
  const fs::path dir = fresh_dir("snapshot_grains");
  runs::write_snapshot_files(dir, "state", runs::snapshot(scene, sim));
  const runs::Snapshot snap = runs::read_snapshot(dir / "state.h5");
  const std::vector<edmd::Grain> gs = runs::grains_from_snapshot(scene, snap, "state.h5");
  ASSERT_EQ(gs.size(), sim.grains().size());
  for (std::size_t i = 0; i < gs.size(); ++i) {
    EXPECT_EQ(gs[i].position, sim.grains()[i].position);
    EXPECT_EQ(gs[i].velocity, sim.grains()[i].velocity);
    EXPECT_EQ(gs[i].spin, sim.grains()[i].spin);
    EXPECT_EQ(gs[i].species, sim.grains()[i].species);
  }
  auto refused = [&](const Scene& other, const std::string& part) {
    try {
      runs::grains_from_snapshot(other, snap, "state.h5");
      ADD_FAILURE() << "accepted; expected: " << part;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("state.h5: " + part), std::string::npos) << e.what();
    }
  };
  refused(load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"species.heavy.count=30", "species.light.count=50", "box.height=1.7"}),
          "taken in a box with box.height = 1.78, the scene has 1.7");
  refused(load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"species.heavy.count=30", "species.light.count=50", "species.heavy.mass=5"}),
          "species \"heavy\" has mass 7.8, the scene has species.heavy.mass = 5");
  refused(load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml",
                     {"species.heavy.count=30", "species.light.count=50", "box.boundaries=periodic", "box.bottom=flat"}),
          "taken with walled sides");
  runs::Snapshot renamed = snap;
  renamed.species_names[0] = "dust";
  EXPECT_THROW(runs::grains_from_snapshot(scene, renamed, "state.h5"), InputError);
}
