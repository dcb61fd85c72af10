#include "shallowbox/calibration/run_keys.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "shallowbox/calibration/validation.hpp"
#include "shallowbox/core/errors.hpp"
#include "../runs/run_fixtures.hpp"

using namespace shallowbox;
namespace fs = std::filesystem;

namespace {
fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = test_runs::fresh_dir("run_keys_" + fs::path(name).stem().string()) / name;
  std::ofstream(p) << text;
  return p;
}
std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(RunKeys, EachRunsRowSetsItsValuesOnItsSceneAfterTheSharedOnes) {
  const fs::path csv = write("keys.csv",
                             "# per-run values: the probe's density\n"
                             "run, closing_ready, lattice.light_trigger\n"
                             "\n"
                             "train_062, 0.4983, 9.6e-4\n"
                             "runs/validation/held_062_h174_10seeds,0.597,1e-3\n");
  const calibration::RunKeys k = calibration::read_run_keys(csv);
  ASSERT_EQ(k.keys, (std::vector<std::string>{"lattice.closing_ready", "lattice.light_trigger"}));
  ASSERT_EQ(k.rows.size(), 2u);
  EXPECT_EQ(k.rows[0].line, 4);
  // A run is named as given or by its directory's last component.
  EXPECT_TRUE(k.has("runs/validation/train_062/"));
  EXPECT_TRUE(k.has("runs/validation/held_062_h174_10seeds"));
  EXPECT_FALSE(k.has("held_062_h176_10seeds"));
  const Scene shared = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  const Scene s = calibration::with_run_keys(k, "runs/validation/train_062", shared);
  EXPECT_EQ(s.lattice->closing_ready, 0.4983);
  EXPECT_EQ(s.lattice->light_trigger, 9.6e-4);
  EXPECT_EQ(s.lattice->expansion, shared.lattice->expansion);  // the rest is the shared [lattice]
  EXPECT_EQ(calibration::with_run_keys(k, "runs/validation/held_062_h174_10seeds", shared).lattice->closing_ready, 0.597);
  EXPECT_EQ(calibration::with_run_keys(calibration::RunKeys{}, "any", shared), shared);  // no file: nothing changes
  EXPECT_NE(message([&] { calibration::with_run_keys(k, "runs/validation/held_055", shared); })
                .find("keys.csv: no row for run runs/validation/held_055 (named as given or as held_055)"),
            std::string::npos);
  // A value the scene refuses is refused with the loader's words, naming the file's line and run.
  const calibration::RunKeys bad = calibration::read_run_keys(write("range.csv", "run,closing_ready\nx,7\n"));
  const std::string why = message([&] { calibration::with_run_keys(bad, "x", shared); });
  EXPECT_NE(why.find("range.csv:2 (run x)"), std::string::npos) << why;
  EXPECT_NE(why.find("lattice.closing_ready = 7: expected 0 <= lattice.closing_ready < 1"), std::string::npos) << why;
}

TEST(RunKeys, AMalformedFileIsRefusedNamingItsLineColumnAndValue) {
  auto refused = [](const std::string& text) { return message([&] { calibration::read_run_keys(write("bad.csv", text)); }); };
  EXPECT_NE(refused("name,closing_ready\n").find("bad.csv:1: expected a header `run,KEY,...`"), std::string::npos);
  EXPECT_NE(refused("run\n").find("bad.csv:1: expected a header"), std::string::npos);
  const std::string unknown = refused("run,closing_readiness\n");
  EXPECT_NE(unknown.find("bad.csv:1: column 2 `closing_readiness`: not a real [lattice] key; allowed: "), std::string::npos);
  EXPECT_NE(unknown.find("closing_ready"), std::string::npos) << unknown;
  EXPECT_NE(refused("run,growth_share\n").find("not a real [lattice] key"), std::string::npos);  // an array, not one number
  EXPECT_NE(refused("run,dephasing,lattice.dephasing\n").find("column 3 `lattice.dephasing`: given twice"), std::string::npos);
  EXPECT_NE(refused("run,dephasing\na,1,2\n").find("bad.csv:2: 3 fields, expected 2"), std::string::npos);
  EXPECT_NE(refused("run,dephasing\na,\n").find("bad.csv:2: column 2 (lattice.dephasing) = ``: expected a finite number"),
            std::string::npos);
  EXPECT_NE(refused("run,dephasing\na,1e3x\n").find("= `1e3x`: expected a finite number"), std::string::npos);
  EXPECT_NE(refused("run,dephasing\na,nan\n").find("= `nan`: expected a finite number"), std::string::npos);
  EXPECT_NE(refused("run,dephasing\na,1\n#\na,2\n").find("bad.csv:4: run a is already given on line 2"), std::string::npos);
  EXPECT_NE(refused("# nothing\n").find("bad.csv: empty"), std::string::npos);
  EXPECT_NE(message([] { calibration::read_run_keys("/nonexistent/keys.csv"); }).find("/nonexistent/keys.csv: cannot be read"),
            std::string::npos);
}

// validate() predicts each run with its own per-run values: a run given a far smaller trigger
// waits longer between the model's bursts than the same run without it.
TEST(RunKeys, ValidateSetsEachRunsValuesOnItsPrediction) {
  const test_runs::LatticeRun a = test_runs::lattice_run("keys_validation", load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml"), 10000);
  calibration::ValidationOptions options;
  options.skip = 500;
  options.periods = 20000;
  options.replicates = 2;
  const calibration::ValidationReport plain = calibration::validate(a.scene, {a.run.dir.string()}, options);
  options.run_keys = calibration::read_run_keys(write("slow.csv", "run,light_trigger\nkeys_validation," +
                                                                      std::to_string(*a.scene.lattice->light_trigger / 4) + "\n"));
  const calibration::ValidationReport slow = calibration::validate(a.scene, {a.run.dir.string()}, options);
  ASSERT_TRUE(plain.rows[0].model.occur && slow.rows[0].model.occur);
  EXPECT_GT(slow.rows[0].model.value.mean_period(), 1.2 * plain.rows[0].model.value.mean_period());
  EXPECT_EQ(slow.rows[0].simulator_value.mean_period(), plain.rows[0].simulator_value.mean_period());  // the run is the same
}
