#include "shallowbox/maps/continuation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "shallowbox/maps/closed_form.hpp"

using namespace shallowbox;
using namespace shallowbox::maps;

namespace {

const std::string models = SHALLOWBOX_MODELS_DIR;

struct S2Heavy {
  Scene scene;
  int heavy;
  SingleGrainModel model;
};

S2Heavy s2(const std::string& waveform, bool gravity) {
  S2Heavy s{load_scene(models + "/S2_A0.062.toml", {"drive.waveform=" + waveform}), 0, {}};
  s.heavy = s.scene.species_index("heavy");
  s.model = single_grain_model(s.scene, s.heavy, gravity);
  return s;
}

const SpecialPoint* first_of(const Branch& b, SpecialPointType t) {
  for (const auto& s : b.special_points)
    if (s.type == t) return &s;
  return nullptr;
}

}  // namespace

TEST(Continuation, LocatesTheSineFoldWhereTheClosedFormPutsIt) {
  const S2Heavy s = s2("sine", false);
  const ModelParameter A("drive.amplitude", s.scene, s.heavy);
  const auto orbits = find_periodic_orbits(s.model, 1, {}, {"bt"});
  ASSERT_EQ(orbits.size(), 2u);
  const Branch b = continue_orbit(s.model, A, orbits[0], 0.004);
  const SpecialPoint* fold = first_of(b, SpecialPointType::fold);
  ASSERT_NE(fold, nullptr) << b.stop_reason;
  const double expected = zero_gravity_fold_amplitude(WaveformKind::sine, s.model.gap(), s.model.wall.normal_restitution);
  EXPECT_NEAR(fold->param, expected, 1e-9 * expected);
  // At a fold one multiplier is +1; the other is det M = alpha^4.
  const auto& m = fold->orbit.vertical.multipliers;
  const double near_one = std::min(std::abs(m[0] - 1.0), std::abs(m[1] - 1.0));
  EXPECT_LT(near_one, 1e-6);
  // The branch turns at the fold and comes back along the other orbit to A = 0.062.
  EXPECT_NEAR(b.points.back().param, 0.062, 1e-12);
  EXPECT_EQ(b.stop_reason, "reached the end of the range");
}

TEST(Continuation, EveryBranchPointIsAnOrbitAndNoValueIsNaN) {
  const S2Heavy s = s2("biparabolic", true);
  const ModelParameter A("drive.amplitude", s.scene, s.heavy);
  for (const auto& o : find_periodic_orbits(s.model, 1)) {
    const Branch b = continue_orbit(s.model, A, o, 0.2);
    ASSERT_GT(b.points.size(), 3u);
    for (const auto& p : b.points) {
      ASSERT_TRUE(std::isfinite(p.param) && std::isfinite(p.orbit.vertical_energy));
      SingleGrainModel m = s.model;
      A.set(m, p.param);
      const auto r = orbit_residual(m, b.sequence, b.period, p.orbit.impacts[0]);
      ASSERT_TRUE(r.has_value());
      EXPECT_LT(r->residual.norm(), 1e-9);
      EXPECT_NEAR(p.orbit.monodromy.determinant(),
                  std::pow(m.wall.normal_restitution, 2.0 * static_cast<double>(b.sequence.size())), 1e-9);
    }
  }
}

TEST(Continuation, BiparabolicFoldIsABorderCollisionAtKappaHOverFour) {
  // Without gravity the biparabolic branches meet at the half-period switch: the turning
  // point is a border collision, at A = kappa h / 4 (closed form).
  const S2Heavy s = s2("biparabolic", false);
  const ModelParameter A("drive.amplitude", s.scene, s.heavy);
  const auto orbits = find_periodic_orbits(s.model, 1, {}, {"bt"});
  ASSERT_FALSE(orbits.empty());
  const Branch b = continue_orbit(s.model, A, orbits[0], 0.004);
  const SpecialPoint* border = first_of(b, SpecialPointType::border_collision);
  ASSERT_NE(border, nullptr);
  const double expected = zero_gravity_fold_amplitude(WaveformKind::biparabolic, s.model.gap(), s.model.wall.normal_restitution);
  EXPECT_NEAR(border->param, expected, 1e-8);
  // An impact sits on the switch there.
  double nearest = HUGE_VAL;
  for (const auto& p : border->orbit.impacts) nearest = std::min(nearest, std::abs(std::remainder(p.time, pi)));
  EXPECT_LT(nearest, 1e-7);
}

