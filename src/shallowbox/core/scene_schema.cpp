// Reading and validating scene files (TOML, via toml++).  Every accepted key is read through
// the key table (scene_table.hpp) by KeyReader; everything that is not read is an unknown key.  Errors are collected, not thrown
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
#include "shallowbox/core/scene_table.hpp"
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

using detail::at_least;
using detail::Bound;
using detail::closed_interval;
using detail::greater_than;
using detail::left_open;
using detail::Note;
using detail::open_interval;

std::string number_text(double x) { return detail::shortest_number(x); }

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
  void record(std::string key, const char* type, std::string expected, std::string default_value,
              const Bound& bound = {}) {
    if (!keys_) return;
    if (next_default_) default_value = *std::exchange(next_default_, std::nullopt);
    if (next_expected_) expected = *std::exchange(next_expected_, std::nullopt);
    for (std::string* text : {&key, &expected})
      for (const char* list : {"[0]", "[1]"})  // one row for every element of an array of tables
        for (std::size_t at; (at = text->find(list)) != std::string::npos;) text->erase(at, 3);
    for (const auto& k : *keys_)
      if (k.key == key) return;
    keys_->push_back({std::move(key), type, std::move(expected), std::move(default_value), bound.lo, bound.hi});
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
    if (errors_.recording())
      errors_.record(path, "real", expected, fallback ? number_text(*fallback) : unset_ ? "unset" : "required", bound);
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
    errors_.record(path, "real", bound.describe(path) + (meaning.empty() ? "" : " (" + std::string(meaning) + ")"), "unset", bound);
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

// The key table's reader (scene_table.hpp's visitor V with V::reading): each row read and
// checked by the section's TableReader, recorded when scene_keys() asks.
class KeyReader {
 public:
  static constexpr bool reading = true;
  // `names`: the species names seen so far (label); `scene`: the scene read so far (an
  // override's mixing-rule coefficients).
  explicit KeyReader(TableReader& r, std::set<std::string>* names = nullptr, const Scene* scene = nullptr)
      : r_(r), names_(names), scene_(scene) {}

  void number(std::string_view key, double& x, std::optional<double> fallback, const Bound& bound,
              std::string_view meaning, const Note& = {}) {
    x = r_.number(key, fallback, bound, meaning);
  }
  template <class I>
  void integer(std::string_view key, I& x, std::optional<long> fallback, long min_value, std::string_view meaning,
               long max_value = detail::integer_max, const Note& = {}) {
    x = static_cast<I>(r_.integer(key, fallback, min_value, meaning, max_value));
  }
  void boolean(std::string_view key, bool& x, bool fallback, const Note& = {}) { x = r_.boolean(key, fallback); }
  template <class E>
  void choice(std::string_view key, E& x, detail::Choices choices, int fallback, const Note& = {}) {
    x = static_cast<E>(r_.choice(key, std::vector<std::string_view>(choices), fallback));
  }
  void optional_number(std::string_view key, std::optional<double>& x, const Bound& bound, std::string_view meaning,
                       const Note& = {}) {
    x = r_.optional_number(key, bound, meaning);
  }
  void optional_integer(std::string_view key, std::optional<long>& x, long min_value, std::string_view meaning,
                        long max_value, const Note& = {}) {
    x = r_.optional_integer(key, min_value, meaning, max_value);
  }
  // An array of numbers, each in `bound`, strictly increasing when `increasing`; empty when
  // absent (the feature it feeds is then off or derived).
  void number_list(std::string_view key, std::vector<double>& x, const Bound& bound, bool increasing,
                   std::string_view meaning, const Note& = {}) {
    Errors& errors = r_.errors();
    const std::string path = r_.key_path(key);
    const std::string expected = "an array of numbers, each " + bound.describe("x") + (increasing ? ", increasing" : "") +
                                 (meaning.empty() ? "" : " (" + std::string(meaning) + ")");
    errors.record(path, "array", expected, "unset");
    const toml::node* node = r_.find(key);
    if (!node) return;
    const toml::array* a = node->as_array();
    x.clear();
    if (!a || a->empty()) return errors.bad_value(*node, path, expected);
    for (std::size_t k = 0; k < a->size(); ++k) {  // every entry kept (a bad one is reported, once)
      const std::optional<double> v = finite_number((*a)[k]);
      if (!v || !bound.contains(*v) || (increasing && !x.empty() && *v <= x.back()))
        errors.bad_value((*a)[k], path + "[" + std::to_string(k) + "]", expected);
      x.push_back(v.value_or(0.0));
    }
  }
  void string(std::string_view key, std::string& x, std::string_view meaning, bool required = false) {
    if (auto s = r_.string(key, meaning)) x = *s;
    else if (required && !r_.has(key))
      r_.errors().missing(r_.table().source(), r_.key_path(key), "a string (" + std::string(meaning) + ")");
  }
  // Read only when stated (the default rule of assign_roles decides otherwise).
  template <class E>
  void role(std::string_view key, E& x, detail::Choices choices, std::string_view by_default, const Note& = {}) {
    if (!r_.has(key)) return;
    r_.errors().describe_next(std::string(by_default));
    x = static_cast<E>(r_.choice(key, std::vector<std::string_view>(choices), 0));
  }
  // A species' name: non-empty, without characters that dotted keys and --set use, unique.
  void label(std::string_view key, std::string& x) {
    Errors& errors = r_.errors();
    const std::string path = r_.key_path(key);
    errors.record(path, "string", "a non-empty string without '.', '=', quotes or blanks, unique", "required");
    const toml::node* node = r_.find(key);
    if (!node) return errors.missing(r_.table().source(), path, "a species name, e.g. \"heavy\"");
    auto n = node->as_string();
    if (!n || n->get().empty() || n->get().find_first_of(". \t\"=") != std::string::npos)
      return errors.bad_value(*node, path, "a non-empty string without '.', '=', quotes or blanks");
    x = n->get();
    if (names_ && !names_->insert(x).second) errors.bad_value(*node, path, "a name no other species has");
  }
  // An override's two species names; false unless both were read.
  bool label_pair(std::string_view key, std::string& first, std::string& second) {
    constexpr const char* expected = "two species names, e.g. [\"light\", \"heavy\"]";
    r_.errors().record(r_.key_path(key), "array", expected, "required");
    const toml::node* names = r_.find(key);
    const toml::array* pair = names ? names->as_array() : nullptr;
    if (!names) r_.errors().missing(r_.table().source(), r_.key_path(key), expected);
    else if (!pair || pair->size() != 2 || !(*pair)[0].is_string() || !(*pair)[1].is_string())
      r_.errors().bad_value(*names, r_.key_path(key), expected);
    else {
      first = *(*pair)[0].value<std::string>(), second = *(*pair)[1].value<std::string>();
      return true;
    }
    return false;
  }
  // What the mixing rule gives the pair an override names (the override's fallbacks).
  ContactCoefficients mixed_coefficients(const PairOverride& p, bool named) {
    if (!named || !scene_) return {};
    const int i = scene_->species_index(p.first), j = scene_->species_index(p.second);
    if (i < 0 || j < 0) {
      std::string known;
      for (const auto& s : scene_->species) known += (known.empty() ? "" : ", ") + s.name;
      r_.errors().bad_value(*r_.table().get("species"), r_.key_path("species"), "names of declared species (" + known + ")");
      return {};
    }
    Scene mixed_only = *scene_;
    mixed_only.pair_overrides.clear();
    return mixed_only.pair_coefficients(i, j);
  }
  void pair_table(std::string_view key, std::vector<LatticeSettings::ValidationResult::Change>& out, std::string_view) {
    read_pair_table(r_, key, "two finite numbers", finite_number, [&out](std::string k, double value, double reference) {
      out.push_back({std::move(k), value, reference});
    });
  }
  void pair_table(std::string_view key, std::vector<LatticeSettings::ValidationResult::SettingChange>& out, std::string_view) {
    read_pair_table(r_, key, "two strings", string_value, [&out](std::string k, std::string value, std::string reference) {
      out.push_back({std::move(k), std::move(value), std::move(reference)});
    });
  }
  void domain(std::string_view key, std::vector<LatticeSettings::DomainRange>& ranges,
              std::vector<LatticeSettings::DomainValues>& settings);
  // An array of tables, each element's keys read by keys(element reader, element).
  template <class T, class Keys>
  void tables(std::string_view key, std::vector<T>& out, Keys keys, std::string_view meaning) {
    const toml::node* node = r_.find(key);
    if (!node) return;
    const toml::array* arr = node->as_array();
    if (!arr || !arr->is_array_of_tables()) return r_.errors().bad_value(*node, r_.key_path(key), std::string(meaning));
    for (std::size_t k = 0; k < arr->size(); ++k) {
      TableReader er(*(*arr)[k].as_table(), r_.key_path(key) + "[" + std::to_string(k) + "]", r_.errors());
      KeyReader element(er, names_, scene_);
      T t;
      keys(element, t);
      er.finish();
      out.push_back(std::move(t));
    }
  }
  double peek_number(std::string_view key, const double&, double fallback) const {
    const toml::node* n = r_.table().get(key);
    return n ? finite_number(*n).value_or(fallback) : fallback;
  }
  bool peek_boolean(std::string_view key, const bool&, bool fallback) const {
    const toml::node* n = r_.table().get(key);
    return n && n->is_boolean() ? *n->value<bool>() : fallback;
  }
  void describe_next(std::optional<std::string> default_value, std::optional<std::string> expected = std::nullopt) {
    r_.errors().describe_next(std::move(default_value), std::move(expected));
  }
  template <class F>
  void rule(F&& check) {
    check(r_);
  }
  template <class F>
  void comment(F&&) {}

 private:
  TableReader& r_;
  std::set<std::string>* names_;
  const Scene* scene_;
};

void KeyReader::domain(std::string_view key, std::vector<LatticeSettings::DomainRange>& ranges,
                       std::vector<LatticeSettings::DomainValues>& settings) {
  Errors& errors = r_.errors();
  const std::string path = r_.key_path(key);
  errors.record(path + ".\"KEY\"", "table",
                "[min, max] of a dotted physics number, or [\"value\", ...] of a setting, over the validation's scenes "
                "(written by shallowbox validate --write-scene)",
                "unset");
  const toml::node* d = r_.find(key);
  if (!d) return;
  if (!d->is_table()) return errors.bad_value(*d, path, "a table of dotted scene keys, each = [min, max]");
  for (const auto& [k, node] : *d->as_table()) {
    const std::string at = path + ".\"" + std::string(k.str()) + "\"";
    const toml::array* a = node.as_array();
    if (a && !a->empty() && (*a)[0].is_string()) {  // a setting's validated values
      LatticeSettings::DomainValues v{std::string(k.str()), {}};
      for (const auto& e : *a)
        if (e.is_string()) v.values.push_back(*e.value<std::string>());
      if (v.values.size() != a->size())
        errors.bad_value(node, at, "[min, max] (a number) or [\"value\", ...] (a setting), not a mixed list");
      else
        settings.push_back(std::move(v));
      continue;
    }
    std::optional<double> lo, hi;
    if (a && a->size() == 2) lo = finite_number((*a)[0]), hi = finite_number((*a)[1]);
    if (!lo || !hi || *lo > *hi)
      errors.bad_value(node, at, "[min, max], two finite numbers with min <= max (the validated range of that key)");
    else
      ranges.push_back({std::string(k.str()), *lo, *hi});
  }
}

// One section read through its keys' function; `finish` reports the keys no row asked for.
template <class Settings, class Keys>
Settings read_section(const toml::table& t, std::string_view name, Errors& errors, Keys keys) {
  TableReader r(t, std::string(name), errors);
  KeyReader v(r);
  Settings s;
  keys(v, s);
  r.finish();
  return s;
}

BoxSettings read_box(const toml::table& t, Errors& errors) {
  return read_section<BoxSettings>(t, "box", errors, [](KeyReader& v, BoxSettings& b) { detail::box_keys(v, b); });
}
DriveSettings read_drive(const toml::table& t, Errors& errors) {
  return read_section<DriveSettings>(t, "drive", errors, [](KeyReader& v, DriveSettings& d) { detail::drive_keys(v, d); });
}
CollapseSettings read_collapse(const toml::table& t, const Scene& scene, Errors& errors) {
  return read_section<CollapseSettings>(t, "collapse", errors,
                                        [&scene](KeyReader& v, CollapseSettings& c) { detail::collapse_keys(v, c, scene); });
}
MapsSettings read_maps(const toml::table& t, Errors& errors) {
  return read_section<MapsSettings>(t, "maps", errors, [](KeyReader& v, MapsSettings& m) { detail::maps_keys(v, m); });
}
LatticeSettings read_lattice(const toml::table& t, Errors& errors) {
  return read_section<LatticeSettings>(t, "lattice", errors, [](KeyReader& v, LatticeSettings& l) { detail::lattice_keys(v, l); });
}
SimulationSettings read_simulation(const toml::table& t, Errors& errors) {
  return read_section<SimulationSettings>(t, "simulation", errors,
                                          [](KeyReader& v, SimulationSettings& s) { detail::simulation_keys(v, s); });
}
AnalysisSettings read_analysis(const toml::table& t, Errors& errors) {
  return read_section<AnalysisSettings>(t, "analysis", errors, [](KeyReader& v, AnalysisSettings& a) { detail::analysis_keys(v, a); });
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

// [[species]]: each table labelled by its name (species.NAME.KEY in messages), then the roles.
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
    KeyReader v(r, &names);
    Species s;
    detail::species_keys(v, s);
    if (r.has("role")) explicit_roles.push_back(static_cast<int>(k));
    r.finish();
    out.push_back(std::move(s));
  }
  assign_roles(out, explicit_roles, *arr, errors);
  return out;
}

void read_pairs(const toml::table& t, Scene& scene, Errors& errors) {
  TableReader r(t, "pairs", errors);
  KeyReader v(r, nullptr, &scene);
  detail::pairs_keys(v, scene);
  r.finish();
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
  {
    KeyReader v(root);
    detail::top_keys(v, scene);
  }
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
  if (auto t = top("pairs")) read_pairs(*t, scene, errors);
  if (auto t = top("collapse")) scene.collapse = read_collapse(*t, scene, errors);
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
    Scene scene;
    KeyReader top(root);
    detail::top_keys(top, scene);
    if (auto t = section(root, "box")) (void)read_box(*t, errors);
    if (auto t = section(root, "drive")) (void)read_drive(*t, errors);
    if (const toml::node* sp = root.find("species")) scene.species = read_species(*sp, errors);
    if (auto t = section(root, "pairs")) read_pairs(*t, scene, errors);
    if (auto t = section(root, "collapse")) (void)read_collapse(*t, scene, errors);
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
