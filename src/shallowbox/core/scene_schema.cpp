// Reading and validating scene files (TOML, via toml++).  Every accepted key is read here,
// once; everything that is not read is an unknown key.  Errors are collected, not thrown
// one by one, so a user sees every problem of a file at once.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <utility>
#include <toml++/toml.h>

#include "shallowbox/core/scene.hpp"
#include "shallowbox/core/toml_format.hpp"

namespace shallowbox {

SceneError::SceneError(std::vector<std::string> messages)
    : InputError([&] {
        std::string all;
        for (const auto& m : messages) all += (all.empty() ? "" : "\n") + m;
        return all;
      }()),
      messages_(std::move(messages)) {}

namespace {

// An allowed interval, with the words used in messages.
struct Bound {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  bool lo_open = true, hi_open = true;
  bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  std::string describe(const std::string& key) const;
};

std::string number_text(double x) { return detail::shortest_number(x); }

std::string Bound::describe(const std::string& key) const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return number_text(lo) + (lo_open ? " < " : " <= ") + key + (hi_open ? " < " : " <= ") +
           number_text(hi);
  if (has_lo) return key + (lo_open ? " > " : " >= ") + number_text(lo);
  if (has_hi) return key + (hi_open ? " < " : " <= ") + number_text(hi);
  return "a finite " + key;
}

Bound greater_than(double lo) { return {lo, HUGE_VAL, true, true}; }
Bound at_least(double lo) { return {lo, HUGE_VAL, false, true}; }
Bound open_interval(double lo, double hi) { return {lo, hi, true, true}; }
Bound closed_interval(double lo, double hi) { return {lo, hi, false, false}; }
Bound left_open(double lo, double hi) { return {lo, hi, true, false}; }

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

class Errors {
 public:
  explicit Errors(std::string source) : source_(std::move(source)) {}

  // "file:line" for a file node, "file: --set k=v" for a node that came from an override.
  std::string where(const toml::source_region& region) const {
    const std::string path = region.path ? *region.path : std::string();
    if (path.rfind("--set", 0) == 0) return source_ + ": " + path;
    if (path.empty()) return source_;
    return path + ":" + std::to_string(region.begin.line);
  }
  // The value as a user would write it: numbers in shortest form, strings double-quoted.
  static std::string value_text(const toml::node& node) {
    if (node.is_table()) return "{...}";
    if (node.is_array()) return "[...]";
    if (auto s = node.as_string()) return detail::toml_string(s->get());
    if (auto f = node.as_floating_point()) return detail::toml_float(f->get());
    if (auto i = node.as_integer()) return std::to_string(i->get());
    if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
    std::ostringstream os;  // dates and times
    node.visit([&](const auto& v) { os << v; });
    return os.str();
  }
  void bad_value(const toml::node& node, const std::string& key, const std::string& expected) {
    add(where(node.source()) + ": " + key + " = " + value_text(node) + ": expected " + expected);
  }
  void missing(const toml::source_region& table, const std::string& key,
               const std::string& expected) {
    add(where(table) + ": " + key + " is missing: expected " + expected);
  }
  void add(std::string message) { messages_.push_back(std::move(message)); }
  // With a recorder set (scene_keys), every key the readers ask for is described to it.
  void record(std::string key, const char* type, std::string expected, std::string default_value) {
    if (!keys_) return;
    if (next_default_) default_value = *std::exchange(next_default_, std::nullopt);
    if (next_expected_) expected = *std::exchange(next_expected_, std::nullopt);
    for (std::string* text : {&key, &expected})
      for (const char* list : {"[0]", "[1]"})  // one row for every element of an array of tables
        for (std::size_t at; (at = text->find(list)) != std::string::npos;) text->erase(at, 3);
    for (const auto& k : *keys_)
      if (k.key == key) return;
    keys_->push_back({std::move(key), type, std::move(expected), std::move(default_value)});
  }
  void record_into(std::vector<SceneKeyInfo>* keys) { keys_ = keys; }
  bool recording() const { return keys_ != nullptr; }
  // For the next key recorded: its default, or what it expects, in words (where they depend on
  // other keys, which the reference scenes of scene_keys() would otherwise show as numbers).
  void describe_next(std::optional<std::string> default_value, std::optional<std::string> expected = std::nullopt) {
    if (!keys_) return;
    next_default_ = std::move(default_value), next_expected_ = std::move(expected);
  }
  bool empty() const { return messages_.empty(); }
  std::vector<std::string> take() { return std::move(messages_); }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<std::string> messages_;
  std::vector<SceneKeyInfo>* keys_ = nullptr;
  std::optional<std::string> next_default_, next_expected_;
};

// Reads the keys of one TOML table; remembers which it read, so `finish` can report the
// rest as unknown.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string prefix, Errors& errors)
      : table_(table), prefix_(std::move(prefix)), errors_(errors) {}

