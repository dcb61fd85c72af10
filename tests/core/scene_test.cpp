#include "shallowbox/core/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "shallowbox/core/output.hpp"

using namespace shallowbox;

namespace {

const std::string models = SHALLOWBOX_MODELS_DIR;

// A small valid scene; tests edit one line of it.
const std::string minimal = R"(description = "test"
[box]
height = 1.78
length_x = 20.0
boundaries = "walls"
bottom = "flat"

[drive]
waveform = "biparabolic"
amplitude = 0.062
frequency = 11.0

[[species]]
name = "light"
mass = 1.0
count = 10
restitution = 0.97
tangential_restitution = 0.97
static_friction = 0.1
dynamic_friction = 0.05

[[species]]
name = "heavy"
mass = 7.8
count = 5
restitution = 0.94
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The messages of a scene that must be rejected (empty if it was accepted).
std::string rejection(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene(text, "test.toml", overrides);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_REJECTED_WITH(text, fragment)                                        \
  do {                                                                              \
    const std::string msg_ = rejection(text);                                       \
    EXPECT_NE(msg_.find(fragment), std::string::npos) << "message was: " << msg_;   \
  } while (false)

}  // namespace

TEST(Scene, BundledScenesMatchThePapersTable) {
  const Scene s1 = load_scene(models + "/S1.toml");
  EXPECT_EQ(s1.box.boundaries, HorizontalBoundary::periodic);
  EXPECT_EQ(s1.box.bottom, BottomShape::flat);
  EXPECT_DOUBLE_EQ(s1.box.height, 1.82);
  EXPECT_DOUBLE_EQ(s1.box.length_x, 40.0);
  EXPECT_DOUBLE_EQ(s1.drive.amplitude, 0.15);
  EXPECT_DOUBLE_EQ(s1.drive.frequency, 7.0);
  const int L = s1.species_index("light"), H = s1.species_index("heavy");
  ASSERT_GE(L, 0);
  ASSERT_GE(H, 0);
  EXPECT_DOUBLE_EQ(s1.species[H].mass / s1.species[L].mass, 10.0);
  EXPECT_EQ(s1.species[L].count, 1000);
  EXPECT_EQ(s1.species[H].count, 500);
  EXPECT_NEAR(s1.packing_fraction(), 0.736, 5e-4);  // the paper's rho for S1

  for (const char* name : {"/S2_A0.055.toml", "/S2_A0.062.toml"}) {
    const Scene s2 = load_scene(models + name);
    EXPECT_EQ(s2.box.boundaries, HorizontalBoundary::walls);
    EXPECT_EQ(s2.box.bottom, BottomShape::bowl);
    EXPECT_DOUBLE_EQ(s2.box.bowl_drop, 0.04);  // [fitted] (docs/REGIME.md); the paper says 1%
    EXPECT_DOUBLE_EQ(s2.box.height, 1.78);
    const int l = s2.species_index("light"), h = s2.species_index("heavy");
    EXPECT_DOUBLE_EQ(s2.species[h].mass, 7.8);
    EXPECT_EQ(s2.species[l].count, 291);
    EXPECT_EQ(s2.species[h].count, 170);
    EXPECT_DOUBLE_EQ(s2.species[l].coefficients.normal_restitution, 0.97);
    EXPECT_DOUBLE_EQ(s2.species[h].coefficients.normal_restitution, 0.94);
    EXPECT_DOUBLE_EQ(s2.drive.frequency, 11.0);
    // The tangential restitutions the regime campaign chose (the paper gives none).
    EXPECT_DOUBLE_EQ(s2.species[h].coefficients.tangential_restitution, 0.45);
    EXPECT_DOUBLE_EQ(s2.species[l].coefficients.tangential_restitution, -0.3);
    // The bowl: the centre's gap at the middle of a side wall is 4% of L_z smaller.
    const BowlShape b = s2.box.bowl();
    EXPECT_NEAR(b.curvature * 16.5 * 16.5, 0.04 * 1.78, 1e-15);
    // Mixing rule: the L-H pair takes the arithmetic mean.
    EXPECT_DOUBLE_EQ(s2.pair_coefficients(l, h).normal_restitution, 0.955);
  }
  EXPECT_DOUBLE_EQ(load_scene(models + "/S2_A0.055.toml").drive.amplitude, 0.055);
  EXPECT_DOUBLE_EQ(load_scene(models + "/S2_A0.062.toml").drive.amplitude, 0.062);
}

TEST(Scene, ResolvedSceneReloadsToTheSameScene) {
  for (const char* name : {"/S1.toml", "/S2_A0.055.toml", "/S2_A0.062.toml"}) {
    const Scene s = load_scene(models + name);
    const std::string resolved = to_toml(s);
    const Scene again = parse_scene(resolved, "resolved.toml");
    EXPECT_EQ(again, s) << name << "\n" << resolved;
    EXPECT_EQ(to_toml(again), resolved);
  }
  // Every optional part present, awkward numbers included.
  const std::string full = minimal + R"(
[pairs]
mixing = "geometric"
[[pairs.override]]
species = ["heavy", "light"]
restitution = 0.3333333333333333
[collapse]
model = "restitution_cutoff"
cutoff_velocity = 1e-7
[maps]
tolerance = 1e-13
[lattice]
seed = 12345678901
trigger_gating = 0.5
excitation_share = 0.25
quiescent_share = 1e-6
calibration = "fitted \"here\""
expected_period_error = 0.2
expected_cv_error = 0.4
[simulation]
periods = 7
[analysis]
burst_threshold = 3.5
burst_min_gap = 250
)";
  const Scene s = parse_scene(full, "full.toml");
  ASSERT_TRUE(s.maps && s.lattice && s.simulation && s.analysis);
  ASSERT_EQ(s.pair_overrides.size(), 1u);
  EXPECT_DOUBLE_EQ(s.pair_coefficients(0, 1).normal_restitution, 0.3333333333333333);
  // Unset override keys come from the mixing rule (geometric mean of the frictions).
  EXPECT_DOUBLE_EQ(s.pair_coefficients(0, 1).static_friction, 0.0);
  EXPECT_EQ(s.lattice->calibration, "fitted \"here\"");
  EXPECT_EQ(s.lattice->expected_cv_error, 0.4);
  EXPECT_EQ(s.analysis->burst_min_gap, 250);
  EXPECT_EQ(parse_scene(to_toml(s), "again.toml"), s);
}

