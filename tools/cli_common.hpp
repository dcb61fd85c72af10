#pragma once
// What every shallowbox subcommand shares: the scene argument with its --set overrides,
// and the exit-status convention (0 ok, 1 run-time failure, 2 bad input).

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/core/scene.hpp"
#include "shallowbox/maps/scan.hpp"

namespace shallowbox::cli {

inline constexpr int exit_ok = 0;
inline constexpr int exit_failure = 1;
inline constexpr int exit_bad_input = 2;

// A bad-input condition found by a command itself: the libraries' one error type
// (core/errors.hpp), printed and turned into exit status 2 by main.
using BadInput = shallowbox::InputError;

struct SceneArguments {
  std::string path;
  std::vector<std::string> overrides;
  // Adds SCENE (positional, required) and --set key=value (repeatable) to `command`.
  void add_to(CLI::App& command);
  Scene load() const;  // throws SceneError
};

// An output file of a command (--out FILE): `extension` is the kind it writes (".csv", ".svg").
// Unless `force`, refuses (BadInput, exit 2) a name with another extension, and an existing file
// named as one a run, ensemble or sweep writes (checkpoint.bin, observables.h5, sweep.csv, ...):
// a command's table never replaces a run's data.  Called before any work, so a refusal costs
// nothing.
void check_output_file(const std::filesystem::path& path, const std::string& extension, bool force);
// Adds --force (for check_output_file) to `command`.
void add_force_flag(CLI::App& command, bool& force);

// Checks for the commands' numeric flags, with messages that say what is expected: a count
// of periods 1 .. 10^12 (a run of more would take years; also catches values that overflow),
// a number of periods to skip or merge 0 .. 10^12, a finite positive real.
const CLI::Validator& period_count();
const CLI::Validator& period_offset();
const CLI::Validator& positive_real();
// A finite real, and one in [lo, hi] (CLI::Range lets NaN through).
const CLI::Validator& finite_real();
CLI::Validator real_range(double lo, double hi);

// Numbers for CSV and messages: shallowbox::number_text (core/output.hpp).
// A number for JSON output: null when it is not finite (NaN marks "undefined" throughout).
nlohmann::json number_or_null(double x);

// The index of species `name` in the scene, or BadInput naming the scene's species (or
// saying that a periodic_3d scene has no plates for the maps tier).
int species_or_throw(const Scene& scene, const std::string& name);

// "a, b, c": the files a command wrote, for its "written:" line.
std::string comma_list(const std::vector<std::string>& items);
// The fields of `text` between `sep`s ("a,,b," -> a, "", b, ""): a CSV line, a list of names.
std::vector<std::string> split_fields(const std::string& text, char sep);

// The whole of `text` as a decimal integer (no sign but '-', no blanks, no overflow: false then).
bool parse_integer(std::string_view text, long& out);

// --seeds FIRST:LAST: two integers 0 <= FIRST <= LAST <= 10^15 with at most `max_seeds` seeds
// between them (an ensemble or sweep that size is already days of simulation), or BadInput
// naming the option, the value and the range (`example`, e.g. "1:32", in the message).
struct SeedRange {
  long first = 0, last = 0;
  long count() const { return last - first + 1; }
};
SeedRange parse_seed_range(const std::string& text, const std::string& example, long max_seeds = 100000);

// A scan axis KEY=FROM:TO:COUNT (1 <= COUNT <= 100000), or BadInput saying so.
maps::ScanAxis parse_scan_axis(const std::string& text);

// A plotting script shipped with the executable (tools/plots/NAME in the source tree): the
// copy beside the executable in the build tree (tools/plots/NAME), else the installed one
// (PREFIX/share/shallowbox/plots/NAME); empty if neither exists.
std::filesystem::path plot_script(const std::string& name);
// Runs /usr/bin/python3 SCRIPT ARGS... quietly; true on success.  false (nothing drawn) when
// there is no Debian python3 or no script.
bool run_plot_script(const std::string& name, const std::vector<std::string>& args);
// The same, keeping what the script printed: status -1 when there is no python3 or no script.
struct ScriptResult {
  int status = -1;
  std::string out, err;
};
ScriptResult run_plot_script_output(const std::string& name, const std::vector<std::string>& args);

// Each command registers itself with a callback that returns the exit status.
using CommandRunner = std::function<int()>;
void register_check(CLI::App& app, CommandRunner& run);
void register_keys(CLI::App& app, CommandRunner& run);
void register_fixed_point(CLI::App& app, CommandRunner& run);
void register_continue(CLI::App& app, CommandRunner& run);
void register_scan(CLI::App& app, CommandRunner& run);
void register_simulate(CLI::App& app, CommandRunner& run);
void register_picture(CLI::App& app, CommandRunner& run);
void register_analyze(CLI::App& app, CommandRunner& run);
void register_lattice(CLI::App& app, CommandRunner& run);
void register_lattice_scan(CLI::App& app, CommandRunner& run);
void register_ladder(CLI::App& app, CommandRunner& run);
void register_calibrate(CLI::App& app, CommandRunner& run);
void register_predict(CLI::App& app, CommandRunner& run);
void register_validate(CLI::App& app, CommandRunner& run);
void register_sweep(CLI::App& app, CommandRunner& run);
void register_plot(CLI::App& app, CommandRunner& run);
void register_probe(CLI::App& app, CommandRunner& run);

}  // namespace shallowbox::cli
