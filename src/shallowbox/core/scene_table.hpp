#pragma once
// The scene's key table (internal to core): every key of every section, once, in the order the
// resolved scene writes them, with its type, default, allowed range, meaning (the words of its
// error message and of docs/scenes.md's key reference) and the note the resolved scene writes
// beside it.  The cross-key rules of a section sit with its keys.
//
// Each section is one function template over a visitor: the loader (scene_schema.cpp) reads,
// checks and records the keys through it, `to_toml` (scene.cpp) writes them through it, so a key
// added here is read, validated, listed by `shallowbox keys` and written back without a second
// mention.  A visitor V has
//   V::reading                          true for the loader
//   number / integer / boolean / choice a key with its default (nullopt: required)
//   optional_number / optional_integer  a key derived (or unused) when absent
//   string, label, label_pair           text keys; a species' name; an override's two names
//   role                                a choice read only when stated (species.NAME.role)
//   pair_table, domain                  [lattice.validation]'s and [lattice.domain]'s tables
//   peek_number / peek_boolean          a key's value before its row (a default that depends on
//                                       a key written after it)
//   describe_next                       the next key's default/range in words, for the reference
//   rule(f)                             a cross-key check, f(TableReader&) when reading
//   comment(f)                          a derived quantity, f() written as a comment
// and each row's `Note` says what `to_toml` writes beside it (and instead of it when unset).

#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include "shallowbox/core/scene.hpp"
#include "shallowbox/core/toml_format.hpp"

namespace shallowbox::detail {

// An allowed interval, with the words used in messages.
struct Bound {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  bool lo_open = true, hi_open = true;
  bool contains(double x) const { return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi); }
  std::string describe(const std::string& key) const {
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (has_lo && has_hi)
      return shortest_number(lo) + (lo_open ? " < " : " <= ") + key + (hi_open ? " < " : " <= ") + shortest_number(hi);
    if (has_lo) return key + (lo_open ? " > " : " >= ") + shortest_number(lo);
    if (has_hi) return key + (hi_open ? " < " : " <= ") + shortest_number(hi);
    return "a finite " + key;
  }
};
inline Bound greater_than(double lo) { return {lo, HUGE_VAL, true, true}; }
inline Bound at_least(double lo) { return {lo, HUGE_VAL, false, true}; }
inline Bound open_interval(double lo, double hi) { return {lo, hi, true, true}; }
inline Bound closed_interval(double lo, double hi) { return {lo, hi, false, false}; }
inline Bound left_open(double lo, double hi) { return {lo, hi, true, false}; }

// What the resolved scene writes beside a key; with `written` false (or an optional key unset),
// the key is left out and `otherwise` (if any) is written as a comment in its place.
struct Note {
  std::string_view text = {};
  bool written = true;
  std::string_view otherwise = {};
};

using Choices = std::initializer_list<std::string_view>;
constexpr long integer_max = 1000000000000000L;

// ---- the top level (the sections are structure, read and written by the loader and to_toml) ---
template <class V>
void top_keys(V& v, Scene& s) {
  v.string("description", s.description, "what the scene is");
}