// A key added to the table (maps.max_points and the continuation steps) is read with its bound,
// its cross-key rule is checked, and the resolved scene writes it back.
TEST(Scene, ContinuationKeysAreReadCheckedAndWrittenBack) {
  const Scene s = parse_scene(minimal + "[maps]\nmax_points = 200\ninitial_step = 0.002\n", "maps.toml");
  ASSERT_TRUE(s.maps);
  EXPECT_EQ(s.maps->max_points, 200);
  EXPECT_EQ(s.maps->initial_step, 0.002);
  EXPECT_EQ(s.maps->max_step, MapsSettings{}.max_step);
  const std::string resolved = to_toml(s);
  EXPECT_NE(resolved.find("max_points = 200"), std::string::npos) << resolved;
  EXPECT_EQ(parse_scene(resolved, "again.toml"), s);
  EXPECT_REJECTED_WITH(minimal + "[maps]\nmax_points = 1\n", "maps.max_points = 1: expected an integer 2 <= maps.max_points");
  EXPECT_REJECTED_WITH(minimal + "[maps]\nmin_step = 0.01\n", "expected min_step <= initial_step <= max_step");
  EXPECT_REJECTED_WITH(minimal + "[maps]\nmax_step = 1e-4\n", "maps.max_step = 1e-04: expected min_step <= initial_step <= max_step");
  EXPECT_REJECTED_WITH(minimal + "[maps]\ninitial_step = 0\n", "expected 0 < maps.initial_step <= 1");
}

// A [lattice] number by its key, through the key table: plain and optional keys, read and set.
TEST(Scene, LatticeNumbersAreFoundByTheirKey) {
  LatticeSettings l;
  EXPECT_EQ(lattice_number(l, "recompression_rate"), LatticeSettings{}.recompression_rate);
  EXPECT_TRUE(std::isnan(lattice_number(l, "light_trigger")));  // optional, unset
  set_lattice_number(l, "light_trigger", 2e-3);
  set_lattice_number(l, "expansion", 0.4);
  EXPECT_EQ(l.light_trigger, 2e-3);
  EXPECT_EQ(l.expansion, 0.4);
  EXPECT_EQ(lattice_number(l, "light_trigger"), 2e-3);
  EXPECT_THROW(lattice_number(l, "periods"), InputError);  // an integer key
  EXPECT_THROW(set_lattice_number(l, "no_such_key", 1.0), InputError);
}