  std::string key_path(std::string_view key) const { return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key); }
  const toml::node* find(std::string_view key) {
    known_.emplace(key);
    return table_.get(key);
  }
  bool has(std::string_view key) const { return table_.contains(key); }

  // A number (TOML float or integer) in `bound`; `fallback` when absent (nullopt: required).
  double number(std::string_view key, std::optional<double> fallback, const Bound& bound,
                std::string_view meaning) {
    const std::string path = key_path(key);
    const std::string expected =
        bound.describe(path) + (meaning.empty() ? "" : " (" + std::string(meaning) + ")");
    if (errors_.recording()) errors_.record(path, "real", expected, fallback ? number_text(*fallback) : unset_ ? "unset" : "required");
    const toml::node* node = find(key);
    if (!node) {
      if (!fallback) errors_.missing(table_.source(), path, expected);
      return fallback.value_or(0.0);
    }
    std::optional<double> x;
    if (auto f = node->as_floating_point()) x = f->get();
    else if (auto i = node->as_integer()) x = static_cast<double>(i->get());
    if (!x) {
      errors_.bad_value(*node, path, "a number: " + expected);
      return fallback.value_or(0.0);
    }
    if (!std::isfinite(*x)) {
      errors_.bad_value(*node, path, "a finite number: " + expected);
      return fallback.value_or(0.0);
    }
    if (!bound.contains(*x)) errors_.bad_value(*node, path, expected);
    return *x;
  }

  long integer(std::string_view key, std::optional<long> fallback, long min_value,
               std::string_view meaning, long max_value = 1000000000000000L) {
    const std::string path = key_path(key);
    const std::string expected = "an integer " + std::to_string(min_value) + " <= " + path + " <= " +
                                 std::to_string(max_value) + (meaning.empty() ? "" : " (" + std::string(meaning) + ")");
    if (errors_.recording()) errors_.record(path, "integer", expected, fallback ? std::to_string(*fallback) : unset_ ? "unset" : "required");
    const toml::node* node = find(key);
    if (!node) {
      if (!fallback) errors_.missing(table_.source(), path, expected);
      return fallback.value_or(min_value);
    }
    auto i = node->as_integer();
    if (!i) {
      errors_.bad_value(*node, path, expected);
      return fallback.value_or(min_value);
    }
    if (i->get() < min_value || i->get() > max_value) {
      errors_.bad_value(*node, path, expected);
      return fallback.value_or(min_value);
    }
    return static_cast<long>(i->get());
  }

  bool boolean(std::string_view key, bool fallback) {
    if (errors_.recording()) errors_.record(key_path(key), "boolean", "true or false", fallback ? "true" : "false");
    const toml::node* node = find(key);
    if (!node) return fallback;
    auto b = node->as_boolean();
    if (!b) {
      errors_.bad_value(*node, key_path(key), "true or false");
      return fallback;
    }
    return b->get();
  }

  std::optional<std::string> string(std::string_view key, std::string_view meaning) {
    if (errors_.recording()) errors_.record(key_path(key), "string", std::string(meaning), "unset");
    const toml::node* node = find(key);
    if (!node) return std::nullopt;
    auto s = node->as_string();
    if (!s) {
      errors_.bad_value(*node, key_path(key), "a string (" + std::string(meaning) + ")");
      return std::nullopt;
    }
    return s->get();
  }

  // One of `choices` (index into it); `fallback` index when absent (-1: required).
  int choice(std::string_view key, const std::vector<std::string_view>& choices, int fallback) {
    std::string list;
    for (auto c : choices) list += (list.empty() ? "\"" : ", \"") + std::string(c) + "\"";
    const std::string path = key_path(key);
    if (errors_.recording())
      errors_.record(path, "choice", "one of " + list, fallback < 0 ? "required" : "\"" + std::string(choices[fallback]) + "\"");
    const toml::node* node = find(key);
    if (!node) {
      if (fallback < 0) errors_.missing(table_.source(), path, "one of " + list);
      return std::max(fallback, 0);
    }
    auto s = node->as_string();
    if (s) {
      const auto it = std::find(choices.begin(), choices.end(), s->get());
      if (it != choices.end()) return static_cast<int>(it - choices.begin());
    }
    errors_.bad_value(*node, path, "one of " + list);
    return std::max(fallback, 0);
  }

  // A key that is derived when absent: nullopt then, else read and checked as number() does.
  std::optional<double> optional_number(std::string_view key, const Bound& bound, std::string_view meaning) {
    unset_ = true;
    std::optional<double> out;
    if (has(key)) out = number(key, std::nullopt, bound, meaning);
    else number_description(key, bound, meaning);
    unset_ = false;
    return out;
  }
  std::optional<long> optional_integer(std::string_view key, long min_value, std::string_view meaning, long max_value) {
    unset_ = true;
    std::optional<long> out;
    if (has(key)) out = integer(key, std::nullopt, min_value, meaning, max_value);
    else known_.emplace(key), errors_.record(key_path(key), "integer", "an integer " + std::to_string(min_value) + " <= " +
                                                 key_path(key) + " <= " + std::to_string(max_value) + " (" + std::string(meaning) + ")", "unset");
    unset_ = false;
    return out;
  }

  // Report every key of the table that no reader asked for.
  void finish() {
    for (const auto& [key, node] : table_) {
      if (known_.count(std::string(key.str()))) continue;
      std::string hint;
      std::size_t best = 3;
      for (const auto& k : known_) {
        const std::size_t d = edit_distance(key.str(), k);
        if (d < best) best = d, hint = k;
      }
      std::string allowed;
      for (const auto& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
      errors_.bad_value(node, key_path(key.str()),
                        "no such key" + (hint.empty() ? "" : " (did you mean " + hint + "?)") +
                            "; keys allowed here: " + allowed);
    }
  }

  const toml::table& table() const { return table_; }
  const std::string& prefix() const { return prefix_; }
  Errors& errors() { return errors_; }

 private:
  // Records an absent optional key as number() would describe it.
  void number_description(std::string_view key, const Bound& bound, std::string_view meaning) {
    known_.emplace(key);
    const std::string path = key_path(key);
    errors_.record(path, "real", bound.describe(path) + (meaning.empty() ? "" : " (" + std::string(meaning) + ")"), "unset");
  }
  const toml::table& table_;
  std::string prefix_;
  Errors& errors_;
  std::set<std::string> known_;
  bool unset_ = false;  // the key being read is derived when absent
};

// The table `key` of `root` (reporting a wrong type), or nullptr when absent.
const toml::table* section(TableReader& root, std::string_view key) {
  const toml::node* node = root.find(key);
  if (!node) return nullptr;
  if (!node->is_table()) {
    root.errors().bad_value(*node, std::string(key), "a table [" + std::string(key) + "]");
    return nullptr;
  }
  return node->as_table();
}

constexpr const char* shallow_box_meaning =
    "L_z/sigma: a shallow box holds one layer of grains, sigma < L_z < 2 sigma";

