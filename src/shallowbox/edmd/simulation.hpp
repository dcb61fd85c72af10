#pragma once
// A run of the whole vibrated box: the scene's grains placed at random (seeded), the
// event-driven engine for the scene's drive, and one row of observables per period
// (physics.md, "Observables").  Checkpoints at period boundaries hold the engine's whole
// state (EngineState), so writing one changes nothing and a run resumed from one continues
// bitwise as the uninterrupted run would, whatever the checkpoint cadence.
//
// Units: energies per grain in m_L (sigma omega)^2, lengths sigma, impulses
// m_L sigma omega per period, periods T.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "shallowbox/core/scene.hpp"
#include "shallowbox/edmd/shallow_box.hpp"

namespace shallowbox::edmd {

// One period's observables.  Energies: mean per grain of the species, averaged over the
// period exactly (time integrals of the free flights); delta, sigma_Hz and the heavy cluster
// (heavy_cluster.hpp) at the instant the box is lowest (phase 3 pi/2); impulses: summed
// vertical plate impulse on the species' grains.
struct PeriodObservables {
  double E_Hh = 0, E_Hv = 0, E_Lh = 0, E_Lv = 0, E_rot = 0;
  double delta = 0, sigma_Hz = 0;
  double impulse_H = 0, impulse_L = 0;
  std::int64_t pair_collisions = 0, plate_collisions = 0, wall_collisions = 0, collapse_rule_uses = 0;
  std::int64_t cluster_size = 0, cluster_light_inside = 0;
  double cluster_area_fraction = 0, cluster_offset = 0;
};

// A checkpoint that cannot be resumed from (unreadable, corrupt, another run's).
struct CheckpointError : InputError {
  using InputError::InputError;
};

struct SimulationOptions {
  std::int64_t checkpoint_every = 100;  // periods
  // Run the general engine variant (rough grains, bowl possible) even for a smooth or flat
  // scene; the result is the same physics, only slower (for benchmarks and cross-checks).
  bool general_engine = false;
};

class Simulation {
 public:
  // The scene's heavy and light species (Scene::heavy_species, light_species: by role, not
  // name) give the H and L observables (another species contributes only to counts and E_rot).  Throws InputError if the
  // grains cannot be placed.
  Simulation(const Scene& scene, std::uint64_t seed, const SimulationOptions& options = {});
  // Start from given grains instead (a snapshot's, taken at a period boundary: the drive's phase
  // 0 and the plates where they are at t = 0), e.g. to branch runs off one state of another run;
  // `seed` is only recorded (the engine draws no random numbers).  Throws InputError if a grain's
  // species is not the scene's, the counts per species differ from the scene's, or grains
  // overlap each other, a plate or a side wall (`what` names the grains' origin in the message).
  Simulation(const Scene& scene, std::vector<Grain> grains, std::uint64_t seed, const std::string& what,
             const SimulationOptions& options = {});
  // Resume from a checkpoint written by write_checkpoint.  Throws CheckpointError naming the
  // file and the reason if it is unreadable, corrupt (CRC-32), truncated, or was written for
  // another scene (the first differing line of the resolved physics) or another grain count.
  // seed() is then the seed of the run that wrote it.
  Simulation(const Scene& scene, const std::filesystem::path& checkpoint, const SimulationOptions& options = {});

  void run_period();  // one more period, one more row
  std::int64_t periods() const { return static_cast<std::int64_t>(rows_.size()); }
  const std::vector<PeriodObservables>& observables() const { return rows_; }
  bool checkpoint_due() const { return periods() % options_.checkpoint_every == 0; }
  std::uint64_t seed() const { return seed_; }
  void write_checkpoint(const std::filesystem::path& path);  // atomically; at a checkpoint period
  std::int64_t events() const;
  std::int64_t overlaps();
  const std::vector<Grain>& grains();

  // The drive, rough or smooth grains, bowl or flat bottom: each scene gets the variant
  // that does only what it declares.
  using Engine = std::variant<ShallowBox<SineDrive, true, true>, ShallowBox<SineDrive, true, false>,
                              ShallowBox<SineDrive, false, true>, ShallowBox<SineDrive, false, false>,
                              ShallowBox<BiparabolicDrive, true, true>, ShallowBox<BiparabolicDrive, true, false>,
                              ShallowBox<BiparabolicDrive, false, true>, ShallowBox<BiparabolicDrive, false, false>>;
  // Which engine variant runs this simulation, e.g. "biparabolic, rough, bowl".
  std::string engine_variant() const;

 private:
  static Engine make_engine(const Scene& scene, std::vector<Grain> grains, bool general);
  void attach();
  Scene scene_;
  SimulationOptions options_;
  std::uint64_t seed_ = 0;
  int heavy_ = -1, light_ = -1;
  std::vector<PeriodObservables> rows_;
  std::vector<int> species_of_;  // grain -> species (never changes)
  std::vector<std::uint8_t> role_;  // grain -> 1 heavy, 2 light, 0 other (heavy_cluster.hpp)
  std::vector<Eigen::Vector3d> positions_;  // scratch for the cluster diagnostics
  double impulse_H_ = 0, impulse_L_ = 0;  // this period so far
  std::optional<Engine> engine_;
};

// One grain of `species` alone at the centre of the scene's box (where a bowl is flat),
// dropped from mid-gap at rest: its exact period-averaged vertical energy over `average`
// periods after `transient` (m_L (sigma omega)^2).  The simulator's rung of the ladder.
double lone_grain_vertical_energy(const Scene& scene, int species, int transient, int average);
// The same run, also keeping the grain's state at the period start after `transient` (where a
// prepared cluster starts its grains: cluster_probe.hpp).
struct LoneGrain {
  Grain state;                 // after `transient` periods
  double vertical_energy = 0;  // over the `average` periods after it
};
LoneGrain lone_grain_on_fixed_point(const Scene& scene, int species, int transient, int average);

// Random mixing: grains on a jittered square lattice of pitch >= 1.01 sigma in the
// horizontal plane, at random heights between the plates, species shuffled, velocities
// random (|v| ~ 0.1 sigma omega), no spin.  Throws InputError if they do not fit.
std::vector<Grain> random_mixture(const Scene& scene, std::uint64_t seed);

}  // namespace shallowbox::edmd