TEST(Scene, CalibrationKeysAreValidated) {
  auto message = [](const std::string& line) {
    try {
      parse_scene(minimal + "[lattice]\n" + line + "\n", "c.toml");
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("excitation_share = 0").find("lattice.excitation_share = 0: expected 0 < lattice.excitation_share <= 1"),
            std::string::npos);
  EXPECT_NE(message("trigger_gating = 1.5").find("lattice.trigger_gating = 1.5: expected 0 <= lattice.trigger_gating <= 1"),
            std::string::npos);
  EXPECT_NE(message("expected_cv_error = -0.1").find("lattice.expected_cv_error = -0.1: expected lattice.expected_cv_error >= 0"),
            std::string::npos);
  EXPECT_NE(message("calibration = 3").find("lattice.calibration"), std::string::npos);
}

TEST(Scene, DerivedLatticeKeysAndTheValidatedDomainAreValidated) {
  auto message = [](const std::string& lines) { return rejection(minimal + "[lattice]\n" + lines + "\n"); };
  EXPECT_NE(message("light_trigger = 1e-3\nedge_trigger = 1e-4")
                .find("lattice.light_trigger and lattice.edge_trigger both set: edge_trigger is derived from light_trigger"),
            std::string::npos);
  EXPECT_NE(message("gathering_rate = 2").find("lattice.gathering_rate = 2: expected 0 <= lattice.gathering_rate <= 1"),
            std::string::npos);
  EXPECT_NE(message("gathering_share = -1").find("lattice.gathering_share = -1"), std::string::npos);
  EXPECT_NE(message("[lattice.domain]\n\"box.height\" = [1.8, 1.7]")
                .find("lattice.domain.\"box.height\" = [...]: expected [min, max], two finite numbers with min <= max"),
            std::string::npos);
  EXPECT_NE(message("[lattice.domain]\n\"box.height\" = 1.7").find("expected [min, max]"), std::string::npos);
  EXPECT_NE(message("domain = 3").find("lattice.domain = 3: expected a table"), std::string::npos);
  // What is written reads back the same.
  const Scene s = parse_scene(minimal + "[lattice]\nlight_trigger = 1e-3\ngathering_share = 0.8\n"
                                        "[lattice.domain]\n\"box.height\" = [1.7, 1.78]\n\"species.heavy.mass\" = [5, 7.8]\n",
                              "d.toml");
  ASSERT_EQ(s.lattice->domain.size(), 2u);
  EXPECT_EQ(s.lattice->domain[1].key, "species.heavy.mass");
  EXPECT_EQ(s.lattice->domain[1].min, 5.0);
  EXPECT_EQ(parse_scene(to_toml(s), "again.toml"), s);
}

TEST(Scene, TheReadinessTableIsReadCheckedAndWrittenBack) {
  auto message = [](const std::string& lines) { return rejection(minimal + "[lattice]\n" + lines + "\n"); };
  EXPECT_NE(message("readiness_trapped = [5, 15]\nreadiness_share = [0.2]")
                .find("lattice.readiness_trapped has 2 entries and lattice.readiness_share 1: expected one share per trapped count"),
            std::string::npos);
  EXPECT_NE(message("readiness_trapped = [5, 5]\nreadiness_share = [0.2, 0.3]").find("lattice.readiness_trapped[1] = 5: expected"),
            std::string::npos);
  EXPECT_NE(message("readiness_trapped = [5, 15]\nreadiness_share = [0.2, 1.3]").find("lattice.readiness_share[1] = 1.3: expected"),
            std::string::npos);
  EXPECT_NE(message("readiness_trapped = [0, 15]\nreadiness_share = [0.2, 0.3]").find("lattice.readiness_trapped[0] = 0"),
            std::string::npos);
  EXPECT_NE(message("readiness_share = 0.5").find("lattice.readiness_share = 0.5: expected an array of numbers"), std::string::npos);
  EXPECT_NE(message("readiness_share = []").find("lattice.readiness_share = [...]: expected an array of numbers"), std::string::npos);
  EXPECT_NE(message("readiness_trapped = [5, 15]\nreadiness_share = [0.2, 0.3]\nreadiness_hazard = [1e-3]")
                .find("lattice.readiness_hazard has 1 entries and lattice.readiness_trapped 2: expected one hazard per trapped count"),
            std::string::npos);
  const Scene s = parse_scene(minimal + "[lattice]\nreadiness_trapped = [5, 15, 25]\nreadiness_share = [0.165, 0.54, 0.84]\n"
                                        "readiness_hazard = [5.9e-4, 2.5e-3, 6.1e-3]\nedge_keeps_trapped = true\n", "r.toml");
  EXPECT_TRUE(s.lattice->edge_keeps_trapped);
  EXPECT_EQ(s.lattice->readiness_hazard.size(), 3u);
  EXPECT_EQ(s.lattice->readiness_trapped, (std::vector<double>{5, 15, 25}));
  EXPECT_EQ(s.lattice->readiness_share, (std::vector<double>{0.165, 0.54, 0.84}));
  EXPECT_EQ(parse_scene(to_toml(s), "again.toml"), s);
  EXPECT_EQ(to_toml(parse_scene(minimal + "[lattice]\n", "none.toml")).find("readiness"), std::string::npos);
}

TEST(Scene, ValidationRecordsAreReadCheckedAndWrittenBack) {
  auto message = [](const std::string& lines) { return rejection(minimal + "[lattice]\n" + lines + "\n"); };
  EXPECT_NE(message("[[lattice.validation]]\nrun = \"r\"\nchanged = { \"box.height\" = 1.7 }")
                .find("lattice.validation[0].changed.\"box.height\" = 1.7: expected [value, calibrated value], two finite numbers"),
            std::string::npos);
  EXPECT_NE(message("[[lattice.validation]]\nchanged = {}").find("lattice.validation[0].run is missing"), std::string::npos);
  EXPECT_NE(message("[[lattice.validation]]\nrun = \"r\"\nperiod_error = -2")
                .find("lattice.validation[0].period_error = -2: expected lattice.validation[0].period_error > -1"),
            std::string::npos);
  EXPECT_NE(message("[[lattice.validation]]\nrun = \"r\"\nmodel_burst = true").find("no such key (did you mean model_bursts?)"),
            std::string::npos);
  EXPECT_NE(message("validation = 3").find("lattice.validation = 3: expected [[lattice.validation]] tables"), std::string::npos);
  EXPECT_NE(message("[[lattice.validation]]\nrun = \"r\"\nchanged_settings = { \"box.bottom\" = [\"flat\", 2] }")
                .find("lattice.validation[0].changed_settings.\"box.bottom\" = [...]: expected [value, calibrated value], two strings"),
            std::string::npos);
  const Scene s = parse_scene(minimal + "[lattice]\n[[lattice.validation]]\nrun = \"runs/a\"\ntraining = true\n"
                                        "changed = { \"box.height\" = [1.7, 1.78], \"species.heavy.mass\" = [5, 7.8] }\n"
                                        "simulator_bursts = true\nmodel_bursts = true\nperiod_error = -0.92\n"
                                        "[[lattice.validation]]\nrun = \"runs/b\"\nchanged = {}\n"
                                        "changed_settings = { \"box.bottom\" = [\"flat\", \"bowl\"] }\n",
                              "v.toml");
  ASSERT_EQ(s.lattice->validation_runs.size(), 2u);
  const auto& r = s.lattice->validation_runs[0];
  EXPECT_EQ(r.run, "runs/a");
  EXPECT_TRUE(r.training);
  ASSERT_EQ(r.changed.size(), 2u);
  EXPECT_EQ(r.changed[1].key, "species.heavy.mass");
  EXPECT_EQ(r.changed[1].value, 5.0);
  EXPECT_EQ(r.changed[1].reference, 7.8);
  EXPECT_EQ(r.period_error, -0.92);
  EXPECT_FALSE(r.cv_error.has_value());
  EXPECT_FALSE(s.lattice->validation_runs[1].simulator_bursts);
  ASSERT_EQ(s.lattice->validation_runs[1].changed_settings.size(), 1u);
  EXPECT_EQ(s.lattice->validation_runs[1].changed_settings[0].value, "flat");
  EXPECT_EQ(s.lattice->validation_runs[1].changed_settings[0].reference, "bowl");
  EXPECT_EQ(parse_scene(to_toml(s), "again.toml"), s);
}

TEST(Scene, PhysicsNumbersNameEveryNumberOfThePhysicsByDottedKey) {
  const Scene s = load_scene(models + "/S2_A0.062.toml");
  const auto numbers = physics_numbers(s);
  auto value = [&](const std::string& key) {
    for (const auto& [k, v] : numbers)
      if (k == key) return v;
    return std::nan("");
  };
  EXPECT_EQ(value("box.height"), 1.78);
  EXPECT_EQ(value("drive.amplitude"), 0.062);
  EXPECT_EQ(value("species.heavy.mass"), 7.8);
  EXPECT_EQ(value("species.light.count"), 291.0);
  EXPECT_EQ(value("species.heavy.tangential_restitution"), 0.45);
  // Species by role: renamed, the same keys.
  const Scene renamed = load_scene(models + "/S2_A0.062.toml", {"species.heavy.name=\"steel\"", "species.light.name=\"polyamide\""});
  ASSERT_EQ(renamed.species[static_cast<std::size_t>(renamed.heavy_species())].name, "steel");
  EXPECT_EQ(physics_numbers(renamed), numbers);
  for (const auto& [k, v] : numbers) {  // not the tiers' settings
    EXPECT_NE(k.rfind("lattice.", 0), 0u) << k;
    EXPECT_NE(k.rfind("simulation.", 0), 0u) << k;
    EXPECT_NE(k.rfind("analysis.", 0), 0u) << k;
  }
}

TEST(Scene, PhysicsSettingsNameTheChoicesOfThePhysicsButNotTheSpeciesNames) {
  const Scene s = load_scene(models + "/S2_A0.062.toml");
  const auto settings = physics_settings(s);
  auto value = [&](const std::string& key) {
    for (const auto& [k, v] : settings)
      if (k == key) return v;
    return std::string("(absent)");
  };
  EXPECT_EQ(value("box.bottom"), "bowl");
  EXPECT_EQ(value("box.boundaries"), "walls");
  EXPECT_EQ(value("drive.waveform"), "biparabolic");
  EXPECT_EQ(value("drive.gravity"), "true");
  EXPECT_EQ(value("collapse.model"), "tc");
  EXPECT_EQ(value("pairs.mixing"), "arithmetic");
  EXPECT_EQ(value("species.heavy.name"), "(absent)");
  EXPECT_EQ(value("species.heavy.role"), "(absent)");
  for (const auto& [k, v] : physics_numbers(s)) EXPECT_EQ(value(k), "(absent)") << k;  // numbers are not settings
  const Scene renamed = load_scene(models + "/S2_A0.062.toml", {"species.heavy.name=\"steel\"", "box.bottom=flat"});
  const auto other = physics_settings(renamed);
  ASSERT_EQ(other.size(), settings.size());
  for (std::size_t k = 0; k < other.size(); ++k)
    EXPECT_EQ(other[k].second == settings[k].second, other[k].first != "box.bottom") << other[k].first;
}

TEST(Scene, SectionsATierDoesNotUseStayOut) {
  const Scene s = parse_scene(minimal, "m.toml");
  EXPECT_FALSE(s.maps || s.lattice || s.simulation || s.analysis);
  const std::string text = to_toml(s);
  for (const char* section : {"[maps]", "[lattice]", "[simulation]", "[analysis]"})
    EXPECT_EQ(text.find(section), std::string::npos) << section;
  // Frictionless species get the neutral tangential coefficient.
  EXPECT_TRUE(s.species[1].coefficients.smooth());
}

TEST(Scene, OverridesAreAppliedAndValidatedLikeTheFile) {
  const Scene s = parse_scene(minimal, "m.toml",
                              {"drive.amplitude=0.07", "species.heavy.count=6", "box.boundaries=periodic",
                               "simulation.seed=42", "drive.waveform=sine"});
  EXPECT_DOUBLE_EQ(s.drive.amplitude, 0.07);
  EXPECT_EQ(s.species[1].count, 6);
  EXPECT_EQ(s.box.boundaries, HorizontalBoundary::periodic);
  EXPECT_EQ(s.drive.waveform, WaveformKind::sine);
  ASSERT_TRUE(s.simulation);
  EXPECT_EQ(s.simulation->seed, 42u);

  EXPECT_EQ(rejection(minimal, {"drive.amplitude=-1"}),
            "test.toml: --set drive.amplitude=-1: drive.amplitude = -1: expected drive.amplitude > 0 (A/sigma)");
  EXPECT_NE(rejection(minimal, {"species.medium.count=3"}).find("NAME a declared species"), std::string::npos);
  EXPECT_NE(rejection(minimal, {"drive.amplitude"}).find("expected key=value"), std::string::npos);
  EXPECT_NE(rejection(minimal, {"drive=3"}).find("is a section of the scene"), std::string::npos);
  EXPECT_NE(rejection(minimal, {"drive.amplitud=0.1"}).find("did you mean amplitude?"), std::string::npos);
  // The S2 bowl can be switched off for a with/without comparison.
  EXPECT_EQ(load_scene(models + "/S2_A0.062.toml", {"box.bottom=flat"}).box.bottom, BottomShape::flat);
}

// One test per class of bad input; each checks location, key, value and expectation.
TEST(SceneBadInput, UnknownKeysAreRejectedWithASuggestion) {
  EXPECT_REJECTED_WITH(replace(minimal, "height = 1.78", "heigth = 1.78"),
                       "test.toml:3: box.heigth = 1.78: expected no such key (did you mean height?)");
  EXPECT_REJECTED_WITH(minimal + "[drvie]\nx = 1\n", "drvie = {...}: expected a top-level section");
}

TEST(SceneBadInput, WrongTypesAreRejected) {
  EXPECT_REJECTED_WITH(replace(minimal, "amplitude = 0.062", "amplitude = \"big\""),
                       "test.toml:10: drive.amplitude = \"big\": expected a number: drive.amplitude > 0");
  EXPECT_REJECTED_WITH(replace(minimal, "count = 10", "count = 10.5"),
                       "test.toml:16: species.light.count = 10.5: expected an integer 0 <= species.light.count <= 2147483647");
  EXPECT_REJECTED_WITH("drive = 3\n" + replace(minimal, "[drive]", "[drivex]"),
                       "test.toml:1: drive = 3: expected a table [drive]");
}

TEST(SceneBadInput, MissingRequiredKeysAreNamed) {
  EXPECT_REJECTED_WITH(replace(minimal, "height = 1.78\n", ""),
                       "test.toml:2: box.height is missing: expected 1 < box.height < 2");
  EXPECT_REJECTED_WITH(replace(minimal, "mass = 7.8\n", ""), "species.heavy.mass is missing");
  EXPECT_REJECTED_WITH(replace(minimal, "waveform = \"biparabolic\"\n", ""),
                       "drive.waveform is missing: expected one of \"sine\", \"biparabolic\"");
  EXPECT_REJECTED_WITH(replace(minimal, "frequency = 11.0\n", ""), "drive.frequency is missing");
  // ... but without gravity the frequency is not needed.
  EXPECT_EQ(rejection(replace(minimal, "frequency = 11.0\n", "gravity = false\n")), "");
  EXPECT_REJECTED_WITH(replace(minimal, "tangential_restitution = 0.97\n", ""),
                       "species.light.tangential_restitution is missing: expected -1 <= "
                       "species.light.tangential_restitution <= 1 (tangential restitution beta0; required when "
                       "friction is > 0)");
}

TEST(SceneBadInput, ShallowBoxHeightMustLieBetweenOneAndTwoDiameters) {
  EXPECT_REJECTED_WITH(replace(minimal, "height = 1.78", "height = 2.0"),
                       "test.toml:3: box.height = 2.0: expected 1 < box.height < 2 (L_z/sigma");
  EXPECT_REJECTED_WITH(replace(minimal, "height = 1.78", "height = 1"), "box.height = 1: expected 1 < box.height < 2");
}

TEST(SceneBadInput, OutOfRangeAndNonFiniteNumbersAreRejected) {
  EXPECT_REJECTED_WITH(replace(minimal, "amplitude = 0.062", "amplitude = -0.1"),
                       "test.toml:10: drive.amplitude = -0.1: expected drive.amplitude > 0 (A/sigma)");
  EXPECT_REJECTED_WITH(replace(minimal, "restitution = 0.94", "restitution = 0.0"),
                       "species.heavy.restitution = 0.0: expected 0 < species.heavy.restitution <= 1");
  EXPECT_REJECTED_WITH(replace(minimal, "restitution = 0.94", "restitution = 1.01"),
                       "species.heavy.restitution = 1.01: expected 0 < species.heavy.restitution <= 1");
  EXPECT_REJECTED_WITH(replace(minimal, "tangential_restitution = 0.97", "tangential_restitution = 1.5"),
                       "expected -1 <= species.light.tangential_restitution <= 1");
  EXPECT_REJECTED_WITH(replace(minimal, "frequency = 11.0", "frequency = nan"),
                       "drive.frequency = nan: expected a finite number");
  EXPECT_REJECTED_WITH(replace(minimal, "length_x = 20.0", "length_x = inf"), "box.length_x = inf: expected a finite number");
  EXPECT_REJECTED_WITH(replace(minimal, "mass = 7.8", "mass = 0"), "species.heavy.mass = 0: expected 1e-09 <= species.heavy.mass <= 1e+09");
}

TEST(SceneBadInput, NegativeCountsAreRejected) {
  EXPECT_REJECTED_WITH(replace(minimal, "count = 5", "count = -3"),
                       "test.toml:25: species.heavy.count = -3: expected an integer 0 <= species.heavy.count <= 2147483647");
}

TEST(SceneBadInput, DynamicFrictionAboveStaticIsRejected) {
  EXPECT_REJECTED_WITH(replace(minimal, "dynamic_friction = 0.05", "dynamic_friction = 0.2"),
                       "test.toml:20: species.light.dynamic_friction = 0.2: expected "
                       "species.light.dynamic_friction <= static_friction (= 0.1)");
}

TEST(SceneBadInput, MoreGrainsThanFitAreRejected) {
  EXPECT_REJECTED_WITH(replace(minimal, "count = 10", "count = 100000"),
                       "test.toml:2: species counts total = 100005: expected at most");
  // The bound is about the projected packing: a near-2-sigma box holds far more than a
  // near-1-sigma one.
  BoxSettings b;
  b.length_x = b.length_y = 20.0;
  b.height = 1.01;
  const long thin = max_grains_that_fit(b);
  b.height = 1.99;
  EXPECT_GT(max_grains_that_fit(b), 5 * thin);
}

TEST(SceneBadInput, SpeciesMustBeNamedUniquely) {
  EXPECT_REJECTED_WITH(replace(minimal, "name = \"heavy\"", "name = \"light\""),
                       "test.toml:23: species.light.name = \"light\": expected a name no other species has");
  EXPECT_REJECTED_WITH(replace(minimal, "name = \"heavy\"", "name = \"he avy\""), "expected a non-empty string");
}

TEST(SceneBadInput, ImpossibleGeometriesAreRejected) {
  EXPECT_REJECTED_WITH(replace(replace(minimal, "bottom = \"flat\"", "bottom = \"bowl\""), "\"walls\"", "\"periodic\""),
                       "box.bottom = \"bowl\": expected \"flat\" with box.boundaries = \"periodic\"");
  EXPECT_REJECTED_WITH(replace(minimal, "bottom = \"flat\"", "bottom = \"bowl\"\nbowl_drop = 0.3"),
                       "box.bowl_drop = 0.3: expected 0 < box.bowl_drop <= 0.219");
  EXPECT_REJECTED_WITH(replace(minimal, "boundaries = \"walls\"", "boundaries = \"open\""),
                       "box.boundaries = \"open\": expected one of \"periodic\", \"walls\"");
}

TEST(SceneBadInput, PairOverridesMustNameDeclaredSpecies) {
  EXPECT_REJECTED_WITH(minimal + "[pairs]\n[[pairs.override]]\nspecies = [\"light\", \"steel\"]\nrestitution = 0.9\n",
                       "pairs.override[0].species = [...]: expected names of declared species (light, heavy)");
}

TEST(SceneBadInput, TomlSyntaxErrorsGiveLineAndColumn) {
  EXPECT_REJECTED_WITH(replace(minimal, "amplitude = 0.062", "amplitude = = 0.062"), "test.toml:10:");
  EXPECT_REJECTED_WITH(replace(minimal, "amplitude = 0.062", "amplitude = = 0.062"), "not valid TOML");
}

TEST(SceneBadInput, EveryProblemOfAFileIsReportedAtOnce) {
  std::string bad = replace(replace(minimal, "height = 1.78", "height = 3"), "amplitude = 0.062", "amplitude = 0");
  try {
    parse_scene(bad, "test.toml");
    FAIL() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.messages().size(), 2u) << e.what();
  }
}

