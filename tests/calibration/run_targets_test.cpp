#include "shallowbox/calibration/run_targets.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "shallowbox/calibration/prediction.hpp"
#include "shallowbox/calibration/validation.hpp"
#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/edmd/simulation.hpp"
#include "shallowbox/lattice/lattice_scene.hpp"
#include "shallowbox/runs/run_directory.hpp"
#include "../runs/run_fixtures.hpp"

using namespace shallowbox;
namespace fs = std::filesystem;

using test_runs::fresh_dir;
using test_runs::LatticeRun;

namespace {
// A lattice run of the bundled S2 as a run directory: ~20 bursts in 10^4 T.
LatticeRun lattice_run(const std::string& name) {
  return test_runs::lattice_run(name, load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml"), 10000);
}
}  // namespace

TEST(RunTargets, ARunDirectorysBurstsAreThoseOfItsSeriesMeasuredAsItsSceneSays) {
  const LatticeRun r = lattice_run("target_run");
  const calibration::BurstStatisticsOptions options = calibration::burst_statistics_options(r.scene);
  const calibration::RunBursts loaded = calibration::load_run_bursts(r.run.dir, 500, options);
  std::vector<double> e, d;
  for (std::size_t t = 500; t < r.rows.size(); ++t) e.push_back(r.rows[t].E_Hh), d.push_back(r.rows[t].delta);
  const calibration::BurstSamples direct = calibration::burst_samples(e, d, calibration::for_scene(options, r.scene));
  ASSERT_GE(direct.bursts(), 3);
  EXPECT_EQ(loaded.samples.periods, 9500);
  EXPECT_EQ(loaded.samples.intervals, direct.intervals);
  EXPECT_EQ(loaded.samples.sizes, direct.sizes);
  EXPECT_EQ(loaded.samples.peaks, direct.peaks);
  EXPECT_EQ(loaded.samples.jumps, direct.jumps);
  EXPECT_EQ(loaded.scene, r.scene);
  EXPECT_GT(loaded.baseline, 0.0);
  EXPECT_EQ(loaded.wall_seconds, 0.0);  // no summary.json

  const calibration::CalibrationTarget t = calibration::load_calibration_target(r.run.dir, std::nullopt, 500, options);
  EXPECT_EQ(t.name, r.run.dir.string());
  EXPECT_FALSE(t.scene.lattice.has_value());  // the scene being calibrated supplies the model
  EXPECT_EQ(t.samples.intervals, direct.intervals);
}

TEST(RunTargets, ASimulatorRunDirectoryLoadsAsATarget) {
  const Scene scene =
      load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"species.heavy.count=30", "species.light.count=50"});
  edmd::Simulation sim(scene, 2);
  for (int k = 0; k < 30; ++k) sim.run_period();
  const runs::RunDirectory run{fresh_dir("simulator_target")};
  write_resolved_scene(run.dir, scene);
  runs::write_observables(run, scene, sim.observables());
  const calibration::RunBursts loaded =
      calibration::load_run_bursts(run.dir, 10, calibration::burst_statistics_options(scene));
  EXPECT_EQ(loaded.samples.periods, 20);
  EXPECT_EQ(loaded.scene, scene);
}

// An ensemble directory (simulate --seeds) is one scene's runs: its bursts are every seed's
// pooled, as the calibration and the validation read it.
TEST(RunTargets, AnEnsembleDirectoryPoolsItsSeedsBursts) {
  const fs::path dir = fresh_dir("ensemble_target");
  std::vector<LatticeRun> seeds;
  for (int seed : {1, 2}) {
    Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"simulation.seed=" + std::to_string(seed)});
    seeds.push_back(test_runs::lattice_run("ensemble_target/seed_" + std::to_string(seed), s, 10000));
  }
  write_file_atomically(dir / "ensemble.json", "{\"seeds\": [1, 2]}\n");
  const calibration::BurstStatisticsOptions options = calibration::burst_statistics_options(seeds[0].scene);
  const calibration::RunBursts pooled = calibration::load_run_bursts(dir, 500, options);
  calibration::BurstSamples both = calibration::load_run_bursts(seeds[0].run.dir, 500, options).samples;
  both.append(calibration::load_run_bursts(seeds[1].run.dir, 500, options).samples);
  ASSERT_GE(both.bursts(), 6);
  EXPECT_EQ(pooled.samples.periods, 2 * 9500);
  EXPECT_EQ(pooled.samples.intervals, both.intervals);  // intervals within each run, none across
  EXPECT_EQ(pooled.samples.sizes, both.sizes);
  EXPECT_EQ(pooled.scene, seeds[0].scene);
  // A seed of another scene, or a missing seed, is refused, naming the run.
  auto message = [&] {
    try {
      calibration::load_run_bursts(dir, 500, options);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  test_runs::lattice_run("ensemble_target/seed_2",
                         load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"simulation.seed=2", "box.height=1.74"}), 10000);
  EXPECT_NE(message().find("seed_2: its scene differs from"), std::string::npos) << message();
  fs::remove_all(dir / "seed_2");
  EXPECT_NE(message().find("the ensemble's runs seed_2 are missing"), std::string::npos) << message();
}