BoxSettings read_box(const toml::table& t, Errors& errors) {
  TableReader r(t, "box", errors);
  BoxSettings box;
  box.kind = static_cast<BoxKind>(r.choice("kind", {"shallow", "periodic_3d"}, 0));
  if (box.kind == BoxKind::periodic_3d) {
    // The validation box: periodic in x, y, z, no plates; cell lists need 3 sigma per side.
    constexpr const char* side = "side of the fully periodic box in sigma, at least 3 for the cell lists";
    box.length_x = r.number("length_x", std::nullopt, at_least(3.0), side);
    errors.describe_next("= box.length_x");
    box.length_y = r.number("length_y", box.length_x, at_least(3.0), side);
    errors.describe_next("= box.length_x");
    box.length_z = r.number("length_z", box.length_x, at_least(3.0), side);
    box.boundaries = HorizontalBoundary::periodic;
    r.finish();
    return box;
  }
  box.height = r.number("height", std::nullopt, open_interval(1.0, 2.0), shallow_box_meaning);
  box.length_x = r.number("length_x", std::nullopt, greater_than(1.0), "L_x/sigma");
  errors.describe_next("= box.length_x");
  box.length_y = r.number("length_y", box.length_x, greater_than(1.0), "L_y/sigma");
  box.boundaries = static_cast<HorizontalBoundary>(r.choice("boundaries", {"periodic", "walls"}, 1));
  box.bottom = static_cast<BottomShape>(r.choice("bottom", {"flat", "bowl"}, 0));
  // bowl_drop is read whatever the bottom, so that --set box.bottom=flat|bowl toggles it.
  const double h = box.gap();
  // The corners, at sqrt(2) times the wall distance, get twice the drop: keep their gap > 0.
  const double max_drop = (h > 0.0 ? h : 0.0) / (2.0 * box.height);
  // Its range depends on the gap only where it is used (docs/scenes.md): with a flat bottom any
  // positive value is kept, unused.
  errors.describe_next(std::nullopt, "0 < box.bowl_drop <= (L_z - sigma) / (2 L_z) with a bowl bottom, > 0 with a flat one "
                                     "(fraction of L_z by which a bowl bottom narrows the gap at the middle of a side wall; "
                                     "the corners must keep a gap > 0)");
  box.bowl_drop = r.number("bowl_drop", 0.01,
                           box.bottom == BottomShape::bowl ? left_open(0.0, max_drop) : greater_than(0.0),
                           "fraction of L_z by which a bowl bottom narrows the gap at the middle "
                           "of a side wall; the corners must keep a gap > 0");
  if (box.bottom == BottomShape::bowl && box.boundaries == HorizontalBoundary::periodic) {
    const toml::node* b = t.get("bottom");
    errors.bad_value(*b, "box.bottom",
                     "\"flat\" with box.boundaries = \"periodic\" (a bowl bottom needs side walls)");
  }
  r.finish();
  return box;
}

DriveSettings read_drive(const toml::table& t, Errors& errors) {
  TableReader r(t, "drive", errors);
  DriveSettings d;
  d.waveform = static_cast<WaveformKind>(r.choice("waveform", {"sine", "biparabolic"}, -1));
  d.amplitude = r.number("amplitude", std::nullopt, greater_than(0.0), "A/sigma");
  d.gravity = r.boolean("gravity", true);
  d.frequency = r.number("frequency", d.gravity ? std::nullopt : std::optional<double>(0.0),
                         d.gravity ? left_open(0.0, 1e6) : at_least(0.0),
                         "omega sqrt(sigma/g); required when drive.gravity = true (at most 10^6: g = 1/frequency^2 "
                         "must stay a number)");
  r.finish();
  return d;
}

// alpha, beta0, mu_s, mu_d from a table; `base` gives the fallbacks (nullopt: required).
ContactCoefficients read_coefficients(TableReader& r, const std::optional<ContactCoefficients>& base) {
  ContactCoefficients c;
  auto fb = [&](double ContactCoefficients::*field, std::optional<double> dflt) {
    return base ? std::optional<double>((*base).*field) : dflt;
  };
  if (base) r.errors().describe_next("the mixing rule's");
  c.normal_restitution = r.number("restitution", fb(&ContactCoefficients::normal_restitution, std::nullopt),
                                  left_open(0.0, 1.0), "normal restitution alpha");
  if (base) r.errors().describe_next("the mixing rule's");
  c.static_friction = r.number("static_friction", fb(&ContactCoefficients::static_friction, 0.0),
                               at_least(0.0), "mu_s");
  r.errors().describe_next(base ? "the mixing rule's" : "= static_friction");
  c.dynamic_friction = r.number("dynamic_friction", base ? base->dynamic_friction : c.static_friction,
                                at_least(0.0), "mu_d <= mu_s");
  // beta0 matters only with friction; then it must be stated, since no value is neutral.
  const bool rough = c.static_friction > 0.0 || c.dynamic_friction > 0.0;
  r.errors().describe_next(base ? "the mixing rule's" : "required with friction, else -1");
  c.tangential_restitution =
      r.number("tangential_restitution",
               fb(&ContactCoefficients::tangential_restitution,
                  rough ? std::nullopt : std::optional<double>(-1.0)),
               closed_interval(-1.0, 1.0),
               "tangential restitution beta0; required when friction is > 0");
  if (c.dynamic_friction > c.static_friction) {
    const toml::node* node = r.table().get("dynamic_friction");
    const std::string key = r.key_path("dynamic_friction");
    const std::string expected = key + " <= static_friction (= " + number_text(c.static_friction) + ")";
    if (node) r.errors().bad_value(*node, key, expected);
    else r.errors().add(r.errors().where(r.table().source()) + ": " + r.key_path("static_friction") +
                        " = " + number_text(c.static_friction) + ": expected >= dynamic_friction (= " +
                        number_text(c.dynamic_friction) + ")");
  }
  return c;
}

// Species roles: explicit ones (each role at most once), or, when no species states one, the
// default rule of Scene::species_with_role.
void assign_roles(std::vector<Species>& species, const std::vector<int>& explicit_roles, const toml::array& tables,
                  Errors& errors) {
  if (!explicit_roles.empty()) {
    for (SpeciesRole role : {SpeciesRole::heavy, SpeciesRole::light}) {
      int first = -1;
      for (int k : explicit_roles)
        if (species[k].role == role) {
          if (first < 0) {
            first = k;
            continue;
          }
          const toml::node* n = tables[static_cast<std::size_t>(k)].as_table()->get("role");
          errors.bad_value(*n, "species." + species[k].name + ".role",
                           "a role no other species has (species." + species[first].name + " is already " +
                               (role == SpeciesRole::heavy ? "\"heavy\")" : "\"light\")"));
        }
    }
    return;
  }
  std::vector<int> heaviest, lightest;
  for (std::size_t k = 0; k < species.size(); ++k) {
    const double m = species[k].mass;
    if (heaviest.empty() || m > species[heaviest[0]].mass) heaviest.assign(1, static_cast<int>(k));
    else if (m == species[heaviest[0]].mass) heaviest.push_back(static_cast<int>(k));
    if (lightest.empty() || m < species[lightest[0]].mass) lightest.assign(1, static_cast<int>(k));
    else if (m == species[lightest[0]].mass) lightest.push_back(static_cast<int>(k));
  }
  if (species.size() >= 2 && heaviest.size() == 1 && lightest.size() == 1) {
    species[heaviest[0]].role = SpeciesRole::heavy;
    species[lightest[0]].role = SpeciesRole::light;
    return;
  }
  for (Species& s : species)
    s.role = s.name == "heavy" ? SpeciesRole::heavy : s.name == "light" ? SpeciesRole::light : SpeciesRole::none;
}

