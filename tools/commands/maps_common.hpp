#pragma once
// Shared by the maps commands (fixed-point, continue, scan).
#include <nlohmann/json.hpp>

#include "shallowbox/core/scene.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"

namespace shallowbox::cli {

// Newton and scan settings from the scene's [maps] section (defaults when absent).
maps::OrbitOptions orbit_options(const Scene& scene);

// An orbit as JSON: phases, velocities, energy, multipliers, eigenvectors, classification.
nlohmann::json orbit_json(const maps::PeriodicOrbit& o);

}  // namespace shallowbox::cli