// ---- [box] -----------------------------------------------------------------------------------
template <class V>
void box_keys(V& v, BoxSettings& b) {
  v.choice("kind", b.kind, {"shallow", "periodic_3d"}, 0, {"\"shallow\" | \"periodic_3d\"", b.kind != BoxKind::shallow});
  if (b.kind == BoxKind::periodic_3d) {
    // The validation box: periodic in x, y, z, no plates; cell lists need 3 sigma per side.
    constexpr const char* side = "side of the fully periodic box in sigma, at least 3 for the cell lists";
    v.number("length_x", b.length_x, std::nullopt, at_least(3.0), side, {"L_x/sigma"});
    v.describe_next("= box.length_x");
    v.number("length_y", b.length_y, b.length_x, at_least(3.0), side, {"L_y/sigma"});
    v.describe_next("= box.length_x");
    v.number("length_z", b.length_z, b.length_x, at_least(3.0), side, {"L_z/sigma"});
    if constexpr (V::reading) b.boundaries = HorizontalBoundary::periodic;
    v.comment([&] {
      return "derived: no plates, no gravity, periodic in x, y and z; at most " + std::to_string(max_grains_that_fit(b)) +
             " grains fit the simple-cubic start";
    });
    return;
  }
  v.number("height", b.height, std::nullopt, open_interval(1.0, 2.0),
           "L_z/sigma: a shallow box holds one layer of grains, sigma < L_z < 2 sigma", {"L_z/sigma, in (1, 2)"});
  v.number("length_x", b.length_x, std::nullopt, greater_than(1.0), "L_x/sigma", {"L_x/sigma"});
  v.describe_next("= box.length_x");
  v.number("length_y", b.length_y, b.length_x, greater_than(1.0), "L_y/sigma", {"L_y/sigma"});
  v.choice("boundaries", b.boundaries, {"periodic", "walls"}, 1, {"\"periodic\" | \"walls\""});
  v.choice("bottom", b.bottom, {"flat", "bowl"}, 0, {"\"flat\" | \"bowl\""});
  // bowl_drop is read whatever the bottom, so that --set box.bottom=flat|bowl toggles it.  The
  // corners, at sqrt(2) times the wall distance, get twice the drop: keep their gap > 0.  Its
  // range depends on the gap only where it is used: with a flat bottom any positive value is
  // kept, unused.
  const double h = b.gap();
  const double max_drop = (h > 0.0 ? h : 0.0) / (2.0 * b.height);
  v.describe_next(std::nullopt,
                  "0 < box.bowl_drop <= (L_z - sigma) / (2 L_z) with a bowl bottom, > 0 with a flat one "
                  "(fraction of L_z by which a bowl bottom narrows the gap at the middle of a side wall; "
                  "the corners must keep a gap > 0)");
  v.number("bowl_drop", b.bowl_drop, 0.01, b.bottom == BottomShape::bowl ? left_open(0.0, max_drop) : greater_than(0.0),
           "fraction of L_z by which a bowl bottom narrows the gap at the middle of a side wall; the corners must "
           "keep a gap > 0",
           {"used when bottom = \"bowl\": gap at a side wall smaller by this * L_z"});
  v.rule([&](auto& r) {
    if (b.bottom == BottomShape::bowl && b.boundaries == HorizontalBoundary::periodic)
      r.errors().bad_value(*r.table().get("bottom"), "box.bottom",
                           "\"flat\" with box.boundaries = \"periodic\" (a bowl bottom needs side walls)");
  });
  if (b.bottom == BottomShape::bowl)
    v.comment([&] { return "derived: bottom contact surface Z(t) + 1/2 + c r^2 with c = " + toml_float(b.bowl().curvature) + " /sigma"; });
  v.comment([&] {
    return "derived: gap h = L_z - sigma = " + toml_float(b.gap()) + "; at most " + std::to_string(max_grains_that_fit(b)) +
           " grains fit";
  });
}

// ---- [drive] ---------------------------------------------------------------------------------
template <class V>
void drive_keys(V& v, DriveSettings& d) {
  v.choice("waveform", d.waveform, {"sine", "biparabolic"}, -1, {"\"sine\" | \"biparabolic\""});
  v.number("amplitude", d.amplitude, std::nullopt, greater_than(0.0), "A/sigma", {"A/sigma"});
  const bool gravity = v.peek_boolean("gravity", d.gravity, true);  // written after frequency, which it decides
  v.number("frequency", d.frequency, gravity ? std::nullopt : std::optional<double>(0.0),
           gravity ? left_open(0.0, 1e6) : at_least(0.0),
           "omega sqrt(sigma/g); required when drive.gravity = true (at most 10^6: g = 1/frequency^2 must stay a number)",
           {"omega sqrt(sigma/g)"});
  v.boolean("gravity", d.gravity, true);
  if (d.gravity)
    v.comment([&] {
      return "derived: g = " + toml_float(d.gravity_acceleration()) + " sigma omega^2; peak acceleration " +
             toml_float(d.peak_acceleration_over_g()) + " g";
    });
}

