#pragma once
// The single-grain model of the maps tier: one sphere between the flat bottom and lid of
// the box, which moves as Z(t) (physics.md, "The single-grain fixed point").
//
// The grain's centre moves between the plates' contact surfaces Z(t) + 1/2 (bottom) and
// Z(t) + L_z - 1/2 (lid), in free flight under gravity g between impacts; each impact is
// core's collision law against a flat wall (vertically: v' - Zdot = -alpha (v - Zdot)).
// The bowl's curvature is neglected here (c r^2 ~ 1e-2 sigma at the walls of S2, and the
// fixed point lives where heavy grains gather, at the centre, where the bowl is flat).
//
// Units: sigma, m_L, 1/omega; a drive period is 2 pi.

#include <string>
#include <utility>
#include <string_view>
#include <vector>

#include "shallowbox/core/collision.hpp"
#include "shallowbox/core/scene.hpp"
#include "shallowbox/core/waveform.hpp"

namespace shallowbox::maps {

struct SingleGrainModel {
  WaveformKind waveform = WaveformKind::sine;
  double amplitude = 0.0;   // A/sigma
  double gravity = 0.0;     // g in sigma omega^2 (0: no gravity)
  double box_height = 1.5;  // L_z/sigma
  double mass = 1.0;        // m/m_L (energies only)
  ContactCoefficients wall; // the species' coefficients against the plates

  double gap() const { return box_height - 1.0; }
  Waveform drive() const { return make_waveform(waveform, amplitude); }
};

// The model for species `species` of a scene; `gravity` false drops gravity whatever the
// scene says (the paper's zero-gravity approximation).
// The species a maps computation is asked for: a name of the scene, or a role ("heavy",
// "light") standing for the species that has it.  InputError naming `what` (e.g. "--species")
// and the scene's species, or for a fully periodic box (no plates).
int maps_species(const Scene& scene, const std::string& name, const std::string& what = "species");

SingleGrainModel single_grain_model(const Scene& scene, int species, bool gravity);

// A scene key the maps tier can vary (continuation, scans), with its current value.
// Keys: drive.amplitude, drive.frequency (omega sqrt(sigma/g); needs gravity), box.height,
// and species.NAME.{restitution, tangential_restitution, static_friction,
// dynamic_friction, mass} for the model's species.
class ModelParameter {
 public:
  // Throws InputError naming the key and the allowed ones.  `source` names the scene in
  // messages (its file, as the loader does).
  ModelParameter(std::string_view key, const Scene& scene, int species, std::string_view source = "scene");
  double get(const SingleGrainModel& m) const;
  void set(SingleGrainModel& m, double value) const;
  // Why the scene with this key set to `value` is not a valid scene: the loader's own message
  // (as `shallowbox check ... --set KEY=VALUE` prints it), empty when it is valid.  The
  // loader sees the whole scene, so cross-key rules (mu_d <= mu_s, grains that fit a lower
  // box, ...) hold too.
  std::string why_not(double value) const;
  bool allowed(double value) const { return why_not(value).empty(); }
  // The closure of the allowed range along this key alone (for continuation's end points): the
  // loader's bound of the key (scene_keys), with the cross-key rule mu_d <= mu_s at the scene's
  // other friction.
  std::pair<double, double> range() const;
  const std::string& key() const { return key_; }

 private:
  enum class Kind { amplitude, frequency, height, restitution, tangential_restitution, static_friction,
                    dynamic_friction, mass };
  Kind kind_;
  std::string key_;
  std::string scene_text_, source_;  // the resolved scene, for why_not
  double other_friction_ = 0.0;      // the species' mu_s (for mu_d) or mu_d (for mu_s)
  double lower_ = -HUGE_VAL, upper_ = HUGE_VAL;  // the loader's bound of the key
};

std::vector<std::string> model_parameter_keys(const Scene& scene, int species);

}  // namespace shallowbox::maps
