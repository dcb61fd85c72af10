#include "shallowbox/core/scene.hpp"

#include "shallowbox/core/toml_format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace shallowbox {

BowlShape BoxSettings::bowl() const {
  BowlShape b{0.5 * length_x, 0.5 * length_y, 0.0};
  if (bottom == BottomShape::bowl) {
    const double half_side = 0.5 * std::min(length_x, length_y);
    b.curvature = bowl_drop * height / (half_side * half_side);
  }
  return b;
}

double DriveSettings::peak_acceleration_over_g() const {
  const double peak = waveform == WaveformKind::sine ? amplitude : 8.0 * amplitude / (pi * pi);
  return gravity ? peak * frequency * frequency : HUGE_VAL;
}

int Scene::species_index(std::string_view name) const {
  for (std::size_t i = 0; i < species.size(); ++i)
    if (species[i].name == name) return static_cast<int>(i);
  return -1;
}

ContactCoefficients Scene::pair_coefficients(int i, int j) const {
  const std::string_view a = species[i].name, b = species[j].name;
  for (const auto& o : pair_overrides)
    if ((o.first == a && o.second == b) || (o.first == b && o.second == a)) return o.coefficients;
  const ContactCoefficients& ci = species[i].coefficients;
  const ContactCoefficients& cj = species[j].coefficients;
  if (i == j) return ci;
  auto mix = [&](double x, double y) {
    return mixing == MixingRule::arithmetic ? 0.5 * (x + y) : std::sqrt(x * y);
  };
  ContactCoefficients c;
  c.normal_restitution = mix(ci.normal_restitution, cj.normal_restitution);
  c.static_friction = mix(ci.static_friction, cj.static_friction);
  c.dynamic_friction = mix(ci.dynamic_friction, cj.dynamic_friction);
  // beta0 may be negative, so it is always mixed arithmetically.
  c.tangential_restitution = 0.5 * (ci.tangential_restitution + cj.tangential_restitution);
  return c;
}

int Scene::species_with_role(SpeciesRole role) const {
  for (std::size_t k = 0; k < species.size(); ++k)
    if (species[k].role == role) return static_cast<int>(k);
  return -1;
}

long Scene::grain_count() const {
  long n = 0;
  for (const auto& s : species) n += s.count;
  return n;
}

double Scene::packing_fraction() const {
  if (!box.has_plates())
    return static_cast<double>(grain_count()) * pi / (6.0 * box.length_x * box.length_y * box.length_z);
  return static_cast<double>(grain_count()) * pi / (4.0 * box.length_x * box.length_y);
}

long max_grains_that_fit(const BoxSettings& box) {
  // The gas's simple-cubic start: floor(L / a) sites per side at a pitch a a little (0.1 %, the
  // start's search step) above sigma.
  if (!box.has_plates())
    return static_cast<long>(std::min(std::floor(box.length_x / 1.001) * std::floor(box.length_y / 1.001) *
                                          std::floor(box.length_z / 1.001),
                                      1e18));
  const double h = box.gap();
  const double d2 = 1.0 - h * h;  // squared least horizontal distance of two centres
  const double d = std::sqrt(d2);
  // Centres range over the box (periodic) or over the box less R at each wall; discs of
  // diameter d about them lie in that region widened by d/2 on every side.
  const double wx = box.boundaries == HorizontalBoundary::periodic ? box.length_x : box.length_x - 1.0 + d;
  const double wy = box.boundaries == HorizontalBoundary::periodic ? box.length_y : box.length_y - 1.0 + d;
  // In double, clamped: a box of 3e9 x 3e9 sigma would overflow a long.
  return static_cast<long>(std::min(std::floor(2.0 / std::sqrt(3.0) * wx * wy / d2), 1e18));
}

