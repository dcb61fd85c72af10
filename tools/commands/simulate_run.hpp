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
// Returns 0, or 1 if the run ended with overlapping grains.
int simulate_one(Scene scene, const std::filesystem::path& dir, bool resuming, bool quiet = false);

// Runs that would not finish: BadInput (exit 2, unless the command's --force) for a shallow box
// whose plates cannot lift a grain (gravity on and the peak plate acceleration below g: grains
// rest on the bottom and every period costs 10^5-10^6 contacts instead of ~250) or whose gap
// L_z - sigma is below min_plate_gap (every grain then touches both plates nearly always), or
// whose peak plate acceleration exceeds max_peak_acceleration g (the event rate grows with it).
inline constexpr double min_plate_gap = 0.01;  // sigma
// ... or whose plates accelerate beyond this many g (docs/cli.md: the cost measured against it).
inline constexpr double max_peak_acceleration = 1e4;
void check_feasible(const Scene& scene);

}  // namespace shallowbox::cli
