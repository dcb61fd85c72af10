#include "shallowbox/calibration/lattice_calibration.hpp"
#include "shallowbox/calibration/calibration_report.hpp"

#include <gtest/gtest.h>

#include "shallowbox/core/errors.hpp"

#include <cmath>

#include "shallowbox/calibration/prediction.hpp"
#include "shallowbox/lattice/lattice_scene.hpp"

using namespace shallowbox;
using namespace shallowbox::calibration;

namespace {
// A lattice-only scene (every parameter explicit, no maps needed) with a small cluster.
Scene small_cluster() {
  Scene s = load_scene(SHALLOWBOX_MODELS_DIR "/lattice/cluster_only.toml",
                       {"lattice.sites=300", "lattice.impurity_fraction=0", "lattice.compaction_width=0.02"});
  return s;
}

// A "measured" run: the lattice itself at known parameters, seed 99 (the fits use 1, 2, ...).
CalibrationTarget synthetic_target(double edge_trigger, double recompression_rate, long periods) {
  CalibrationTarget t;
  t.name = "synthetic";
  t.scene = small_cluster();
  t.scene.lattice->edge_trigger = edge_trigger;
  t.scene.lattice->recompression_rate = recompression_rate;
  lattice::ChainReactionParameters p = lattice::lattice_parameters(t.scene).parameters;
  p.seed = 99;
  lattice::ChainReaction m(p);
  std::vector<lattice::LatticeObservables> rows;
  m.run(periods, &rows);
  std::vector<double> e, d;
  for (const auto& r : rows) e.push_back(r.E_Hh), d.push_back(r.delta);
  t.samples = burst_samples(e, d);
  t.baseline = p.quiescent_energy;
  finish_target(t);
  return t;
}
}  // namespace

TEST(LatticeCalibration, RecoversTheParametersOfASyntheticRunWithinItsUncertainty) {
  const double edge = 3e-4, recompression = 4e-3;
  CalibrationTarget target = synthetic_target(edge, recompression, 60000);
  ASSERT_GE(target.samples.bursts(), 30);
  // Start the fit elsewhere: the scene's own values are 1e-4 and 5e-3.
  ObjectiveOptions oo;
  oo.replicates = 2;
  oo.use = {true, true, false, false, false, false};  // period and CV fix these two rates
  const LatticeObjective objective({target}, {{"edge_trigger", 1e-5, 1e-2, true}, {"recompression_rate", 1e-4, 0.05, true}}, oo);
  CalibrationOptions co;
  co.max_evaluations = 80;
  co.start = {3e-5, 1.5e-2};
  const CalibrationResult r = calibrate(objective, co);
  ASSERT_EQ(r.parameters.size(), 2u);
  EXPECT_LT(r.best.chi2, r.chi2_start);
  EXPECT_LT(r.best.chi2, 6.0);  // 2 residuals: a good fit has chi2 ~ 1
  for (const auto& p : r.parameters) {
    const double truth = p.key == "edge_trigger" ? edge : recompression;
    ASSERT_TRUE(std::isfinite(p.standard_error)) << p.key;
    EXPECT_GT(p.standard_error, 0.0) << p.key;
    EXPECT_LT(std::abs(std::log(p.value / truth)), 0.4) << p.key << " = " << p.value << " vs " << truth;
    EXPECT_LT(std::abs(p.value - truth), 4 * p.standard_error + 0.1 * truth) << p.key;
  }
  EXPECT_NEAR(r.best.model[0][0], target.value[0], 3 * std::hypot(target.error[0], 0.05 * target.value[0]));
}

TEST(LatticeCalibration, CommonRandomNumbersMakeTheObjectiveDeterministic) {
  CalibrationTarget target = synthetic_target(3e-4, 4e-3, 20000);
  ObjectiveOptions oo;
  oo.replicates = 2;
  oo.periods = 20000;
  const LatticeObjective objective({target}, {{"recompression_rate", 1e-4, 0.05, true}}, oo);
  const Evaluation a = objective.evaluate_unit({0.4}), b = objective.evaluate_unit({0.4});
  EXPECT_EQ(a.chi2, b.chi2);
  EXPECT_NE(objective.with({target}, 17).evaluate_unit({0.4}).chi2, a.chi2);  // other seeds, other draw
}

