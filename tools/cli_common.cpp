#include "cli_common.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

namespace shallowbox::cli {

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

void SceneArguments::add_to(CLI::App& command) {
  command.add_option("scene", path, "Scene file (TOML), e.g. models/S2_A0.062.toml")->required();
  command.add_option("--set", overrides,
                     "Override a scene key, validated like the file: KEY=VALUE with KEY dotted as\n"
                     "in the file (drive.amplitude=0.06, box.bottom=flat, species.heavy.count=100).\n"
                     "Repeatable; later ones win.")
      ->type_name("KEY=VALUE")
      ->take_all();
}

Scene SceneArguments::load() const { return load_scene(path, overrides); }

int species_or_throw(const Scene& scene, const std::string& name) { return maps::maps_species(scene, name, "--species"); }

std::string comma_list(const std::vector<std::string>& items) {
  std::string list;
  for (const auto& i : items) list += (list.empty() ? "" : ", ") + i;
  return list;
}

std::vector<std::string> split_fields(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (std::size_t at; (at = text.find(sep, begin)) != std::string::npos; begin = at + 1) parts.push_back(text.substr(begin, at - begin));
  parts.push_back(text.substr(begin));
  return parts;
}

bool parse_integer(std::string_view text, long& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}

SeedRange parse_seed_range(const std::string& text, const std::string& example, long max_seeds) {
  constexpr long max_seed = 1000000000000000L;
  const std::string expected = "expected FIRST:LAST, integers with 0 <= FIRST <= LAST <= 10^15 and at most " +
                               std::to_string(max_seeds) + " seeds, e.g. " + example;
  const auto colon = text.find(':');
  SeedRange r;
  const std::string_view whole(text);
  if (colon == std::string::npos || !parse_integer(whole.substr(0, colon), r.first) ||
      !parse_integer(whole.substr(colon + 1), r.last) ||
      r.first < 0 || r.last < r.first || r.last > max_seed || r.count() > max_seeds)
    throw BadInput("--seeds " + text + ": " + expected);
  return r;
}

maps::ScanAxis parse_scan_axis(const std::string& text) {
  const auto eq = text.find('=');
  maps::ScanAxis a;
  if (eq != std::string::npos) {
    a.key = text.substr(0, eq);
    double from = 0, to = 0;
    long n = 0;
    char tail = 0;
    std::string range = text.substr(eq + 1);
    if (range.size() > 4 && range.compare(range.size() - 4, 4, ":log") == 0) {
      a.log = true;
      range.resize(range.size() - 4);
    }
    // The count read whole (sscanf's %d wraps 4294967297 to 1, a silent one-cell scan).
    const auto last = range.rfind(':');
    if (last != std::string::npos && parse_integer(std::string_view(range).substr(last + 1), n) &&
        std::sscanf(range.substr(0, last).c_str(), "%lf:%lf%c", &from, &to, &tail) == 2 && n >= 1 && n <= 100000 &&
        std::isfinite(from) && std::isfinite(to)) {
      if (a.log && !(from > 0 && to > 0))
        throw BadInput("--param " + text + ": a :log axis needs FROM > 0 and TO > 0 (its values are spaced evenly in log)");
      a.from = from;
      a.to = to;
      a.count = static_cast<int>(n);
      return a;
    }
  }
  throw BadInput("--param " + text + ": expected KEY=FROM:TO:COUNT[:log], e.g. drive.amplitude=0.02:0.2:1000 or "
                 "lattice.edge_trigger=1e-5:1e-3:10:log (1 <= COUNT <= 100000)");
}

std::filesystem::path plot_script(const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  for (const fs::path& candidate : {exe.parent_path() / "plots" / name, exe.parent_path().parent_path() / "share" / "shallowbox" / "plots" / name})
    if (fs::exists(candidate, ec)) return candidate;
  return {};
}

ScriptResult run_plot_script_output(const std::string& name, const std::vector<std::string>& args) {
  namespace fs = std::filesystem;
  ScriptResult r;
  const fs::path script = plot_script(name);
  if (script.empty() || !fs::exists("/usr/bin/python3")) return r;
  auto quoted = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::string command = "/usr/bin/python3 " + quoted(script.string());
  for (const auto& a : args) command += " " + quoted(a);
  // The script's two streams go to temporary files, read back and removed.
  std::error_code ec;
  const fs::path tmp = fs::temp_directory_path(ec) / ("shallowbox_plot_" + std::to_string(::getpid()));
  const std::string out = tmp.string() + ".out", err = tmp.string() + ".err";
  const int status = std::system((command + " > " + quoted(out) + " 2> " + quoted(err)).c_str());
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  auto slurp = [](const std::string& path) {
    std::string text;
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
      char buffer[4096];
      for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) text.append(buffer, n);
      std::fclose(f);
    }
    return text;
  };
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out, ec);
  fs::remove(err, ec);
  return r;
}