std::vector<Species> read_species(const toml::node& node, Errors& errors) {
  std::vector<Species> out;
  std::vector<int> explicit_roles;
  const toml::array* arr = node.as_array();
  if (!arr || !arr->is_array_of_tables() || arr->empty()) {
    errors.bad_value(node, "species", "one or more [[species]] tables");
    return out;
  }
  std::set<std::string> names;
  for (std::size_t k = 0; k < arr->size(); ++k) {
    const toml::table& t = *(*arr)[k].as_table();
    std::string label = "species[" + std::to_string(k) + "]";
    if (auto n = t.get_as<std::string>("name"); n && !n->get().empty()) label = "species." + n->get();
    TableReader r(t, label, errors);
    Species s;
    errors.record(label + ".name", "string", "a non-empty string without '.', '=', quotes or blanks, unique", "required");
    const toml::node* name_node = r.find("name");
    if (!name_node) errors.missing(t.source(), label + ".name", "a species name, e.g. \"heavy\"");
    else if (auto n = name_node->as_string(); !n || n->get().empty() ||
                                              n->get().find_first_of(". \t\"=") != std::string::npos)
      errors.bad_value(*name_node, label + ".name",
                       "a non-empty string without '.', '=', quotes or blanks");
    else {
      s.name = n->get();
      if (!names.insert(s.name).second)
        errors.bad_value(*name_node, label + ".name", "a name no other species has");
    }
    s.mass = r.number("mass", std::nullopt, closed_interval(1e-9, 1e9), "m/m_L; 10^-9 .. 10^9 keeps energies and impulses finite");
    // At most 2^31 - 1 (the engines index grains with 32-bit integers); the sum over species
    // then fits a long, and the fit check below refuses what the box cannot hold.
    s.count = r.integer("count", std::nullopt, 0, "number of grains", 2147483647L);
    s.coefficients = read_coefficients(r, std::nullopt);
    if (r.has("role")) {
      errors.describe_next("by mass: the heaviest species is heavy, the lightest light");
      s.role = static_cast<SpeciesRole>(r.choice("role", {"none", "heavy", "light"}, 0));
      explicit_roles.push_back(static_cast<int>(k));
    }
    r.finish();
    out.push_back(std::move(s));
  }
  assign_roles(out, explicit_roles, *arr, errors);
  return out;
}

void read_pairs(const toml::table& t, const std::vector<Species>& species, Scene& scene,
                Errors& errors) {
  TableReader r(t, "pairs", errors);
  scene.mixing = static_cast<MixingRule>(r.choice("mixing", {"arithmetic", "geometric"}, 0));
  if (const toml::node* node = r.find("override")) {
    const toml::array* arr = node->as_array();
    if (!arr || !arr->is_array_of_tables()) {
      errors.bad_value(*node, "pairs.override", "[[pairs.override]] tables");
    } else {
      for (std::size_t k = 0; k < arr->size(); ++k) {
        const toml::table& o = *(*arr)[k].as_table();
        TableReader orr(o, "pairs.override[" + std::to_string(k) + "]", errors);
        PairOverride p;
        errors.record(orr.key_path("species"), "array", "two species names, e.g. [\"light\", \"heavy\"]", "required");
        const toml::node* names = orr.find("species");
        const toml::array* pair = names ? names->as_array() : nullptr;
        std::optional<ContactCoefficients> base;
        if (!names) {
          errors.missing(o.source(), orr.key_path("species"), "two species names, e.g. [\"light\", \"heavy\"]");
        } else if (!pair || pair->size() != 2 || !(*pair)[0].is_string() || !(*pair)[1].is_string()) {
          errors.bad_value(*names, orr.key_path("species"), "two species names, e.g. [\"light\", \"heavy\"]");
        } else {
          p.first = *(*pair)[0].value<std::string>();
          p.second = *(*pair)[1].value<std::string>();
          const int i = scene.species_index(p.first), j = scene.species_index(p.second);
          if (i < 0 || j < 0) {
            std::string known;
            for (const auto& s : species) known += (known.empty() ? "" : ", ") + s.name;
            errors.bad_value(*names, orr.key_path("species"), "names of declared species (" + known + ")");
          } else {
            Scene mixed_only = scene;
            mixed_only.pair_overrides.clear();
            base = mixed_only.pair_coefficients(i, j);
          }
        }
        p.coefficients = read_coefficients(orr, base ? base : std::optional<ContactCoefficients>(ContactCoefficients{}));
        orr.finish();
        scene.pair_overrides.push_back(std::move(p));
      }
    }
  }
  r.finish();
}

CollapseSettings read_collapse(const toml::table& t, Errors& errors) {
  TableReader r(t, "collapse", errors);
  CollapseSettings c;
  c.model = static_cast<CollapseModel>(r.choice("model", {"none", "tc", "restitution_cutoff"}, 0));
  // Both parameters are read whatever the model, so --set collapse.model=... toggles it.
  c.tc_time = r.number("tc_time", 1e-5, greater_than(0.0),
                       "t_c in 1/omega: with model = \"tc\", a collision is elastic if either grain "
                       "collided less than t_c ago");
  c.plate_floor_velocity = r.number("plate_floor_velocity", c.plate_floor_velocity, open_interval(0.0, 0.01),
                                    "sigma*omega: the slowest a plate sends a grain back, normal to it (grains at "
                                    "rest on a pressing plate bounce at this speed instead of colliding endlessly)");
  c.cutoff_velocity = r.number("cutoff_velocity", 1e-5, greater_than(0.0),
                               "sigma*omega: with model = \"restitution_cutoff\", collisions slower "
                               "than this (normal) are elastic");
  r.finish();
  return c;
}

