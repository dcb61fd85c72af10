#pragma once
// One simulation of a scene into a run directory, as `shallowbox simulate` does it (shared
// with `sweep`): scene.toml, observables.h5 and checkpoint.bin (kept with the one before it)
// every [simulation] checkpoint_every periods and at the end, snapshots every snapshot_every,
// summary.json.  Bad scenes and checkpoints that are not this run's are BadInput.
#include <filesystem>

#include "shallowbox/core/scene.hpp"

namespace shallowbox::cli {

// Fresh, or resumed from dir/checkpoint.bin to scene.simulation->periods.  quiet: no progress
// on the terminal and no summary line (a caller running several at once reports its own).
// Returns 0, 1 if the run ended with overlapping grains, 130 if Ctrl-C stopped an interruptible
// run (cleanly, at the end of a period, with a checkpoint there).  The run itself is runs::simulate.
// json: the summary (with the run directory) as JSON on standard output instead of the line.
// interruptible: Ctrl-C stops the run cleanly (a single run; ensembles and sweeps, which run
// several, keep the default: the process ends, and rerunning resumes).
// initial: start a fresh run from that snapshot (runs::simulate's `initial`).
int simulate_one(Scene scene, const std::filesystem::path& dir, bool resuming, bool quiet = false, bool json = false,
                 bool interruptible = false, const std::filesystem::path& initial = {});

// Runs that would not finish (runs::check_feasible): BadInput, exit 2 unless the command's --force.
void check_feasible(const Scene& scene);

}  // namespace shallowbox::cli