TEST(LatticeCalibration, GlobalMethodThenPolishReachesTheSameMinimumRegion) {
  CalibrationTarget target = synthetic_target(3e-4, 4e-3, 40000);
  ObjectiveOptions oo;
  oo.replicates = 2;
  oo.use = {true, false, false, false, false, false};
  const LatticeObjective objective({target}, {{"recompression_rate", 1e-4, 0.05, true}}, oo);
  CalibrationOptions co;
  co.method = Method::direct;
  co.max_evaluations = 30;
  co.polish_evaluations = 20;
  const CalibrationResult r = calibrate(objective, co);
  EXPECT_LT(std::abs(std::log(r.parameters[0].value / 4e-3)), 0.4) << r.parameters[0].value;
  EXPECT_NE(r.status.find("polished"), std::string::npos);
}

TEST(LatticeCalibration, BootstrapIntervalBracketsTheEstimate) {
  CalibrationTarget target = synthetic_target(3e-4, 4e-3, 30000);
  ObjectiveOptions oo;
  oo.replicates = 2;
  oo.use = {true, false, false, false, false, false};
  const LatticeObjective objective({target}, {{"recompression_rate", 1e-4, 0.05, true}}, oo);
  CalibrationOptions co;
  co.max_evaluations = 40;
  co.bootstrap = 6;
  co.bootstrap_evaluations = 20;
  const CalibrationResult r = calibrate(objective, co);
  EXPECT_EQ(r.bootstrap_done, 6);
  const ParameterEstimate& p = r.parameters[0];
  EXPECT_LT(p.bootstrap_low, p.bootstrap_high);
  EXPECT_LT(p.bootstrap_low, 1.5 * p.value);
  EXPECT_GT(p.bootstrap_high, p.value / 1.5);

  // The report calibrate writes carries the same fit: the parameter, its range, the target's
  // statistics with the model's, unmatched ones flagged, undefined ones null.
  const nlohmann::json j = calibration_report_json(objective, r, {"scene.toml", "bobyqa", 250});
  ASSERT_EQ(j["parameters"].size(), 1u);
  EXPECT_EQ(j["parameters"][0]["key"], "lattice.recompression_rate");
  EXPECT_EQ(j["parameters"][0]["value"].get<double>(), p.value);
  EXPECT_EQ(j["parameters"][0]["bootstrap_16_84"][1].get<double>(), p.bootstrap_high);
  EXPECT_TRUE(j["parameters"][0]["log_scale"].get<bool>());
  EXPECT_EQ(j["chi2"].get<double>(), r.best.chi2);
  EXPECT_EQ(j["bootstrap_refits"], 6);
  EXPECT_EQ(j["options"]["skip"], 250);
  ASSERT_EQ(j["targets"].size(), 1u);
  const nlohmann::json& period = j["targets"][0]["statistics"]["mean_period"];
  EXPECT_EQ(period["run"].get<double>(), target.value[0]);
  EXPECT_EQ(period["model"].get<double>(), r.best.model[0][0]);
  EXPECT_TRUE(period["matched"].get<bool>());
  EXPECT_FALSE(j["targets"][0]["statistics"]["cv"]["matched"].get<bool>());
  EXPECT_EQ(j["targets"][0]["bursts"], target.samples.bursts());
  for (const auto& [name, s] : j["targets"][0]["statistics"].items())
    for (const char* field : {"run", "error", "model"})
      EXPECT_TRUE(s[field].is_null() || std::isfinite(s[field].get<double>())) << name << "." << field;
}