// ---- a species' or an override's contact coefficients; `base`: the fallbacks (nullopt: a species)
template <class V>
void coefficient_keys(V& v, ContactCoefficients& c, const std::optional<ContactCoefficients>& base) {
  using CC = ContactCoefficients;
  auto fallback = [&](double CC::*field, std::optional<double> otherwise) {
    return base ? std::optional<double>((*base).*field) : otherwise;
  };
  if (base) v.describe_next("the mixing rule's");
  v.number("restitution", c.normal_restitution, fallback(&CC::normal_restitution, std::nullopt), left_open(0.0, 1.0),
           "normal restitution alpha", {"alpha, normal restitution"});
  // beta0 matters only with friction (written before the frictions); then it must be stated,
  // since no value is neutral.
  const double mu_s = v.peek_number("static_friction", c.static_friction, *fallback(&CC::static_friction, 0.0));
  const double mu_d = v.peek_number("dynamic_friction", c.dynamic_friction, base ? base->dynamic_friction : mu_s);
  v.describe_next(base ? "the mixing rule's" : "required with friction, else -1");
  v.number("tangential_restitution", c.tangential_restitution,
           fallback(&CC::tangential_restitution, mu_s > 0.0 || mu_d > 0.0 ? std::nullopt : std::optional<double>(-1.0)),
           closed_interval(-1.0, 1.0), "tangential restitution beta0; required when friction is > 0",
           {"beta0 in [-1, 1]"});
  if (base) v.describe_next("the mixing rule's");
  v.number("static_friction", c.static_friction, fallback(&CC::static_friction, 0.0), at_least(0.0), "mu_s", {"mu_s"});
  v.describe_next(base ? "the mixing rule's" : "= static_friction");
  v.number("dynamic_friction", c.dynamic_friction, base ? base->dynamic_friction : c.static_friction, at_least(0.0),
           "mu_d <= mu_s", {"mu_d <= mu_s"});
  v.rule([&](auto& r) {
    if (c.dynamic_friction <= c.static_friction) return;
    const std::string key = r.key_path("dynamic_friction");
    if (const auto* node = r.table().get("dynamic_friction"))
      r.errors().bad_value(*node, key, key + " <= static_friction (= " + shortest_number(c.static_friction) + ")");
    else
      r.errors().add(r.errors().where(r.table().source()) + ": " + r.key_path("static_friction") + " = " +
                     shortest_number(c.static_friction) + ": expected >= dynamic_friction (= " +
                     shortest_number(c.dynamic_friction) + ")");
  });
}

// ---- [[species]] -----------------------------------------------------------------------------
template <class V>
void species_keys(V& v, Species& s) {
  v.label("name", s.name);
  v.number("mass", s.mass, std::nullopt, closed_interval(1e-9, 1e9),
           "m/m_L; 10^-9 .. 10^9 keeps energies and impulses finite", {"m/m_L"});
  // At most 2^31 - 1 (the engines index grains with 32-bit integers); the sum over species then
  // fits a long, and the loader's fit check refuses what the box cannot hold.
  v.integer("count", s.count, std::nullopt, 0, "number of grains", 2147483647L);
  v.role("role", s.role, {"none", "heavy", "light"}, "by mass: the heaviest species is heavy, the lightest light",
         {"\"heavy\" | \"light\" | \"none\": what the observables and reduced models take it for"});
  coefficient_keys(v, s.coefficients, std::nullopt);
}

// ---- [pairs] and [[pairs.override]] ----------------------------------------------------------
// An override's unstated coefficients are the mixing rule's for its pair.
template <class V>
void override_keys(V& v, PairOverride& p) {
  const bool named = v.label_pair("species", p.first, p.second);
  coefficient_keys(v, p.coefficients, std::optional<ContactCoefficients>(v.mixed_coefficients(p, named)));
}
template <class V>
void pairs_keys(V& v, Scene& s) {
  v.choice("mixing", s.mixing, {"arithmetic", "geometric"}, 0, {"unlike pairs without an override"});
  v.comment([] { return std::string("derived: pair coefficients (alpha, beta0, mu_s, mu_d)"); });
  for (std::size_t i = 0; i < s.species.size(); ++i)
    for (std::size_t j = i; j < s.species.size(); ++j)
      v.comment([&] {
        const ContactCoefficients c = s.pair_coefficients(static_cast<int>(i), static_cast<int>(j));
        return "  " + s.species[i].name + "-" + s.species[j].name + ": " + toml_float(c.normal_restitution) + ", " +
               toml_float(c.tangential_restitution) + ", " + toml_float(c.static_friction) + ", " +
               toml_float(c.dynamic_friction);
      });
  v.tables("override", s.pair_overrides, [](auto& element, PairOverride& p) { override_keys(element, p); },
           "[[pairs.override]] tables");
}

