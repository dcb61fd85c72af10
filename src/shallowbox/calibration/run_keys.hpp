#pragma once
// Per-run [lattice] values (docs/calibration.md, "Per-run values"): what a scene's lattice takes
// from a measurement it does not make itself, such as `closing_ready` from the cluster probe
// (`shallowbox probe --follow`), which differs from run to run while the fitted constants are
// shared.  `calibrate --run-keys FILE` and `validate --run-keys FILE` apply them to each run's
// scene after the shared [lattice].
//
// FILE is CSV: a header `run,KEY,...` (KEY a real [lattice] key, with or without "lattice."),
// then one row per run: its name (the run directory as given to --against, or its last path
// component) and one number per key.  Lines starting with '#' and blank lines are skipped.

#include <filesystem>
#include <string>
#include <vector>

#include "shallowbox/core/scene.hpp"

namespace shallowbox::calibration {

struct RunKeys {
  std::string file;               // as named, for the messages
  std::vector<std::string> keys;  // "lattice.KEY"
  struct Row {
    std::string run;
    std::vector<double> values;   // one per key
    int line = 0;
  };
  std::vector<Row> rows;
  bool empty() const { return rows.empty() && keys.empty(); }
  // The row that names `run` (as given, or its last path component); nullptr if none does.
  const Row* find(const std::string& run) const;
  bool has(const std::string& run) const { return find(run) != nullptr; }
};

// InputError naming the file, the line, the column and the value for a header that does not
// start with `run`, a key that is not a real [lattice] key, a row of the wrong width, a value
// that is not a finite number, or a run named twice.
RunKeys read_run_keys(const std::filesystem::path& csv);

// `scene` with `run`'s values set (through the scene loader, so they are range-checked like a
// --set; its message names the file and the run).  InputError if the file has no row for it.
// An empty RunKeys changes nothing.
Scene with_run_keys(const RunKeys& keys, const std::string& run, const Scene& scene);

}  // namespace shallowbox::calibration
