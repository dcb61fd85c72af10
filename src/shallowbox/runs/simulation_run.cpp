#include "shallowbox/runs/simulation_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/edmd/gas_simulation.hpp"
#include "shallowbox/edmd/simulation.hpp"
#include "shallowbox/runs/directory_lock.hpp"
#include "shallowbox/runs/run_directory.hpp"

namespace shallowbox::runs {

namespace {

namespace fs = std::filesystem;

const char* collapse_name(CollapseModel m) {
  return m == CollapseModel::none ? "none" : m == CollapseModel::tc ? "tc" : "restitution_cutoff";
}

// The run loop, the same for both box kinds: periods, checkpoints, snapshots, summary.  On an
// engine inconsistency it saves the state it stopped in and says where.
template <class Sim>
SimulationOutcome run(Sim& sim, const Scene& scene, const fs::path& dir, long target, bool resuming,
                      const SimulationHooks& hooks, std::string initial) {
  const SimulationSettings& settings = *scene.simulation;
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t events0 = sim.events();
  const RunDirectory files{dir};
  // The wall time of the invocations before a resume, from the summary the last one wrote
  // (an invocation killed before writing one is not counted: the total is then a lower bound).
  double wall_before = 0.0;
  long invocations_before = 0;
  bool uncounted = false;
  if (resuming) {
    const nlohmann::json prev = read_summary(files);  // {} when absent or unreadable
    const auto number = [&](const char* key, double fallback) {
      return prev.contains(key) && prev[key].is_number() ? prev[key].get<double>() : fallback;
    };
    wall_before = number("wall_seconds_total", number("wall_seconds", 0.0));
    if (prev.contains("initial_state") && prev["initial_state"].is_string()) initial = prev["initial_state"].get<std::string>();
    invocations_before = static_cast<long>(number("invocations", prev.empty() ? 0.0 : 1.0));
    uncounted = prev.empty() || (prev.contains("wall_seconds_total_is_lower_bound") && prev["wall_seconds_total_is_lower_bound"] == true) ||
                number("periods", -1.0) != static_cast<double>(sim.periods());
  }
  const fs::path snapshots = files.snapshots();
  if (!resuming) write_snapshot_files(snapshots, snapshot_stem(0), snapshot(scene, sim));
  if (hooks.note && scene.box.has_plates() && scene.drive.gravity && scene.drive.peak_acceleration_over_g() > 100.0)
    hooks.note("warning: " + slow_period_hint(scene));
  SimulationOutcome outcome;
  while (sim.periods() < target) {
    try {
      sim.run_period();
    } catch (const std::runtime_error& e) {
      write_snapshot_files(dir, "failure_state", snapshot(scene, sim));
      const fs::path checkpoint = files.checkpoint();
      throw std::runtime_error(std::string(e.what()) + " in period " + std::to_string(sim.periods() + 1) +
                               "; the state it stopped in is saved as " + (dir / "failure_state.h5").string() +
                               " and .xyz" +
                               (fs::exists(checkpoint) ? "; the last checkpoint is still " + checkpoint.string()
                                                       : "; no checkpoint was written yet"));
    }
    const bool stopping = sim.periods() < target && hooks.stop && hooks.stop();
    if (sim.periods() % settings.snapshot_every == 0)
      write_snapshot_files(snapshots, snapshot_stem(sim.periods()), snapshot(scene, sim));
    if (sim.checkpoint_due() || sim.periods() == target || stopping) {
      write_observables(files, scene, sim.observables());
      // Keep the one before: a checkpoint.bin found corrupt still leaves a good one to go back to.
      // (A hard link, then the atomic write's rename: checkpoint.bin exists at every instant.)
      if (fs::exists(files.checkpoint())) {
        fs::remove(files.previous_checkpoint());
        fs::create_hard_link(files.checkpoint(), files.previous_checkpoint());
      }
      sim.write_checkpoint(files.checkpoint());
    }
    if (hooks.period_done) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      hooks.period_done(static_cast<long>(sim.periods()), target, static_cast<double>(sim.events() - events0) / std::max(s, 1e-9));
    }
    if (stopping) {
      outcome.interrupted = true;
      break;
    }
  }
  write_trajectory(files);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.overlaps = sim.overlaps();
  nlohmann::json summary = {{"periods", sim.periods()},
                            {"grains", scene.grain_count()},
                            {"events", sim.events()},
                            {"events_this_invocation", sim.events() - events0},
                            {"wall_seconds", wall},
                            {"wall_seconds_total", wall_before + wall},
                            {"wall_seconds_total_is_lower_bound", uncounted},
                            {"invocations", invocations_before + 1},
                            {"events_per_second", static_cast<double>(sim.events() - events0) / std::max(wall, 1e-9)},
                            {"overlaps", outcome.overlaps}};
  if (outcome.interrupted) summary["interrupted_at_period"] = sim.periods();
  if (!initial.empty()) {
    summary["initial_state"] = initial;
    summary["initial_state_note"] = "the run started from this snapshot's grains (copied as initial_state.h5), not from the seed's mixture";
  }
  if constexpr (std::is_same_v<Sim, edmd::GasSimulation>) {
    summary["time_unit"] = "sigma sqrt(m_L/kT0)";
    summary["packing_fraction"] = scene.packing_fraction();
    summary["pair_collisions"] = sim.collisions();
    // Undefined (null) until two spheres have met.
    summary["mean_free_time"] = sim.collisions() > 0 ? nlohmann::json(sim.mean_free_time()) : nlohmann::json(nullptr);
    summary["mean_free_time_enskog"] = sim.enskog_mean_free_time();
    summary["mean_free_time_note"] =
        "N t / (2 collisions) over the whole run; Enskog with the Carnahan-Starling contact value, one species of unit mass";
  } else {
    std::int64_t collapse = 0;
    for (const auto& r : sim.observables()) collapse += r.collapse_rule_uses;
    summary["time_unit"] = "T = 2 pi / omega";
    summary["collapse_rule_uses"] = collapse;
    summary["collapse_model"] = collapse_name(scene.collapse.model);
  }
  write_file_atomically(files.summary(), summary.dump(2) + "\n");
  outcome.summary = std::move(summary);
  return outcome;
}

// Builds the simulation (bad checkpoints become InputError), checks the periods against a
// resumed run, writes the resolved scene and runs.
template <class Sim, class Make>
SimulationOutcome start(const Scene& scene, const fs::path& dir, long target, bool resuming, const SimulationHooks& hooks,
                        Make make, const fs::path& initial = {}) {
  std::optional<Sim> sim;
  try {
    make(sim);
  } catch (const edmd::CheckpointError& e) {
    throw InputError(std::string(e.what()) + (fs::exists(RunDirectory{dir}.previous_checkpoint())
                                                  ? "; the checkpoint before it is kept as checkpoint.previous.bin"
                                                  : ""));
  }
  if (resuming && sim->periods() > target)
    throw InputError("--periods " + std::to_string(target) + ": the run already has " + std::to_string(sim->periods()));
  if (resuming && sim->periods() == target) {  // nothing to do: leave the run's files as they are
    SimulationOutcome done;
    done.already_done = true;
    done.summary = read_summary(RunDirectory{dir});
    return done;
  }
  fs::create_directories(dir);
  // A branched run is its scene and its initial state: the scene file says so (a resume keeps it).
  std::string preface;
  if (!initial.empty() || (resuming && fs::exists(RunDirectory{dir}.initial_state())))
    preface = "# This run started from initial_state.h5 (simulate --initial), not from the seed's mixture: replay it with\n"
              "# shallowbox simulate " + (dir / "scene.toml").string() + " --initial " + RunDirectory{dir}.initial_state().string() +
              " --out NEW\n";
  write_resolved_scene(dir, scene, preface);
  if (!initial.empty()) {  // the state it starts from, kept with the run
    std::ifstream in(initial, std::ios::binary | std::ios::ate);
    std::string bytes(static_cast<std::size_t>(std::max<std::streamoff>(0, in.tellg())), '\0');
    in.seekg(0);
    if (!in || !in.read(bytes.data(), static_cast<std::streamsize>(bytes.size())))
      throw InputError(initial.string() + ": cannot read it to copy it into the run");
    write_file_atomically(RunDirectory{dir}.initial_state(), bytes);
  }
  return run(*sim, scene, dir, target, resuming, hooks, initial.string());
}

}  // namespace