// ---- [collapse] ------------------------------------------------------------------------------
// Both parameters are read whatever the model, so --set collapse.model=... toggles it.
template <class V>
void collapse_keys(V& v, CollapseSettings& c, const Scene& scene) {
  v.choice("model", c.model, {"none", "tc", "restitution_cutoff"}, 0, {"\"none\" | \"tc\" | \"restitution_cutoff\""});
  v.number("tc_time", c.tc_time, 1e-5, greater_than(0.0),
           "t_c in 1/omega: with model = \"tc\", a collision is elastic if either grain collided less than t_c ago",
           {"used when model = \"tc\", 1/omega"});
  v.number("cutoff_velocity", c.cutoff_velocity, 1e-5, greater_than(0.0),
           "sigma*omega: with model = \"restitution_cutoff\", collisions slower than this (normal) are elastic",
           {"used when model = \"restitution_cutoff\", sigma*omega"});
  v.number("plate_floor_velocity", c.plate_floor_velocity, CollapseSettings{}.plate_floor_velocity, open_interval(0.0, 0.01),
           "sigma*omega: the slowest a plate sends a grain back, normal to it (grains at rest on a pressing plate "
           "bounce at this speed instead of colliding endlessly)",
           {"sigma*omega: slowest rebound off a plate, any model"});
  v.comment([&] {
    return "derived: " + std::to_string(scene.grain_count()) + " grains, packing fraction " +
           toml_float(scene.packing_fraction());
  });
}

// ---- [maps] ----------------------------------------------------------------------------------
template <class V>
void maps_keys(V& v, MapsSettings& m) {
  const MapsSettings d;
  v.number("tolerance", m.tolerance, d.tolerance, open_interval(0.0, 1.0), "Newton tolerance on |P(x) - x|");
  v.integer("max_iterations", m.max_iterations, d.max_iterations, 1, "Newton iterations", 100000000L);
  v.integer("phase_samples", m.phase_samples, d.phase_samples, 1, "starting phases scanned", 100000000L);
  v.integer("max_points", m.max_points, d.max_points, 2, "continuation: most points per branch", 100000000L);
  v.number("initial_step", m.initial_step, d.initial_step, left_open(0.0, 1.0),
           "continuation: first arclength step, in the scaled (t0, v0, parameter)");
  v.number("min_step", m.min_step, d.min_step, left_open(0.0, 1.0), "continuation: smallest step before a branch ends");
  v.number("max_step", m.max_step, d.max_step, left_open(0.0, 1.0), "continuation: largest step");
  v.rule([&](auto& r) {
    if (m.min_step <= m.initial_step && m.initial_step <= m.max_step) return;
    r.errors().add(r.errors().where(r.table().source()) + ": maps.min_step = " + shortest_number(m.min_step) +
                   ", maps.initial_step = " + shortest_number(m.initial_step) + ", maps.max_step = " +
                   shortest_number(m.max_step) + ": expected min_step <= initial_step <= max_step");
  });
}

// ---- [lattice] -------------------------------------------------------------------------------
template <class V>
void validation_keys(V& v, LatticeSettings::ValidationResult& h) {
  v.string("run", h.run, "the validation run directory", true);
  v.boolean("training", h.training, false);
  v.pair_table("changed", h.changed, "[value here, calibrated scene's value]");
  v.pair_table("changed_settings", h.changed_settings, "");
  v.boolean("simulator_bursts", h.simulator_bursts, false);
  v.boolean("model_bursts", h.model_bursts, false);
  v.optional_number("period_error", h.period_error, greater_than(-1.0), "relative error of the mean period",
                    {"(model - simulator) / simulator"});
  v.optional_number("cv_error", h.cv_error, at_least(-1.0), "relative error of the CV", {"(model - simulator) / simulator"});
}

