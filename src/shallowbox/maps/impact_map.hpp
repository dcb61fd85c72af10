#pragma once
// The impact map of one grain between the moving plates.
//
// State just after an impact: (t, v, plate) with t the impact time (1/omega), v the lab
// vertical velocity just after it (sigma omega), and the plate hit.  One step of the map
// flies the grain (z = z0 + v u - g u^2/2) to its next impact, found by core's
// first_plate_contact, and applies core's collision law there.
//
// Analytic Jacobian d(t', v')/d(t, v) (saltation through the impact time by the implicit
// function theorem): with u = t' - t, v- = v - g u the velocity before impact and
// w- = v- - Zdot(t') the relative one,
//   dt'/dt = (v- - Zdot(t)) / w-,     dt'/dv = -u / w-,
//   dv-/dx = d(v - g u)/dx,           dv'/dx = (1 + alpha) Zddot(t') dt'/dx - alpha dv-/dx.
// Its determinant is alpha^2 w-_previous / w-_this, so over a closed orbit of m impacts the
// map's determinant is exactly alpha^(2m) (alpha^4 for bottom-lid): a test of it.
// The Jacobian diverges at grazing (w- -> 0); such impacts are flagged, not returned.
//
// The full map (FullState) also carries horizontal velocity, spin and position through
// core's rough-sphere collision law; the vertical part is the same map.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "shallowbox/core/collision.hpp"
#include "shallowbox/core/contact_time.hpp"
#include "shallowbox/maps/single_grain.hpp"

namespace shallowbox::maps {

enum class Plate { bottom, lid };
char plate_letter(Plate p);  // 'b' or 't' (top)

struct ImpactPoint {
  double time = 0.0;      // 1/omega
  double velocity = 0.0;  // lab vertical velocity just after the impact, sigma omega
  Plate plate = Plate::bottom;
};

enum class FlightStatus {
  ok,
  no_impact,  // no contact with the plate(s) within the search horizon
  grazing,    // |relative velocity at impact| below the grazing tolerance: Jacobian undefined
  wrong_way,  // the grain starts into the plate it just hit (an unphysical state)
};
std::string to_string(FlightStatus s);

struct FlightOptions {
  double horizon = 64.0 * drive_period;  // longest flight searched, 1/omega
  double grazing_velocity = 1e-10;       // sigma omega
  ContactOptions contact;
};

struct Flight {
  FlightStatus status = FlightStatus::no_impact;
  ImpactPoint next;                                // the impact reached
  double pre_impact_velocity = 0.0;                // v-, lab
  double relative_impact_velocity = 0.0;           // w- = v- - Zdot(t')
  double flight_time = 0.0;                        // u = t' - t
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Zero();  // d(t', v')/d(t, v)
  double kinetic_integral = 0.0;                   // integral of v^2 over the flight
};

// Flight from an impact to the next one on `target` (ignoring the other plate), or to the
// first contact with either plate when target is nullopt.
Flight next_impact(const SingleGrainModel& model, const ImpactPoint& from, std::optional<Plate> target = std::nullopt,
                   const FlightOptions& options = {});

// The same, templated on the drive type for loops that must not dispatch per impact.
template <class Drive>
Flight next_impact(const Drive& drive, const SingleGrainModel& model, const ImpactPoint& from,
                   std::optional<Plate> target, const FlightOptions& options);

// The map to the next *bottom* impact: natural flights (lid impacts included) until the
// grain meets the bottom; the Jacobian is the product of theirs, kinetic_integral their
// sum, flight_time the total.  At most `max_impacts` flights.
Flight next_bottom_impact(const SingleGrainModel& model, const ImpactPoint& from, const FlightOptions& options = {},
                          int max_impacts = 1000);

// Full state after an impact: vertical state plus horizontal velocity, spin, position.
struct FullState {
  ImpactPoint vertical;
  Eigen::Vector2d horizontal_velocity = Eigen::Vector2d::Zero();  // (vx, vy), sigma omega
  Vec3 spin = Vec3::Zero();                                       // omega
  Eigen::Vector2d position = Eigen::Vector2d::Zero();             // (x, y), sigma
  bool sticking = true;                                           // at the last impact
};

struct FullFlight {
  FlightStatus status = FlightStatus::no_impact;
  FullState next;
};

// One step of the full map: flight to the first contact with either plate, then core's
// rough-sphere law against that flat plate.
FullFlight next_impact_full(const SingleGrainModel& model, const FullState& from, const FlightOptions& options = {});

// Time reduced to [0, 2 pi): the drive is periodic, and long iterations keep t local.
inline double reduce_to_period(double t) {
  return t - drive_period * std::floor(t / drive_period);
}

}  // namespace shallowbox::maps