TEST(Continuation, TwoParameterFoldCurveFollowsTheClosedForm) {
  const S2Heavy s = s2("sine", false);
  const ModelParameter A("drive.amplitude", s.scene, s.heavy);
  const ModelParameter alpha("species.heavy.restitution", s.scene, s.heavy);
  const Branch b = continue_orbit(s.model, A, find_periodic_orbits(s.model, 1, {}, {"bt"})[0], 0.004);
  const SpecialPoint* fold = first_of(b, SpecialPointType::fold);
  ASSERT_NE(fold, nullptr);
  SingleGrainModel m = s.model;
  A.set(m, fold->param);
  const Curve c = continue_special_point(m, A, alpha, *fold, 0.8, 0.99);
  ASSERT_GT(c.points.size(), 10u) << c.stop_reason;
  double lo = 1.0, hi = 0.0;
  for (const auto& p : c.points) {
    EXPECT_NEAR(p.param, zero_gravity_fold_amplitude(WaveformKind::sine, m.gap(), p.param2), 1e-8);
    lo = std::min(lo, p.param2);
    hi = std::max(hi, p.param2);
  }
  EXPECT_LT(lo, 0.81);  // spans the range both ways from alpha = 0.94
  EXPECT_GT(hi, 0.98);
}

TEST(Continuation, FlipIsLocatedAndBranchSwitchingFindsThePeriodTwoOrbit) {
  // The single-bounce orbit on the bottom (sequence "b", gravity on; the bouncing ball)
  // loses stability by a period doubling as the sine drive's amplitude grows.  (With the
  // biparabolic drive that flip is degenerate: no period-2 branch is born; docs/maps.md.)
  S2Heavy s = s2("sine", true);
  const ModelParameter A("drive.amplitude", s.scene, s.heavy);
  A.set(s.model, 0.0082);
  PeriodicOrbit start;
  for (const auto& o : find_periodic_orbits(s.model, 1, {}, {"b"}))
    if (o.vertical.stable) start = o;  // (transversally marginal: one bounce conserves spin)
  ASSERT_EQ(start.status, OrbitStatus::converged);
  const Branch b = continue_orbit(s.model, A, start, 0.05);
  const SpecialPoint* flip = first_of(b, SpecialPointType::flip);
  ASSERT_NE(flip, nullptr) << b.stop_reason;
  const auto& m = flip->orbit.vertical.multipliers;
  EXPECT_LT(std::min(std::abs(m[0] + 1.0), std::abs(m[1] + 1.0)), 1e-6);
  const auto doubled = switch_at_flip(s.model, A, *flip, 0.0082, 0.05);
  ASSERT_TRUE(doubled.has_value());
  EXPECT_EQ(doubled->sequence, "bb");
  EXPECT_EQ(doubled->period, 2);
  ASSERT_FALSE(doubled->points.empty());
  // Its two bounces differ: a genuine period-2 orbit, not the period-1 one twice.
  const auto& o = doubled->points.front().orbit;
  EXPECT_GT(std::abs(o.impacts[1].velocity - o.impacts[0].velocity), 1e-6);
  // ... and it flips in turn further on: the start of the period-doubling cascade.
  const SpecialPoint* second = first_of(*doubled, SpecialPointType::flip);
  ASSERT_NE(second, nullptr);
  EXPECT_GT(second->param, flip->param);
}