TEST(LatticeCalibration, BadParametersAndBoundsAreNamed) {
  CalibrationTarget target = synthetic_target(3e-4, 4e-3, 20000);
  auto message = [&](std::vector<FreeParameter> f) {
    try {
      LatticeObjective({target}, std::move(f), {});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({{"speed", 0, 1, false}}).find("lattice.speed: not a fittable lattice parameter; fittable: edge_trigger"),
            std::string::npos);
  EXPECT_NE(message({{"propagation", 0.5, 1.5, false}}).find("lattice.propagation bounds 0.5:1.5: outside the key's range"),
            std::string::npos);
  EXPECT_NE(message({{"propagation", 0.5, 0.2, false}}).find("expected lower < upper"), std::string::npos);
  EXPECT_NE(message({{"edge_trigger", 0, 0.1, true}}).find("logarithmic search needs lower > 0"), std::string::npos);
  EXPECT_NE(message({{"expansion", 0.1, 0.9, false}, {"expansion", 0.1, 0.9, false}}).find("given twice"), std::string::npos);
  CalibrationTarget quiet = target;
  quiet.samples = BurstSamples{};
  EXPECT_THROW(LatticeObjective({quiet}, default_free_parameters(), {}), InputError);
}

TEST(LatticeCalibration, UnitCubeMapsBoundsLinearlyOrLogarithmically) {
  CalibrationTarget target = synthetic_target(3e-4, 4e-3, 20000);
  const LatticeObjective o({target}, {{"edge_trigger", 1e-6, 1e-2, true}, {"propagation", 0.3, 1.0, false}}, {});
  const std::vector<double> v = o.to_values({0.5, 0.5});
  EXPECT_NEAR(v[0], 1e-4, 1e-16);
  EXPECT_NEAR(v[1], 0.65, 1e-15);
  const std::vector<double> u = o.to_unit(v);
  EXPECT_NEAR(u[0], 0.5, 1e-14);
  EXPECT_NEAR(u[1], 0.5, 1e-14);
}

// The applicability domain: each physics number's range over the validation's scenes, and a
// scene's departures from it (by key, with the value and the range).
TEST(PredictionDomain, AValidationsRangesAndTheScenesOutsideThem) {
  const Scene a = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  const Scene b = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"drive.amplitude=0.055", "box.height=1.7"});
  const auto domain = validated_domain({a, b});
  auto range = [&](const std::string& key) {
    for (const auto& r : domain)
      if (r.key == key) return std::pair{r.min, r.max};
    return std::pair{std::nan(""), std::nan("")};
  };
  EXPECT_EQ(range("drive.amplitude"), (std::pair{0.055, 0.062}));
  EXPECT_EQ(range("box.height"), (std::pair{1.7, 1.78}));
  EXPECT_EQ(range("species.heavy.mass"), (std::pair{7.8, 7.8}));
  Scene inside = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"drive.amplitude=0.058"});
  inside.lattice->domain = domain;
  EXPECT_TRUE(outside_domain(inside).empty());
  Scene out = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"drive.amplitude=0.07", "species.heavy.mass=5"});
  out.lattice->domain = domain;
  const auto d = outside_domain(out);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].key, "drive.amplitude");
  EXPECT_EQ(d[0].value, 0.07);
  EXPECT_EQ(d[0].max, 0.062);
  EXPECT_EQ(d[1].key, "species.heavy.mass");
  EXPECT_FALSE(d[1].unvalidated);
  // A key the validation never saw is named as never validated.
  out.lattice->domain.erase(out.lattice->domain.begin());  // box.bowl_drop, first in to_toml's order
  bool named = false;
  for (const auto& x : outside_domain(out)) named = named || (x.key == "box.bowl_drop" && x.unvalidated);
  EXPECT_TRUE(named);
  // No recorded domain: nothing to be outside of.
  out.lattice->domain.clear();
  out.lattice->domain_settings.clear();
  EXPECT_TRUE(outside_domain(out).empty());
}