TEST(SceneBadInput, UnreadableFileIsNamed) {
  try {
    load_scene("/nonexistent/scene.toml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/scene.toml: cannot open scene file");
  }
}

TEST(ResolvedSceneFile, IsWrittenAtomicallyBesideTheResults) {
  const auto dir = std::filesystem::temp_directory_path() / "shallowbox_scene_test";
  std::filesystem::remove_all(dir);
  const Scene s = parse_scene(minimal, "m.toml");
  const auto path = write_resolved_scene(dir / "run", s);
  EXPECT_EQ(load_scene(path), s);
  for (const auto& entry : std::filesystem::directory_iterator(dir / "run"))
    EXPECT_EQ(entry.path().filename(), "scene.toml") << "left a temporary behind";
  EXPECT_THROW(write_file_atomically(dir / "no" / "such" / "dir" / "x", "y"), InputError);  // a path the user named: bad input
  std::filesystem::remove_all(dir);
}

namespace {
const std::string gas = R"(
[box]
kind = "periodic_3d"
length_x = 10.0
[[species]]
name = "gas"
mass = 1.0
count = 100
restitution = 1.0
)";
}  // namespace

TEST(Scene, PeriodicGasBoxHasNoPlatesAndReloadsToTheSameScene) {
  const Scene s = parse_scene(gas, "gas.toml");
  EXPECT_FALSE(s.box.has_plates());
  EXPECT_EQ(s.box.length_y, 10.0);
  EXPECT_EQ(s.box.length_z, 10.0);
  EXPECT_FALSE(s.drive.gravity);
  EXPECT_NEAR(s.packing_fraction(), 100 * 3.14159265358979 / 6 / 1000, 1e-12);
  EXPECT_EQ(max_grains_that_fit(s.box), 729);  // 9^3: the start's pitch must exceed sigma (10 sites of 1.0 would touch)
  EXPECT_EQ(parse_scene(to_toml(s), "resolved.toml"), s);
  const Scene bundled = load_scene(SHALLOWBOX_MODELS_DIR "/validation/hard_sphere_gas.toml");
  EXPECT_NEAR(bundled.packing_fraction(), 0.2, 1e-5);
  EXPECT_EQ(bundled.grain_count(), 4096);
}

