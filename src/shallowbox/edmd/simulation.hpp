#pragma once
// A run of the whole vibrated box: the scene's grains placed at random (seeded), the
// event-driven engine for the scene's drive, and one row of observables per period
// (physics.md, "Observables").  Checkpoints at period boundaries; a run resumed from one
// continues bitwise as the uninterrupted run would, because every run re-predicts all
// events at every checkpoint period whether or not it writes the file.
//
// Units: energies per grain in m_L (sigma omega)^2, lengths sigma, impulses
// m_L sigma omega per period, periods T.

#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "shallowbox/core/scene.hpp"
#include "shallowbox/edmd/shallow_box.hpp"

namespace shallowbox::edmd {

// One period's observables.  Energies: mean per grain of the species, averaged over the
// period exactly (time integrals of the free flights); delta and sigma_Hz at the instant the box is
// lowest (phase 3 pi/2); impulses: summed vertical plate impulse on the species' grains.
struct PeriodObservables {
  double E_Hh = 0, E_Hv = 0, E_Lh = 0, E_Lv = 0, E_rot = 0;
  double delta = 0, sigma_Hz = 0;
  double impulse_H = 0, impulse_L = 0;
  std::int64_t pair_collisions = 0, plate_collisions = 0, wall_collisions = 0, collapse_rule_uses = 0;
};

struct SimulationOptions {
  std::int64_t checkpoint_every = 100;  // periods
  // Run the general engine variant (rough grains, bowl possible) even for a smooth or flat
  // scene; the result is the same physics, only slower (for benchmarks and cross-checks).
  bool general_engine = false;
};

class Simulation {
 public:
  // The scene's species named "heavy" and "light" give the H and L observables (another
  // species contributes only to counts and E_rot).  Throws std::invalid_argument if the
  // grains cannot be placed.
  Simulation(const Scene& scene, std::uint64_t seed, const SimulationOptions& options = {});
  // Resume from a checkpoint written by write_checkpoint (same scene); throws
  // std::runtime_error naming the file if it is unreadable or for another scene.
  Simulation(const Scene& scene, const std::filesystem::path& checkpoint, const SimulationOptions& options = {});

  void run_period();  // one more period, one more row
  std::int64_t periods() const { return static_cast<std::int64_t>(rows_.size()); }
  const std::vector<PeriodObservables>& observables() const { return rows_; }
  bool checkpoint_due() const { return periods() % options_.checkpoint_every == 0; }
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
  int heavy_ = -1, light_ = -1;
  std::vector<PeriodObservables> rows_;
  std::vector<int> species_of_;  // grain -> species (never changes)
  double impulse_H_ = 0, impulse_L_ = 0;  // this period so far
  std::optional<Engine> engine_;
};

// One grain of `species` alone at the centre of the scene's box (where a bowl is flat),
// dropped from mid-gap at rest: its exact period-averaged vertical energy over `average`
// periods after `transient` (m_L (sigma omega)^2).  The simulator's rung of the ladder.
double lone_grain_vertical_energy(const Scene& scene, int species, int transient, int average);

// Random mixing: grains on a jittered square lattice of pitch >= 1.01 sigma in the
// horizontal plane, at random heights between the plates, species shuffled, velocities
// random (|v| ~ 0.1 sigma omega), no spin.  Throws std::invalid_argument if they do not fit.
std::vector<Grain> random_mixture(const Scene& scene, std::uint64_t seed);

}  // namespace shallowbox::edmd
