#pragma once
// The lattice model's parameters for a scene: its [lattice] section, with what is unset
// derived from the scene (LatticeSettings in core/scene.hpp): the cluster size from the
// heavy species' count, the energy of an excited grain and the relaxation rate from the
// heavy grains' fixed point in the maps tier, the bowl's gathering from that fixed point's
// bowl drift (maps::bowl_drift), the edge trigger from the light-grain density when
// [lattice] gives it per density (docs/lattice.md, "Derived rates"), and with
// lattice.dephasing the fronts' dephasing from the heavy fixed point's kick response, the mass
// ratio, the light gas at the edge and the light fixed point's energy ("Dephasing").

#include <string>

#include "shallowbox/core/scene.hpp"
#include "shallowbox/lattice/chain_reaction.hpp"

namespace shallowbox::lattice {

struct DerivedParameters {
  ChainReactionParameters parameters;
  std::string excitation_energy_source, relaxation_source, sites_source;  // "scene" or how derived
  std::string gathering_source, trigger_source, expansion_source;
  double single_grain_drift = 0;  // the maps tier's bowl drift rate K of a lone heavy grain, 1/T (0: none)
  double light_density = 0;       // n_L: light grains per unit area the close-packed cluster leaves free, 1/sigma^2
  double kick_share = 0;          // m_L / (m_L + m_H) when the expansion follows the mass ratio (0: it does not)
  double kick_response = 0;       // R_v: sum over n of (M^n e_v)_v^2, the heavy fixed point's (0: not needed)
  double light_energy = 0;        // the light fixed point's vertical energy, m_L (sigma omega)^2 (dephasing only)
};

// Throws InputError with the key to set when a value can be neither read nor
// derived (no heavy species, no stable fixed point).
DerivedParameters lattice_parameters(const Scene& scene);

}  // namespace shallowbox::lattice
