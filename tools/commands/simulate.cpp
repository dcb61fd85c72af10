// shallowbox simulate SCENE --periods N --out DIR   |   shallowbox simulate --resume DIR --periods N
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stop_token>
#include <thread>
#include <unistd.h>

#include "../cli_common.hpp"
#include "../mpi_ranks.hpp"
#include "../progress.hpp"
#include "simulate_run.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/edmd/gas_simulation.hpp"
#include "shallowbox/edmd/simulation.hpp"
#include "shallowbox/runs/directory_lock.hpp"
#include "shallowbox/runs/run_directory.hpp"

namespace shallowbox::cli {

namespace {

namespace fs = std::filesystem;

const char* collapse_name(CollapseModel m) {
  return m == CollapseModel::none ? "none" : m == CollapseModel::tc ? "tc" : "restitution_cutoff";
}

// A period that does not end is said so: every 30 s of one period (SHALLOWBOX_SLOW_PERIOD_SECONDS
// to change it), a line on standard error with how long it has run and what the scene makes of it.  The watching thread reads only
// the wall clock and the count of finished periods (an atomic), never the simulation.
class SlowPeriodWatch {
 public:
  explicit SlowPeriodWatch(std::string hint) : hint_(std::move(hint)) {
    if (const char* e = std::getenv("SHALLOWBOX_SLOW_PERIOD_SECONDS"); e && std::atof(e) > 0) seconds_ = std::atof(e);
    thread_ = std::jthread([this](std::stop_token stop) { watch(stop); });
  }
  void finished(long periods) { periods_.store(periods, std::memory_order_relaxed); }

