#pragma once
// Event-driven dynamics of smooth hard spheres (sigma = 1) in a fully periodic box, no
// gravity, no plates: the validation case of the simulator (issue 4), bundled as the scene
// models/validation/hard_sphere_gas.toml.
//
// Algorithm.  Cell lists (cells >= sigma, at least 3 per side): each cell a count and
// three inline slots in 16 bytes (four cells to a cache line; a cell holds 0.4-0.9 spheres
// at packing fractions 0.2-0.45), further spheres in a spill array sized by the densest
// packing, so no overflow is possible.  Every sphere keeps its position at its own last
// update time (local, delayed updates: an event touches only the spheres it involves) and
// two predictions: its earliest pair collision with the spheres of its 27 neighbour cells,
// and its next cell crossing.  An indexed d-ary heap orders spheres by the earlier of the
// two (one entry per sphere, O(N) memory).  A pair prediction stores the partner's
// collision count; if the partner has collided since, the prediction is stale and the
// pairs are scanned again when it reaches the top (it is a lower bound of the true next
// event, so nothing is missed).  A cell crossing keeps the pair prediction and scans only
// the 9 cells that became neighbours.  Periodic images come from the neighbour cell's
// wrap, never from remainder()/fmod.  The hot loops avoid unpredictable branches (they,
// not the arithmetic, bound the speed; PERFORMANCE.md has the measurements), and the pair
// test runs four candidates at a time (collision_candidates.hpp: AVX2 where the CPU has it,
// bitwise the same results without).  The
// collision law is core's (collide_pair_smooth: no tangential impulse, no spin).
//
// Units: sigma, masses in the caller's unit m, time in whatever the initial velocities
// imply (sigma sqrt(m/kT) for kT = 1).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "shallowbox/core/collision.hpp"
#include "shallowbox/edmd/event_heap.hpp"

namespace shallowbox::edmd {

// Which sphere is of which species, the species' masses and their pair restitutions.
struct GasComposition {
  std::vector<int> species;         // per sphere, 0 .. masses.size()-1
  std::vector<double> masses;       // per species (> 0)
  std::vector<double> restitution;  // species x species, row-major, symmetric, in (0, 1]
};

template <class Heap>
class BasicPeriodicHardSpheres {
 public:
  // One species of unit mass.  Throws InputError when the box is too small
  // (< 3 sigma per side), sizes differ, or two spheres overlap.
  BasicPeriodicHardSpheres(const Eigen::Vector3d& box, std::vector<Vec3> positions, std::vector<Vec3> velocities,
                           double restitution = 1.0);
  BasicPeriodicHardSpheres(const Eigen::Vector3d& box, std::vector<Vec3> positions, std::vector<Vec3> velocities,
                           GasComposition composition, double time = 0.0);

  // Process events up to time t (all spheres are then synchronised to t).
  void run_until(double t);
  // Process events until `n` more pair collisions have happened.
  void run_collisions(std::int64_t n);
  // Synchronise every sphere, re-sort them in cell order (memory locality) and predict
  // every event afresh from the state alone, as a run restored from that state does: a
  // run that calls this at its checkpoints is bitwise equal to one resumed from them.
  // (Between calls the spheres are re-sorted every 16 N + 1000 events, keeping their
  // predictions: the same in a resumed run, which counts from the same call.)
  void rebuild_events();

  // After restoring a state: the counters of the run it came from (and the re-sort
  // schedule they imply).
  void restore_counts(std::int64_t collisions, std::int64_t events) {
    collisions_ = collisions;
    events_ = events;
    next_sort_ = events_ + sort_every_;
  }

  double time() const { return now_; }
  std::int64_t collisions() const { return collisions_; }
  std::int64_t events() const { return events_; }
  std::size_t size() const { return body_.size(); }
  const Eigen::Vector3d& box() const { return box_; }
  const GasComposition& composition() const { return composition_; }

  // State at the current time (synchronises every sphere first); positions in [0, L).
  std::vector<Vec3> positions();
  std::vector<Vec3> velocities() const;
  double kinetic_energy() const;  // sum m v^2 / 2
  Vec3 momentum() const;
  // Pairs closer than 1 - tolerance (O(N) with the cells).
  std::int64_t overlaps(double tolerance = 1e-9);

 private:
  // 64 bytes, one cache line: all a prediction reads of a neighbour, laid out as the pair
  // filter reads it (collision_candidates.hpp: [r, t, v, -] as 8 doubles; checked in setup).
  struct Body {
    Vec3 r;         // position at time t
    double t = 0;   // time of the last update
    Vec3 v;
    std::int16_t c[3] = {0, 0, 0};  // cell coordinates
    std::uint8_t slot = 0;          // place in the cell's array
  };
  struct Prediction {
    double pair_time, cell_time;
    std::int64_t partner_collisions;
    std::int32_t partner;
    std::int8_t axis, direction;  // cell crossing
  };

