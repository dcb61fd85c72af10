#pragma once
// A run of a periodic_3d scene (the simulator's validation case, bundled as
// models/validation/hard_sphere_gas.toml): the scene's smooth spheres at random sites of a
// simple-cubic lattice with Maxwellian velocities at kT = 1 (seeded), the fully periodic
// event-driven engine, one row of observables per unit of time.  Checkpoints as for the
// shallow box: every run rebuilds its events at every checkpoint interval, so a resumed run
// is bitwise the uninterrupted one.
//
// Units: lengths sigma, masses m_L, times sigma sqrt(m_L/kT0) with kT0 = 1 the initial
// temperature; a "period" of this box kind is one such time unit.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "shallowbox/core/scene.hpp"
#include "shallowbox/edmd/periodic_hard_spheres.hpp"

namespace shallowbox::edmd {

struct GasObservables {
  double temperature = 0;  // kT = 2 E_kin / (3 N) at the end of the interval, kT0
  std::int64_t collisions = 0, events = 0;  // in the interval
};

class GasSimulation {
 public:
  // Throws InputError if the scene is not periodic_3d or its spheres do not fit.
  GasSimulation(const Scene& scene, std::uint64_t seed, std::int64_t checkpoint_every);
  // Resume; throws std::runtime_error naming the file if unreadable or for another scene.
  GasSimulation(const Scene& scene, const std::filesystem::path& checkpoint, std::int64_t checkpoint_every);

  void run_period();  // one more time unit, one more row
  std::int64_t periods() const { return static_cast<std::int64_t>(rows_.size()); }
  const std::vector<GasObservables>& observables() const { return rows_; }
  bool checkpoint_due() const { return periods() % checkpoint_every_ == 0; }
  void write_checkpoint(const std::filesystem::path& path);  // atomically
  std::int64_t events() const { return engine_->events(); }
  std::int64_t collisions() const { return engine_->collisions(); }
  std::int64_t overlaps() { return engine_->overlaps(); }
  // Mean time between collisions of one sphere over the whole run, N t / (2 C), in
  // sigma sqrt(m_L/kT0); Enskog's prediction for a one-species gas of unit mass.
  double mean_free_time() const;
  double enskog_mean_free_time() const;
  PeriodicHardSpheres& engine() { return *engine_; }

 private:
  static GasComposition composition(const Scene& scene);
  Scene scene_;
  std::int64_t checkpoint_every_;
  std::vector<GasObservables> rows_;
  std::optional<PeriodicHardSpheres> engine_;
};

}  // namespace shallowbox::edmd