TEST(RunTargets, WhatIsNotARunOrTooShortOrWithoutBurstsIsBadInputNamingIt) {
  const fs::path empty = fresh_dir("not_a_run");
  const calibration::BurstStatisticsOptions options;
  auto message = [&](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "(accepted)";
  };
  EXPECT_NE(message([&] { calibration::load_run_bursts(empty, 0, options); }).find(empty.string() + ": no observables.h5"),
            std::string::npos);
  const LatticeRun r = lattice_run("short_target");
  EXPECT_NE(message([&] { calibration::load_run_bursts(r.run.dir, 9990, options); }).find("has only 10000 periods"),
            std::string::npos);
  // The first 300 periods hold at most the start's burst.
  const LatticeRun quiet = test_runs::write_lattice_run("quiet_target", r.scene, {r.rows.begin(), r.rows.begin() + 300});
  EXPECT_NE(message([&] { calibration::load_calibration_target(quiet.run.dir, std::nullopt, 0, options); })
                .find("calibration needs at least 3 in every run"),
            std::string::npos);
}

// The summary over held-out rows: the RMS errors and the least-squares slope of the model's
// period on the simulator's, over all rows compared and over those with regular bursts.
TEST(Validation, TheSlopeOfTheModelsPeriodOnTheSimulatorsIsTheLeastSquaresOne) {
  const LatticeRun a = lattice_run("slope_a");
  std::vector<std::string> runs = {a.run.dir.string()};
  int k = 0;
  for (const char* change : {"box.bowl_drop=0.06", "box.bowl_drop=0.03", "box.length_x=40"})
    runs.push_back(test_runs::lattice_run("slope_" + std::to_string(k++),
                                          load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {change}), 10000)
                       .run.dir.string());
  Scene calibrated = a.scene;
  calibrated.lattice->calibration = "fitted against " + a.run.dir.string();
  calibration::ValidationOptions options;
  options.skip = 500;
  options.periods = 10000;
  options.replicates = 2;
  const calibration::ValidationReport report = calibration::validate(calibrated, runs, options);
  ASSERT_EQ(report.held_out_compared, 3);
  // The slope from the rows, written out.
  double sx = 0, sy = 0, sxx = 0, sxy = 0, sp = 0;
  for (const auto& row : report.rows) {
    if (row.training) continue;
    const double x = row.simulator_value.mean_period(), y = row.model.value.mean_period();
    sx += x, sy += y, sxx += x * x, sxy += x * y, sp += row.period_error * row.period_error;
  }
  const double slope = (3 * sxy - sx * sy) / (3 * sxx - sx * sx);
  EXPECT_NEAR(report.period_slope, slope, 1e-9 * std::abs(slope));
  // The "simulator" is the same model: across a twofold range of bowls its period follows.
  EXPECT_GT(report.period_slope, 0.7);
  EXPECT_LT(report.period_slope, 1.3);
  EXPECT_DOUBLE_EQ(report.rms_period_error, std::sqrt(sp / 3));
  // Every row is regular here (CV well below 1): the regular summary is the same.
  EXPECT_EQ(report.regular_compared, 3);
  EXPECT_DOUBLE_EQ(report.period_slope_regular, report.period_slope);
  EXPECT_DOUBLE_EQ(report.rms_cv_error_regular, report.rms_cv_error);
}