TEST(Continuation, StickSlipIsReportedWhereFrictionVanishes) {
  S2Heavy s = s2("biparabolic", true);
  // mu_d = 0 in the scene, so that mu_s may go all the way down (the loader keeps mu_d <= mu_s).
  s.scene.species[static_cast<std::size_t>(s.heavy)].coefficients.dynamic_friction = 0.0;
  const ModelParameter mu_s("species.heavy.static_friction", s.scene, s.heavy);
  SingleGrainModel m = s.model;
  m.wall.dynamic_friction = 0.0;
  PeriodicOrbit stable;
  for (const auto& o : find_periodic_orbits(m, 1, {}, {"bt"}))
    if (o.stable()) stable = o;
  ASSERT_EQ(stable.status, OrbitStatus::converged);
  const Branch b = continue_orbit(m, mu_s, stable, 0.0);
  EXPECT_NE(first_of(b, SpecialPointType::stick_slip), nullptr) << b.stop_reason;
  EXPECT_NEAR(b.points.back().param, 0.0, 1e-12);
}

TEST(Continuation, SwitchingAtABranchPointFollowsAnotherBranch) {
  // The stable bottom-lid orbit (sine, no gravity) meets a second family at a branch point
  // (a multiplier +1 without a fold) near A = 0.27, where it stops being stable.
  const S2Heavy s = s2("sine", false);
  const ModelParameter A("drive.amplitude", s.scene, s.heavy);
  const auto orbits = find_periodic_orbits(s.model, 1, {}, {"bt"});
  ASSERT_EQ(orbits.size(), 2u);
  ASSERT_TRUE(orbits[0].stable());
  const Branch b = continue_orbit(s.model, A, orbits[0], 0.4);
  const SpecialPoint* bp = first_of(b, SpecialPointType::branch_point);
  ASSERT_NE(bp, nullptr) << b.stop_reason;
  const auto& m = bp->orbit.vertical.multipliers;
  EXPECT_LT(std::min(std::abs(m[0] - 1.0), std::abs(m[1] - 1.0)), 1e-6);
  // Both ways from the branch point along the second branch, inside the window [A0, 0.4].
  const auto others = switch_at_branch_point(s.model, A, *bp, A.get(s.model), 0.4);
  ASSERT_FALSE(others.empty());
  for (const Branch& other : others) {
    ASSERT_GT(other.points.size(), 2u);
    // The second branch leaves the first: at the same amplitude its orbit differs.
    const BranchPoint& q = other.points[other.points.size() / 2];
    double closest = HUGE_VAL;
    for (const auto& p : b.points)
      if (std::abs(p.param - q.param) < 1e-3)
        closest = std::min(closest, std::abs(p.orbit.impacts[0].velocity - q.orbit.impacts[0].velocity) +
                                        std::abs(wrap_phase(p.orbit.impacts[0].time - q.orbit.impacts[0].time)));
    EXPECT_GT(closest, 1e-4);
  }
}

TEST(Continuation, TwoParameterFlipCurveKeepsAMultiplierAtMinusOne) {
  S2Heavy s = s2("sine", true);
  const ModelParameter A("drive.amplitude", s.scene, s.heavy);
  const ModelParameter alpha("species.heavy.restitution", s.scene, s.heavy);
  A.set(s.model, 0.0082);
  PeriodicOrbit start;
  for (const auto& o : find_periodic_orbits(s.model, 1, {}, {"b"}))
    if (o.vertical.stable) start = o;
  ASSERT_EQ(start.status, OrbitStatus::converged);
  const Branch b = continue_orbit(s.model, A, start, 0.05);
  const SpecialPoint* flip = first_of(b, SpecialPointType::flip);
  ASSERT_NE(flip, nullptr);
  SingleGrainModel m = s.model;
  A.set(m, flip->param);
  const Curve c = continue_special_point(m, A, alpha, *flip, 0.85, 0.99);
  ASSERT_GT(c.points.size(), 5u) << c.stop_reason;
  for (const auto& p : c.points) {
    const auto& mu = p.orbit.vertical.multipliers;
    EXPECT_LT(std::min(std::abs(mu[0] + 1.0), std::abs(mu[1] + 1.0)), 1e-6) << "alpha " << p.param2;
  }
}