MapsSettings read_maps(const toml::table& t, Errors& errors) {
  TableReader r(t, "maps", errors);
  MapsSettings m;
  m.tolerance = r.number("tolerance", m.tolerance, open_interval(0.0, 1.0), "Newton tolerance on |P(x) - x|");
  m.max_iterations = static_cast<int>(r.integer("max_iterations", m.max_iterations, 1, "Newton iterations", 100000000L));
  m.phase_samples = static_cast<int>(r.integer("phase_samples", m.phase_samples, 1, "starting phases scanned", 100000000L));
  r.finish();
  return m;
}

std::uint64_t read_seed(TableReader& r, std::uint64_t fallback) {
  return static_cast<std::uint64_t>(r.integer("seed", static_cast<long>(fallback), 0, "random seed"));
}

// A TOML number (float or integer) as a double, nullopt for anything else or a non-finite float.
std::optional<double> finite_number(const toml::node& n) {
  if (auto f = n.as_floating_point()) return std::isfinite(f->get()) ? std::optional<double>(f->get()) : std::nullopt;
  if (auto i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}
std::optional<std::string> string_value(const toml::node& n) { return n.value<std::string>(); }

// A table of quoted dotted keys, each = [value, calibrated value] of what `convert` reads
// (nullopt: not that kind of value); `add(key, value, reference)` for each good entry.
template <class Convert, class Add>
void read_pair_table(TableReader& r, std::string_view name, const char* kind, Convert convert, Add add) {
  const std::string expected = std::string("[value, calibrated value], ") + kind;
  r.errors().record(r.key_path(name) + ".\"KEY\"", "table", expected, "unset");
  const toml::node* node = r.find(name);
  if (!node) return;
  const toml::table* table = node->as_table();
  if (!table) {
    r.errors().bad_value(*node, r.key_path(name), "a table of dotted scene keys, each = [value, calibrated value]");
    return;
  }
  for (const auto& [key, v] : *table) {
    const toml::array* pair = v.as_array();
    decltype(convert(v)) value, reference;
    if (pair && pair->size() == 2) value = convert((*pair)[0]), reference = convert((*pair)[1]);
    if (!value || !reference) r.errors().bad_value(v, r.key_path(name) + ".\"" + std::string(key.str()) + "\"", expected);
    else add(std::string(key.str()), *value, *reference);
  }
}

// [[lattice.validation]]: what `shallowbox validate --write-scene` measured on each run.
void read_validation_runs(const toml::node& node, LatticeSettings& l, Errors& errors) {
  const toml::array* arr = node.as_array();
  if (!arr || !arr->is_array_of_tables()) {
    errors.bad_value(node, "lattice.validation", "[[lattice.validation]] tables (written by shallowbox validate --write-scene)");
    return;
  }
  for (std::size_t k = 0; k < arr->size(); ++k) {
    const toml::table& t = *(*arr)[k].as_table();
    TableReader r(t, "lattice.validation[" + std::to_string(k) + "]", errors);
    LatticeSettings::ValidationResult h;
    if (auto run = r.string("run", "the validation run directory")) h.run = *run;
    else errors.missing(t.source(), r.key_path("run"), "a string (the validation run directory)");
    read_pair_table(r, "changed", "two finite numbers", finite_number, [&h](std::string key, double value, double reference) {
      h.changed.push_back({std::move(key), value, reference});
    });
    read_pair_table(r, "changed_settings", "two strings", string_value, [&h](std::string key, std::string value, std::string reference) {
      h.changed_settings.push_back({std::move(key), std::move(value), std::move(reference)});
    });
    h.training = r.boolean("training", false);
    h.simulator_bursts = r.boolean("simulator_bursts", false);
    h.model_bursts = r.boolean("model_bursts", false);
    h.period_error = r.optional_number("period_error", greater_than(-1.0), "relative error of the mean period");
    h.cv_error = r.optional_number("cv_error", at_least(-1.0), "relative error of the CV");
    r.finish();
    l.validation_runs.push_back(std::move(h));
  }
}

LatticeSettings read_lattice(const toml::table& t, Errors& errors) {
  TableReader r(t, "lattice", errors);
  LatticeSettings l;
  l.seed = read_seed(r, l.seed);
  l.periods = r.integer("periods", l.periods, 1, "drive periods T to run");
  if (auto sites = r.optional_integer("sites", 7, "lattice sites of the cluster", 100000000L)) l.sites = *sites;
  const Bound fraction = closed_interval(0.0, 1.0);
  l.impurity_fraction = r.number("impurity_fraction", l.impurity_fraction, fraction, "share of sites holding light grains");
  l.hole_fraction = r.number("hole_fraction", l.hole_fraction, fraction, "share of empty sites");
  l.edge_trigger = r.number("edge_trigger", l.edge_trigger, fraction, "excitation probability per period of an edge grain");
  l.impurity_trigger = r.number("impurity_trigger", l.impurity_trigger, fraction,
                                "excitation probability per period and impurity neighbour");
  l.propagation = r.number("propagation", l.propagation, fraction, "front passing probability at full compaction");
  l.compaction_threshold = r.number("compaction_threshold", l.compaction_threshold, fraction,
                                    "compaction at which passing is half as likely");
  l.compaction_width = r.number("compaction_width", l.compaction_width, greater_than(0.0), "width of that step");
  l.impurity_damping = r.number("impurity_damping", l.impurity_damping, fraction, "passing lost per impurity neighbour");
  l.expansion = r.number("expansion", l.expansion, fraction, "compaction lost by a site when its grain is excited");
  l.recompression_rate = r.number("recompression_rate", l.recompression_rate, fraction, "per period");
  l.trigger_gating = r.number("trigger_gating", l.trigger_gating, fraction, "how far triggers are gated by compaction");
  l.gathering_rate = r.optional_number("gathering_rate", fraction, "the bowl's inward drift K per period, dr/dt = -K r");
  l.gathering_share = r.number("gathering_share", l.gathering_share, closed_interval(0.0, 100.0),
                               "the cluster's bowl drift over a lone grain's (maps tier)");
  l.light_trigger = r.optional_number("light_trigger", closed_interval(0.0, 1e6),
                                      "edge trigger per period per light-grain density, sigma^2");
  if (r.has("light_trigger") && r.has("edge_trigger"))
    errors.add(errors.where(t.source()) +
               ": lattice.light_trigger and lattice.edge_trigger both set: edge_trigger is derived from light_trigger "
               "(times the light-grain density); give one");
  errors.record("lattice.domain.\"KEY\"", "table",
                "[min, max] of a dotted physics number, or [\"value\", ...] of a setting, over the validation's scenes "
                "(written by shallowbox validate --write-scene)",
                "unset");
  if (const toml::node* d = r.find("domain")) {
    if (!d->is_table()) {
      errors.bad_value(*d, "lattice.domain", "a table of dotted scene keys, each = [min, max]");
    } else {
      for (const auto& [key, node] : *d->as_table()) {
        const std::string path = "lattice.domain.\"" + std::string(key.str()) + "\"";
        const toml::array* a = node.as_array();
        if (a && !a->empty() && (*a)[0].is_string()) {  // a setting's validated values
          LatticeSettings::DomainValues v{std::string(key.str()), {}};
          for (const auto& e : *a)
            if (e.is_string()) v.values.push_back(*e.value<std::string>());
          if (v.values.size() != a->size())
            errors.bad_value(node, path, "[min, max] (a number) or [\"value\", ...] (a setting), not a mixed list");
          else
            l.domain_settings.push_back(std::move(v));
          continue;
        }
        std::optional<double> lo, hi;
        if (a && a->size() == 2) {
          lo = finite_number((*a)[0]), hi = finite_number((*a)[1]);
        }
        if (!lo || !hi || !std::isfinite(*lo) || !std::isfinite(*hi) || *lo > *hi)
          errors.bad_value(node, path, "[min, max], two finite numbers with min <= max (the validated range of that key)");
        else
          l.domain.push_back({std::string(key.str()), *lo, *hi});
      }
    }
  }
  if (const toml::node* h = r.find("validation")) read_validation_runs(*h, l, errors);
  l.relaxation_rate = r.optional_number("relaxation_rate", fraction, "excited grains relaxing per period");
  l.excitation_energy = r.optional_number("excitation_energy", greater_than(0.0),
                                          "horizontal energy of an excited grain, m_L (sigma omega)^2");
  l.quiescent_energy = r.optional_number("quiescent_energy", at_least(0.0), "E_Hh of a locked cluster");
  l.excitation_share = r.number("excitation_share", l.excitation_share, Bound{0.0, 1.0, true, false},
                                "share of the fixed point's vertical energy an excited grain carries horizontally");
  l.quiescent_share = r.number("quiescent_share", l.quiescent_share, at_least(0.0),
                               "E_Hh of a locked cluster per excitation energy");
  if (auto c = r.string("calibration", "where the calibrated values come from")) l.calibration = *c;
  l.expected_period_error =
      r.optional_number("expected_period_error", at_least(0.0), "relative error of the predicted mean burst period");
  l.expected_cv_error = r.optional_number("expected_cv_error", at_least(0.0), "relative error of the predicted CV");
  if (l.impurity_fraction + l.hole_fraction >= 1.0)
    errors.add(errors.where(t.source()) + ": lattice.impurity_fraction + lattice.hole_fraction = " +
               detail::toml_float(l.impurity_fraction + l.hole_fraction) + ": expected < 1 (some heavy grains)");
  r.finish();
  return l;
}

SimulationSettings read_simulation(const toml::table& t, Errors& errors) {
  TableReader r(t, "simulation", errors);
  SimulationSettings s;
  s.seed = read_seed(r, s.seed);
  s.periods = r.integer("periods", s.periods, 1, "drive periods T to run");
  s.snapshot_every = r.integer("snapshot_every", s.snapshot_every, 1, "periods between snapshots");
  s.checkpoint_every = r.integer("checkpoint_every", s.checkpoint_every, 1, "periods between checkpoints");
  r.finish();
  return s;
}

AnalysisSettings read_analysis(const toml::table& t, Errors& errors) {
  TableReader r(t, "analysis", errors);
  AnalysisSettings a;
  a.burst_reference = static_cast<BurstReference>(
      r.choice("burst_reference", {"median", "fixed_point"}, static_cast<int>(a.burst_reference)));
  const bool median = a.burst_reference == BurstReference::median;
  if (!median) a.burst_threshold = 0.01, a.burst_hysteresis = 0.002;
  const char* of = median ? "E_Hh over its median" : "E_Hh over the heavy fixed point's vertical energy";
  errors.describe_next("5 (median), 0.01 (fixed_point)",
                       "E_Hh over the reference that starts a burst: > 1 with burst_reference = \"median\", "
                       "in (0, 1] with \"fixed_point\"");
  a.burst_threshold = r.number("burst_threshold", a.burst_threshold, median ? greater_than(1.0) : left_open(0.0, 1.0),
                               std::string(of) + " that starts a burst");
  errors.describe_next("2 (median), 0.002 (fixed_point)",
                       "E_Hh over the reference that ends a burst, <= burst_threshold: > 0 with burst_reference = "
                       "\"median\", in (0, 1] with \"fixed_point\"");
  a.burst_hysteresis = r.number("burst_hysteresis", a.burst_hysteresis, median ? greater_than(0.0) : left_open(0.0, 1.0),
                                std::string(of) + " that ends a burst; <= burst_threshold");
  if (a.burst_hysteresis > a.burst_threshold)
    if (const toml::node* n = t.get("burst_hysteresis"))
      errors.bad_value(*n, "analysis.burst_hysteresis", "<= analysis.burst_threshold");
  a.welch_segment = r.integer("welch_segment", a.welch_segment, 8, "periods per Welch segment");
  a.burst_min_gap = r.integer("burst_min_gap", a.burst_min_gap, 0, "periods: closer bursts are merged");
  a.psd_min_period = r.number("psd_min_period", a.psd_min_period, at_least(2.0),
                              "T: the shortest period at which a spectral peak is sought");
  r.finish();
  return a;
}

// Apply one "key=value" override onto the parsed document.  The assignment is parsed as a
// TOML document itself (dotted keys), so its values keep a source that names the --set.
void merge_override(toml::table& into, toml::table&& from, const std::string& prefix,
                    const std::string& assignment, Errors& errors);

void apply_override(toml::table& root, const std::string& assignment, Errors& errors) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    errors.add(errors.source() + ": --set " + assignment + ": expected key=value, e.g. drive.amplitude=0.06");
    return;
  }
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  const std::string origin = "--set " + assignment;
  toml::table parsed;
  try {
    parsed = toml::parse(key + " = " + value, origin);
  } catch (const toml::parse_error&) {
    // Not a TOML value: take it as a bare string (box.boundaries=walls).
    std::string quoted;
    for (char ch : value) {
      if (ch == '"' || ch == '\\') quoted += '\\';
      quoted += ch;
    }
    try {
      parsed = toml::parse(key + " = \"" + quoted + "\"", origin);
    } catch (const toml::parse_error& e) {
      errors.add(errors.source() + ": " + origin + ": expected key=value with a dotted key (" +
                 std::string(e.description()) + ")");
      return;
    }
  }
  merge_override(root, std::move(parsed), "", assignment, errors);
}