// A training run is one the provenance names as a whole entry, not one whose path begins another's.
TEST(Validation, ATrainingRunIsNamedAsAWholeEntryOfTheProvenance) {
  const std::string c = "shallowbox calibrate (bobyqa, chi2 10 for 4 dof) against runs/validation/train_062, "
                        "runs/validation/held_062_h170_seed2 with the per-run values of keys.csv, 2026-12-22";
  EXPECT_TRUE(calibration::calibration_names_run(c, "runs/validation/train_062"));
  EXPECT_TRUE(calibration::calibration_names_run(c, "runs/validation/held_062_h170_seed2"));
  EXPECT_FALSE(calibration::calibration_names_run(c, "runs/validation/held_062_h170"));  // a prefix of a training run
  EXPECT_FALSE(calibration::calibration_names_run(c, "validation/train_062"));            // a suffix of one
  EXPECT_FALSE(calibration::calibration_names_run(c, "runs/validation/train_06"));
  EXPECT_FALSE(calibration::calibration_names_run(c, ""));
  EXPECT_TRUE(calibration::calibration_names_run("fitted against a", "a"));
}

// The validation workflow on two real run directories (lattice runs of the bundled scene and of
// a lower lid): one row per run, errors where both tiers burst, RMS over the held-out rows, and
// the validated scene carrying the errors, the domain and one record per run.
TEST(Validation, EachRunIsPredictedOnItsOwnSceneAndTheScenePicksUpTheRecords) {
  const LatticeRun a = lattice_run("validation_a");
  const LatticeRun b =
      test_runs::lattice_run("validation_b", load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"box.height=1.74"}), 10000);

  Scene calibrated = a.scene;
  calibrated.lattice->calibration = "fitted against " + a.run.dir.string();  // names run a: training
  calibration::ValidationOptions options;
  options.skip = 500;
  options.periods = 20000;
  options.replicates = 2;
  long reported = 0;
  const calibration::ValidationReport report =
      calibration::validate(calibrated, {a.run.dir.string(), b.run.dir.string()}, options, [&](long done, long total) {
        EXPECT_EQ(total, 2);
        reported = done;
      });
  EXPECT_EQ(reported, 2);
  ASSERT_EQ(report.rows.size(), 2u);
  EXPECT_TRUE(report.rows[0].training);
  EXPECT_FALSE(report.rows[1].training);
  EXPECT_EQ(report.rows[1].scene.box.height, 1.74);
  for (const auto& row : report.rows) {
    ASSERT_TRUE(row.simulator_bursts && row.model.occur) << row.run;
    EXPECT_EQ(row.model.periods, 2 * 20000);
    EXPECT_DOUBLE_EQ(row.period_error,
                     (row.model.value.mean_period() - row.simulator_value.mean_period()) / row.simulator_value.mean_period());
    EXPECT_LT(std::abs(row.period_error), 0.2) << row.run;  // the "simulator" is the same model here
    EXPECT_TRUE(std::isnan(row.speedup));                   // no summary.json: no simulator wall time
  }
  EXPECT_EQ(report.occurrence_agrees, 2);
  EXPECT_EQ(report.held_out_compared, 1);  // the training row is not averaged
  EXPECT_DOUBLE_EQ(report.rms_period_error, std::abs(report.rows[1].period_error));

  const Scene v = calibration::validated_scene(calibrated, report);
  EXPECT_EQ(v.lattice->expected_period_error, report.rms_period_error);
  EXPECT_EQ(v.lattice->expected_period_error_regular, report.rms_period_error_regular);  // the one held-out run is regular
  EXPECT_EQ(v.lattice->regular_scenes, 1);
  ASSERT_EQ(v.lattice->validation_runs.size(), 2u);
  EXPECT_TRUE(v.lattice->validation_runs[0].changed.empty());
  ASSERT_EQ(v.lattice->validation_runs[1].changed.size(), 1u);
  EXPECT_EQ(v.lattice->validation_runs[1].changed[0].key, "box.height");
  bool height_range = false;
  for (const auto& r : v.lattice->domain) height_range = height_range || (r.key == "box.height" && r.min == 1.74 && r.max == 1.78);
  EXPECT_TRUE(height_range);
  EXPECT_EQ(parse_scene(to_toml(v), "again.toml"), v);

  calibration::ValidationReport none = report;
  none.held_out_compared = 0;
  EXPECT_THROW(calibration::validated_scene(calibrated, none), InputError);
  Scene uncalibrated = calibrated;
  uncalibrated.lattice.reset();
  EXPECT_THROW(calibration::validate(uncalibrated, {a.run.dir.string()}), InputError);
}
