#pragma once
// Brute-force stability diagrams and basins of attraction of the single-grain impact map.
//
// For each grid cell the natural map (first contact with either plate) is iterated from a
// fixed initial condition for a transient, then the attractor is identified on the
// section of bottom impacts: the smallest n <= max_period drive periods after which the
// state (phase, velocity) returns within `tolerance`.  Reported: which attractor (its
// impact sequence), its period, its time-averaged vertical energy and bottom impact phase.
// Cells are independent and deterministic, so results do not depend on the thread count
// (OpenMP over cells).

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "shallowbox/maps/impact_map.hpp"

namespace shallowbox::maps {

enum class AttractorStatus {
  periodic,   // returned within tolerance after `period` drive periods
  aperiodic,  // no return within max_period periods (chaotic, quasi-periodic or slow)
  stuck,      // impacts accumulated (chatter) and the grain rides a plate: grazing
  escaped,    // no impact within the flight horizon
};
std::string to_string(AttractorStatus s);

struct AttractorOptions {
  int transient_periods = 400;
  int max_period = 16;
  double tolerance = 1e-7;            // on the returned phase (rad) and velocity (sigma omega)
  int max_impacts_per_period = 200;   // more than this is chatter
  FlightOptions flight;
};

struct Attractor {
  AttractorStatus status = AttractorStatus::aperiodic;
  int period = 0;               // drive periods (periodic only)
  std::string sequence;         // impacts over one period of the attractor, from a bottom impact
  double vertical_energy = 0.0; // m_L (sigma omega)^2; over the last max_period periods if aperiodic
  double bottom_impact_phase = 0.0;  // rad, (-pi, pi]
  double bottom_impact_velocity = 0.0;
};

// The attractor reached from `initial` (a state just after an impact).
Attractor find_attractor(const SingleGrainModel& model, const ImpactPoint& initial, const AttractorOptions& options = {});

struct ScanAxis {
  std::string key;  // a ModelParameter key
  double from = 0.0, to = 0.0;
  int count = 1;
  bool log = false;  // values evenly spaced in log (from, to > 0), e.g. a rate over decades
  double value(int i) const {
    if (count == 1) return from;
    // The ends exactly; between them linear or geometric steps.
    if (i == count - 1) return to;
    const double f = static_cast<double>(i) / (count - 1);
    return log ? from * std::pow(to / from, f) : from + (to - from) * f;
  }
};

// Progress: called now and then with (cells done, cells total), from one thread at a time.
using ScanProgress = std::function<void(long, long)>;

// A block of a scan's cells, [begin, end) in row-major order (end < 0: to the last cell):
// what one MPI rank computes.  Every cell is independent of the others, so any split gives
// the cells of the whole scan.
struct CellRange {
  long begin = 0, end = -1;
};

// Cells in row-major order: axis1 outer, axis2 inner (a single axis: count2 = 1).  Every
// cell starts from `initial`: its time, plate, and its velocity taken *relative* to the
// plate (so the same launch at every amplitude).
// Throws InputError for an unknown key or a value the scene loader refuses (every axis
// value and the grid's corners are checked; the message is the loader's, naming `source`).
std::vector<Attractor> stability_scan(const Scene& scene, int species, bool gravity, const ScanAxis& axis1,
                                      const std::optional<ScanAxis>& axis2, const ImpactPoint& initial,
                                      const AttractorOptions& options, const ScanProgress& progress = {},
                                      const CellRange& range = {}, std::string_view source = "scene");

// Basins: the attractor from each initial condition just after a bottom impact, on a grid
// of phases (-pi, pi] x relative velocities [v_lo, v_hi] (sigma omega), at fixed parameters.
std::vector<Attractor> basin_scan(const SingleGrainModel& model, int phases, double v_lo, double v_hi, int velocities,
                                  const AttractorOptions& options, const ScanProgress& progress = {},
                                  const CellRange& range = {});

}  // namespace shallowbox::maps