TEST(SceneBadInput, PeriodicGasBoxRefusesPlatesFrictionCollapseRulesAndSmallSides) {
  EXPECT_REJECTED_WITH(gas + "[drive]\nwaveform = \"sine\"\namplitude = 0.1\nfrequency = 5.0\n",
                       "test.toml:10: drive = {...}: expected no [drive] section with box.kind = \"periodic_3d\"");
  EXPECT_REJECTED_WITH(replace(gas, "restitution = 1.0", "restitution = 1.0\nstatic_friction = 0.1\ntangential_restitution = 0.5"),
                       "species.gas.static_friction = 0.1: expected 0 with box.kind = \"periodic_3d\" (smooth spheres only)");
  EXPECT_REJECTED_WITH(gas + "[collapse]\nmodel = \"tc\"\n", "collapse.model: expected \"none\" with box.kind = \"periodic_3d\"");
  EXPECT_REJECTED_WITH(replace(gas, "length_x = 10.0", "length_x = 2.5"),
                       "box.length_x = 2.5: expected box.length_x >= 3");
  EXPECT_REJECTED_WITH(replace(gas, "length_x = 10.0", "length_x = 10.0\nheight = 1.5"), "box.height");
  EXPECT_REJECTED_WITH(replace(gas, "count = 100", "count = 1001"),
                       "expected at most 729 spheres, the sites of the simple-cubic start");
  EXPECT_REJECTED_WITH(replace(gas, "kind = \"periodic_3d\"", "kind = \"torus\""),
                       "box.kind = \"torus\": expected one of \"shallow\", \"periodic_3d\"");
}