void merge_override(toml::table& into, toml::table&& from, const std::string& prefix,
                    const std::string& assignment, Errors& errors) {
  for (auto&& [k, node] : from) {
    const std::string key(k.str());
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    toml::node* existing = into.get(key);
    if (existing && existing->is_array_of_tables() && node.is_table()) {
      // species.NAME.key: the element of the array of tables whose name is NAME.
      for (auto&& [name, sub] : *node.as_table()) {
        toml::table* target = nullptr;
        for (auto& element : *existing->as_array())
          if (auto n = element.as_table()->get_as<std::string>("name"); n && n->get() == name.str())
            target = element.as_table();
        if (!target || !sub.is_table()) {
          errors.add(errors.source() + ": --set " + assignment + ": " + path + "." +
                     std::string(name.str()) + ": expected " + path + ".NAME.KEY with NAME a declared " + key);
          continue;
        }
        merge_override(*target, std::move(*sub.as_table()), path + "." + std::string(name.str()),
                       assignment, errors);
      }
    } else if (existing && existing->is_table() && node.is_table()) {
      merge_override(*existing->as_table(), std::move(*node.as_table()), path, assignment, errors);
    } else if (existing && (existing->is_table() || existing->is_array()) ) {
      errors.add(errors.source() + ": --set " + assignment + ": " + path +
                 " is a section of the scene: expected a key inside it, e.g. " + path + ".KEY=VALUE");
    } else {
      // New key or new value: move it in so it keeps its --set source.
      node.visit([&](auto&& v) { into.insert_or_assign(key, std::move(v)); });
    }
  }
}

}  // namespace