 private:
  void watch(std::stop_token stop) {
    std::mutex m;
    std::unique_lock lock(m);
    long seen = periods_.load(std::memory_order_relaxed);
    auto since = std::chrono::steady_clock::now();
    std::condition_variable_any wake;
    while (!stop.stop_requested()) {
      // Returns early (false) when the run ends and stop is requested.
      wake.wait_for(lock, stop, std::chrono::duration<double>(seconds_), [] { return false; });
      if (stop.stop_requested()) break;
      const long now = periods_.load(std::memory_order_relaxed);
      if (now != seen) {
        seen = now, since = std::chrono::steady_clock::now();
        continue;
      }
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
      std::fprintf(stderr, "simulate: period %ld has run for %s and has not ended%s%s\n", seen + 1,
                   Progress::duration(s).c_str(), told_ ? "" : "; ", told_ ? "" : hint_.c_str());
      told_ = true;
    }
  }
  std::string hint_;
  bool told_ = false;
  double seconds_ = 30.0;
  std::atomic<long> periods_{0};
  std::jthread thread_;  // last: joined (stop requested) before the members it uses go
};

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

// The run loop, the same for both box kinds: periods, checkpoints, snapshots, progress,
// summary.  On an engine inconsistency it saves the state it stopped in and says where.
template <class Sim>
int run(Sim& sim, const Scene& scene, const fs::path& dir, long target, bool resuming, bool quiet) {
  const SimulationSettings& settings = *scene.simulation;
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t events0 = sim.events(), periods0 = sim.periods();
  Progress progress("simulate, periods", 0, static_cast<double>(periods0), quiet);
  const bool tty = progress.terminal();
  const runs::RunDirectory files{dir};
  const fs::path snapshots = files.snapshots();
  if (!resuming) runs::write_snapshot_files(snapshots, runs::snapshot_stem(0), runs::snapshot(scene, sim));
  SlowPeriodWatch watch(slow_period_hint(scene));
  watch.finished(static_cast<long>(sim.periods()));
  if (scene.box.has_plates() && scene.drive.gravity && scene.drive.peak_acceleration_over_g() > 100.0 && !quiet)
    std::fprintf(stderr, "simulate: warning: %s\n", slow_period_hint(scene).c_str());
  while (sim.periods() < target) {
    try {
      sim.run_period();
      watch.finished(static_cast<long>(sim.periods()));
    } catch (const std::runtime_error& e) {
      runs::write_snapshot_files(dir, "failure_state", runs::snapshot(scene, sim));
      const fs::path checkpoint = files.checkpoint();
      throw std::runtime_error(std::string(e.what()) + " in period " + std::to_string(sim.periods() + 1) +
                               "; the state it stopped in is saved as " + (dir / "failure_state.h5").string() +
                               " and .xyz" +
                               (fs::exists(checkpoint) ? "; the last checkpoint is still " + checkpoint.string()
                                                       : "; no checkpoint was written yet"));
    }
    if (sim.periods() % settings.snapshot_every == 0)
      runs::write_snapshot_files(snapshots, runs::snapshot_stem(sim.periods()), runs::snapshot(scene, sim));
    if (sim.checkpoint_due() || sim.periods() == target) {
      runs::write_observables(files, scene, sim.observables());
      // Keep the one before: a checkpoint.bin found corrupt still leaves a good one to go back to.
      // (A hard link, then the atomic write's rename: checkpoint.bin exists at every instant.)
      if (fs::exists(files.checkpoint())) {
        fs::remove(files.previous_checkpoint());
        fs::create_hard_link(files.checkpoint(), files.previous_checkpoint());
      }
      sim.write_checkpoint(files.checkpoint());
    }
    // The cost measured over the first periods, said once in logs too when the run is long.
    if (!quiet && !tty && sim.periods() - periods0 == 10 && target - sim.periods() > 0) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double eta = s / 10.0 * static_cast<double>(target - sim.periods());
      if (eta > 600.0)
        std::fprintf(stderr, "simulate: the first 10 periods took %s (%.3g events per period): the %ld asked for take about %s more\n",
                     Progress::duration(s).c_str(), static_cast<double>(sim.events() - events0) / 10.0, target,
                     Progress::duration(eta).c_str());
    }
    if (tty) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      char rate[48];
      std::snprintf(rate, sizeof rate, "%.3g events/s", static_cast<double>(sim.events() - events0) / std::max(s, 1e-9));
      progress(static_cast<double>(sim.periods()), static_cast<double>(target), rate);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::int64_t overlaps = sim.overlaps();
  nlohmann::json summary = {{"periods", sim.periods()},
                            {"grains", scene.grain_count()},
                            {"events", sim.events()},
                            {"events_this_invocation", sim.events() - events0},
                            {"wall_seconds", wall},
                            {"events_per_second", static_cast<double>(sim.events() - events0) / std::max(wall, 1e-9)},
                            {"overlaps", overlaps}};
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
  if (!quiet)
    std::printf("%lld periods, %lld events, %.3g events/s, %lld overlaps: %s\n", static_cast<long long>(sim.periods()),
              static_cast<long long>(sim.events()), summary["events_per_second"].get<double>(),
              static_cast<long long>(overlaps), dir.c_str());
  return overlaps == 0 ? exit_ok : exit_failure;
}

// Builds the simulation (bad scenes become BadInput), checks --periods against a resumed
// run, writes the resolved scene and runs.
template <class Sim, class Make>
int start(const Scene& scene, const fs::path& dir, long target, bool resuming, bool quiet, Make make) {
  std::optional<Sim> sim;
  try {
    make(sim);
  } catch (const edmd::CheckpointError& e) {
    throw BadInput(std::string(e.what()) + (fs::exists(runs::RunDirectory{dir}.previous_checkpoint())
                                                ? "; the checkpoint before it is kept as checkpoint.previous.bin"
                                                : ""));
  }
  if (resuming && sim->periods() > target)
    throw BadInput("--periods " + std::to_string(target) + ": the run already has " + std::to_string(sim->periods()));
  if (resuming && sim->periods() == target) {  // nothing to do: leave the run's files as they are
    if (!quiet) std::printf("%ld periods: %s already has them\n", target, dir.c_str());
    return exit_ok;
  }
  fs::create_directories(dir);
  write_resolved_scene(dir, scene);
  return run(*sim, scene, dir, target, resuming, quiet);
}

}  // namespace

void check_feasible(const Scene& scene) {
  if (!scene.box.has_plates()) return;
  const DriveSettings& d = scene.drive;
  if (d.gravity && d.peak_acceleration_over_g() < 1.0)
    throw BadInput("drive.amplitude = " + number_text(d.amplitude) + ", drive.frequency = " + number_text(d.frequency) +
                   ": the plates' peak acceleration is " + number_text(d.peak_acceleration_over_g()) +
                   " g < 1 g, so they cannot lift a grain off the bottom (grains rest and every period costs 10^5-10^6 "
                   "plate contacts): raise the amplitude or the frequency, or add --force");
  if (d.gravity && d.peak_acceleration_over_g() > max_peak_acceleration)
    throw BadInput("drive.amplitude = " + number_text(d.amplitude) + ", drive.frequency = " + number_text(d.frequency) +
                   ": the plates' peak acceleration is " + number_text(std::round(d.peak_acceleration_over_g())) + " g > " +
                   number_text(max_peak_acceleration) +
                   " g: the grains' speeds and the collisions per period grow with the plates' speed (9e5 events per period at 1e4 g, "
                   "a period takes over 10 s at 3e4 g; the paper's scenes: 3-5 g, ~2000 events per period); add --force to run it anyway");
  const double gap = scene.box.height - 1.0;
  if (gap < min_plate_gap)
    throw BadInput("box.height = " + number_text(scene.box.height) + ": the gap L_z - sigma = " + number_text(gap) +
                   " sigma is below " + number_text(min_plate_gap) +
                   " sigma (every grain touches both plates nearly always; the event rate diverges): add --force to run it anyway");
}

int simulate_one(Scene scene, const fs::path& dir, bool resuming, bool quiet) {
  // The directory is this run's alone while it runs (a second simulate into it is refused),
  // and a fresh run starts in an empty one.
  const runs::DirectoryLock lock(dir, "simulate");
  if (!resuming && !runs::DirectoryLock::empty_but_the_lock(dir))
    throw BadInput("--out " + dir.string() + ": exists and is not empty");
  // Temporaries of an earlier process killed mid-write (FILE.tmpPID, every write's first step):
  // with the lock held, none is being written, so they are stale.
  if (resuming)
    for (const fs::path& d : {dir, runs::RunDirectory{dir}.snapshots()}) {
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
  const fs::path checkpoint = runs::RunDirectory{dir}.checkpoint();
  if (scene.box.has_plates()) {
    edmd::SimulationOptions options;
    options.checkpoint_every = every;
    return start<edmd::Simulation>(scene, dir, target, resuming, quiet, [&](std::optional<edmd::Simulation>& sim) {
      if (resuming) {
        sim.emplace(scene, checkpoint, options);
        if (sim->seed() != seed)
          throw edmd::CheckpointError(checkpoint.string() + ": written by the run of seed " + std::to_string(sim->seed()) +
                                      ", its scene.toml says seed " + std::to_string(seed));
      } else {
        sim.emplace(scene, seed, options);
      }
    });
  }
  return start<edmd::GasSimulation>(scene, dir, target, resuming, quiet, [&](std::optional<edmd::GasSimulation>& sim) {
    if (resuming) sim.emplace(scene, checkpoint, every);
    else sim.emplace(scene, seed, every);
  });
}

namespace {

struct SimulateArguments {
  SceneArguments scene;
  std::string out, resume, seeds;
  bool force = false;
  long periods = 0;
};

int run_ensemble(const SimulateArguments& a) {
  if (a.scene.path.empty() || !a.resume.empty()) throw BadInput("--seeds: give SCENE --out DIR (rerun the same command to resume)");
  long first = 0, last = 0;
  char tail = 0;
  if (std::sscanf(a.seeds.c_str(), "%ld:%ld%c", &first, &last, &tail) != 2 || first < 0 || last < first)
    throw BadInput("--seeds " + a.seeds + ": expected FIRST:LAST with 0 <= FIRST <= LAST, e.g. 1:32");
  Scene scene = a.scene.load();
  if (!a.force) check_feasible(scene);
  if (!scene.simulation) scene.simulation = SimulationSettings{};
  if (a.periods > 0) scene.simulation->periods = a.periods;
  const long target = scene.simulation->periods;
  const fs::path dir(a.out);
  const MpiRanks& ranks = mpi_ranks();
  const auto [begin, end] = ranks.block(last - first + 1);
  int status = exit_ok;
  nlohmann::json mine = nlohmann::json::array();
  for (long k = begin; k < end; ++k) {
    const long seed = first + k;
    const fs::path run_dir = dir / ("seed_" + std::to_string(seed));
    const runs::RunDirectory run{run_dir};
    Scene s = scene;
    s.simulation->seed = static_cast<std::uint64_t>(seed);
    nlohmann::json done = runs::read_summary(run);
    if (done.value("periods", 0L) < target) {
      const bool resume = fs::exists(run.checkpoint());
      if (!resume && fs::exists(run_dir) && !fs::is_empty(run_dir)) fs::remove_all(run_dir);  // killed before its first checkpoint
      Scene to_run = resume ? load_scene(run.scene()) : s;
      to_run.simulation->periods = target;
      status = std::max(status, simulate_one(to_run, run_dir, resume));
      done = runs::read_summary(run);
    }
    done["seed"] = seed;
    done["run"] = run_dir.string();
    mine.push_back(done);
  }
  // Rank 0 merges every rank's summaries (one JSON array per rank, in rank order).
  const std::string text = ranks.gather(mine.dump() + "\n");
  if (!ranks.root()) return status;
  nlohmann::json runs = nlohmann::json::array();
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty())
      for (auto& r : nlohmann::json::parse(line)) runs.push_back(r);
  std::int64_t events = 0, overlaps = 0;
  for (const auto& r : runs) events += r.value("events", 0LL), overlaps += r.value("overlaps", 0LL);
  const nlohmann::json ensemble = {{"scene", a.scene.path},     {"periods", target},  {"seeds", {first, last}},
                                   {"runs", runs},              {"ranks", ranks.size()}, {"events", events},
                                   {"overlaps", overlaps},      {"time_unit", "T = 2 pi / omega"}};
  write_file_atomically(dir / "ensemble.json", ensemble.dump(2) + "\n");
  std::printf("ensemble of %zu runs (seeds %ld-%ld, %d ranks): %s\n", runs.size(), first, last, ranks.size(),
              (dir / "ensemble.json").c_str());
  return overlaps == 0 ? status : exit_failure;
}

}  // namespace

void register_simulate(CLI::App& app, CommandRunner& run_command) {
  auto* cmd = app.add_subcommand(
      "simulate",
      "Event-driven simulation of the whole box (the scene's grains, randomly mixed with the\n"
      "seed of [simulation]): exact collision times, core's collision law, the scene's drive\n"
      "and collapse rule. Writes in DIR: scene.toml (resolved), observables.h5 (one row per\n"
      "period T: E_Hh, E_Hv, E_Lh, E_Lv, E_rot in m_L (sigma omega)^2 averaged exactly over\n"
      "the period, delta and sigma_Hz in sigma, plate impulses in m_L sigma omega, collision\n"
      "counts; units as attributes), snapshots/snapshot_PPPPPPPP.{h5,xyz} every [simulation]\n"
      "snapshot_every periods (positions, velocities, spins, species; the .xyz is extended XYZ\n"
      "for OVITO; 'shallowbox picture' draws one), checkpoint.bin every checkpoint_every\n"
      "periods (atomic), summary.json at the end. --resume DIR continues a run to --periods in\n"
      "total, bitwise as if uninterrupted. A box.kind = \"periodic_3d\" scene (e.g.\n"
      "models/validation/hard_sphere_gas.toml) runs the fully periodic hard-sphere gas: a\n"
      "period is then one time unit sigma sqrt(m_L/kT) and summary.json has mean_free_time.\n"
      "Progress (period, events/s, ETA) on a terminal.\n"
      "Ensembles: --seeds FIRST:LAST runs one simulation per seed into DIR/seed_K (a run already\n"
      "complete is kept, one with a checkpoint is resumed: rerun the same command after a kill)\n"
      "and writes DIR/ensemble.json with every run's summary; under 'mpirun -np K' the seeds are\n"
      "split across the ranks (each run identical to a single-process one) and rank 0 writes it.");
  auto a = std::make_shared<SimulateArguments>();
  cmd->add_option("scene", a->scene.path, "Scene file (TOML); not with --resume");
  cmd->add_option("--set", a->scene.overrides, "Override a scene key (as for check); not with --resume")
      ->type_name("KEY=VALUE")
      ->take_all();
  cmd->add_option("--periods", a->periods, "Periods to run (in total, with --resume); default [simulation] periods")
      ->check(period_count());
  cmd->add_option("--out", a->out, "Run directory (created; must be empty or absent)");
  cmd->add_option("--resume", a->resume, "Continue the run in this directory from its checkpoint");
  cmd->add_option("--seeds", a->seeds, "An ensemble FIRST:LAST of [simulation] seeds into DIR/seed_K (with --out)");
  cmd->add_flag("--force", a->force, "Run a scene refused as one that would not finish (peak acceleration < g, gap < 0.01 sigma)");
  cmd->callback([&run_command, a] {
    run_command = [a] {
      const bool resuming = !a->resume.empty();
      if (resuming == !a->out.empty()) throw BadInput("give either SCENE --out DIR or --resume DIR");
      if (!a->seeds.empty()) return run_ensemble(*a);
      if (mpi_ranks().size() > 1) throw BadInput("under mpirun, simulate runs an ensemble: give --seeds FIRST:LAST");
      if (resuming && (!a->scene.path.empty() || !a->scene.overrides.empty()))
        throw BadInput("--resume takes the run's own scene.toml: no SCENE or --set");
      if (!resuming && a->scene.path.empty()) throw BadInput("SCENE is required (or --resume DIR)");
      const fs::path dir = resuming ? fs::path(a->resume) : fs::path(a->out);
      if (resuming && !fs::exists(runs::RunDirectory{dir}.checkpoint()))
        throw BadInput("--resume " + dir.string() + ": no checkpoint.bin there (not a simulate run directory?)");
      Scene scene = resuming ? load_scene(dir / "scene.toml") : a->scene.load();
      if (!resuming && !a->force) check_feasible(scene);
      if (!scene.simulation) scene.simulation = SimulationSettings{};
      if (a->periods > 0) scene.simulation->periods = a->periods;
      if (!resuming && fs::exists(dir) && !runs::DirectoryLock::empty_but_the_lock(dir))
        throw BadInput("--out " + dir.string() + ": exists and is not empty");
      return simulate_one(scene, dir, resuming);
    };
  });
}

}  // namespace shallowbox::cli