// A validation run's record names exactly what its scene changed; predict's neighbours of a
// scene are the runs that changed the same number, nearest below and above (all runs at
// those values), and nothing for a number no run changed.
TEST(PredictionDomain, AScenesNearestValidationRunsAreThoseThatChangedTheSameNumber) {
  const Scene calibrated = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  auto run = [&](const std::string& name, const std::vector<std::string>& set, double period_error) {
    return validation_result(name, false, load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", set), calibrated, true, true,
                             period_error, std::nan(""));
  };
  const auto h170 = run("h170", {"box.height=1.70"}, -0.9), h170b = run("h170b", {"box.height=1.70", "simulation.seed=2"}, -0.8),
             h176 = run("h176", {"box.height=1.76"}, -0.1), m5 = run("m5", {"species.heavy.mass=5"}, -0.2);
  ASSERT_EQ(h170.changed.size(), 1u);  // the seed is not physics
  EXPECT_EQ(h170.changed[0].key, "box.height");
  EXPECT_EQ(h170.changed[0].value, 1.70);
  EXPECT_EQ(h170.changed[0].reference, 1.78);
  EXPECT_EQ(h170b.changed, h170.changed);
  EXPECT_FALSE(h170.cv_error.has_value());  // NaN: not recorded
  EXPECT_TRUE(run("same", {}, 0.0).changed.empty());

  Scene scene = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"box.height=1.72", "drive.amplitude=0.06"});
  scene.lattice->validation_runs = {h170, h176, m5, h170b};
  const auto near = nearest_validation(scene);
  ASSERT_EQ(near.size(), 1u);  // amplitude: no run changed it, so no neighbour is claimed
  EXPECT_EQ(near[0].key, "box.height");
  EXPECT_EQ(near[0].value, 1.72);
  EXPECT_EQ(near[0].reference, 1.78);
  ASSERT_EQ(near[0].nearest.size(), 3u);  // both runs at 1.70 below, the one at 1.76 above
  EXPECT_EQ(near[0].nearest[0].run, "h170");
  EXPECT_EQ(near[0].nearest[1].run, "h176");
  EXPECT_EQ(near[0].nearest[2].run, "h170b");
  EXPECT_EQ(near[0].nearest_value[1], 1.76);
  // At a run's value: that run only; the calibrated scene itself: nothing to say.
  scene = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"species.heavy.mass=5"});
  scene.lattice->validation_runs = {h170, m5};
  ASSERT_EQ(nearest_validation(scene).size(), 1u);
  EXPECT_EQ(nearest_validation(scene)[0].nearest.size(), 1u);
  Scene same = calibrated;
  same.lattice->validation_runs = {h170, m5};
  EXPECT_TRUE(nearest_validation(same).empty());
  // The calibrated scene's own run lies at its value of every number.
  const auto itself = validation_result("itself", true, calibrated, calibrated, true, true, -0.02, 0.1);
  scene = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"species.heavy.mass=6.5"});
  scene.lattice->validation_runs = {itself, m5};
  ASSERT_EQ(nearest_validation(scene).size(), 1u);
  ASSERT_EQ(nearest_validation(scene)[0].nearest.size(), 2u);
  EXPECT_EQ(nearest_validation(scene)[0].nearest_value, (std::vector<double>{7.8, 5.0}));
}

