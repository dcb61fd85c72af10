// shallowbox simulate SCENE --periods N --out DIR   |   shallowbox simulate --resume DIR --periods N
#include <atomic>
#include <csignal>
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
#include "shallowbox/runs/simulation_run.hpp"

namespace shallowbox::cli {

namespace {

namespace fs = std::filesystem;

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

// Ctrl-C (SIGINT) while a run goes: the first stops it cleanly at the end of the period (a
// checkpoint there; --resume continues), a second one ends the process at once.
std::atomic<bool> interrupt_requested{false};
extern "C" void on_interrupt(int) {
  interrupt_requested.store(true);
  std::signal(SIGINT, SIG_DFL);
}

}  // namespace

int simulate_one(Scene scene, const fs::path& dir, bool resuming, bool quiet, bool json, bool interruptible, const fs::path& initial) {
  if (!scene.simulation) scene.simulation = SimulationSettings{};
  const long target = scene.simulation->periods;
  const auto start = std::chrono::steady_clock::now();
  long first = -1;  // the first period finished in this invocation, less one
  std::optional<Progress> progress;  // from the first period of this invocation (a resumed run's ETA)
  bool tty = false;
  SlowPeriodWatch watch(runs::slow_period_hint(scene));
  // Only a single run stops cleanly on Ctrl-C: an ensemble or a sweep (several runs, in threads)
  // keeps the default, which ends the process; rerunning it resumes every run.
  interrupt_requested.store(false);
  const auto previous = interruptible ? std::signal(SIGINT, on_interrupt) : SIG_DFL;
  runs::SimulationHooks hooks;
  hooks.note = [quiet](const std::string& line) {
    if (!quiet) std::fprintf(stderr, "simulate: %s\n", line.c_str());
  };
  hooks.stop = [] { return interrupt_requested.load(); };
  hooks.period_done = [&](long periods, long total, double events_per_second) {
    watch.finished(periods);
    if (first < 0) {
      first = periods - 1;
      progress.emplace("simulate, periods", 0, static_cast<double>(first), quiet);
      tty = progress->terminal();
    }
    // The cost measured over the first periods, said once in logs too when the run is long.
    if (!quiet && !tty && periods - first == 10 && total - periods > 0) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double eta = s / 10.0 * static_cast<double>(total - periods);
      if (eta > 600.0)
        std::fprintf(stderr, "simulate: the first 10 periods took %s (%.3g events per period): the %ld asked for take about %s more\n",
                     Progress::duration(s).c_str(), events_per_second * s / 10.0, total, Progress::duration(eta).c_str());
    }
    if (tty) {
      char rate[48];
      std::snprintf(rate, sizeof rate, "%.3g events/s", events_per_second);
      (*progress)(static_cast<double>(periods), static_cast<double>(total), rate);
    }
  };
  runs::SimulationOutcome outcome;
  try {
    outcome = runs::simulate(scene, dir, resuming, hooks, initial);
  } catch (...) {
    if (interruptible) std::signal(SIGINT, previous);
    throw;
  }
  if (interruptible) std::signal(SIGINT, previous);
  if (outcome.already_done) {
    if (!quiet) std::printf("%ld periods: %s already has them\n", target, dir.c_str());
    return exit_ok;
  }
  const nlohmann::json& summary = outcome.summary;
  if (outcome.interrupted) {
    std::fprintf(stderr, "simulate: interrupted after period %lld; checkpoint written: shallowbox simulate --resume %s continues\n",
                 summary["periods"].get<long long>(), dir.c_str());
    return 130;
  }
  if (json) {
    nlohmann::json shown = summary;
    shown["run"] = dir.string();
    std::printf("%s\n", shown.dump(2).c_str());
  } else if (!quiet) {
    std::printf("%lld periods, %lld events, %.3g events/s, %lld overlaps: %s\n", summary["periods"].get<long long>(),
                summary["events"].get<long long>(), summary["events_per_second"].get<double>(), outcome.overlaps, dir.c_str());
    // The validation gas: its mean free time beside Enskog's (summary.json has both).
    if (summary.contains("mean_free_time_enskog") && summary["mean_free_time"].is_number()) {
      const double t = summary["mean_free_time"].get<double>(), e = summary["mean_free_time_enskog"].get<double>();
      std::printf("mean free time %.4g sigma sqrt(m_L/kT0), Enskog %.4g: %+.2f %%\n", t, e, 100.0 * (t - e) / e);
    }
  }
  return outcome.overlaps == 0 ? exit_ok : exit_failure;
}

