#include "shallowbox/calibration/scene_answer.hpp"
#include "shallowbox/calibration/ladder.hpp"

#include <gtest/gtest.h>

#include "shallowbox/core/errors.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"

using namespace shallowbox;
using namespace shallowbox::calibration;

namespace {
const std::string models = SHALLOWBOX_MODELS_DIR;
PredictionOptions quick() {
  PredictionOptions o;
  o.periods = 20000;
  o.replicates = 2;
  return o;
}
}  // namespace

// The bundled scene: both species lock (the maps tier's stable fixed point, the same one the
// maps tier finds by itself), the lattice answers, and the held-out errors apply there.
TEST(SceneAnswer, TheBundledSceneLocksBurstsAndLiesInsideItsValidation) {
  const Scene s = load_scene(models + "/S2_A0.062.toml");
  const SceneAnswer a = answer_scene(s, quick());
  ASSERT_EQ(a.fixed_points.size(), 2u);
  for (const auto& f : a.fixed_points) EXPECT_TRUE(f.found && f.stable) << f.species;
  const auto heavy = static_cast<std::size_t>(s.heavy_species());
  EXPECT_EQ(a.fixed_points[heavy].species, s.species[heavy].name);
  EXPECT_DOUBLE_EQ(a.fixed_points[heavy].vertical_energy, *maps::heavy_fixed_point_energy(s));
  EXPECT_EQ(a.burst_tier, BurstTier::lattice);
  EXPECT_TRUE(a.bursts.occur);
  EXPECT_EQ(a.bursts.periods, 2 * 20000);
  EXPECT_TRUE(a.calibrated);
  EXPECT_TRUE(a.domain_recorded);
  EXPECT_TRUE(a.outside.empty());
  EXPECT_TRUE(a.errors_apply);
  EXPECT_TRUE(a.nearby.empty());  // the calibrated scene itself
}

// Without a stable heavy fixed point the maps tier answers "no bursts" and the lattice is not
// run; outside the domain the held-out errors do not apply; a gas is refused.
TEST(SceneAnswer, NoLockedClusterNoBurstsAndOutsideTheDomainNoErrorBars) {
  const SceneAnswer unlocked = answer_scene(load_scene(models + "/S2_A0.062.toml", {"drive.amplitude=0.8"}), quick());
  EXPECT_EQ(unlocked.burst_tier, BurstTier::impact_map);
  EXPECT_EQ(unlocked.bursts.periods, 0);
  EXPECT_NE(unlocked.no_burst_note.find("no stable vertical fixed point"), std::string::npos);
  EXPECT_FALSE(unlocked.errors_apply);
  const SceneAnswer low = answer_scene(load_scene(models + "/S2_A0.062.toml", {"box.height=1.5"}), quick());
  ASSERT_FALSE(low.outside.empty());
  EXPECT_EQ(low.outside[0].key, "box.height");
  EXPECT_FALSE(low.errors_apply);
  ASSERT_EQ(low.nearby.size(), 1u);
  EXPECT_EQ(low.nearby[0].key, "box.height");
  EXPECT_THROW(answer_scene(load_scene(models + "/validation/hard_sphere_gas.toml")), InputError);
}

// The ladder: every tier answers the fixed-point question, the reference has error 0 and the
// event-driven simulator's lone grain agrees with it closely; without a run the lattice rungs
// have no error; a species without a stable fixed point is refused.
TEST(Ladder, EveryTierAnswersAndIsComparedWithTheReference) {
  const Scene s = load_scene(models + "/S2_A0.062.toml");
  const LadderReport r = speed_accuracy_ladder(s, s.heavy_species());
  ASSERT_GE(r.rungs.size(), 10u);
  int references = 0;
  for (const auto& rung : r.rungs) {
    if (rung.tier.find("(reference)") != std::string::npos) {
      ++references;
      EXPECT_EQ(rung.error, 0.0);
      EXPECT_DOUBLE_EQ(rung.answer, *maps::heavy_fixed_point_energy(s));
    }
    if (rung.tier == "event-driven simulator, one grain") {
      EXPECT_LT(std::abs(rung.error), 1e-6);
    }
    if (rung.question == "burst regularity") {
      EXPECT_TRUE(std::isnan(rung.error)) << rung.tier;
    }
    EXPECT_GE(rung.wall, 0.0);
  }
  EXPECT_EQ(references, 1);
  EXPECT_NE(r.reference_note.find("no --against run"), std::string::npos);
  EXPECT_THROW(speed_accuracy_ladder(load_scene(models + "/S2_A0.062.toml", {"drive.amplitude=0.8"}), s.heavy_species()),
               InputError);
}
