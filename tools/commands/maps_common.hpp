#pragma once
// Shared by the maps commands (fixed-point, continue, scan).
#include <nlohmann/json.hpp>

#include "shallowbox/core/scene.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"

namespace shallowbox::cli {

// An orbit as JSON: phases, velocities, energy, multipliers, eigenvectors, classification.
nlohmann::json orbit_json(const maps::PeriodicOrbit& o);

}  // namespace shallowbox::cli
