#include "shallowbox/core/scene.hpp"

#include "shallowbox/core/scene_table.hpp"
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

using detail::Note;
using detail::toml_string;
std::string num(double x) { return detail::toml_float(x); }
// "[" + name + "]" built by appending (g++ 12 -O3 flags "[" + string with a false -Wrestrict).
std::string bracketed(std::string_view open, std::string_view name, std::string_view close) {
  std::string out(open);
  return out.append(name).append(close);
}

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
  std::string str() const { return os_.str(); }

 private:
  std::ostringstream os_;
};

// What the table's visitors that do not read share: no checks, no descriptions, a key's value
// is the field's own.
struct NotReading {
  static constexpr bool reading = false;
  ContactCoefficients mixed_coefficients(const PairOverride&, bool) const { return {}; }
  double peek_number(std::string_view, const double& x, double) const { return x; }
  bool peek_boolean(std::string_view, const bool& x, bool) const { return x; }
  void describe_next(std::optional<std::string>, std::optional<std::string> = std::nullopt) {}
  template <class F>
  void rule(F&&) {}
};

// The key table's writer (scene_table.hpp's visitor V without V::reading): each row written
// with its note, or the note's comment in its place; `section` names the arrays' headers.
class KeyWriter : public NotReading {
 public:
  KeyWriter(Writer& w, std::string section) : w_(w), section_(std::move(section)) {}

  void number(std::string_view key, double& x, std::optional<double>, const detail::Bound&, std::string_view,
              const Note& note = {}) {
    put(key, num(x), note, true);
  }
  template <class I>
  void integer(std::string_view key, I& x, std::optional<long>, long, std::string_view, long = 0, const Note& note = {}) {
    put(key, std::to_string(x), note, true);
  }
  void boolean(std::string_view key, bool& x, bool, const Note& note = {}) { put(key, x ? "true" : "false", note, true); }
  template <class E>
  void choice(std::string_view key, E& x, detail::Choices choices, int, const Note& note = {}) {
    put(key, toml_string(choices.begin()[static_cast<int>(x)]), note, true);
  }
  template <class E>
  void role(std::string_view key, E& x, detail::Choices choices, std::string_view, const Note& note = {}) {
    choice(key, x, choices, 0, note);
  }
  void optional_number(std::string_view key, std::optional<double>& x, const detail::Bound&, std::string_view,
                       const Note& note = {}) {
    put(key, x ? num(*x) : std::string(), note, x.has_value());
  }
  void optional_integer(std::string_view key, std::optional<long>& x, long, std::string_view, long, const Note& note = {}) {
    put(key, x ? std::to_string(*x) : std::string(), note, x.has_value());
  }
  void number_list(std::string_view key, std::vector<double>& x, const detail::Bound&, bool, std::string_view,
                   const Note& note = {}) {
    std::string text;
    for (double v : x) text.append(text.empty() ? "[" : ", ").append(num(v));
    put(key, text.append("]"), note, !x.empty());
  }
  void string(std::string_view key, std::string& x, std::string_view, bool required = false) {
    if (required || !x.empty()) w_.key(key, toml_string(x));
  }
  void label(std::string_view key, std::string& x) { w_.key(key, toml_string(x)); }
  bool label_pair(std::string_view key, std::string& first, std::string& second) {
    // (appended piecewise: g++ 12 -O3 flags "[" + string with a false -Wrestrict)
    std::string names = toml_string(first);
    names.insert(0, 1, '[').append(", ").append(toml_string(second)).append("]");
    w_.key(key, names);
    return true;
  }
  void pair_table(std::string_view key, std::vector<LatticeSettings::ValidationResult::Change>& changes, std::string_view note) {
    std::string text;  // appended piece by piece (g++ 12 -Wrestrict, as above)
    for (const auto& c : changes)
      text.append(text.empty() ? "{ " : ", ").append(toml_string(c.key)).append(" = [").append(num(c.value))
          .append(", ").append(num(c.reference)).append("]");
    w_.key(key, text.append(text.empty() ? "{}" : " }"), note);
  }
  void pair_table(std::string_view key, std::vector<LatticeSettings::ValidationResult::SettingChange>& changes,
                  std::string_view note) {
    if (changes.empty()) return;
    std::string text;
    for (const auto& c : changes)
      text.append(text.empty() ? "{ " : ", ").append(toml_string(c.key)).append(" = [").append(toml_string(c.value))
          .append(", ").append(toml_string(c.reference)).append("]");
    w_.key(key, text.append(" }"), note);
  }
  void domain(std::string_view key, std::vector<LatticeSettings::DomainRange>& ranges,
              std::vector<LatticeSettings::DomainValues>& settings) {
    if (ranges.empty() && settings.empty()) return;
    w_.header(bracketed("[", section_ + "." + std::string(key), "]"));
    for (const auto& range : ranges) {
      std::string bounds = num(range.min);  // appended, not "[" + ...: g++ 12 -Wrestrict misfires on that
      bounds.insert(0, 1, '[');
      bounds.append(", ").append(num(range.max)).append("]");
      w_.key(toml_string(range.key), bounds);
    }
    for (const auto& setting : settings) {
      std::string values;
      for (const auto& v : setting.values) values.append(values.empty() ? "[" : ", ").append(toml_string(v));
      w_.key(toml_string(setting.key), values.append("]"));
    }
  }
  template <class T, class Keys>
  void tables(std::string_view key, std::vector<T>& elements, Keys keys, std::string_view) {
    const std::string path = section_ + "." + std::string(key);
    for (T& t : elements) {
      w_.header(bracketed("[[", path, "]]"));
      KeyWriter element(w_, path);
      keys(element, t);
    }
  }
  template <class F>
  void comment(F&& text) {
    w_.comment(text());
  }