// The single-grain model's parameters are scene keys (core's scene_keys, what the loader
// reads), named with the species' own name: not a list of keys of their own.
TEST(ModelParameter, EveryParameterIsARealSceneKey) {
  const Scene s = load_scene(models + "/S2_A0.062.toml");
  const auto keys = scene_keys();
  const int heavy = s.heavy_species();
  const std::string own = "species." + s.species[static_cast<std::size_t>(heavy)].name + ".";
  for (std::string key : model_parameter_keys(s, heavy)) {
    if (key.rfind(own, 0) == 0) key.replace(0, own.size(), "species.NAME.");
    bool real = false;
    for (const auto& k : keys) real = real || (k.key == key && k.type == "real");
    EXPECT_TRUE(real) << key;
  }
}

// Continuation's range ends are the loader's bounds of the key (its key table), with mu_d <= mu_s.
TEST(ModelParameter, TheRangeIsTheLoadersBound) {
  const Scene s = load_scene(models + "/S2_A0.062.toml");
  const int heavy = s.heavy_species();
  const auto range = [&](const char* key) { return ModelParameter(key, s, heavy).range(); };
  EXPECT_EQ(range("box.height"), std::make_pair(1.0, 2.0));
  EXPECT_EQ(range("species.heavy.restitution"), std::make_pair(0.0, 1.0));
  EXPECT_EQ(range("species.heavy.tangential_restitution"), std::make_pair(-1.0, 1.0));
  EXPECT_EQ(range("species.heavy.mass"), std::make_pair(1e-9, 1e9));
  const ContactCoefficients& c = s.species[static_cast<std::size_t>(heavy)].coefficients;
  EXPECT_EQ(range("species.heavy.dynamic_friction"), std::make_pair(0.0, c.static_friction));
  EXPECT_EQ(range("species.heavy.static_friction").first, c.dynamic_friction);
  // Inside the range the loader accepts; outside it refuses with its own message.
  const ModelParameter height("box.height", s, heavy);
  EXPECT_TRUE(height.allowed(1.5));
  EXPECT_NE(height.why_not(2.0).find("expected 1 < box.height < 2"), std::string::npos);
}

// The bifurcation diagram is the branches of every orbit found, and the curves of their folds
// and flips: the same as the single calls it is made of.
TEST(Continuation, TheDiagramIsTheBranchesOfEveryOrbitAndTheCurvesOfTheirFolds) {
  const S2Heavy s = s2("sine", false);
  const ModelParameter A("drive.amplitude", s.scene, s.heavy);
  const ModelParameter alpha("species.heavy.restitution", s.scene, s.heavy);
  DiagramRequest request;
  request.sequences = {"bt"};
  request.to = 0.004;
  request.param2 = &alpha;
  request.p2_from = 0.8;
  request.p2_to = 0.99;
  const Diagram d = bifurcation_diagram(s.model, A, request);
  const auto orbits = find_periodic_orbits(s.model, 1, {}, {"bt"});
  // An orbit that lies on a branch already followed (the same orbit found twice, or the other
  // side of a fold) does not start a second one.
  ASSERT_GE(d.branches.size(), 1u);
  ASSERT_LE(d.branches.size(), orbits.size());
  const Branch single = continue_orbit(s.model, A, orbits[0], 0.004);
  ASSERT_EQ(d.branches[0].points.size(), single.points.size());
  EXPECT_EQ(d.branches[0].points.back().param, single.points.back().param);
  std::size_t folds_and_flips = 0;
  for (const auto& b : d.branches)
    for (const auto& p : b.special_points)
      folds_and_flips += p.type == SpecialPointType::fold || p.type == SpecialPointType::flip;
  EXPECT_EQ(d.curves.size(), folds_and_flips);
  // Every special point is labelled by its type and its number over the diagram, in the order met.
  std::map<std::string, int> seen;
  for (const auto& b : d.branches)
    for (const auto& p : b.special_points) EXPECT_EQ(p.label, to_string(p.type) + std::to_string(++seen[to_string(p.type)]));
  ASSERT_FALSE(d.curves.empty());
  EXPECT_GT(d.curves[0].points.size(), 10u);
}

