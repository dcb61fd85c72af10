#pragma once
// Event-driven simulation of grains in the vibrated shallow box (physics.md): flat bottom
// and lid moving as Z(t), gravity, rough spheres (core's collision law with spin), several
// species, periodic sides or hard side walls moving with the box, flat or bowl bottom.
// Templated on the drive type so a biparabolic scene does no iterative root finding and a
// sine scene no piece bookkeeping, and on whether grains are rough (spin) and the bottom
// may be a bowl, so a frictionless or flat scene pays nothing for those.  The scene's inelastic-collapse rule (physics.md) makes a
// collision elastic and smooth (alpha = 1, no tangential impulse) when either grain collided
// less than t_c ago (TC model) or the normal approach is slower than the cutoff; each use is
// counted.  Time is kept as whole periods plus a local time in [0, 2 pi): every period all
// stored times shift back by 2 pi (the drive is periodic), so a run of 10^7 periods keeps
// its phases as exact as in period 1.  Simulation (simulation.hpp) runs a scene on it and
// records the observables.
//
// Events per grain: pair collision (neighbours in the 9 surrounding cells of the xy cell
// grid: a box under 2 sigma high holds one layer of cells), xy cell crossing (linear: all
// grains feel the same gravity, which only acts along z), plate contact (core's
// first_plate_contact, searched `horizon` ahead; a grain with none is re-predicted then;
// the bowl's contact surface is core's BowlShape, its normal the surface normal), side-wall
// contact (walls are vertical and move vertically, so the contact time is linear).
// Pair motion is relative-linear under common gravity, so the drive never enters it.
//
// Units: sigma, m_L, 1/omega.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "shallowbox/core/contact_time.hpp"
#include "shallowbox/core/scene.hpp"
#include "shallowbox/edmd/event_heap.hpp"

namespace shallowbox::edmd {

struct Grain {
  Vec3 position = Vec3::Zero();  // z: centre height, lab frame (the bottom surface is at Z(t))
  Vec3 velocity = Vec3::Zero();
  Vec3 spin = Vec3::Zero();
  int species = 0;
};

struct PlateImpactRecord {
  int grain = 0;
  bool lid = false;
  std::int64_t period = 0;   // whole periods before the impact
  double local_time = 0.0;   // in [0, 2 pi): the impact phase, exact however long the run
  double velocity_after = 0.0;  // lab vertical velocity just after
  double impulse_z = 0.0;       // vertical impulse the plate gave the grain, m_L sigma omega
  double time() const { return static_cast<double>(period) * drive_period + local_time; }  // rounded for long runs
};

// One grain's predicted next event (the engine's bookkeeping, kept in checkpoints).
enum class PredictedEventType : std::uint8_t { none, pair, cell, bottom, lid, side_wall };
struct PredictedEvent {
  std::int32_t partner = -1;  // pair: the other grain; cell, side wall: axis (0 or 1)
  std::int32_t direction = 0;
  std::int64_t partner_collisions = 0;  // pair: the partner's collision count when predicted
  PredictedEventType type = PredictedEventType::none;
};

// The engine's whole state at a period boundary, for checkpoints: the grains and every
// piece of event bookkeeping (predictions, their heap, cell lists, collision counts), so
// that `restore` continues exactly where the original engine was, with nothing
// re-predicted.  Writing a checkpoint therefore never changes a trajectory, and a resumed
// run is bitwise the uninterrupted one whatever the checkpoint cadence.
struct EngineState {
  std::int64_t periods = 0;
  std::vector<Grain> grains;           // synchronised to the period start
  std::vector<double> last_collision;  // local times (TC rule)
  std::int64_t pair_collisions = 0, plate_collisions = 0, wall_collisions = 0, events = 0, collapse_rule_uses = 0;
  std::vector<std::int64_t> collision_count;   // per grain (stale pair predictions)
  std::vector<std::int32_t> cell, next, prev;  // per grain: cell and its neighbours in the cell's list
  std::vector<std::int32_t> head;              // per cell: first grain of its list
  std::vector<PredictedEvent> event;           // per grain
  std::vector<double> event_time;              // per grain, local time
  std::vector<EventHeap::Node> heap;           // the heap's nodes in heap order
  double last_instant = -1.0;
  std::int64_t events_at_instant = 0;
};

// Time integrals of the kinetic energy of one species' grains, summed over its grains, since
// the last reset: exact (free flight is a parabola), m_L (sigma omega)^2 / omega.
struct EnergyIntegrals {
  double horizontal = 0, vertical = 0, rotational = 0;
};

struct ShallowBoxOptions {
  double horizon = 2.0 * drive_period;  // plate contacts are searched this far ahead
  ContactOptions contact;
  std::int64_t max_events_at_one_instant = 100000;  // more is an inelastic collapse: stop
};

// True when no contact of the scene has friction (mu_s = 0 for every species and pair):
// such a scene can run on the smooth engine variant (no spin work).
bool scene_is_smooth(const Scene& scene);

// Rough: friction and spin (core's full law) or the smooth limit only.  Bowl: the bowl
// bottom is possible, or the scene is known flat.  The general variant <Drive, true, true>
// runs any shallow scene; the others refuse a scene they cannot run (InputError)
// and cost nothing for what they leave out (PERFORMANCE.md measures the difference).
template <class Drive, bool Rough = true, bool Bowl = true>
class ShallowBox {
 public:
  // Throws InputError for grains outside the box or overlapping, or an unknown
  // species index.
  ShallowBox(const Scene& scene, std::vector<Grain> grains, const ShallowBoxOptions& options = {});