  void setup(std::vector<Vec3> positions, std::vector<Vec3> velocities);
  // Permutes the spheres (and everything per sphere) into the order of `cell`, ties by the
  // caller's index, and refills the cells; returns the order (new place -> old index).
  std::vector<std::int32_t> into_cell_order(const std::vector<std::int32_t>& cell);
  void resort();
  void synchronise(int i);
  // Earliest collision of i with the spheres of its 27 neighbour cells (Layer = -1) or of
  // the layer of 9 on side `side` (+-1) of axis Layer, improving p's pair prediction.
  template <int Layer>
  void scan_pairs(int i, int side, Prediction& p) const;
  void predict_cell(int i, Prediction& p) const;
  void predict(int i);        // both parts, all 27 cells
  void predict_pairs(int i);  // the pair part alone (the crossing time stands)
  void process_top();
  void insert_in_cell(int i);  // into the cell of body_[i].c
  void remove_from_cell(int i);
  int cell_index(int cx, int cy, int cz) const { return (cz * cells_[1] + cy) * cells_[0] + cx; }
  int cell_of(const Body& b) const { return cell_index(b.c[0], b.c[1], b.c[2]); }
  double mass(int i) const { return composition_.masses[species_[i]]; }

  Eigen::Vector3d box_;
  int cells_[3] = {0, 0, 0};
  double cell_size_[3] = {0, 0, 0};
  int capacity_ = 0;  // spheres a cell can hold
  GasComposition composition_;
  double now_ = 0.0;
  std::int64_t collisions_ = 0, events_ = 0;
  std::vector<Body> body_;  // in cell order since the last re-sort
  std::vector<std::int32_t> id_, species_;  // per body: the caller's index, its species
  std::int64_t sort_every_ = 0, next_sort_ = 0;  // events between re-sorts (resort)
  std::vector<std::int64_t> collision_count_;
  // Cells: a count and the first inline_slots spheres in 16 bytes, four cells to a cache
  // line (a cell holds 0.4-0.9 spheres at packing fractions 0.2-0.45, so a row of three
  // neighbour cells is one or two lines); the rest, up to capacity_, in spill_.
  static constexpr int inline_slots = 3, cell_stride = inline_slots + 1;
  std::vector<std::int32_t> members_;  // per cell: [count, sphere, sphere, sphere]
  int spill_stride_ = 0;               // capacity_ - inline_slots
  std::vector<std::int32_t> spill_;    // per cell: its spheres beyond the inline slots
  std::int32_t& member(int cell, int s) {
    return s < inline_slots ? members_[static_cast<std::size_t>(cell) * cell_stride + 1 + s]
                            : spill_[static_cast<std::size_t>(cell) * spill_stride_ + (s - inline_slots)];
  }
  std::vector<Prediction> prediction_;
  std::vector<double> event_time_;  // min(pair_time, cell_time): the heap's keys
  Heap heap_;
};

// Arity 8 by measurement (PERFORMANCE.md, "Event queue"): with the keys in the nodes,
// eight children are two cache lines per level and half the levels of a binary heap; as
// fast as 4 up to 10^4 spheres, 15-25 % faster at 10^5.
using PeriodicHardSpheres = BasicPeriodicHardSpheres<BasicEventHeap<8>>;

// A gas at packing fraction phi: N spheres on a simple-cubic lattice filling a cube,
// Maxwellian velocities (seeded), zero total momentum, kT = 1 exactly.
struct GasState {
  Eigen::Vector3d box;
  std::vector<Vec3> positions, velocities;
};
GasState lattice_gas(int n_per_side, double packing_fraction, std::uint64_t seed);

// `count` spheres of the given masses (per sphere) at random sites of the smallest simple-
// cubic lattice that holds them in `box`, Maxwellian velocities at kT = 1 (seeded), zero
// total momentum.  Throws InputError if the lattice pitch would be below sigma.
GasState random_gas(const Eigen::Vector3d& box, const std::vector<double>& masses, std::uint64_t seed);

// Enskog collision frequency per particle, 4 n sigma^2 g(sigma) sqrt(pi kT/m), with the
// Carnahan-Starling contact value g(sigma) = (1 - phi/2)/(1 - phi)^3 (kT = m = sigma = 1).
double enskog_collision_frequency(double packing_fraction);

}  // namespace shallowbox::edmd