// The scene's [maps] section steers continuation (maps.max_points, the three steps): read by the
// loader's key table, passed on by continuation_options, and a branch stops where it says.
TEST(Continuation, TheScenesMapsSectionSetsTheStepsAndTheLength) {
  const S2Heavy plain = s2("biparabolic", true);
  const ContinuationOptions defaults = continuation_options(plain.scene);  // no [maps]: its defaults
  EXPECT_EQ(defaults.max_points, ContinuationOptions{}.max_points);
  EXPECT_EQ(defaults.initial_step, ContinuationOptions{}.initial_step);
  EXPECT_EQ(defaults.max_step, ContinuationOptions{}.max_step);

  const Scene scene = load_scene(models + "/S2_A0.062.toml",
                                 {"maps.max_points=12", "maps.initial_step=2e-3", "maps.min_step=1e-8", "maps.max_step=4e-3"});
  const ContinuationOptions o = continuation_options(scene);
  EXPECT_EQ(o.max_points, 12);
  EXPECT_EQ(o.initial_step, 2e-3);
  EXPECT_EQ(o.min_step, 1e-8);
  EXPECT_EQ(o.max_step, 4e-3);
  EXPECT_EQ(o.orbit.tolerance, orbit_options(scene).tolerance);

  const int heavy = scene.heavy_species();
  const SingleGrainModel model = single_grain_model(scene, heavy, true);
  const ModelParameter height("box.height", scene, heavy);
  const auto orbits = find_periodic_orbits(model, 1, o.orbit, {"bt"});
  ASSERT_FALSE(orbits.empty());
  const Branch limited = continue_orbit(model, height, orbits[0], 1.3, o);
  EXPECT_EQ(limited.points.size(), 12u);
  EXPECT_EQ(limited.stop_reason, "max_points reached");
  // The largest step bounds how far 12 points get: less far than with the default steps.
  const Branch free = continue_orbit(model, height, orbits[0], 1.3, defaults);
  ASSERT_GT(free.points.size(), 12u);
  EXPECT_LT(std::abs(limited.points.back().param - 1.78), std::abs(free.points[11].param - 1.78));
}

// --switch-branches at every flip met: in the biparabolic S2 the heavy grain's bottom-lid orbit
// loses stability at a flip near L_z = 1.398 and regains it at a second near 1.344.  The
// period-doubled orbit born at the first exists below it (supercritical, with a steep start: it
// is 0.1 rad away 3e-4 below the flip), and the second flip's doubled orbit is the same branch
// seen from its other end: the diagram holds it once.
TEST(Continuation, SwitchingFindsThePeriodDoubledBranchAtEveryFlipAndKeepsEachBranchOnce) {
  const S2Heavy s = s2("biparabolic", true);
  SingleGrainModel model = s.model;
  const ModelParameter height("box.height", s.scene, s.heavy);
  height.set(model, 1.5);
  DiagramRequest r;
  r.to = 1.3;
  r.sequences = {"bt"};
  r.switch_branches = true;
  const Diagram d = bifurcation_diagram(model, height, r, continuation_options(s.scene));
  std::vector<const SpecialPoint*> flips;
  for (const auto& b : d.branches)
    if (b.period == 1)
      for (const auto& sp : b.special_points)
        if (sp.type == SpecialPointType::flip) flips.push_back(&sp);
  ASSERT_EQ(flips.size(), 2u);
  // Of the period-2 branches (others are born further on, at branch points of this one), one
  // starts at a flip.
  const Branch* doubled = nullptr;
  for (const auto& b : d.branches)
    if (b.period == 2 && (std::abs(b.points.front().param - flips[0]->param) < 1e-3 ||
                          std::abs(b.points.front().param - flips[1]->param) < 1e-3)) {
      EXPECT_EQ(doubled, nullptr) << "a second period-2 branch from a flip: the bubble twice";
      doubled = &b;
    }
  ASSERT_NE(doubled, nullptr);
  // It starts at the first flip and is stable next to it (the flip is supercritical) ...
  EXPECT_NEAR(doubled->points.front().param, flips[0]->param, 1e-3);
  EXPECT_LT(doubled->points.front().param, flips[0]->param);
  EXPECT_TRUE(doubled->points.front().orbit.stable());
  // ... and spans the second flip's parameter value.
  double lowest = HUGE_VAL;
  for (const auto& p : doubled->points) lowest = std::min(lowest, p.param);
  EXPECT_LT(lowest, flips[1]->param);
  // The period-1 branches are the orbits found at the start, each once (switching adds none).
  std::size_t period_one = 0;
  for (const auto& b : d.branches) period_one += b.period == 1 ? 1 : 0;
  EXPECT_EQ(period_one, find_periodic_orbits(model, 1, continuation_options(s.scene).orbit, {"bt"}).size());
}