TEST(SceneRoles, TheHeaviestSpeciesIsHeavyAndTheLightestLightWhateverTheirNames) {
  const std::string named = replace(replace(minimal, "name = \"light\"", "name = \"polyamide\""), "name = \"heavy\"", "name = \"steel\"");
  const Scene s = parse_scene(named, "steel.toml");
  EXPECT_EQ(s.heavy_species(), s.species_index("steel"));
  EXPECT_EQ(s.light_species(), s.species_index("polyamide"));
  // The resolved scene states the roles, and reloads to the same scene.
  EXPECT_NE(to_toml(s).find("role = \"heavy\""), std::string::npos);
  EXPECT_EQ(parse_scene(to_toml(s), "again.toml"), s);
}

TEST(SceneRoles, ExplicitRolesWinAndEachRoleIsGivenOnce) {
  // The lighter species declared "heavy": the scene says so, the loader follows.
  const std::string swapped = replace(replace(minimal, "count = 10\n", "count = 10\nrole = \"heavy\"\n"), "count = 5\n",
                                      "count = 5\nrole = \"light\"\n");
  const Scene s = parse_scene(swapped, "swapped.toml");
  EXPECT_EQ(s.heavy_species(), s.species_index("light"));
  EXPECT_EQ(s.light_species(), s.species_index("heavy"));
  const std::string twice = replace(replace(minimal, "count = 10\n", "count = 10\nrole = \"heavy\"\n"), "count = 5\n",
                                    "count = 5\nrole = \"heavy\"\n");
  EXPECT_REJECTED_WITH(twice, "species.heavy.role = \"heavy\": expected a role no other species has (species.light is already \"heavy\")");
  EXPECT_REJECTED_WITH(replace(minimal, "count = 5\n", "count = 5\nrole = \"big\"\n"),
                       "species.heavy.role = \"big\": expected one of \"none\", \"heavy\", \"light\"");
}

TEST(SceneRoles, EqualMassesFallBackToTheNamesAndOtherwiseHaveNoRoles) {
  const Scene equal = parse_scene(replace(minimal, "mass = 7.8", "mass = 1.0"), "equal.toml");
  EXPECT_EQ(equal.heavy_species(), equal.species_index("heavy"));
  EXPECT_EQ(equal.light_species(), equal.species_index("light"));
  const Scene anonymous = parse_scene(replace(replace(replace(minimal, "mass = 7.8", "mass = 1.0"), "name = \"light\"", "name = \"a\""),
                                              "name = \"heavy\"", "name = \"b\""),
                                      "anonymous.toml");
  EXPECT_EQ(anonymous.heavy_species(), -1);
  EXPECT_EQ(anonymous.light_species(), -1);
}