bool run_plot_script(const std::string& name, const std::vector<std::string>& args) {
  return run_plot_script_output(name, args).status == 0;
}

void check_output_file(const std::filesystem::path& path, const std::string& extension, bool force) {
  namespace fs = std::filesystem;
  if (force) return;
  if (path.extension() != extension)
    throw BadInput("--out " + path.string() + ": this command writes a " + extension + " file (name it *" + extension +
                   ", or add --force)");
  std::error_code ec;
  if (!fs::exists(path, ec)) return;
  if (fs::is_directory(path, ec)) throw BadInput("--out " + path.string() + ": is a directory, expected a file");
  // The files a run, an ensemble or a sweep writes into its directory.
  static const char* const run_files[] = {"checkpoint.bin", "checkpoint.previous.bin", "observables.h5", "summary.json",
                                          "scene.toml", "analysis.json", "sweep_plan.json", "sweep.csv", "sweep.json",
                                          "ensemble.json", "trajectory.xyz", ".lock"};
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const std::string name = path.filename().string();
  for (const char* f : run_files)
    if (name == f)
      throw BadInput("--out " + path.string() + ": would replace " + name + " of the run directory " + dir.string() +
                     "; choose another name, or add --force");
}

void add_force_flag(CLI::App& command, bool& force) {
  command.add_flag("--force", force, "Write --out even where it is refused (another extension, a run directory's file)");
}

namespace {
CLI::Validator integer_range(long lo, long hi, const std::string& what) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        errno = 0;
        char* end = nullptr;
        const long long v = std::strtoll(text.c_str(), &end, 10);
        if (text.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi)
          return text + ": expected " + what + ", an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
        return "";
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}
}  // namespace

const CLI::Validator& period_count() {
  static const CLI::Validator v = integer_range(1, 1000000000000L, "a number of periods");
  return v;
}
const CLI::Validator& period_offset() {
  static const CLI::Validator v = integer_range(0, 1000000000000L, "a number of periods");
  return v;
}
namespace {
// A real number for which `ok` holds, else "TEXT: expected WHAT".
template <class Ok>
CLI::Validator real_check(Ok ok, const std::string& what, const std::string& type) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        return !text.empty() && *end == '\0' && ok(x) ? std::string() : text + ": expected " + what;
      },
      type);
}
}  // namespace

const CLI::Validator& finite_real() {
  static const CLI::Validator v = real_check([](double x) { return std::isfinite(x); }, "a finite number", "REAL");
  return v;
}

CLI::Validator real_range(double lo, double hi) {
  return real_check([=](double x) { return x >= lo && x <= hi; },
                    "a number from " + number_text(lo) + " to " + number_text(hi),
                    "REAL in [" + number_text(lo) + ", " + number_text(hi) + "]");
}

const CLI::Validator& positive_real() {
  static const CLI::Validator v =
      real_check([](double x) { return std::isfinite(x) && x > 0.0; }, "a finite number > 0", "POSITIVE");
  return v;
}

}  // namespace shallowbox::cli
