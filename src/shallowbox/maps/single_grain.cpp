#include "shallowbox/maps/single_grain.hpp"
#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/toml_format.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace shallowbox::maps {

int maps_species(const Scene& scene, const std::string& name, const std::string& what) {
  if (!scene.box.has_plates()) throw InputError("box.kind = \"periodic_3d\": the maps tier needs the plates of a shallow box");
  if (const int i = scene.species_index(name); i >= 0) return i;
  if (const int i = name == "heavy" ? scene.heavy_species() : name == "light" ? scene.light_species() : -1; i >= 0) return i;
  std::string names;
  for (const auto& s : scene.species) names += (names.empty() ? "" : ", ") + s.name;
  throw InputError(what + " " + name + ": expected a species of the scene (" + names + ") or a role (heavy, light)");
}

SingleGrainModel single_grain_model(const Scene& scene, int species, bool gravity) {
  SingleGrainModel m;
  m.waveform = scene.drive.waveform;
  m.amplitude = scene.drive.amplitude;
  m.gravity = gravity ? scene.drive.gravity_acceleration() : 0.0;
  m.box_height = scene.box.height;
  m.mass = scene.species[species].mass;
  m.wall = scene.wall_coefficients(species);
  return m;
}

std::vector<std::string> model_parameter_keys(const Scene& scene, int species) {
  const std::string s = "species." + scene.species[species].name + ".";
  return {"drive.amplitude", "drive.frequency", "box.height", s + "restitution", s + "tangential_restitution",
          s + "static_friction", s + "dynamic_friction", s + "mass"};
}

ModelParameter::ModelParameter(std::string_view key, const Scene& scene, int species, std::string_view source)
    : key_(key), scene_text_(to_toml(scene)), source_(std::string(source) + " (resolved, as check prints it)") {
  const std::string s = "species." + scene.species[species].name + ".";
  if (key == "drive.amplitude") kind_ = Kind::amplitude;
  else if (key == "drive.frequency") kind_ = Kind::frequency;
  else if (key == "box.height") kind_ = Kind::height;
  else if (key == s + "restitution") kind_ = Kind::restitution;
  else if (key == s + "tangential_restitution") kind_ = Kind::tangential_restitution;
  else if (key == s + "static_friction") kind_ = Kind::static_friction;
  else if (key == s + "dynamic_friction") kind_ = Kind::dynamic_friction;
  else if (key == s + "mass") kind_ = Kind::mass;
  else {
    std::string keys;
    for (const auto& k : model_parameter_keys(scene, species)) keys += (keys.empty() ? "" : ", ") + k;
    throw InputError("--param " + std::string(key) + ": expected a parameter of the single-grain model: " + keys);
  }
  const ContactCoefficients& c = scene.species[species].coefficients;
  other_friction_ = kind_ == Kind::dynamic_friction ? c.static_friction : c.dynamic_friction;
  // The bound is the loader's (its key table), under the key's generic name.
  std::string generic(key);
  if (generic.rfind(s, 0) == 0) generic.replace(0, s.size(), "species.NAME.");
  for (const SceneKeyInfo& k : scene_keys())
    if (k.key == generic) lower_ = k.lower, upper_ = k.upper;
}

std::string ModelParameter::why_not(double v) const {
  if (!std::isfinite(v)) return key_ + " = " + std::to_string(v) + ": expected a finite number";
  try {
    parse_scene(scene_text_, source_, {key_ + "=" + detail::shortest_number(v)});
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

double ModelParameter::get(const SingleGrainModel& m) const {
  switch (kind_) {
    case Kind::amplitude: return m.amplitude;
    case Kind::frequency: return m.gravity > 0.0 ? 1.0 / std::sqrt(m.gravity) : HUGE_VAL;
    case Kind::height: return m.box_height;
    case Kind::restitution: return m.wall.normal_restitution;
    case Kind::tangential_restitution: return m.wall.tangential_restitution;
    case Kind::static_friction: return m.wall.static_friction;
    case Kind::dynamic_friction: return m.wall.dynamic_friction;
    case Kind::mass: return m.mass;
  }
  return 0.0;
}

void ModelParameter::set(SingleGrainModel& m, double v) const {
  switch (kind_) {
    case Kind::amplitude: m.amplitude = v; break;
    case Kind::frequency: m.gravity = 1.0 / (v * v); break;
    case Kind::height: m.box_height = v; break;
    case Kind::restitution: m.wall.normal_restitution = v; break;
    case Kind::tangential_restitution: m.wall.tangential_restitution = v; break;
    case Kind::static_friction: m.wall.static_friction = v; break;
    case Kind::dynamic_friction: m.wall.dynamic_friction = v; break;
    case Kind::mass: m.mass = v; break;
  }
}

std::pair<double, double> ModelParameter::range() const {
  // The cross-key rule mu_d <= mu_s, with the other friction held at the scene's value.
  if (kind_ == Kind::static_friction) return {std::max(lower_, other_friction_), upper_};
  if (kind_ == Kind::dynamic_friction) return {lower_, std::min(upper_, other_friction_)};
  return {lower_, upper_};
}

}  // namespace shallowbox::maps
