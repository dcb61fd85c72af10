#pragma once
// Periodic orbits of the impact map: n drive periods, m impacts in a given sequence of
// plates ("bt": bottom then lid; "bbt"; ...), always written from a bottom impact.
//
// Unknowns: the state (t0, v0) just after the first bottom impact.  Residual:
// P_seq(t0, v0) - (t0 + 2 pi n, v0), with P_seq the composition of flights each aimed at the
// next plate of the sequence; damped Newton on it with the analytic Jacobian.  A converged
// orbit is then *validated*: each flight's first contact with either plate must be the
// impact the sequence says (the grain never crosses a plate between its impacts).
//
// Stability: multipliers of the monodromy matrix (vertical), and the *transverse*
// multipliers: at a fixed point horizontal velocity and spin vanish, so every impact sticks
// (Walton's rule, small slip) and core's collision law acts linearly on (v_x, omega_y)
// [and identically on (v_y, -omega_x)]; the product of those per-impact matrices over the
// orbit gives them.  Horizontal position and omega_z are neutral (multiplier 1) and not
// listed.  Energies in m_L (sigma omega)^2, phases in rad (plate phase, (-pi, pi]).

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "shallowbox/core/scene.hpp"
#include "shallowbox/maps/impact_map.hpp"
#include "shallowbox/maps/stability.hpp"

namespace shallowbox::maps {

// The defaults are the scene's ([maps]: orbit_options below).
struct OrbitOptions {
  double tolerance = MapsSettings{}.tolerance;  // on |residual| (time and velocity components)
  int max_iterations = MapsSettings{}.max_iterations;
  int phase_samples = MapsSettings{}.phase_samples;  // starting phases of the scan
  int velocity_samples = 6;  // starting relative velocities per phase, 0.01 .. 2 sigma omega
  FlightOptions flight;
};

enum class OrbitStatus {
  converged,      // a valid periodic orbit
  not_converged,  // Newton did not reach the tolerance
  invalid,        // converged, but the grain crosses a plate between impacts
  grazing,        // an impact with (nearly) zero relative velocity
  no_impact,      // a flight never reaches its plate
  singular,       // DP - I singular (a multiplier exactly 1)
};
std::string to_string(OrbitStatus s);

struct PeriodicOrbit {
  OrbitStatus status = OrbitStatus::not_converged;
  std::string message;
  std::string sequence;  // e.g. "bt"
  int period = 1;        // drive periods
  std::vector<ImpactPoint> impacts;              // impacts[0]: the first bottom impact
  std::vector<double> relative_impact_velocities;  // w- at each impact (impacts[1..], then back to [0])
  Eigen::Matrix2d monodromy = Eigen::Matrix2d::Zero();
  Stability vertical;
  Eigen::Matrix2d transverse_monodromy = Eigen::Matrix2d::Identity();  // on (v_x, omega_y)
  Stability transverse;
  double stick_radius = 0.0;     // smallest slip speed (sigma omega) above which an impact slides
  double vertical_energy = 0.0;  // time average of m v^2 / 2
  double residual = 0.0;
  int iterations = 0;
  bool stable() const { return vertical.stable && transverse.stable; }
  double bottom_impact_phase() const;
};

// Newton from a guess (the guess's plate must be the bottom).
PeriodicOrbit find_periodic_orbit(const SingleGrainModel& model, std::string_view sequence, int period,
                                  const ImpactPoint& guess, const OrbitOptions& options = {});

// Evaluate an orbit through (t0, v0) without iterating: residual, monodromy, validity,
// stability (used by continuation).  status is converged when valid and |residual| small.
PeriodicOrbit evaluate_orbit(const SingleGrainModel& model, std::string_view sequence, int period,
                             const ImpactPoint& start, const OrbitOptions& options = {});

// The residual P_seq(t0, v0) - (t0 + 2 pi n, v0) and monodromy alone, without validation or
// stability: what a Newton corrector needs.  nullopt when a flight fails.
struct OrbitResidual {
  Eigen::Vector2d residual = Eigen::Vector2d::Zero();
  Eigen::Matrix2d monodromy = Eigen::Matrix2d::Identity();
};
std::optional<OrbitResidual> orbit_residual(const SingleGrainModel& model, std::string_view sequence, int period,
                                            const ImpactPoint& start, const FlightOptions& options = {});

// Sequences of m <= max_impacts plates starting with 'b', one per orbit family (the least
// rotation that starts with 'b').
std::vector<std::string> canonical_sequences(int max_impacts);
// How many there are, without listing them: binary necklaces of each length m (Burnside:
// (1/m) sum over d | m of phi(d) 2^(m/d)) less the all-lid one.  The default search of
// period N tries canonical_sequence_count(2N) sequences; the count about doubles per impact.
double canonical_sequence_count(int max_impacts);

// Every valid orbit of exactly `period` drive periods (orbits of a smaller period are left
// out), found by Newton from the zero-gravity closed form and a scan of starting phases
// and velocities; sequences default to canonical_sequences(2 * period).  Sorted by
// sequence, then phase.
// The default sequences are generated one at a time (period 16 has 2.7e8 of them).
// `progress(done, total)`, if given, after each sequence: the work done and to do, counted
// in impacts (a sequence's Newton solves cost about its length each).
using SearchProgress = std::function<void(double done, double total)>;
std::vector<PeriodicOrbit> find_periodic_orbits(const SingleGrainModel& model, int period,
                                                const OrbitOptions& options = {},
                                                std::vector<std::string> sequences = {},
                                                const SearchProgress& progress = {});

// Newton and scan settings from the scene's [maps] section (its defaults when absent): the one
// place a Scene becomes OrbitOptions.
OrbitOptions orbit_options(const Scene& scene);

// The stable period-1 bottom-lid orbit of one grain of `species` alone in the scene's box
// (the fixed point of physics.md), found with orbit_options(scene); nullopt if it has none.
std::optional<PeriodicOrbit> stable_fixed_point(const Scene& scene, int species, bool gravity);
// The vertical energy of the scene's heavy species' stable fixed point (with gravity if the
// scene has it): the burst reference of [analysis] burst_reference = "fixed_point".  nullopt
// without a heavy species, without plates, or without a stable fixed point.
std::optional<double> heavy_fixed_point_energy(const Scene& scene);

}  // namespace shallowbox::maps
