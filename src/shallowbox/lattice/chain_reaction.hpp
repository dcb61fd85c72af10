#pragma once
// The lattice chain-reaction model of energy bursts in a heavy-grain cluster (issue 6;
// equations and assumptions in docs/lattice.md).
//
// A triangular lattice (spacing sigma) holds the cluster: the `sites` sites nearest its
// centre are heavy grains, light-grain impurities or holes.  A heavy grain is quiescent (on
// the vertical fixed point) or excited (its vertical energy turned horizontal); each site
// has a compaction c in [0, 1].  One step is one drive period T:
//   1. triggers: a quiescent heavy grain on the cluster edge is excited with probability
//      edge_trigger, one next to k impurities with 1 - (1 - impurity_trigger)^k; times
//      (1 - trigger_gating + trigger_gating s(c_k)), s the compaction gate of step 2;
//   2. fronts: every grain excited at the last step (once: a front passes, it does not
//      linger) excites each quiescent heavy neighbour
//      j with probability  propagation * (1 - impurity_damping)^(impurities next to j) /
//      (1 + exp(-(c_j - compaction_threshold) / compaction_width));  impurities and holes
//      pass nothing on;
//   3. a newly excited grain expands its site: c -> (1 - expansion) c;
//   4. an excited grain relaxes back to the fixed point with probability relaxation_rate
//      per period (checked from the step after its excitation);
//   5. every non-excited site recompresses: c -> c + recompression_rate (1 - c), then the
//      bowl gathers it: c -> min(1, c exp(2 gathering_rate)) (the cluster's radius shrinks
//      as exp(-gathering_rate t), its area fraction grows as the square of that).
// Observables per step, named as the simulator's: E_Hh = excited fraction x
// excitation_energy + quiescent_energy, E_Hv = quiescent fraction x excitation_energy,
// delta = delta_0 / sqrt(mean heavy compaction), sigma_Hz = excited fraction x
// (L_z - sigma)/2.
//
// Units: periods T, energies m_L (sigma omega)^2, lengths sigma.

#include <cstdint>
#include <string>
#include <vector>

#include "shallowbox/core/scene.hpp"