Scene parse_scene(std::string_view toml_text, std::string_view source_name,
                  const std::vector<std::string>& overrides) {
  Errors errors{std::string(source_name)};
  toml::table doc;
  try {
    doc = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& s = e.source();
    throw SceneError({std::string(source_name) + ":" + std::to_string(s.begin.line) + ":" +
                      std::to_string(s.begin.column) + ": not valid TOML: " +
                      std::string(e.description())});
  }
  for (const auto& o : overrides) apply_override(doc, o, errors);
  if (!errors.empty()) throw SceneError(errors.take());

  Scene scene;
  TableReader root(doc, "", errors);
  auto top = [&](std::string_view key) -> const toml::table* { return section(root, key); };
  if (auto d = root.string("description", "what the scene is")) scene.description = *d;
  const toml::source_region whole = doc.source();
  if (auto t = top("box")) scene.box = read_box(*t, errors);
  else errors.missing(whole, "[box]", "a [box] section with height, length_x, ...");
  if (auto t = top("drive")) {
    if (scene.box.has_plates()) scene.drive = read_drive(*t, errors);
    else
      errors.bad_value(*doc.get("drive"), "drive",
                       "no [drive] section with box.kind = \"periodic_3d\" (a fully periodic box has no plates)");
  } else if (scene.box.has_plates()) {
    errors.missing(whole, "[drive]", "a [drive] section with waveform, amplitude, frequency");
  } else {
    scene.drive.gravity = false;  // no plates, no gravity
  }
  if (const toml::node* s = root.find("species")) scene.species = read_species(*s, errors);
  else errors.missing(whole, "[[species]]", "one or more [[species]] tables");
  if (auto t = top("pairs")) read_pairs(*t, scene.species, scene, errors);
  if (auto t = top("collapse")) scene.collapse = read_collapse(*t, errors);
  if (auto t = top("maps")) scene.maps = read_maps(*t, errors);
  if (auto t = top("lattice")) scene.lattice = read_lattice(*t, errors);
  if (auto t = top("simulation")) scene.simulation = read_simulation(*t, errors);
  if (auto t = top("analysis")) scene.analysis = read_analysis(*t, errors);
  // Top-level keys have no section prefix.
  for (const auto& [key, node] : doc) {
    static const std::set<std::string, std::less<>> top_keys{
        "description", "box", "drive", "species", "pairs", "collapse",
        "maps", "lattice", "simulation", "analysis"};
    if (!top_keys.count(key.str()))
      errors.bad_value(node, std::string(key.str()),
                       "a top-level section: box, drive, species, pairs, collapse, maps, lattice, "
                       "simulation, analysis (or description)");
  }

  // Cross-section checks, once every section read cleanly.
  if (errors.empty() && !scene.box.has_plates()) {
    // The fully periodic box runs smooth spheres without a collapse rule (its engine has
    // neither spin nor the rules).
    const toml::array* species = doc.get("species") ? doc.get("species")->as_array() : nullptr;
    for (std::size_t i = 0; i < scene.species.size(); ++i)
      if (scene.species[i].coefficients.static_friction > 0.0) {
        const toml::node* at = species ? species->get(i) : nullptr;
        errors.add(errors.where(at ? at->source() : whole) + ": species." + scene.species[i].name +
                   ".static_friction = " + detail::toml_float(scene.species[i].coefficients.static_friction) +
                   ": expected 0 with box.kind = \"periodic_3d\" (smooth spheres only)");
      }
    if (scene.collapse.model != CollapseModel::none) {
      const toml::node* c = doc.get("collapse");
      errors.add(errors.where(c ? c->source() : whole) +
                 ": collapse.model: expected \"none\" with box.kind = \"periodic_3d\" (no collapse rule there)");
    }
    for (const PairOverride& o : scene.pair_overrides)
      if (o.coefficients.static_friction > 0.0) {
        const toml::node* pairs = doc.get("pairs");
        errors.add(errors.where(pairs ? pairs->source() : whole) + ": pairs.override " + o.first + "-" + o.second +
                   ": static_friction: expected 0 with box.kind = \"periodic_3d\" (smooth spheres only)");
      }
  }
  if (errors.empty() && !scene.species.empty()) {
    const long n = scene.grain_count();
    const long fit = max_grains_that_fit(scene.box);
    if (n > fit) {
      const toml::node* box = doc.get("box");
      errors.add(errors.where(box ? box->source() : whole) + ": species counts total = " +
                 std::to_string(n) + ": expected at most " + std::to_string(fit) +
                 (scene.box.has_plates() ? " grains, the most that fit in this box (projected centres at least "
                                           "sqrt(1 - h^2) apart, hexagonal packing)"
                                         : " spheres, the sites of the simple-cubic start (floor(L/1.001) per side: its "
                                           "pitch must exceed sigma)"));
    }
  }
  if (!errors.empty()) throw SceneError(errors.take());
  return scene;
}