  // Process events up to time t (since the start), then synchronise every grain to t.
  // Throws std::runtime_error if the event sequence stalls (inelastic collapse).
  void run_until(double t);
  void run_periods(std::int64_t n);  // to the start of period periods() + n
  // Within the current period: process events up to local time t in [local_time(), 2 pi).
  void run_to_local_time(double t);

  // Time since the start: whole periods plus the local time, 1/omega.
  double time() const { return static_cast<double>(periods_) * drive_period + now_; }
  std::int64_t periods() const { return periods_; }  // whole periods elapsed
  double local_time() const { return now_; }          // in [0, 2 pi)
  std::int64_t collapse_rule_uses() const { return collapse_rule_uses_; }
  std::int64_t pair_collisions() const { return pair_collisions_; }
  std::int64_t plate_collisions() const { return plate_collisions_; }
  std::int64_t wall_collisions() const { return wall_collisions_; }
  std::int64_t events() const { return events_; }
  const std::vector<Grain>& grains();  // synchronised to time()
  // Pairs of grains closer than sigma, plus grains reaching into a plate or a side wall, each
  // by more than `tolerance` sigma (relative).
  std::int64_t overlaps(double tolerance = 1e-9);
  // Exact time integrals of the kinetic energies per species since the last reset, up to
  // each grain's last update: call grains() first to bring them all to time().
  const std::vector<EnergyIntegrals>& energy_integrals() const { return energy_integral_; }
  void reset_energy_integrals() { energy_integral_.assign(energy_integral_.size(), {}); }
  // Called after every plate impact.
  std::function<void(const PlateImpactRecord&)> on_plate_impact;

  // The engine's whole state at a period boundary, for checkpoints (EngineState).
  using State = EngineState;
  State state();  // requires local_time() == 0 (a period boundary)
  // Continue from a state of an engine of the same scene; Throws InputError if
  // it does not fit this engine (grain or cell counts, indices, overlaps).
  void restore(const State& s);

 private:
  using EventType = PredictedEventType;
  using Event = PredictedEvent;
  void next_period();  // shift every stored time back by one period
  // The law for a collision of grains i and k (k < 0: a wall), after the collapse rule.
  ContactCoefficients law_for(const ContactCoefficients& law, int i, int k, double approach_speed);
  Vec3 position_at(int i, double t) const;
  Vec3 velocity_at(int i, double t) const;
  void synchronise(int i);
  // Debug builds (SHALLOWBOX_CHECKS), after every event: throws std::runtime_error naming
  // the pair if grain i overlaps a neighbour.
  void check_no_overlap(int i) const;
  // A side wall or plate (normal into the grain) hits grain i; returns the impulse on it.  A
  // plate sends it back at least at the scene's plate_floor_velocity.
  Vec3 collide_with_plate_or_wall(int i, const Vec3& normal, bool plate);
  void predict(int i);
  void process_top();
  template <class F>
  void for_each_neighbour(int i, F&& f) const;
  int cell_of(const Vec3& r) const;
  void insert_in_cell(int i, int cell);
  void remove_from_cell(int i);

  Drive drive_;
  double gravity_, height_, length_x_, length_y_;
  bool periodic_;
  std::optional<BowlShape> bowl_;
  int cells_x_, cells_y_;
  double cell_x_, cell_y_;
  ShallowBoxOptions options_;
  std::vector<double> mass_;
  std::vector<ContactCoefficients> wall_law_, pair_law_;  // pair_law_[s * n_species + t]
  int n_species_;
  std::vector<Grain> grain_;
  std::vector<double> updated_;
  std::vector<std::int64_t> collision_count_;
  std::vector<double> last_collision_;  // local time of each grain's last collision
  std::vector<EnergyIntegrals> energy_integral_;  // per species
  CollapseSettings collapse_;
  std::int64_t periods_ = 0, collapse_rule_uses_ = 0;
  std::vector<int> cell_, next_, prev_, head_;
  std::vector<Event> event_;
  std::vector<double> event_time_;
  EventHeap heap_;
  double now_ = 0.0;
  double last_instant_ = -1.0;
  std::int64_t events_at_instant_ = 0;
  std::int64_t pair_collisions_ = 0, plate_collisions_ = 0, wall_collisions_ = 0, events_ = 0;
};

extern template class ShallowBox<SineDrive, true, true>;
extern template class ShallowBox<SineDrive, true, false>;
extern template class ShallowBox<SineDrive, false, true>;
extern template class ShallowBox<SineDrive, false, false>;
extern template class ShallowBox<BiparabolicDrive, true, true>;
extern template class ShallowBox<BiparabolicDrive, true, false>;
extern template class ShallowBox<BiparabolicDrive, false, true>;
extern template class ShallowBox<BiparabolicDrive, false, false>;

}  // namespace shallowbox::edmd