void check_feasible(const Scene& scene) { runs::check_feasible(scene); }

namespace {

struct SimulateArguments {
  SceneArguments scene;
  std::string out, resume, seeds, initial;
  bool force = false, json = false;
  long periods = 0;
};

int run_ensemble(const SimulateArguments& a) {
  if (a.scene.path.empty() || !a.resume.empty()) throw BadInput("--seeds: give SCENE --out DIR (rerun the same command to resume)");
  const auto [first, last] = parse_seed_range(a.seeds, "1:32");
  Scene scene = a.scene.load();
  if (!a.force) check_feasible(scene);
  if (!scene.simulation) scene.simulation = SimulationSettings{};
  if (a.periods > 0) scene.simulation->periods = a.periods;
  const long target = scene.simulation->periods;
  const fs::path dir(a.out);
  const MpiRanks& ranks = mpi_ranks();
  const auto [begin, end] = ranks.block(last - first + 1);
  // A run already there must be of this scene (runs::same_simulated_scene: its seed, length, file
  // cadence and the other tiers' settings aside): refused before anything runs, so that rerunning
  // with another scene into the same DIR cannot mix two scenes in one ensemble.  Every rank
  // checks every seed, so that under mpirun all refuse alike rather than one leaving the rest
  // waiting in the gather below.
  for (long seed = first; seed <= last; ++seed) {
    const runs::RunDirectory run{dir / ("seed_" + std::to_string(seed))};
    if (!fs::exists(run.scene()) || !(fs::exists(run.checkpoint()) || fs::exists(run.summary()))) continue;
    if (!runs::same_simulated_scene(load_scene(run.scene()), scene))
      throw BadInput("--out " + dir.string() + ": " + run.scene().string() +
                     " is another scene than this command's (beyond the seed, length, snapshot/checkpoint cadence and "
                     "the [maps] and [lattice] settings); give another --out, or the scene that made the ensemble");
  }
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
  if (a.json)
    std::printf("%s\n", ensemble.dump(2).c_str());
  else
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
      "Branching: --initial SNAPSHOT.h5 starts from a saved state instead of the random\n"
      "mixture (any run's snapshot, e.g. one edited to test what makes a burst come; the\n"
      "engine is deterministic, so runs from one state differ only if their states do).\n"
      "Ensembles: --seeds FIRST:LAST runs one simulation per seed into DIR/seed_K (a run already\n"
      "complete is kept, one with a checkpoint is resumed: rerun the same command after a kill;\n"
      "a DIR whose runs are of another scene is refused)\n"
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
  cmd->add_option("--initial", a->initial,
                  "Start from this snapshot (a run's snapshots/snapshot_P.h5 or initial_state.h5, taken at a period boundary; not a failure_state.h5) "
                  "instead of the seed's random mixture: the same box and species (by name and mass) and no overlaps; copied "
                  "into DIR as initial_state.h5, named in summary.json; periods count from 0. Not with --resume or --seeds")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", a->json, "Print summary.json (ensemble.json with --seeds) with the run directory on standard output instead of the line");
  cmd->add_flag("--force", a->force, "Run a scene refused as one that would not finish (peak acceleration < g, gap < 0.01 sigma)");
  cmd->callback([&run_command, a] {
    run_command = [a] {
      const bool resuming = !a->resume.empty();
      if (resuming == !a->out.empty()) throw BadInput("give either SCENE --out DIR or --resume DIR");
      if (!a->initial.empty() && (resuming || !a->seeds.empty()))
        throw BadInput("--initial starts one fresh run: not with --resume (a run continues from its checkpoint) or --seeds "
                       "(every seed would start from the same state and run the same)");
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
      return simulate_one(scene, dir, resuming, false, a->json, true, a->initial);
    };
  });
}

}  // namespace shallowbox::cli
