#pragma once
// A run directory, the one format every command that writes or reads a simulator run shares
// (simulate, sweep, analyze, picture, calibrate, validate, ladder):
//   scene.toml                 the resolved scene (core's to_toml)
//   observables.h5             one row per period (per time unit for a gas run), one 1-D dataset
//                              per column with "units" and "meaning" attributes (observables_columns)
//   checkpoint.bin             the engine's whole state, and checkpoint.previous.bin before it
//   snapshots/snapshot_NNNNNNNN.{h5,xyz}   the grains every snapshot_every periods
//   failure_state.{h5,xyz}     the state an engine inconsistency stopped in
//   initial_state.h5           the snapshot a run started from (simulate --initial), copied
//   summary.json               written at the end of every invocation
//   .lock                      held while a process writes (directory_lock.hpp)
// Every file is written to a temporary and renamed: a directory never holds half a file.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "shallowbox/analysis/run_statistics.hpp"
#include "shallowbox/core/scene.hpp"
#include "shallowbox/edmd/gas_simulation.hpp"
#include "shallowbox/edmd/simulation.hpp"
#include "shallowbox/lattice/chain_reaction.hpp"
#include "shallowbox/runs/run_files.hpp"

namespace shallowbox::runs {

// The paths of a run directory's files.
struct RunDirectory {
  std::filesystem::path dir;
  std::filesystem::path scene() const { return dir / "scene.toml"; }
  std::filesystem::path observables() const { return dir / "observables.h5"; }
  std::filesystem::path summary() const { return dir / "summary.json"; }
  std::filesystem::path checkpoint() const { return dir / "checkpoint.bin"; }
  std::filesystem::path previous_checkpoint() const { return dir / "checkpoint.previous.bin"; }
  std::filesystem::path snapshots() const { return dir / "snapshots"; }
  std::filesystem::path trajectory() const { return dir / "trajectory.xyz"; }
  std::filesystem::path initial_state() const { return dir / "initial_state.h5"; }
  // True when scene.toml and observables.h5 are there: a run to read.
  bool readable() const;
};

// An ensemble directory (simulate --seeds FIRST:LAST): ensemble.json and DIR/seed_K.
bool is_ensemble(const std::filesystem::path& dir);
struct EnsembleRuns {
  std::vector<long> seeds;
  std::vector<std::filesystem::path> dirs;  // DIR/seed_K, in seed order
};
// Its runs.  InputError when ensemble.json holds no "seeds": [first, last] or a seed's run has
// no observables.h5 (naming them: rerun the same simulate --seeds command to complete it).
EnsembleRuns ensemble_runs(const std::filesystem::path& dir);

// Whether two runs' scenes are one scene as far as an ensemble goes: equal in what the simulator
// simulates and what analyze reads ([analysis]), whatever their description, [maps] and
// [lattice] (the other tiers' settings), seed, length and snapshot/checkpoint cadence.
bool same_simulated_scene(Scene a, Scene b);

// The observables' table, one column per quantity with its units and meaning: a shallow box's
// per-period rows, a gas's per-time-unit rows.
std::vector<Column> observables_columns(const std::vector<edmd::PeriodObservables>& rows);
std::vector<Column> observables_columns(const std::vector<edmd::GasObservables>& rows);
// Writes observables.h5 (the time unit as a file attribute).
void write_observables(const RunDirectory& run, const Scene& scene, const std::vector<edmd::PeriodObservables>& rows);
void write_observables(const RunDirectory& run, const Scene& scene, const std::vector<edmd::GasObservables>& rows);
// A lattice-model run (`shallowbox lattice`): the same E_Hh, E_Hv, delta, sigma_Hz columns as a
// simulator run, so that the same analysis reads both, and the lattice's own state.
std::vector<Column> observables_columns(const std::vector<lattice::LatticeObservables>& rows);
void write_observables(const RunDirectory& run, const std::vector<lattice::LatticeObservables>& rows);

// The grains now, with the scene's species names, roles, masses and box.
Snapshot snapshot(const Scene& scene, edmd::Simulation& sim);
Snapshot snapshot(const Scene& scene, edmd::GasSimulation& sim);
// A shallow-box snapshot's grains as the scene's (an initial state for edmd::Simulation): its
// species matched to the scene's by name, with the same masses, the same box (L_x, L_y, L_z and
// side boundaries) and drive time unit.  InputError naming `file` and what differs.
std::vector<edmd::Grain> grains_from_snapshot(const Scene& scene, const Snapshot& s, const std::string& file);
// "snapshot_00001000": the file stem of the snapshot at a period.
std::string snapshot_stem(std::int64_t period);
// DIR/STEM.h5 and DIR/STEM.xyz (DIR created).
void write_snapshot_files(const std::filesystem::path& dir, const std::string& stem, const Snapshot& s);
// DIR/trajectory.xyz: every snapshot's extended-XYZ frame (snapshots/snapshot_*.xyz) in the
// order of their periods, one multi-frame file OVITO opens as an animation.  Rewritten whole
// (atomically) from the snapshots, so a resumed run's trajectory is the uninterrupted one's.
void write_trajectory(const RunDirectory& run);

// The series after the first `skip` periods: from a run directory's observables.h5 (E_Lh and
// the cluster columns when the run has them: a lattice run has neither), or from a run's rows.
// InputError if skip leaves < 16 periods, or a column is damaged or of another length.
analysis::RunSeries read_series(const RunDirectory& run, long skip);
// The start-up (mixing) transient a command leaves out of a run of `periods` unless told
// otherwise (--skip): 1000 periods, or a tenth of a run shorter than 10 000.  Every command that
// reads a run's bursts uses it (analyze, calibrate, validate, ladder).
inline long default_skip(long periods) { return periods >= 10000 ? 1000 : periods / 10; }
analysis::RunSeries series(const std::vector<edmd::PeriodObservables>& rows, long skip);

// summary.json as written at the end of the last invocation; an empty object when there is
// none (a run killed before its end) or when it does not parse.
nlohmann::json read_summary(const RunDirectory& run);

}  // namespace shallowbox::runs