namespace shallowbox::lattice {

// The scene's [lattice] keys have their defaults in core (LatticeSettings: one set, taken here);
// what a scene derives (sites, relaxation, gathering, the energies, the gap) defaults to the
// bundled S2 scene's values, for a model run without a scene.
struct ChainReactionParameters {
  long sites = 170;
  double impurity_fraction = LatticeSettings{}.impurity_fraction, hole_fraction = LatticeSettings{}.hole_fraction;
  double edge_trigger = LatticeSettings{}.edge_trigger, impurity_trigger = LatticeSettings{}.impurity_trigger;  // per period
  double propagation = LatticeSettings{}.propagation, compaction_threshold = LatticeSettings{}.compaction_threshold;
  double compaction_width = LatticeSettings{}.compaction_width, impurity_damping = LatticeSettings{}.impurity_damping;
  // 0: triggers act whatever the compaction; 1: a trigger is gated like a front (a loose
  // grain has room and is not kicked off its fixed point).  Probability x (1 - g + g s(c)).
  double trigger_gating = LatticeSettings{}.trigger_gating;
  double expansion = LatticeSettings{}.expansion, recompression_rate = LatticeSettings{}.recompression_rate;  // per period
  double relaxation_rate = 0.06;  // per period
  double gathering_rate = 0.0;  // per period: the bowl's inward drift K, dr/dt = -K r
  double excitation_energy = 0.32;  // horizontal energy of an excited grain, m_L (sigma omega)^2
  double quiescent_energy = 1e-5;   // E_Hh of a locked cluster (sets the burst baseline)
  double gap = 0.78;                // L_z - sigma, for the sigma_Hz proxy
  // Dephasing (docs/lattice.md, "Dephasing"): with front_noise > 0 a front passes only to the
  // extent the cluster is out of phase, times 1 - 1/sqrt(1 + 2V), V = front_noise x
  // (trapped light grains + gas_exposure + excited_weight x excited heavy grains) / heavy
  // grains: the phase variance the light grains' kicks (trapped ones, and gas_exposure light
  // grains' worth from the gas at the edge) and the excited grains' (excited_weight light
  // grains' worth each) leave on a heavy grain, in units of the variance a front needs.  A site
  // excited by a burst holds a trapped light grain afterwards with probability trap_intake
  // (whether it held one before or not: the expanded site exchanges light grains with the gas);
  // a compact site (gate > 1/2) lets its own go with probability trap_release per period (a
  // closing cluster expels them).  front_noise 0 (default): fronts do not see the phase.
  double front_noise = 0.0, gas_exposure = 0.0, excited_weight = 0.0;
  double trap_intake = 0.0, trap_release = 0.0;
  // true: only interior sites let their trapped light grain go; an edge site, in exchange with
  // the gas, keeps what the last burst left (so a closed cluster keeps ~ trap_intake x its edge
  // sites).  false: every compact site releases.
  bool edge_keeps_trapped = false;
  // The readiness gate (docs/lattice.md, "Readiness gate"): with a table, every trigger's
  // probability is multiplied by G(N_t), the cluster probe's burst share with N_t trapped light
  // grains (the trapped count above), linear between (0, 0) and the table's points
  // (readiness_trapped increasing, readiness_share in [0, 1]) and the last share beyond them.
  std::vector<double> readiness_trapped, readiness_share;
  // With readiness_hazard (one per readiness_trapped, per period): a compact cluster is also
  // excited at one random heavy site with probability h(N_t) per period, interpolated as G is:
  // the closed cluster's own bursts, which the probe measures.
  std::vector<double> readiness_hazard;
  // The closing gate (docs/lattice.md, "Closing gate"): with closing_ready > 0 every trigger is
  // also multiplied by G(psi), the simulator's attempt growth at the cluster's area fraction psi,
  // linear in the table (growth_area_fraction increasing, growth_share), held beyond its ends.
  // psi = closing_ready + closing_amplitude ln(1 + tau / closing_time), tau the periods since the
  // cluster last became compact (mean compaction above compaction_threshold): the probe's area
  // fraction when the cluster is ready again after a burst, then its slow closing.
  double closing_ready = LatticeSettings{}.closing_ready, closing_amplitude = LatticeSettings{}.closing_amplitude,
         closing_time = LatticeSettings{}.closing_time;
  std::vector<double> growth_area_fraction, growth_share;
  std::uint64_t seed = LatticeSettings{}.seed;
};

struct LatticeObservables {
  double E_Hh = 0, E_Hv = 0, delta = 0, sigma_Hz = 0;
  double excited_fraction = 0, mean_compaction = 0;
  std::int64_t newly_excited = 0;
  std::int64_t trapped_light = 0;  // light grains trapped in the cluster (0 without trap_intake)
  // The cluster's area fraction as the simulator measures it (core/cluster_area.hpp): the
  // close-packed lattice's, closed_area_fraction(), times the mean compaction (delta^2 ~ 1/c);
  // and the light grains inside it, impurities plus trapped.
  double area_fraction = 0, cluster_offset = 0;  // the lattice's cluster stays at the centre
  std::int64_t light_inside = 0, cluster_size = 0;  // cluster_size: the heavy sites, all of them one cluster
};

class ChainReaction {
 public:
  // Throws InputError naming a parameter outside its range.
  explicit ChainReaction(const ChainReactionParameters& p);
  void step();  // one period
  void run(long periods, std::vector<LatticeObservables>* rows = nullptr);
  long periods() const { return periods_; }
  std::int64_t site_updates() const { return site_updates_; }
  const LatticeObservables& last() const { return last_; }
  long heavy_sites() const { return heavy_; }
  long edge_sites() const;
  // The heavy sites' area fraction at full compaction: heavy grains x pi/4 over the dilated
  // convex hull of every site (impurities and holes inside it), as the simulator measures its
  // cluster's (about 0.8 for the bundled 170 sites).
  double closed_area_fraction() const { return closed_area_fraction_; }
  // The closing gate's area fraction psi now (closing_ready while the cluster is loose).
  double closing_area_fraction() const;
  // Whether the sites excited since `reset_reached()` touch opposite sides (a spanning front).
  bool front_spanned() const;
  void reset_reached();
  // Excite the heavy site nearest the cluster's left end (smallest x, then |y|): the start
  // of a single front for percolation checks.
  void seed_front_at_left();

  enum Site : std::uint8_t { hole, heavy, impurity };
  const std::vector<Site>& site_kind() const { return kind_; }

 private:
  double uniform();
  // G(N_t) of the readiness gate from `values` (readiness_share or readiness_hazard), linear
  // from (0, 0) through the table and held beyond it; 1 without a table.
  double readiness(const std::vector<double>& values) const;
  // G(psi) of the closing gate; 1 when it is off.
  double closing_growth() const;
  ChainReactionParameters p_;
  std::vector<Site> kind_;
  std::vector<std::int32_t> neighbour_;  // 6 per site, -1 outside the cluster
  std::vector<std::uint8_t> impurity_neighbours_, excited_, reached_, trapped_;
  std::vector<double> compaction_, x_, y_;
  // Excited at the last step (they pass it on now), all excited, trigger candidates.
  std::vector<std::int32_t> active_, next_active_, excited_list_, edge_or_impurity_;
  std::vector<double> trigger_probability_;
  std::vector<std::uint8_t> edge_;
  std::vector<std::int32_t> heavy_list_;
  bool edge_hold_ = false;
  long heavy_ = 0, periods_ = 0, trapped_count_ = 0, compact_since_ = 0;
  bool compact_ = true;  // the cluster starts compact
  std::int64_t site_updates_ = 0;
  double delta0_ = 0, closed_area_fraction_ = 0;
  long impurities_ = 0;
  std::uint64_t rng_[4];
  LatticeObservables last_;
};

}  // namespace shallowbox::lattice
