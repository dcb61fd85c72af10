#pragma once
// Event-driven dynamics of smooth hard spheres (sigma = 1) in a fully periodic box, no
// gravity: the simulator's engine core and its validation case (issue 4; plates, walls,
// gravity, friction and the scene front end are still to come).
//
// Algorithm.  Cell lists (cells >= sigma, at least 3 per side); every particle keeps its
// position at its own last update time (local, delayed updates: an event touches only the
// particles it involves) and one predicted event, the earliest of its pair collisions with
// the particles of its 27 neighbour cells and its next cell crossing.  An indexed binary
// heap orders particles by event time (one entry per particle, so memory stays O(N)).
// A pair event stores the partner's collision count at prediction; if the partner collided
// since, the event is stale and is re-predicted when it reaches the top.  Periodic images
// come from the neighbour cell's wrap, never from remainder()/fmod.  The collision law is
// core's (collide_pair, smooth: no tangential impulse).
//
// Units: sigma, particle mass m (all equal), time in whatever the initial velocities
// imply (sigma sqrt(m/kT) for kT = 1).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "shallowbox/core/collision.hpp"
#include "shallowbox/edmd/event_heap.hpp"

namespace shallowbox::edmd {

class PeriodicHardSpheres {
 public:
  // Throws std::invalid_argument when the box is too small (< 3 sigma per side), sizes
  // differ, or two spheres overlap.
  PeriodicHardSpheres(const Eigen::Vector3d& box, std::vector<Vec3> positions, std::vector<Vec3> velocities,
                      double restitution = 1.0);

  // Process events up to time t (all particles are then synchronised to t).
  void run_until(double t);
  // Process events until `n` more pair collisions have happened.
  void run_collisions(std::int64_t n);

  double time() const { return now_; }
  std::int64_t collisions() const { return collisions_; }
  std::int64_t events() const { return events_; }
  std::size_t size() const { return position_.size(); }

  // State at the current time (synchronises every particle first).
  const std::vector<Vec3>& positions();
  const std::vector<Vec3>& velocities() const { return velocity_; }
  double kinetic_energy() const;  // sum m v^2 / 2 with m = 1
  Vec3 momentum() const;
  // Pairs closer than 1 - tolerance (O(N) with the cells).
  std::int64_t overlaps(double tolerance = 1e-9);

 private:
  enum class EventType : std::uint8_t { none, pair, cell };
  struct Event {
    double time = 0.0;
    std::int32_t partner = -1;            // pair: the other particle; cell: the axis
    std::int32_t direction = 0;           // cell: +1 or -1
    std::int64_t partner_collisions = 0;  // pair: partner's count at prediction
    EventType type = EventType::none;
  };

  // Calls f(k, image_shift) for every particle k != i in i's 27 neighbour cells; the
  // image of k nearest to i is at position(k) + image_shift.
  template <class F>
  void for_each_neighbour(int i, F&& f) const;
  void synchronise(int i);
  void predict(int i);
  void process_top();
  int cell_of(const Vec3& r) const;
  void insert_in_cell(int i, int cell);
  void remove_from_cell(int i);

  Eigen::Vector3d box_;
  Eigen::Vector3i cells_;
  Eigen::Vector3d cell_size_;
  ContactCoefficients law_;
  double now_ = 0.0;
  std::int64_t collisions_ = 0, events_ = 0;
  std::vector<Vec3> position_, velocity_;
  std::vector<double> updated_;  // time each position refers to
  std::vector<std::int64_t> collision_count_;
  std::vector<int> cell_, next_, prev_, head_;
  std::vector<Event> event_;
  std::vector<double> event_time_;  // event_[i].time, the heap's keys
  EventHeap heap_;
};

// A gas at packing fraction phi: N spheres on a simple-cubic lattice filling a cube,
// Maxwellian velocities (seeded), zero total momentum, kT = 1 exactly.
struct GasState {
  Eigen::Vector3d box;
  std::vector<Vec3> positions, velocities;
};
GasState lattice_gas(int n_per_side, double packing_fraction, std::uint64_t seed);

// Enskog collision frequency per particle, 4 n sigma^2 g(sigma) sqrt(pi kT/m), with the
// Carnahan-Starling contact value g(sigma) = (1 - phi/2)/(1 - phi)^3 (kT = m = sigma = 1).
double enskog_collision_frequency(double packing_fraction);

}  // namespace shallowbox::edmd