namespace {
SimulationOutcome simulate_locked(Scene scene, const fs::path& dir, bool resuming, const SimulationHooks& hooks,
                                  const fs::path& initial) {
  if (!initial.empty() && resuming) throw InputError("an initial state is for a fresh run: a resumed run continues from its checkpoint");
  if (!initial.empty() && !scene.box.has_plates())
    throw InputError(initial.string() + ": an initial state needs a shallow box with plates (the scene's box is periodic in 3-D)");
  // The directory is this run's alone while it runs (a second simulate into it is refused),
  // and a fresh run starts in an empty one.
  const DirectoryLock lock(dir, "simulate");
  if (!resuming && !DirectoryLock::empty_but_the_lock(dir)) throw InputError("--out " + dir.string() + ": exists and is not empty");
  // Temporaries of an earlier process killed mid-write (FILE.tmpPID, every write's first step):
  // with the lock held, none is being written, so they are stale.
  if (resuming)
    for (const fs::path& d : {dir, RunDirectory{dir}.snapshots()}) {
      std::error_code ec;
      for (const auto& f : fs::directory_iterator(d, ec)) {
        const std::string name = f.path().filename().string();
        const auto at = name.rfind(".tmp");
        if (at != std::string::npos && at + 4 < name.size() &&
            name.find_first_not_of("0123456789", at + 4) == std::string::npos)
          fs::remove(f.path(), ec);
      }
    }
  if (!scene.simulation) scene.simulation = SimulationSettings{};
  const long target = scene.simulation->periods;
  const std::int64_t every = scene.simulation->checkpoint_every;
  const std::uint64_t seed = scene.simulation->seed;
  const fs::path checkpoint = RunDirectory{dir}.checkpoint();
  if (scene.box.has_plates()) {
    edmd::SimulationOptions options;
    options.checkpoint_every = every;
    return start<edmd::Simulation>(scene, dir, target, resuming, hooks, [&](std::optional<edmd::Simulation>& sim) {
      if (resuming) {
        sim.emplace(scene, checkpoint, options);
        if (sim->seed() != seed)
          throw edmd::CheckpointError(checkpoint.string() + ": written by the run of seed " + std::to_string(sim->seed()) +
                                      ", its scene.toml says seed " + std::to_string(seed));
      } else if (!initial.empty()) {
        sim.emplace(scene, grains_from_snapshot(scene, read_snapshot(initial), initial.string()), seed, initial.string(), options);
      } else {
        sim.emplace(scene, seed, options);
      }
    }, initial);
  }
  return start<edmd::GasSimulation>(scene, dir, target, resuming, hooks, [&](std::optional<edmd::GasSimulation>& sim) {
    if (resuming) sim.emplace(scene, checkpoint, every);
    else sim.emplace(scene, seed, every);
  });
}

}  // namespace

