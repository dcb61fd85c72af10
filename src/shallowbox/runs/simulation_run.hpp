#pragma once
// One simulation of a scene into a run directory (docs/simulator.md "Outputs"), as `shallowbox
// simulate` and the Python module's simulate run it: scene.toml, observables.h5 and
// checkpoint.bin (kept with the one before it) every [simulation] checkpoint_every periods and
// at the end, snapshots every snapshot_every, summary.json.  Fresh, or resumed from the
// directory's checkpoint, to scene.simulation->periods; bitwise the same either way.
#include <functional>
#include <filesystem>
#include <string>
#include <nlohmann/json.hpp>

#include "shallowbox/core/scene.hpp"

namespace shallowbox::runs {

// What the caller sees of a run while it goes (all called on the simulating thread).
struct SimulationHooks {
  // After every period: periods done, periods asked for, events per second this invocation.
  std::function<void(long, long, double)> period_done;
  // Asked after every period: true stops the run there cleanly (observables, a checkpoint and
  // the summary written as at its end; resuming continues from that period).
  std::function<bool()> stop;
  // A line for the user (a warning about the cost, ...).
  std::function<void(const std::string&)> note;
};

struct SimulationOutcome {
  nlohmann::json summary;    // as written to summary.json
  bool interrupted = false;  // stopped by hooks.stop before the periods asked for
  bool already_done = false; // a resumed run that already had them (its files left as they were)
  long long overlaps = 0;    // grain overlaps found at the end (0 for a sound run)
};

// Runs `scene` (its [simulation] section; defaults if absent) in `dir`.  The directory is this
// run's alone while it runs (a second run into it is refused); a fresh run needs it empty or
// absent.  InputError for a bad checkpoint (one of another run, or corrupt: then the one before
// it is named), for more periods already done than asked, or a directory in use.  On an engine
// inconsistency the state it stopped in is saved as dir/failure_state.{h5,xyz} and the error
// says so.
// `initial` (a fresh shallow-box run only): start from that snapshot's grains (grains_from_snapshot,
// edmd::Simulation's constructor from grains) instead of the seed's random mixture; the file is
// copied into the run as initial_state.h5 and named in summary.json ("initial_state"), so the
// run can be replayed (`simulate SCENE --initial DIR/initial_state.h5`).
SimulationOutcome simulate(Scene scene, const std::filesystem::path& dir, bool resuming, const SimulationHooks& hooks = {},
                           const std::filesystem::path& initial = {});

// Runs that would not finish: InputError for a shallow box whose plates cannot lift a grain
// (gravity on and the peak plate acceleration below g: grains rest on the bottom and every
// period costs 10^5-10^6 contacts instead of ~250), whose gap L_z - sigma is below
// min_plate_gap (every grain then touches both plates nearly always), or whose peak plate
// acceleration exceeds max_peak_acceleration g (the event rate grows with it).
inline constexpr double min_plate_gap = 0.01;  // sigma
inline constexpr double max_peak_acceleration = 1e4;
void check_feasible(const Scene& scene);

// What makes a slow period slow, in words, for a scene (the warning of a command watching one).
std::string slow_period_hint(const Scene& scene);

}  // namespace shallowbox::runs
