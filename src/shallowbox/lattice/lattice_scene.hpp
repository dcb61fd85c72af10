#pragma once
// The lattice model's parameters for a scene: its [lattice] section, with what is unset
// derived from the scene (LatticeSettings in core/scene.hpp): the cluster size from the
// heavy species' count, the energy of an excited grain and the relaxation rate from the
// heavy grains' fixed point in the maps tier.

#include <string>

#include "shallowbox/core/scene.hpp"
#include "shallowbox/lattice/chain_reaction.hpp"

namespace shallowbox::lattice {

struct DerivedParameters {
  ChainReactionParameters parameters;
  std::string excitation_energy_source, relaxation_source, sites_source;  // "scene" or how derived
};

// Throws InputError with the key to set when a value can be neither read nor
// derived (no heavy species, no stable fixed point).
DerivedParameters lattice_parameters(const Scene& scene);

}  // namespace shallowbox::lattice