namespace {

using detail::toml_string;
std::string num(double x) { return detail::toml_float(x); }

class Writer {
 public:
  void header(std::string_view h) { os_ << "\n" << h << "\n"; }
  // TOML comments may not hold control characters (a species name may, escaped): shown as '?'.
  void comment(std::string_view c) {
    std::string line(c);
    for (char& ch : line)
      if ((static_cast<unsigned char>(ch) < 0x20 && ch != '\t') || ch == 0x7f) ch = '?';
    os_ << "# " << line << "\n";
  }
  void key(std::string_view k, const std::string& v, std::string_view note = {}) {
    std::string line = std::string(k) + " = " + v;
    if (!note.empty()) line.append(std::max<std::size_t>(1, 34 - std::min<std::size_t>(line.size(), 33)), ' ') += "# " + std::string(note);
    os_ << line << "\n";
  }
  void coefficients(const ContactCoefficients& c) {
    key("restitution", num(c.normal_restitution), "alpha, normal restitution");
    key("tangential_restitution", num(c.tangential_restitution), "beta0 in [-1, 1]");
    key("static_friction", num(c.static_friction), "mu_s");
    key("dynamic_friction", num(c.dynamic_friction), "mu_d <= mu_s");
  }
  std::string str() const { return os_.str(); }

 private:
  std::ostringstream os_;
};

}  // namespace