// A restart from a fold: Newton at the fold's parameter is singular there, the bordered
// corrector is not; continued both ways, the two halves of the branch leave the fold, one
// stable and one not, on the same side of it.
TEST(Continuation, ARestartAtAFoldContinuesBothHalves) {
  const S2Heavy s = s2("sine", false);
  const ModelParameter A("drive.amplitude", s.scene, s.heavy);
  const auto orbits = find_periodic_orbits(s.model, 1, {}, {"bt"});
  const Branch b = continue_orbit(s.model, A, orbits[0], 0.004);
  const SpecialPoint* fold = first_of(b, SpecialPointType::fold);
  ASSERT_NE(fold, nullptr);
  SingleGrainModel at = s.model;
  A.set(at, fold->param);
  const ImpactPoint guess{fold->orbit.bottom_impact_phase(), fold->orbit.impacts[0].velocity, Plate::bottom};
  const auto restart = special_point_at(at, A, "bt", 1, guess, SpecialPointType::fold);
  ASSERT_TRUE(restart.has_value());
  EXPECT_NEAR(restart->param, fold->param, 1e-12);
  DiagramRequest r;
  r.to = 0.03;
  r.restart = restart;
  r.direction = Direction::both;
  const Diagram d = bifurcation_diagram(at, A, r);
  ASSERT_EQ(d.branches.size(), 2u);
  int stable_halves = 0;
  for (const auto& half : d.branches) {
    ASSERT_GT(half.points.size(), 3u);
    EXPECT_GT(half.points.back().param, fold->param);  // both go up in A from the fold
    EXPECT_NEAR(half.points.back().param, 0.03, 1e-12);
    stable_halves += half.points[half.points.size() / 2].orbit.stable() ? 1 : 0;
    EXPECT_TRUE(half.special_points.empty()) << "the fold itself is not met again";
  }
  EXPECT_EQ(stable_halves, 1);
}

// A branch that approaches a grazing lid impact (S1's heavy unstable bottom-lid orbit near
// L_z = 1.4017: its second multiplier passes 1.6e4) can only creep, the map's derivative
// diverging there; it ends after 100 creeping points instead of spending max_points (5000).
TEST(Continuation, ABranchThatCreepsToAGrazingEnds) {
  const Scene scene = load_scene(models + "/S1.toml");
  const int heavy = scene.heavy_species();
  SingleGrainModel model = single_grain_model(scene, heavy, true);
  const ModelParameter height("box.height", scene, heavy);
  height.set(model, 1.5);
  const ContinuationOptions o = continuation_options(scene);
  bool seen = false;
  for (const auto& orbit : find_periodic_orbits(model, 1, o.orbit, {"bt"})) {
    const Branch b = continue_orbit(model, height, orbit, 1.3, o);
    if (b.stop_reason.rfind("the step stayed below", 0) != 0) continue;
    seen = true;
    EXPECT_LT(b.points.size(), 400u);
    EXPECT_GT(std::abs(b.points.back().orbit.vertical.multipliers[1]), 1e4);
    EXPECT_NEAR(b.points.back().param, 1.4017, 1e-3);
  }
  EXPECT_TRUE(seen) << "no S1 branch ended creeping";
}