 private:
  void put(std::string_view key, const std::string& value, const Note& note, bool has_value) {
    if (note.written && has_value) w_.key(key, value, note.text);
    else if (!note.otherwise.empty()) w_.comment(note.otherwise);
  }
  Writer& w_;
  std::string section_;
};

// The field one real key names (the key table's row of that name): what lattice_number finds.
class KeyFinder : public NotReading {
 public:
  explicit KeyFinder(std::string_view key) : key_(key) {}
  double* plain = nullptr;
  std::optional<double>* optional = nullptr;

  void number(std::string_view key, double& x, std::optional<double>, const detail::Bound&, std::string_view, const Note& = {}) {
    if (key == key_) plain = &x;
  }
  void optional_number(std::string_view key, std::optional<double>& x, const detail::Bound&, std::string_view, const Note& = {}) {
    if (key == key_) optional = &x;
  }
  template <class I>
  void integer(std::string_view, I&, std::optional<long>, long, std::string_view, long = 0, const Note& = {}) {}
  void boolean(std::string_view, bool&, bool, const Note& = {}) {}
  template <class E>
  void choice(std::string_view, E&, detail::Choices, int, const Note& = {}) {}
  template <class E>
  void role(std::string_view, E&, detail::Choices, std::string_view, const Note& = {}) {}
  void optional_integer(std::string_view, std::optional<long>&, long, std::string_view, long, const Note& = {}) {}
  void number_list(std::string_view, std::vector<double>&, const detail::Bound&, bool, std::string_view, const Note& = {}) {}
  void string(std::string_view, std::string&, std::string_view, bool = false) {}
  void label(std::string_view, std::string&) {}
  bool label_pair(std::string_view, std::string&, std::string&) { return true; }
  template <class Changes>
  void pair_table(std::string_view, Changes&, std::string_view) {}
  void domain(std::string_view, std::vector<LatticeSettings::DomainRange>&, std::vector<LatticeSettings::DomainValues>&) {}
  template <class T, class Keys>
  void tables(std::string_view, std::vector<T>&, Keys, std::string_view) {}
  template <class F>
  void comment(F&&) {}

 private:
  std::string_view key_;
};

KeyFinder find_lattice_number(LatticeSettings& l, std::string_view key) {
  KeyFinder f(key);
  detail::lattice_keys(f, l);
  if (!f.plain && !f.optional)
    throw InputError("lattice." + std::string(key) + ": not a real-valued key of [lattice] (shallowbox keys lists them)");
  return f;
}

// One section: its header, then its keys (on a copy: the table's functions also read).
template <class Settings, class Keys>
void write_section(Writer& w, std::string_view name, const Settings& settings, Keys keys) {
  w.header(bracketed("[", name, "]"));
  KeyWriter v(w, std::string(name));
  Settings copy = settings;
  keys(v, copy);
}

}  // namespace

double lattice_number(const LatticeSettings& l, std::string_view key) {
  LatticeSettings copy = l;  // the table's functions take what they visit by reference
  const KeyFinder f = find_lattice_number(copy, key);
  return f.plain ? *f.plain : f.optional->value_or(std::nan(""));
}

void set_lattice_number(LatticeSettings& l, std::string_view key, double value) {
  const KeyFinder f = find_lattice_number(l, key);
  if (f.plain) *f.plain = value;
  else *f.optional = value;
}

std::string to_toml(const Scene& s) {
  Writer w;
  w.comment("shallowbox resolved scene: every default filled in. Lengths in sigma, masses in m_L,");
  if (s.box.has_plates())
    w.comment("times in 1/omega (T = 2 pi), velocities in sigma*omega. Replay any run from this file.");
  else
    w.comment("times in sigma sqrt(m_L/kT) (a run's \"period\" is one such unit), velocities in sqrt(kT/m_L).");
  Scene scene = s;  // the table's functions take what they read or write by reference
  {
    KeyWriter v(w, "");
    detail::top_keys(v, scene);
  }
  write_section(w, "box", s.box, [](KeyWriter& v, BoxSettings& b) { detail::box_keys(v, b); });
  if (s.box.has_plates()) write_section(w, "drive", s.drive, [](KeyWriter& v, DriveSettings& d) { detail::drive_keys(v, d); });
  for (Species& sp : scene.species) {
    w.header("[[species]]");
    KeyWriter v(w, "species");
    detail::species_keys(v, sp);
  }
  {
    w.header("[pairs]");
    KeyWriter v(w, "pairs");
    detail::pairs_keys(v, scene);
  }
  write_section(w, "collapse", s.collapse, [&s](KeyWriter& v, CollapseSettings& c) { detail::collapse_keys(v, c, s); });
  if (s.maps) write_section(w, "maps", *s.maps, [](KeyWriter& v, MapsSettings& m) { detail::maps_keys(v, m); });
  if (s.lattice) write_section(w, "lattice", *s.lattice, [](KeyWriter& v, LatticeSettings& l) { detail::lattice_keys(v, l); });
  if (s.simulation)
    write_section(w, "simulation", *s.simulation, [](KeyWriter& v, SimulationSettings& x) { detail::simulation_keys(v, x); });
  if (s.analysis) write_section(w, "analysis", *s.analysis, [](KeyWriter& v, AnalysisSettings& a) { detail::analysis_keys(v, a); });
  return w.str();
}

}  // namespace shallowbox
