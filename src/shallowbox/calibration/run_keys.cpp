#include "shallowbox/calibration/run_keys.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/output.hpp"

namespace shallowbox::calibration {

namespace {
std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(trimmed(f));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
std::string last_component(const std::string& run) {
  std::filesystem::path p(run);
  while (!p.empty() && p.filename().empty()) p = p.parent_path();  // "runs/x/" -> "runs/x"
  return p.filename().string();
}
}  // namespace

const RunKeys::Row* RunKeys::find(const std::string& run) const {
  for (const Row& r : rows)
    if (r.run == run) return &r;  // the name as given first, then the last component
  for (const Row& r : rows)
    if (r.run == last_component(run)) return &r;
  return nullptr;
}

RunKeys read_run_keys(const std::filesystem::path& csv) {
  RunKeys k;
  k.file = csv.string();
  std::ifstream in(csv);
  if (!in) throw InputError(k.file + ": cannot be read (the per-run values of --run-keys)");
  // The real [lattice] keys, from the scene's key table.
  std::vector<std::string> real;
  for (const SceneKeyInfo& info : scene_keys())
    if (info.key.rfind("lattice.", 0) == 0 && info.type == "real") real.push_back(info.key);
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = k.file + ":" + std::to_string(number);
    if (trimmed(line).empty() || trimmed(line)[0] == '#') continue;
    const std::vector<std::string> f = fields(line);
    if (!header) {
      if (f.empty() || f[0] != "run" || f.size() < 2)
        throw InputError(where + ": expected a header `run,KEY,...` (KEY a [lattice] key, e.g. closing_ready)");
      for (std::size_t c = 1; c < f.size(); ++c) {
        const std::string key = f[c].rfind("lattice.", 0) == 0 ? f[c] : "lattice." + f[c];
        if (std::find(real.begin(), real.end(), key) == real.end()) {
          std::string names;
          for (const auto& r : real) names += (names.empty() ? "" : ", ") + r.substr(8);
          throw InputError(where + ": column " + std::to_string(c + 1) + " `" + f[c] +
                           "`: not a real [lattice] key; allowed: " + names);
        }
        for (const auto& seen : k.keys)
          if (seen == key) throw InputError(where + ": column " + std::to_string(c + 1) + " `" + f[c] + "`: given twice");
        k.keys.push_back(key);
      }
      header = true;
      continue;
    }
    if (f.size() != k.keys.size() + 1)
      throw InputError(where + ": " + std::to_string(f.size()) + " fields, expected " + std::to_string(k.keys.size() + 1) +
                       " (run and one value per key of the header)");
    if (f[0].empty()) throw InputError(where + ": column 1: an empty run name");
    RunKeys::Row row{f[0], {}, number};
    for (std::size_t c = 1; c < f.size(); ++c) {
      double v = 0;
      const auto [end, ec] = std::from_chars(f[c].data(), f[c].data() + f[c].size(), v);
      if (ec != std::errc() || end != f[c].data() + f[c].size() || !std::isfinite(v))
        throw InputError(where + ": column " + std::to_string(c + 1) + " (" + k.keys[c - 1] + ") = `" + f[c] +
                         "`: expected a finite number");
      row.values.push_back(v);
    }
    for (const RunKeys::Row& r : k.rows)
      if (r.run == row.run)
        throw InputError(where + ": run " + row.run + " is already given on line " + std::to_string(r.line));
    k.rows.push_back(std::move(row));
  }
  if (!header) throw InputError(k.file + ": empty; expected a header `run,KEY,...` and one row per run");
  return k;
}

Scene with_run_keys(const RunKeys& keys, const std::string& run, const Scene& scene) {
  if (keys.empty()) return scene;
  const RunKeys::Row* found = keys.find(run);
  if (!found) throw InputError(keys.file + ": no row for run " + run + " (named as given or as " + last_component(run) + ")");
  std::vector<std::string> sets;
  for (std::size_t c = 0; c < keys.keys.size(); ++c) sets.push_back(keys.keys[c] + "=" + number_text(found->values[c]));
  return parse_scene(to_toml(scene), keys.file + ":" + std::to_string(found->line) + " (run " + found->run + ")", sets);
}

}  // namespace shallowbox::calibration