template <class V>
void lattice_keys(V& v, LatticeSettings& l) {
  const LatticeSettings d;
  const Bound fraction = closed_interval(0.0, 1.0);
  v.integer("seed", l.seed, static_cast<long>(d.seed), 0, "random seed");
  v.integer("periods", l.periods, d.periods, 1, "drive periods T to run", integer_max, {"T"});
  v.optional_integer("sites", l.sites, 7, "lattice sites of the cluster", 100000000L,
                     {{}, true, "sites: derived, the count of species \"heavy\""});
  v.number("impurity_fraction", l.impurity_fraction, d.impurity_fraction, fraction, "share of sites holding light grains");
  v.number("hole_fraction", l.hole_fraction, d.hole_fraction, fraction, "share of empty sites");
  v.number("edge_trigger", l.edge_trigger, d.edge_trigger, fraction, "excitation probability per period of an edge grain",
           {"per period", !l.light_trigger, "edge_trigger: derived, light_trigger x the light-grain density"});
  v.number("impurity_trigger", l.impurity_trigger, d.impurity_trigger, fraction,
           "excitation probability per period and impurity neighbour", {"per period and impurity neighbour"});
  v.number("propagation", l.propagation, d.propagation, fraction, "front passing probability at full compaction");
  v.number("compaction_threshold", l.compaction_threshold, d.compaction_threshold, fraction,
           "compaction at which passing is half as likely");
  v.number("compaction_width", l.compaction_width, d.compaction_width, greater_than(0.0), "width of that step");
  v.number("impurity_damping", l.impurity_damping, d.impurity_damping, fraction, "passing lost per impurity neighbour");
  v.number("expansion", l.expansion, d.expansion, fraction, "compaction lost by a site when its grain is excited",
           {"with light_kick_expansion > 0: the heavy grains' own part"});
  v.number("light_kick_expansion", l.light_kick_expansion, d.light_kick_expansion, closed_interval(0.0, 100.0),
           "the light grains' kicks' part of a burst's expansion, per m_L/(m_L+m_H) (0: none)",
           {"log of the area growth per m_L/(m_L+m_H)"});
  v.number("recompression_rate", l.recompression_rate, d.recompression_rate, fraction, "per period", {"per period"});
  v.number("trigger_gating", l.trigger_gating, d.trigger_gating, fraction, "how far triggers are gated by compaction",
           {"0: triggers ignore compaction, 1: gated like fronts"});
  v.number("dephasing", l.dephasing, d.dephasing, closed_interval(0.0, 1e9),
           "the light grains' dephasing of the fronts, per kick response and (m_L/(m_L+m_H))^2 (0: fronts ignore phase)",
           {"phase variance per light grain's kicks per heavy grain, in units of the front's"});
  v.number("trap_intake", l.trap_intake, d.trap_intake, fraction,
           "probability that a site a burst excites holds a trapped light grain afterwards");
  v.number("trap_release", l.trap_release, d.trap_release, fraction,
           "probability per period that a compact site lets its trapped light grain go", {"per period"});
  v.boolean("edge_keeps_trapped", l.edge_keeps_trapped, d.edge_keeps_trapped,
            {"true: only interior sites release trapped light grains; the edge keeps what a burst left"});
  v.number_list("readiness_trapped", l.readiness_trapped, Bound{0.0, 1e6, true, false}, true,
                "trapped light grains of the readiness gate's table (with readiness_share)", {"light grains"});
  v.number_list("readiness_share", l.readiness_share, fraction, false,
                "the cluster probe's burst share at each readiness_trapped (shallowbox probe)",
                {"share of probe trials that burst"});
  v.number_list("readiness_hazard", l.readiness_hazard, fraction, false,
                "the cluster probe's burst hazard at each readiness_trapped, per period (shallowbox probe)",
                {"per period"});
  v.rule([&l](auto& r) {
    if (!l.readiness_hazard.empty() && l.readiness_hazard.size() != l.readiness_trapped.size())
      r.errors().add(r.errors().where(r.table().source()) + ": lattice.readiness_hazard has " +
                     std::to_string(l.readiness_hazard.size()) + " entries and lattice.readiness_trapped " +
                     std::to_string(l.readiness_trapped.size()) + ": expected one hazard per trapped count");
    if (l.readiness_trapped.size() == l.readiness_share.size()) return;
    r.errors().add(r.errors().where(r.table().source()) + ": lattice.readiness_trapped has " +
                   std::to_string(l.readiness_trapped.size()) + " entries and lattice.readiness_share " +
                   std::to_string(l.readiness_share.size()) + ": expected one share per trapped count");
  });
  v.number("closing_ready", l.closing_ready, d.closing_ready, Bound{0.0, 1.0, false, true},
           "the cluster's area fraction when it is compact again after a burst (shallowbox probe --follow 300; 0: no closing gate)");
  v.number("closing_amplitude", l.closing_amplitude, d.closing_amplitude, Bound{0.0, 1.0, false, true},
           "the closing's growth of the area fraction per e-fold of 1 + tau / closing_time");
  v.number("closing_time", l.closing_time, d.closing_time, greater_than(0.0), "the closing's time scale", {"T"});
  v.number_list("growth_area_fraction", l.growth_area_fraction, Bound{0.0, 1.0, true, true}, true,
                "area fractions of the closing gate's growth table (with growth_share)");
  v.number_list("growth_share", l.growth_share, fraction, false,
                "the simulator's attempt growth at each growth_area_fraction (docs/VALIDATION.md)",
                {"share of attempts that grew into a burst"});
  v.optional_number("gathering_rate", l.gathering_rate, fraction, "the bowl's inward drift K per period, dr/dt = -K r",
                    {"per period", true,
                     "gathering_rate: derived, gathering_share x the heavy fixed point's bowl drift (maps tier; 0 if flat)"});
  v.number("gathering_share", l.gathering_share, d.gathering_share, closed_interval(0.0, 100.0),
           "the cluster's bowl drift over a lone grain's (maps tier)");
  v.optional_number("light_trigger", l.light_trigger, closed_interval(0.0, 1e6),
                    "edge trigger per period per light-grain density, sigma^2",
                    {"sigma^2 per period: edge_trigger / light density"});
  v.rule([](auto& r) {
    if (r.has("light_trigger") && r.has("edge_trigger"))
      r.errors().add(r.errors().where(r.table().source()) +
                     ": lattice.light_trigger and lattice.edge_trigger both set: edge_trigger is derived from "
                     "light_trigger (times the light-grain density); give one");
  });
  v.optional_number("relaxation_rate", l.relaxation_rate, fraction, "excited grains relaxing per period",
                    {"per period", true, "relaxation_rate: derived, 1 - |transverse multiplier| of the heavy fixed point"});
  v.optional_number("excitation_energy", l.excitation_energy, greater_than(0.0),
                    "horizontal energy of an excited grain, m_L (sigma omega)^2",
                    {"m_L (sigma omega)^2", true,
                     "excitation_energy: derived, excitation_share x the heavy fixed point's energy (maps tier)"});
  v.number("excitation_share", l.excitation_share, d.excitation_share, Bound{0.0, 1.0, true, false},
           "share of the fixed point's vertical energy an excited grain carries horizontally");
  v.optional_number("quiescent_energy", l.quiescent_energy, at_least(0.0), "E_Hh of a locked cluster",
                    {"m_L (sigma omega)^2", true, "quiescent_energy: derived, quiescent_share x excitation_energy"});
  v.number("quiescent_share", l.quiescent_share, d.quiescent_share, at_least(0.0),
           "E_Hh of a locked cluster per excitation energy");
  v.string("calibration", l.calibration, "where the calibrated values come from");
  v.optional_number("expected_period_error", l.expected_period_error, at_least(0.0),
                    "relative error of the predicted mean burst period", {"relative"});
  v.optional_number("expected_cv_error", l.expected_cv_error, at_least(0.0), "relative error of the predicted CV",
                    {"relative"});
  v.optional_number("expected_period_error_regular", l.expected_period_error_regular, at_least(0.0),
                    "the same where the simulator's bursts are regular (CV < 1)", {"relative"});
  v.optional_number("expected_cv_error_regular", l.expected_cv_error_regular, at_least(0.0),
                    "the CV's where the simulator's bursts are regular (CV < 1)", {"relative"});
  v.optional_integer("regular_scenes", l.regular_scenes, 0, "held-out scenes those two were measured on", integer_max);
  v.rule([&](auto& r) {
    if (l.impurity_fraction + l.hole_fraction >= 1.0)
      r.errors().add(r.errors().where(r.table().source()) + ": lattice.impurity_fraction + lattice.hole_fraction = " +
                     toml_float(l.impurity_fraction + l.hole_fraction) + ": expected < 1 (some heavy grains)");
  });
  v.domain("domain", l.domain, l.domain_settings);
  v.tables("validation", l.validation_runs, [](auto& element, LatticeSettings::ValidationResult& h) { validation_keys(element, h); },
           "[[lattice.validation]] tables (written by shallowbox validate --write-scene)");
}