// A setting that is not a number (the bottom's shape): recorded as such, the run that had the
// scene's value is its neighbour, and a value no run had lies outside the validated domain.
TEST(PredictionDomain, SettingsAreRecordedMatchedAndOutsideWhenNoRunHadThem) {
  const Scene calibrated = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml");
  const auto flat = validation_result("flat", false, load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"box.bottom=flat"}),
                                      calibrated, false, false, std::nan(""), std::nan(""));
  EXPECT_TRUE(flat.changed.empty());
  ASSERT_EQ(flat.changed_settings.size(), 1u);
  EXPECT_EQ(flat.changed_settings[0].key, "box.bottom");
  EXPECT_EQ(flat.changed_settings[0].value, "flat");
  EXPECT_EQ(flat.changed_settings[0].reference, "bowl");
  Scene scene = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"box.bottom=flat"});
  scene.lattice->validation_runs = {flat};
  const auto near = nearest_validation(scene);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_TRUE(near[0].setting);
  EXPECT_EQ(near[0].value_text, "flat");
  ASSERT_EQ(near[0].nearest.size(), 1u);
  EXPECT_EQ(near[0].nearest[0].run, "flat");
  // The domain records each setting's validated values; another value is outside, named.
  const auto values = validated_settings({calibrated, scene});
  auto values_of = [&](const std::string& key) {
    for (const auto& v : values)
      if (v.key == key) return v.values;
    return std::vector<std::string>{};
  };
  EXPECT_EQ(values_of("box.bottom"), (std::vector<std::string>{"bowl", "flat"}));
  EXPECT_EQ(values_of("drive.waveform"), (std::vector<std::string>{"biparabolic"}));
  scene.lattice->domain = validated_domain({calibrated, scene});
  scene.lattice->domain_settings = values;
  EXPECT_TRUE(outside_domain(scene).empty());
  Scene sine = load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"drive.waveform=sine"});
  sine.lattice->domain = scene.lattice->domain;
  sine.lattice->domain_settings = values;
  const auto d = outside_domain(sine);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].key, "drive.waveform");
  EXPECT_EQ(d[0].setting, "sine");
  EXPECT_TRUE(d[0].unvalidated);
  // Written and read back.
  EXPECT_EQ(parse_scene(to_toml(sine), "again.toml"), sine);
}

// The fittable keys and the single-grain model's parameters are scene keys: real numbers the
// loader reads (core's scene_keys), not a list of their own.
TEST(LatticeCalibration, FittableKeysAndMapParametersAreRealSceneKeys) {
  const auto keys = shallowbox::scene_keys();
  auto type_of = [&](const std::string& key) {
    for (const auto& k : keys)
      if (k.key == key) return k.type;
    return std::string("(no such key)");
  };
  for (const auto& k : fittable_keys()) EXPECT_EQ(type_of("lattice." + k), "real") << k;
  for (const auto& f : default_free_parameters()) EXPECT_EQ(type_of("lattice." + f.key), "real") << f.key;
}


// The calibrated scene carries the fit: the free keys at the fitted values, the targets'
// quiet level as quiescent_share, the provenance, the detection matched, no expected errors.
TEST(LatticeCalibration, TheCalibratedSceneCarriesTheFitAndItsDetection) {
  CalibrationTarget target = synthetic_target(3e-4, 4e-3, 20000);
  ObjectiveOptions oo;
  oo.replicates = 1;
  oo.statistics.bursts.threshold = 4.0;
  oo.statistics.bursts.hysteresis = 1.5;
  oo.statistics.bursts.min_gap = 7;
  const LatticeObjective objective({target}, {{"edge_trigger", 1e-5, 1e-2, true}}, oo);
  CalibrationResult result;
  result.parameters = {{"edge_trigger", 2.5e-4, 1e-5, 1e-2, 1e-5, 0, 0}};
  Scene scene = small_cluster();
  scene.lattice->expected_period_error = 0.1;
  scene.lattice->quiescent_energy.reset();  // the share then comes from the targets
  const Scene c = calibrated_scene(scene, objective, result, "fitted here");
  EXPECT_EQ(c.lattice->edge_trigger, 2.5e-4);
  EXPECT_EQ(c.lattice->calibration, "fitted here");
  EXPECT_FALSE(c.lattice->expected_period_error.has_value());
  ASSERT_TRUE(c.analysis.has_value());
  EXPECT_EQ(c.analysis->burst_threshold, 4.0);
  EXPECT_EQ(c.analysis->burst_hysteresis, 1.5);
  EXPECT_EQ(c.analysis->burst_min_gap, 7);
  const double excitation = lattice::lattice_parameters(objective.scene_with(0, {2.5e-4})).parameters.excitation_energy;
  EXPECT_DOUBLE_EQ(c.lattice->quiescent_share, target.baseline / excitation);
  EXPECT_EQ(parse_scene(to_toml(c), "again.toml"), c);
}