SimulationOutcome simulate(Scene scene, const fs::path& dir, bool resuming, const SimulationHooks& hooks, const fs::path& initial) {
  const bool made_here = !fs::exists(dir);
  try {
    return simulate_locked(std::move(scene), dir, resuming, hooks, initial);
  } catch (const InputError&) {
    // A run refused before it wrote anything (a bad scene, initial state or checkpoint) leaves no
    // directory behind that it made itself: only the lock's file would be in it.
    std::error_code ec;
    if (made_here && fs::exists(dir, ec) && DirectoryLock::empty_but_the_lock(dir)) fs::remove_all(dir, ec);
    throw;
  }
}

std::string slow_period_hint(const Scene& scene) {
  if (!scene.box.has_plates()) return "the gas's collision rate grows with its packing fraction";
  const double gamma = scene.drive.peak_acceleration_over_g();
  if (scene.drive.gravity && gamma > 100.0)
    return "the plates' peak acceleration is " + number_text(std::round(gamma)) +
           " g: the grains' speeds, and the collisions per period, grow with the plates' speed (~A omega = " +
           number_text(scene.drive.amplitude) + " sigma omega); the paper's scenes run at 3-5 g with ~2000 events per period";
  return "the collisions per period grow with the grains' speeds and the packing (the bundled S2 has ~2000 per period); "
         "the run goes on, Ctrl-C and --resume keep what is checkpointed";
}

void check_feasible(const Scene& scene) {
  if (!scene.box.has_plates()) return;
  const DriveSettings& d = scene.drive;
  if (d.gravity && d.peak_acceleration_over_g() < 1.0)
    throw InputError("drive.amplitude = " + number_text(d.amplitude) + ", drive.frequency = " + number_text(d.frequency) +
                     ": the plates' peak acceleration is " + number_text(d.peak_acceleration_over_g()) +
                     " g < 1 g, so they cannot lift a grain off the bottom (grains rest and every period costs 10^5-10^6 "
                     "plate contacts): raise the amplitude or the frequency, or add --force");
  if (d.gravity && d.peak_acceleration_over_g() > max_peak_acceleration)
    throw InputError("drive.amplitude = " + number_text(d.amplitude) + ", drive.frequency = " + number_text(d.frequency) +
                     ": the plates' peak acceleration is " + number_text(std::round(d.peak_acceleration_over_g())) + " g > " +
                     number_text(max_peak_acceleration) +
                     " g: the grains' speeds and the collisions per period grow with the plates' speed (9e5 events per period at 1e4 g, "
                     "a period takes over 10 s at 3e4 g; the paper's scenes: 3-5 g, ~2000 events per period); add --force to run it anyway");
  const double gap = scene.box.height - 1.0;
  if (gap < min_plate_gap)
    throw InputError("box.height = " + number_text(scene.box.height) + ": the gap L_z - sigma = " + number_text(gap) +
                     " sigma is below " + number_text(min_plate_gap) +
                     " sigma (every grain touches both plates nearly always; the event rate diverges): add --force to run it anyway");
}

}  // namespace shallowbox::runs