std::string to_toml(const Scene& s) {
  Writer w;
  w.comment("shallowbox resolved scene: every default filled in. Lengths in sigma, masses in m_L,");
  if (s.box.has_plates())
    w.comment("times in 1/omega (T = 2 pi), velocities in sigma*omega. Replay any run from this file.");
  else
    w.comment("times in sigma sqrt(m_L/kT) (a run's \"period\" is one such unit), velocities in sqrt(kT/m_L).");
  if (!s.description.empty()) w.key("description", toml_string(s.description));

  const BoxSettings& b = s.box;
  w.header("[box]");
  if (!b.has_plates()) {
    w.key("kind", toml_string("periodic_3d"), "\"shallow\" | \"periodic_3d\"");
    w.key("length_x", num(b.length_x), "L_x/sigma");
    w.key("length_y", num(b.length_y), "L_y/sigma");
    w.key("length_z", num(b.length_z), "L_z/sigma");
    w.comment("derived: no plates, no gravity, periodic in x, y and z; at most " +
              std::to_string(max_grains_that_fit(b)) + " grains fit the simple-cubic start");
  } else {
    w.key("height", num(b.height), "L_z/sigma, in (1, 2)");
    w.key("length_x", num(b.length_x), "L_x/sigma");
    w.key("length_y", num(b.length_y), "L_y/sigma");
    w.key("boundaries", toml_string(b.boundaries == HorizontalBoundary::periodic ? "periodic" : "walls"),
          "\"periodic\" | \"walls\"");
    w.key("bottom", toml_string(b.bottom == BottomShape::flat ? "flat" : "bowl"), "\"flat\" | \"bowl\"");
    w.key("bowl_drop", num(b.bowl_drop), "used when bottom = \"bowl\": gap at a side wall smaller by this * L_z");
    if (b.bottom == BottomShape::bowl)
      w.comment("derived: bottom contact surface Z(t) + 1/2 + c r^2 with c = " + num(b.bowl().curvature) + " /sigma");
    w.comment("derived: gap h = L_z - sigma = " + num(b.gap()) + "; at most " +
              std::to_string(max_grains_that_fit(b)) + " grains fit");
  }

  const DriveSettings& d = s.drive;
  if (b.has_plates()) {
    w.header("[drive]");
    w.key("waveform", toml_string(to_string(d.waveform)), "\"sine\" | \"biparabolic\"");
    w.key("amplitude", num(d.amplitude), "A/sigma");
    w.key("frequency", num(d.frequency), "omega sqrt(sigma/g)");
    w.key("gravity", d.gravity ? "true" : "false");
    if (d.gravity)
      w.comment("derived: g = " + num(d.gravity_acceleration()) + " sigma omega^2; peak acceleration " +
                num(d.peak_acceleration_over_g()) + " g");
  }

  for (const Species& sp : s.species) {
    w.header("[[species]]");
    w.key("name", toml_string(sp.name));
    w.key("mass", num(sp.mass), "m/m_L");
    w.key("count", std::to_string(sp.count));
    w.key("role", toml_string(sp.role == SpeciesRole::heavy ? "heavy" : sp.role == SpeciesRole::light ? "light" : "none"),
          "\"heavy\" | \"light\" | \"none\": what the observables and reduced models take it for");
    w.coefficients(sp.coefficients);
  }

  w.header("[pairs]");
  w.key("mixing", toml_string(s.mixing == MixingRule::arithmetic ? "arithmetic" : "geometric"),
        "unlike pairs without an override");
  w.comment("derived: pair coefficients (alpha, beta0, mu_s, mu_d)");
  for (std::size_t i = 0; i < s.species.size(); ++i)
    for (std::size_t j = i; j < s.species.size(); ++j) {
      const ContactCoefficients c = s.pair_coefficients(static_cast<int>(i), static_cast<int>(j));
      w.comment("  " + s.species[i].name + "-" + s.species[j].name + ": " + num(c.normal_restitution) + ", " +
                num(c.tangential_restitution) + ", " + num(c.static_friction) + ", " + num(c.dynamic_friction));
    }
  for (const PairOverride& o : s.pair_overrides) {
    w.header("[[pairs.override]]");
    // (appended piecewise: g++ 12 -O3 flags "[" + string with a false -Wrestrict)
    std::string names = toml_string(o.first);
    names.insert(0, 1, '[').append(", ").append(toml_string(o.second)).append("]");
    w.key("species", names);
    w.coefficients(o.coefficients);
  }

  const CollapseSettings& c = s.collapse;
  w.header("[collapse]");
  const char* model = c.model == CollapseModel::none ? "none" : c.model == CollapseModel::tc ? "tc" : "restitution_cutoff";
  w.key("model", toml_string(model), "\"none\" | \"tc\" | \"restitution_cutoff\"");
  w.key("tc_time", num(c.tc_time), "used when model = \"tc\", 1/omega");
  w.key("cutoff_velocity", num(c.cutoff_velocity), "used when model = \"restitution_cutoff\", sigma*omega");
  w.key("plate_floor_velocity", num(c.plate_floor_velocity), "sigma*omega: slowest rebound off a plate, any model");
  w.comment("derived: " + std::to_string(s.grain_count()) + " grains, packing fraction " +
            num(s.packing_fraction()));

  if (s.maps) {
    w.header("[maps]");
    w.key("tolerance", num(s.maps->tolerance));
    w.key("max_iterations", std::to_string(s.maps->max_iterations));
    w.key("phase_samples", std::to_string(s.maps->phase_samples));
  }
  if (s.lattice) {
    w.header("[lattice]");
    w.key("seed", std::to_string(s.lattice->seed));
    w.key("periods", std::to_string(s.lattice->periods), "T");
    const LatticeSettings& l = *s.lattice;
    if (l.sites) w.key("sites", std::to_string(*l.sites));
    else w.comment("sites: derived, the count of species \"heavy\"");
    w.key("impurity_fraction", num(l.impurity_fraction));
    w.key("hole_fraction", num(l.hole_fraction));
    if (!l.light_trigger) w.key("edge_trigger", num(l.edge_trigger), "per period");
    else w.comment("edge_trigger: derived, light_trigger x the light-grain density");
    w.key("impurity_trigger", num(l.impurity_trigger), "per period and impurity neighbour");
    w.key("propagation", num(l.propagation));
    w.key("compaction_threshold", num(l.compaction_threshold));
    w.key("compaction_width", num(l.compaction_width));
    w.key("impurity_damping", num(l.impurity_damping));
    w.key("expansion", num(l.expansion));
    w.key("recompression_rate", num(l.recompression_rate), "per period");
    w.key("trigger_gating", num(l.trigger_gating), "0: triggers ignore compaction, 1: gated like fronts");
    if (l.gathering_rate) w.key("gathering_rate", num(*l.gathering_rate), "per period");
    else w.comment("gathering_rate: derived, gathering_share x the heavy fixed point's bowl drift (maps tier; 0 if flat)");
    w.key("gathering_share", num(l.gathering_share));
    if (l.light_trigger) w.key("light_trigger", num(*l.light_trigger), "sigma^2 per period: edge_trigger / light density");
    if (l.relaxation_rate) w.key("relaxation_rate", num(*l.relaxation_rate), "per period");
    else w.comment("relaxation_rate: derived, 1 - |transverse multiplier| of the heavy fixed point");
    if (l.excitation_energy) w.key("excitation_energy", num(*l.excitation_energy), "m_L (sigma omega)^2");
    else w.comment("excitation_energy: derived, excitation_share x the heavy fixed point's energy (maps tier)");
    w.key("excitation_share", num(l.excitation_share));
    if (l.quiescent_energy) w.key("quiescent_energy", num(*l.quiescent_energy), "m_L (sigma omega)^2");
    else w.comment("quiescent_energy: derived, quiescent_share x excitation_energy");
    w.key("quiescent_share", num(l.quiescent_share));
    if (!l.calibration.empty()) w.key("calibration", toml_string(l.calibration));
    if (l.expected_period_error) w.key("expected_period_error", num(*l.expected_period_error), "relative");
    if (l.expected_cv_error) w.key("expected_cv_error", num(*l.expected_cv_error), "relative");
    if (!l.domain.empty() || !l.domain_settings.empty()) {
      w.header("[lattice.domain]");
      for (const auto& range : l.domain) {
        std::string bounds = num(range.min);  // appended, not "[" + ...: g++ 12 -Wrestrict misfires on that
        bounds.insert(0, 1, '[');
        bounds.append(", ").append(num(range.max)).append("]");
        w.key(toml_string(range.key), bounds);
      }
      for (const auto& setting : l.domain_settings) {
        std::string values;
        for (const auto& v : setting.values) values.append(values.empty() ? "[" : ", ").append(toml_string(v));
        w.key(toml_string(setting.key), values.append("]"));
      }
    }
    for (const auto& h : l.validation_runs) {
      w.header("[[lattice.validation]]");
      w.key("run", toml_string(h.run));
      w.key("training", h.training ? "true" : "false");
      std::string changed;  // appended piece by piece (g++ 12 -Wrestrict, as above)
      for (const auto& change : h.changed)
        changed.append(changed.empty() ? "{ " : ", ").append(toml_string(change.key)).append(" = [").append(num(change.value))
            .append(", ").append(num(change.reference)).append("]");
      changed.append(changed.empty() ? "{}" : " }");
      w.key("changed", changed, "[value here, calibrated scene's value]");
      if (!h.changed_settings.empty()) {
        std::string settings;
        for (const auto& change : h.changed_settings)
          settings.append(settings.empty() ? "{ " : ", ").append(toml_string(change.key)).append(" = [")
              .append(toml_string(change.value)).append(", ").append(toml_string(change.reference)).append("]");
        w.key("changed_settings", settings.append(" }"));
      }
      w.key("simulator_bursts", h.simulator_bursts ? "true" : "false");
      w.key("model_bursts", h.model_bursts ? "true" : "false");
      if (h.period_error) w.key("period_error", num(*h.period_error), "(model - simulator) / simulator");
      if (h.cv_error) w.key("cv_error", num(*h.cv_error), "(model - simulator) / simulator");
    }
  }
  if (s.simulation) {
    w.header("[simulation]");
    w.key("seed", std::to_string(s.simulation->seed));
    w.key("periods", std::to_string(s.simulation->periods), "T");
    w.key("snapshot_every", std::to_string(s.simulation->snapshot_every), "T");
    w.key("checkpoint_every", std::to_string(s.simulation->checkpoint_every), "T");
  }
  if (s.analysis) {
    w.header("[analysis]");
    const bool median = s.analysis->burst_reference == BurstReference::median;
    w.key("burst_reference", median ? "\"median\"" : "\"fixed_point\"", "what the burst levels multiply");
    w.key("burst_threshold", num(s.analysis->burst_threshold), median ? "x median E_Hh" : "x heavy fixed-point E_v");
    w.key("burst_hysteresis", num(s.analysis->burst_hysteresis), median ? "x median E_Hh" : "x heavy fixed-point E_v");
    w.key("welch_segment", std::to_string(s.analysis->welch_segment), "T");
    w.key("burst_min_gap", std::to_string(s.analysis->burst_min_gap), "T");
    w.key("psd_min_period", num(s.analysis->psd_min_period), "T");
  }
  return w.str();
}

}  // namespace shallowbox