std::vector<SceneKeyInfo> scene_keys() {
  // Two scenes that between them use every key (the shallow box with every section and every
  // optional key, the fully periodic box), read with the recorder on.  What they violate
  // (edge_trigger next to light_trigger, ...) does not matter here: only the reading is used.
  static constexpr const char* shallow = R"(description = "d"
[box]
kind = "shallow"
height = 1.78
length_x = 33.0
length_y = 33.0
boundaries = "walls"
bottom = "bowl"
bowl_drop = 0.04
[drive]
waveform = "biparabolic"
amplitude = 0.06
frequency = 11.0
gravity = true
[[species]]
name = "NAME"
mass = 1.0
count = 1
role = "light"
restitution = 0.9
tangential_restitution = 0.0
static_friction = 0.1
dynamic_friction = 0.05
[[species]]
name = "NAME"
mass = 2.0
count = 1
restitution = 0.9
tangential_restitution = 0.0
static_friction = 0.1
[pairs]
mixing = "arithmetic"
[[pairs.override]]
species = ["NAME", "NAME"]
restitution = 0.9
tangential_restitution = 0.0
static_friction = 0.1
dynamic_friction = 0.05
[collapse]
[maps]
[lattice]
sites = 10
gathering_rate = 0.0
light_trigger = 0.0
edge_trigger = 0.0
relaxation_rate = 0.5
excitation_energy = 0.1
quiescent_energy = 0.0
calibration = "c"
expected_period_error = 0.1
expected_cv_error = 0.1
[[lattice.validation]]
run = "r"
changed = {}
period_error = 0.0
cv_error = 0.0
[simulation]
[analysis]
)";
  static constexpr const char* periodic = R"([box]
kind = "periodic_3d"
length_x = 10.0
[[species]]
name = "NAME"
mass = 1.0
count = 1
restitution = 1.0
)";
  std::vector<SceneKeyInfo> keys;
  for (const char* text : {shallow, periodic}) {
    Errors errors{"scene_keys"};
    errors.record_into(&keys);
    const toml::table doc = toml::parse(std::string_view(text), std::string_view("scene_keys"));
    TableReader root(doc, "", errors);
    if (auto d = root.string("description", "what the scene is")) (void)d;
    if (auto t = section(root, "box")) (void)read_box(*t, errors);
    if (auto t = section(root, "drive")) (void)read_drive(*t, errors);
    Scene scene;
    if (const toml::node* sp = root.find("species")) scene.species = read_species(*sp, errors);
    if (auto t = section(root, "pairs")) read_pairs(*t, scene.species, scene, errors);
    if (auto t = section(root, "collapse")) (void)read_collapse(*t, errors);
    if (auto t = section(root, "maps")) (void)read_maps(*t, errors);
    if (auto t = section(root, "lattice")) (void)read_lattice(*t, errors);
    if (auto t = section(root, "simulation")) (void)read_simulation(*t, errors);
    if (auto t = section(root, "analysis")) (void)read_analysis(*t, errors);
  }
  // The periodic box's lengths are required there and described as such; the shallow box's
  // rows come first and stay.  Rows in the order the loader reads them.
  return keys;
}

Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw SceneError({path.string() + ": is a directory, expected a scene file (TOML)"});
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError({path.string() + ": cannot open scene file"});
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), path.string(), overrides);
}

namespace {
// The resolved scene's physics sections ([box], [drive], [pairs], [collapse], [[species]] by
// role), each key passed to `add` with its dotted prefix.
template <class Add>
void for_each_physics_key(const Scene& scene, Add add) {
  const std::string text = to_toml(scene);
  const toml::table doc = toml::parse(std::string_view(text), std::string_view("resolved scene"));
  auto all = [&add](const std::string& prefix, const toml::table& t) {
    for (const auto& [key, node] : t) add(prefix + std::string(key.str()), node);
  };
  for (const char* section : {"box", "drive", "pairs", "collapse"})
    if (const toml::table* t = doc[section].as_table()) all(std::string(section) + ".", *t);
  // Species by role (species.heavy.*, species.light.*), whatever their names; others by name.
  if (const toml::array* species = doc["species"].as_array())
    for (std::size_t k = 0; k < species->size() && k < scene.species.size(); ++k)
      if (const toml::table* t = (*species)[k].as_table()) {
        const Species& s = scene.species[k];
        all("species." + (s.role == SpeciesRole::heavy ? std::string("heavy") : s.role == SpeciesRole::light ? std::string("light") : s.name) + ".", *t);
      }
}
}  // namespace

std::vector<std::pair<std::string, double>> physics_numbers(const Scene& scene) {
  std::vector<std::pair<std::string, double>> out;
  for_each_physics_key(scene, [&out](const std::string& key, const toml::node& node) {
    if (auto f = node.as_floating_point()) out.emplace_back(key, f->get());
    else if (auto i = node.as_integer()) out.emplace_back(key, static_cast<double>(i->get()));
  });
  return out;
}

std::vector<std::pair<std::string, std::string>> physics_settings(const Scene& scene) {
  std::vector<std::pair<std::string, std::string>> out;
  for_each_physics_key(scene, [&out](const std::string& key, const toml::node& node) {
    // Names are labels, not physics; the role is what the species key already says.
    if (key.size() >= 5 && (key.ends_with(".name") || key.ends_with(".role")) && key.rfind("species.", 0) == 0) return;
    if (auto str = node.as_string()) out.emplace_back(key, str->get());
    else if (auto b = node.as_boolean()) out.emplace_back(key, b->get() ? "true" : "false");
  });
  return out;
}

}  // namespace shallowbox
