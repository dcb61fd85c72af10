#include "shallowbox/lattice/lattice_scene.hpp"
#include "shallowbox/core/errors.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>

#include "shallowbox/maps/bowl_drift.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"
#include "shallowbox/maps/single_grain.hpp"

namespace shallowbox::lattice {

namespace {
// The light-grain gas's density in the area the heavy cluster, close-packed, leaves free.
double light_density(const Scene& scene, int heavy, int light, const std::string& key) {
  const double area = scene.box.length_x * scene.box.length_y,
               cluster = static_cast<double>(scene.species[heavy].count) * std::sqrt(3.0) / 2.0;
  if (!(area > cluster))
    throw InputError(key + ": the heavy grains close-packed (" + std::to_string(cluster) + " sigma^2) fill the box (" +
                     std::to_string(area) + " sigma^2): no room for a light gas");
  return static_cast<double>(scene.species[light].count) / (area - cluster);
}
}  // namespace

DerivedParameters lattice_parameters(const Scene& scene) {
  const LatticeSettings l = scene.lattice.value_or(LatticeSettings{});
  DerivedParameters d;
  ChainReactionParameters& p = d.parameters;
  p.seed = l.seed;
  p.impurity_fraction = l.impurity_fraction;
  p.hole_fraction = l.hole_fraction;
  p.edge_trigger = l.edge_trigger;
  p.impurity_trigger = l.impurity_trigger;
  p.propagation = l.propagation;
  p.compaction_threshold = l.compaction_threshold;
  p.compaction_width = l.compaction_width;
  p.impurity_damping = l.impurity_damping;
  p.expansion = l.expansion;
  p.recompression_rate = l.recompression_rate;
  p.trigger_gating = l.trigger_gating;
  p.trap_intake = l.trap_intake;
  p.trap_release = l.trap_release;
  p.readiness_trapped = l.readiness_trapped;
  p.readiness_share = l.readiness_share;
  p.readiness_hazard = l.readiness_hazard;
  p.edge_keeps_trapped = l.edge_keeps_trapped;
  p.closing_ready = l.closing_ready;
  p.closing_amplitude = l.closing_amplitude;
  p.closing_time = l.closing_time;
  p.growth_area_fraction = l.growth_area_fraction;
  p.growth_share = l.growth_share;
  p.gap = scene.box.has_plates() ? scene.box.gap() : 0.0;
  const int heavy = scene.heavy_species();
  if (l.sites) {
    p.sites = *l.sites;
    d.sites_source = "scene";
  } else if (heavy >= 0) {
    p.sites = scene.species[heavy].count;
    d.sites_source = "count of the heavy species (" + scene.species[heavy].name + ")";
  } else {
    throw InputError("lattice.sites: not set and the scene has no heavy species to derive it from");
  }
  // The light-grain gas: its density in the area the heavy cluster, close-packed, leaves free.
  const int light = scene.light_species();
  if (l.light_trigger) {
    if (light < 0 || heavy < 0 || !scene.box.has_plates())
      throw InputError(std::string("lattice.light_trigger") +
                       ": derives the edge trigger from the light-grain density, but the scene has no " +
                       (heavy < 0 ? "heavy" : light < 0 ? "light" : "shallow box with a") + " species" +
                       (scene.box.has_plates() ? "" : " (a periodic_3d gas)"));
    d.light_density = light_density(scene, heavy, light, "lattice.light_trigger");
  }
  // The burst's expansion: the heavy grains' own part, and the light grains' kicks, each of
  // which changes a heavy grain's velocity by ~ (1 + alpha) m_L / (m_L + m_H) of the relative one.
  if (l.light_kick_expansion > 0.0) {
    if (light < 0 || heavy < 0)
      throw InputError(std::string("lattice.light_kick_expansion = ") + std::to_string(l.light_kick_expansion) +
                       ": the expansion follows the light-to-heavy mass ratio, but the scene has no " +
                       (heavy < 0 ? "heavy" : "light") + " species; set lattice.light_kick_expansion = 0");
    const double m_L = scene.species[light].mass, m_H = scene.species[heavy].mass;
    d.kick_share = m_L / (m_L + m_H);
    p.expansion = 1.0 - (1.0 - l.expansion) * std::exp(-l.light_kick_expansion * d.kick_share);
    d.expansion_source = "1 - (1 - expansion) exp(-light_kick_expansion m_L/(m_L+m_H))";
  } else {
    d.expansion_source = "scene";
  }
  if (l.light_trigger) {
    p.edge_trigger = std::min(1.0, *l.light_trigger * d.light_density);
    d.trigger_source = "light_trigger x light-grain density";
  } else {
    d.trigger_source = "scene";
  }
  const bool bowl = scene.box.has_plates() && scene.box.bottom == BottomShape::bowl;
  const bool need_gathering = !l.gathering_rate && bowl;
  const bool dephasing = l.dephasing > 0.0;
  if (dephasing && (light < 0 || heavy < 0))
    throw InputError(std::string("lattice.dephasing = ") + std::to_string(l.dephasing) +
                     ": the trapped light grains' kicks follow the light-to-heavy mass ratio, but the scene has no " +
                     (heavy < 0 ? "heavy" : "light") + " species; set lattice.dephasing = 0");
  const bool need_maps = !l.excitation_energy || !l.relaxation_rate || need_gathering || dephasing;
  std::optional<maps::PeriodicOrbit> fixed_point;
  if (need_maps) {
    if (heavy < 0 || !scene.box.has_plates())
      throw InputError(
          "lattice.excitation_energy and lattice.relaxation_rate: not set, and the scene has no heavy species in a "
          "shallow box to derive them from");
    fixed_point = maps::stable_fixed_point(scene, heavy, scene.drive.gravity);
    if (!fixed_point)
      throw InputError(
          std::string(dephasing ? "lattice.dephasing"
                      : need_gathering && l.excitation_energy && l.relaxation_rate
                          ? "lattice.gathering_rate"
                          : "lattice.excitation_energy and lattice.relaxation_rate") +
          ": the heavy grains have no stable period-1 fixed point here to derive it from; set it in [lattice]");
  }
  if (l.gathering_rate) {
    p.gathering_rate = *l.gathering_rate;
    d.gathering_source = "scene";
  } else if (!bowl) {
    p.gathering_rate = 0.0;
    d.gathering_source = "flat bottom: no bowl, no gathering";
  } else {
    const maps::BowlDrift drift =
        maps::bowl_drift(maps::single_grain_model(scene, heavy, scene.drive.gravity), *fixed_point, scene.box.bowl().curvature);
    if (!drift.ok) throw InputError("lattice.gathering_rate: not set, and the bowl drift cannot be derived: " + drift.message);
    d.single_grain_drift = drift.rate;
    p.gathering_rate = std::min(1.0, l.gathering_share * drift.rate);
    d.gathering_source = l.gathering_share == 1.0 ? "the heavy fixed point's bowl drift (maps tier)"
                                                   : "gathering_share x the heavy fixed point's bowl drift (maps tier)";
  }
  if (l.excitation_energy) {
    p.excitation_energy = *l.excitation_energy;
    d.excitation_energy_source = "scene";
  } else {
    p.excitation_energy = l.excitation_share * fixed_point->vertical_energy;
    d.excitation_energy_source = l.excitation_share == 1.0 ? "heavy fixed point's vertical energy (maps tier)"
                                                           : "excitation_share x heavy fixed point's vertical energy (maps tier)";
  }
  if (l.relaxation_rate) {
    p.relaxation_rate = *l.relaxation_rate;
    d.relaxation_source = "scene";
  } else {
    const double lambda = std::max(std::abs(fixed_point->transverse.multipliers[0]), std::abs(fixed_point->transverse.multipliers[1]));
    p.relaxation_rate = std::clamp(1.0 - lambda, 0.0, 1.0);
    d.relaxation_source = "1 - |transverse multiplier| of the heavy fixed point (maps tier)";
  }
  if (dephasing) {
    // A kicked grain's vertical velocity deviation after n periods is (M^n e_v)_v, M the
    // fixed point's monodromy in (phase, velocity): the sum of its squares is the stationary
    // velocity variance that independent unit kicks, one per period, leave on the grain.
    Eigen::Vector2d x(0.0, 1.0);
    double response = 0.0;
    for (int n = 0; n < 100000 && x.squaredNorm() > 1e-30; ++n) {
      response += x[1] * x[1];
      x = fixed_point->monodromy * x;
    }
    d.kick_response = response;
    const double m_L = scene.species[light].mass, m_H = scene.species[heavy].mass, q = m_L / (m_L + m_H);
    p.front_noise = l.dephasing * response * q * q;
    // The light gas kicks the edge grains: each edge site gets n_L sigma^2 light grains' kicks.
    p.gas_exposure = light_density(scene, heavy, light, "lattice.dephasing") * static_cast<double>(ChainReaction(p).edge_sites());
    // An excited heavy grain kicks a quiescent neighbour with velocity changes ~ 1/2 of
    // sqrt(2 eps / m_H), a trapped light grain with m_L/(m_L+m_H) of sqrt(2 E_L / m_L), E_L the
    // light fixed point's vertical energy: the ratio of the two variances.
    const auto light_point = maps::stable_fixed_point(scene, light, scene.drive.gravity);
    if (!light_point)
      throw InputError("lattice.dephasing: the light grains have no stable period-1 fixed point here to weigh an excited "
                       "grain's kicks against theirs; set lattice.dephasing = 0");
    d.light_energy = light_point->vertical_energy;
    p.excited_weight = 0.25 * (2.0 * p.excitation_energy / m_H) / (q * q * 2.0 * d.light_energy / m_L);
  }
  p.quiescent_energy = l.quiescent_energy ? *l.quiescent_energy : l.quiescent_share * p.excitation_energy;
  return d;
}

}  // namespace shallowbox::lattice