// ---- [simulation] ----------------------------------------------------------------------------
template <class V>
void simulation_keys(V& v, SimulationSettings& s) {
  const SimulationSettings d;
  v.integer("seed", s.seed, static_cast<long>(d.seed), 0, "random seed");
  v.integer("periods", s.periods, d.periods, 1, "drive periods T to run", integer_max, {"T"});
  v.integer("snapshot_every", s.snapshot_every, d.snapshot_every, 1, "periods between snapshots", integer_max, {"T"});
  v.integer("checkpoint_every", s.checkpoint_every, d.checkpoint_every, 1, "periods between checkpoints", integer_max, {"T"});
}

// ---- [analysis] ------------------------------------------------------------------------------
template <class V>
void analysis_keys(V& v, AnalysisSettings& a) {
  const AnalysisSettings d;
  v.choice("burst_reference", a.burst_reference, {"median", "fixed_point"}, static_cast<int>(d.burst_reference),
           {"what the burst levels multiply"});
  const bool median = a.burst_reference == BurstReference::median;
  if constexpr (V::reading)
    if (!median) a.burst_threshold = 0.01, a.burst_hysteresis = 0.002;  // the defaults of that reference
  const char* of = median ? "E_Hh over its median" : "E_Hh over the heavy fixed point's vertical energy";
  const char* unit = median ? "x median E_Hh" : "x heavy fixed-point E_v";
  v.describe_next("5 (median), 0.01 (fixed_point)",
                  "E_Hh over the reference that starts a burst: > 1 with burst_reference = \"median\", "
                  "in (0, 1] with \"fixed_point\"");
  v.number("burst_threshold", a.burst_threshold, a.burst_threshold, median ? greater_than(1.0) : left_open(0.0, 1.0),
           std::string(of) + " that starts a burst", {unit});
  v.describe_next("2 (median), 0.002 (fixed_point)",
                  "E_Hh over the reference that ends a burst, <= burst_threshold: > 0 with burst_reference = "
                  "\"median\", in (0, 1] with \"fixed_point\"");
  v.number("burst_hysteresis", a.burst_hysteresis, a.burst_hysteresis, median ? greater_than(0.0) : left_open(0.0, 1.0),
           std::string(of) + " that ends a burst; <= burst_threshold", {unit});
  v.rule([&](auto& r) {
    if (a.burst_hysteresis > a.burst_threshold)
      if (const auto* n = r.table().get("burst_hysteresis"))
        r.errors().bad_value(*n, "analysis.burst_hysteresis", "<= analysis.burst_threshold");
  });
  v.integer("welch_segment", a.welch_segment, d.welch_segment, 8, "periods per Welch segment", integer_max, {"T"});
  v.integer("burst_min_gap", a.burst_min_gap, d.burst_min_gap, 0, "periods: closer bursts are merged", integer_max, {"T"});
  v.number("psd_min_period", a.psd_min_period, d.psd_min_period, at_least(2.0),
           "T: the shortest period at which a spectral peak is sought", {"T"});
}

}  // namespace shallowbox::detail
