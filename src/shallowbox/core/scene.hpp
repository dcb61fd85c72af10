#pragma once
// Scene: the one description of a vibrated shallow box that every tier reads
// (physics.md; format in docs/scenes.md).  A Scene is a model in Pinocchio's sense:
// parameters only, never modified by the algorithms that read it.
//
// Units: lengths in sigma, masses in m_L, times in 1/omega (drive_period = 2 pi), and the
// drive frequency as the dimensionless w = omega sqrt(sigma/g).
//
// Invariants after load_scene / parse_scene (all checked there, with file:line messages):
//   1 < box.height < 2;  box lengths > 1  (periodic_3d: lengths >= 3, no [drive], smooth
//   grains, no collapse rule);  a bowl only with side walls, with its drop
//   leaving a positive gap in the corners;  amplitude > 0;  frequency > 0 when gravity is
//   on;  at least one species, names unique;  mass > 0;  count >= 0;  0 < alpha <= 1;
//   -1 <= beta0 <= 1;  0 <= mu_d <= mu_s;  all grains fit in the box.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "shallowbox/core/collision.hpp"
#include "shallowbox/core/contact_time.hpp"
#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/waveform.hpp"

namespace shallowbox {

// A shallow box between two plates (every tier), or a fully periodic 3D box without plates
// or gravity (the simulator's validation case: models/validation/hard_sphere_gas.toml).
enum class BoxKind { shallow, periodic_3d };
enum class HorizontalBoundary { periodic, walls };
enum class BottomShape { flat, bowl };
enum class MixingRule { arithmetic, geometric };
enum class CollapseModel { none, tc, restitution_cutoff };

struct BoxSettings {
  BoxKind kind = BoxKind::shallow;
  double height = 0.0;    // L_z / sigma (shallow)
  double length_z = 0.0;  // L_z / sigma (periodic_3d only; >= 3)
  double length_x = 0.0;  // L_x / sigma
  double length_y = 0.0;  // L_y / sigma
  HorizontalBoundary boundaries = HorizontalBoundary::walls;
  BottomShape bottom = BottomShape::flat;
  // Used with a bowl bottom: the centre's gap at the middle of the nearest side wall is
  // smaller than at the box centre by bowl_drop * L_z [assumed shape, physics.md].  Kept
  // (and validated) with a flat bottom too, so that the bottom can be switched by --set.
  double bowl_drop = 0.01;

  bool has_plates() const { return kind == BoxKind::shallow; }
  double gap() const { return height - 1.0; }  // h = L_z - sigma, travel of a centre
  BowlShape bowl() const;                      // curvature 0 for a flat bottom
  bool operator==(const BoxSettings&) const = default;
};

struct DriveSettings {
  WaveformKind waveform = WaveformKind::sine;
  double amplitude = 0.0;  // A / sigma
  double frequency = 0.0;  // omega sqrt(sigma/g); 0 when gravity is off and none was given
  bool gravity = true;

  double gravity_acceleration() const {  // g in sigma omega^2
    return gravity ? gravity_from_frequency(frequency) : 0.0;
  }
  // Peak plate acceleration over g (Gamma); +inf without gravity.
  double peak_acceleration_over_g() const;
  Waveform waveform_function() const { return make_waveform(waveform, amplitude); }
  bool operator==(const DriveSettings&) const = default;
};

// What a species is to the observables and the reduced models: the heavy grains (E_Hh, E_Hv,
// delta, sigma_Hz, the cluster, the fixed point, the lattice's sites), the light grains
// (E_Lh, E_Lv, the triggers), or neither.  Names are only labels for output.
enum class SpeciesRole { none, heavy, light };
struct Species {
  std::string name;
  double mass = 1.0;  // m / m_L
  long count = 0;
  ContactCoefficients coefficients;  // used for its own pairs and for walls
  SpeciesRole role = SpeciesRole::none;  // resolved at load (species.NAME.role or the default rule)
  bool operator==(const Species&) const = default;
};

struct PairOverride {
  std::string first, second;  // species names
  ContactCoefficients coefficients;
  bool operator==(const PairOverride&) const = default;
};

struct CollapseSettings {
  CollapseModel model = CollapseModel::none;
  // Both parameters are kept whatever the model, so that the model can be switched by --set.
  double tc_time = 1e-5;         // TC model: elastic if either grain collided < t_c ago (1/omega)
  double cutoff_velocity = 1e-5;  // cutoff: elastic below this relative normal speed (sigma omega)
  // Whatever the model: a plate never sends a grain back slower than this (normal, relative to
  // the plate, sigma omega).  A grain at rest on a plate that accelerates into it would
  // otherwise meet it infinitely often in finite time (or, with rounding, sink into it); with
  // the floor it bounces off every 2 v / (relative acceleration), gaining ~m v^2 / 2 per bounce.
  double plate_floor_velocity = 1e-5;
  bool operator==(const CollapseSettings&) const = default;
};

// Per-tier sections: a scene includes one only when it uses that tier.  Each tier's issue
// extends its section; keys here are the ones defined so far (docs/scenes.md).
struct MapsSettings {
  double tolerance = 1e-12;  // Newton tolerance on |P(x) - x|
  int max_iterations = 50;
  int phase_samples = 64;  // starting phases scanned for fixed points
  // Continuation (shallowbox continue): most points per branch, and the predictor's first,
  // smallest and largest step in the scaled arclength of (t0, v0, parameter).
  int max_points = 5000;
  double initial_step = 1e-3, min_step = 1e-9, max_step = 2e-2;
  bool operator==(const MapsSettings&) const = default;
};
// The lattice chain-reaction model (docs/lattice.md).  Unset optionals are derived from the
// scene: sites = count of the heavy species; excitation_energy = that species' stable
// fixed-point energy (maps tier); relaxation_rate = 1 - |its transverse multiplier|.
struct LatticeSettings {
  std::uint64_t seed = 1;
  long periods = 10000;
  std::optional<long> sites;
  double impurity_fraction = 0.02, hole_fraction = 0.0;
  double edge_trigger = 1e-4, impurity_trigger = 1e-4;  // per period
  double propagation = 0.9, compaction_threshold = 0.8, compaction_width = 0.05, impurity_damping = 0.5;
  double expansion = 0.5, recompression_rate = 5e-3;  // recompression per period
  // The burst's expansion with the mass ratio (docs/lattice.md, "Expansion"): when > 0, a site
  // loses 1 - (1 - expansion) exp(-light_kick_expansion m_L / (m_L + m_H)) of its compaction,
  // the light grains' kicks (a heavy grain's velocity change per kick is ~ m_L / (m_L + m_H))
  // adding to what the heavy grains' own burst gives; 0: `expansion` alone, whatever the masses.
  double light_kick_expansion = 0.0;
  double trigger_gating = 0.0;  // triggers gated by compaction like fronts (0: not, 1: fully)
  // Dephasing by the light grains' kicks (docs/lattice.md, "Dephasing"): when > 0, a front
  // passes times 1 - 1/sqrt(1 + 2 V), V = dephasing x R_v x (m_L/(m_L+m_H))^2 x (trapped light
  // grains + n_L sigma^2 edge sites + w excited grains) / heavy grains, R_v the heavy fixed
  // point's velocity response to kicks and w an excited grain's kicks in light grains' (maps
  // tier).  A burst's excited site traps a light grain with probability trap_intake, a compact
  // one lets it go with probability trap_release per period.  0: off.
  double dephasing = 0.0, trap_intake = 0.0, trap_release = 0.0;
  // true: only interior sites release their trapped light grain; the edge's, in exchange with
  // the gas, stay as the last burst left them (a closed cluster keeps ~ trap_intake x its edge).
  bool edge_keeps_trapped = false;
  // The readiness gate (docs/lattice.md, "Readiness gate"): when given, every trigger is
  // multiplied by G(N_t), the share of the cluster probe's trials (`shallowbox probe`) that burst
  // with N_t trapped light grains, interpolated linearly in the table (readiness_trapped[k],
  // readiness_share[k]) from G(0) = 0 and held at the last share beyond the table; N_t is the
  // lattice's trapped count (trap_intake, trap_release).  Empty: no gate.
  std::vector<double> readiness_trapped, readiness_share;
  // The closed cluster's own bursts (docs/lattice.md, "Readiness gate"): when given (one per
  // readiness_trapped), a compact cluster is also excited at one random heavy site with
  // probability h(N_t) per period, h the probe's burst hazard at N_t trapped light grains
  // (interpolated as the share is).  Empty: none.
  std::vector<double> readiness_hazard;
  // The closing gate (docs/lattice.md, "Closing gate"): when closing_ready > 0, every trigger is
  // also multiplied by G(psi), the simulator's attempt growth (growth_share) at the cluster's area
  // fraction psi (growth_area_fraction), psi = closing_ready + closing_amplitude ln(1 + tau /
  // closing_time), tau the periods since the cluster became compact.  0: off.
  double closing_ready = 0.0, closing_amplitude = 0.033, closing_time = 200.0;
  std::vector<double> growth_area_fraction, growth_share;
  // The bowl's inward drift K per period (dr/dt = -K r); unset: gathering_share x the heavy
  // fixed point's single-grain bowl drift (maps tier), 0 on a flat bottom.
  std::optional<double> gathering_rate;
  double gathering_share = 1.0;
  // Triggers from the light-grain gas (its density n_L in the area the close-packed cluster
  // leaves free, 1/sigma^2): when set, edge_trigger = light_trigger n_L (sigma^2 per period).
  std::optional<double> light_trigger;
  std::optional<double> relaxation_rate, excitation_energy;
  // E_Hh of a locked cluster, m_L (sigma omega)^2; unset: 1% of excitation_energy, so that
  // the analysis' burst threshold (5x baseline) means ~5% of the cluster excited.
  std::optional<double> quiescent_energy;
  // When excitation_energy is derived: excitation_share x the heavy fixed point's vertical
  // energy (the share of it an excited grain carries horizontally; fitted by calibrate).
  double excitation_share = 1.0;
  // When quiescent_energy is unset: quiescent_share x excitation_energy.
  double quiescent_share = 0.01;
  // Written by `shallowbox calibrate` / docs/VALIDATION.md: where the values come from and
  // the relative error of the predicted mean burst period and CV on held-out scenes
  // (unset: uncalibrated, error unknown).
  std::string calibration;
  std::optional<double> expected_period_error, expected_cv_error;
  // ... and the same over the held-out scenes whose simulator bursts are regular (CV < 1: the
  // frozen spells left out), with how many there were.
  std::optional<double> expected_period_error_regular, expected_cv_error_regular;
  std::optional<long> regular_scenes;
  // The region of scene space the expected errors were measured on ([lattice.domain]: a
  // dotted scene key and its [min, max] over the validation's scenes).
  struct DomainRange {
    std::string key;
    double min = 0, max = 0;
    bool operator==(const DomainRange&) const = default;
  };
  std::vector<DomainRange> domain;
  // ... and each setting that is not a number (physics_settings) with the values it had there
  // (in [lattice.domain] as a list of strings: "box.bottom" = ["bowl", "flat"]).
  struct DomainValues {
    std::string key;
    std::vector<std::string> values;
    bool operator==(const DomainValues&) const = default;
  };
  std::vector<DomainValues> domain_settings;
  // What the validation measured on each of its runs ([[lattice.validation]], training and
  // held out): the physics numbers its scene changed from the calibrated scene (dotted key,
  // its value there, the calibrated scene's value), whether each tier's bursts recur, and the
  // relative errors (model - simulator) / simulator of the mean period and the CV (unset
  // unless both tiers burst).  `predict` shows a scene the runs nearest it.
  struct ValidationResult {
    struct Change {
      std::string key;
      double value = 0, reference = 0;
      bool operator==(const Change&) const = default;
    };
    struct SettingChange {  // a setting that is not a number (box.bottom, drive.waveform, ...)
      std::string key, value, reference;
      bool operator==(const SettingChange&) const = default;
    };
    std::string run;
    bool training = false;
    std::vector<Change> changed;
    std::vector<SettingChange> changed_settings;
    bool simulator_bursts = false, model_bursts = false;
    std::optional<double> period_error, cv_error;
    bool operator==(const ValidationResult&) const = default;
  };
  std::vector<ValidationResult> validation_runs;
  bool operator==(const LatticeSettings&) const = default;
};
struct SimulationSettings {
  std::uint64_t seed = 1;
  long periods = 1000;
  long snapshot_every = 100;    // periods
  long checkpoint_every = 100;  // periods
  bool operator==(const SimulationSettings&) const = default;
};
// What burst levels are measured against: E_Hh's median over the run (the quiescent level;
// the levels are factors > 1), or the vertical energy of the heavy grains' stable fixed point
// (maps tier; the levels are fractions <= 1: "a burst turns this share of the vertical energy
// into horizontal energy"), which does not move with the quiescent noise.
enum class BurstReference { median, fixed_point };
struct AnalysisSettings {
  BurstReference burst_reference = BurstReference::median;
  double burst_threshold = 5.0;   // E_Hh above this many times its reference starts a burst
  double burst_hysteresis = 2.0;  // ... and below this many times ends it
  long welch_segment = 4096;      // periods per Welch segment
  long burst_min_gap = 0;         // bursts closer than this many periods are one
  double psd_min_period = 100.0;  // T: spectral peaks are sought at periods >= this (a burst's duration)
  bool operator==(const AnalysisSettings&) const = default;
};

struct Scene {
  std::string description;
  BoxSettings box;
  DriveSettings drive;
  std::vector<Species> species;
  MixingRule mixing = MixingRule::arithmetic;
  std::vector<PairOverride> pair_overrides;
  CollapseSettings collapse;
  std::optional<MapsSettings> maps;
  std::optional<LatticeSettings> lattice;
  std::optional<SimulationSettings> simulation;
  std::optional<AnalysisSettings> analysis;

  // Index of the species called `name`, or -1.
  int species_index(std::string_view name) const;
  // Index of the species with this role, or -1.  Roles come from species.NAME.role; a scene
  // that gives none has the heaviest species (if its mass is unique) as heavy and the lightest
  // (if unique) as light, or, when the masses do not tell (one species, equal masses), the
  // species named "heavy" and "light".
  int species_with_role(SpeciesRole role) const;
  int heavy_species() const { return species_with_role(SpeciesRole::heavy); }
  int light_species() const { return species_with_role(SpeciesRole::light); }
  // Coefficients of an i-j grain contact: an explicit override, else the mixing rule.
  ContactCoefficients pair_coefficients(int i, int j) const;
  // Coefficients of a grain of species i against any wall (its own, as in the paper).
  const ContactCoefficients& wall_coefficients(int i) const { return species[i].coefficients; }
  long grain_count() const;
  // Shallow: N pi sigma^2 / (4 L_x L_y), as the paper defines rho; periodic_3d: the volume
  // fraction N pi sigma^3 / (6 L_x L_y L_z).
  double packing_fraction() const;
  bool operator==(const Scene&) const = default;
};

// Every key a scene file may hold, as the loader reads it: the key table (scene_table.hpp) is the
// one place a key, its type, its default, its bound and its meaning are written (the loader
// reads and to_toml writes through it), and this list is taken from it (docs/scenes.md's key reference is generated from it; a test fails when they differ).
// key: dotted, species.NAME.KEY for any species, pairs.override.KEY for any override;
// expected: the bound and meaning, in the words of the key's error message; default_value:
// "required", "unset" (derived or not used when absent), or the value.
// lower, upper: a real key's bound (open or closed; +-inf where there is none), as the loader
// checks it on its reference scene (for a key whose range depends on other keys, `expected`
// says how; the numbers are then that scene's).
struct SceneKeyInfo {
  std::string key, type, expected, default_value;
  double lower = -HUGE_VAL, upper = HUGE_VAL;
};
std::vector<SceneKeyInfo> scene_keys();

// Bad input: every problem found, one message per line, each "where: key = value:
// expected ..." with where = file:line (or "file: --set k=v" for an override).
class SceneError : public InputError {
 public:
  explicit SceneError(std::vector<std::string> messages);
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  std::vector<std::string> messages_;
};

// Load and validate; `overrides` are "key=value" assignments (e.g. "drive.amplitude=0.06",
// "species.heavy.count=100"), applied before validation so they are checked like the file.
// Throws SceneError on any bad input.
Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});
Scene parse_scene(std::string_view toml_text, std::string_view source_name,
                  const std::vector<std::string>& overrides = {});

// The fully resolved scene as TOML: every default filled in, derived quantities as
// comments.  parse_scene(to_toml(s)) == s.
std::string to_toml(const Scene& scene);

// A real-valued key of [lattice] (`key` without the "lattice." prefix; a row of the key table):
// its value in `l` (NaN for an optional key left unset), and setting it.  Unchecked: load the
// scene to check it.  InputError for a name the table has not as a real [lattice] key.
double lattice_number(const LatticeSettings& l, std::string_view key);
void set_lattice_number(LatticeSettings& l, std::string_view key, double value);

// Every number of the scene's physics ([box], [drive], [[species]] as species.ROLE.KEY, i.e.
// species.heavy.* and species.light.* by role whatever their names, other species by name,
// [pairs], [collapse]; not the tiers' settings) by dotted key, defaults filled in, in the
// order to_toml writes them: what a validation's domain ([lattice.domain]) is measured in.
std::vector<std::pair<std::string, double>> physics_numbers(const Scene& scene);
// The same sections' other settings, as text (box.bottom = "bowl", drive.waveform, drive.gravity
// = "true", collapse.model, pairs.mixing, ...; not the species' names and roles).
std::vector<std::pair<std::string, std::string>> physics_settings(const Scene& scene);

// Largest number of grains the box can hold: in projection two centres are at least
// sqrt(sigma^2 - h^2) apart, and discs of that diameter pack at most hexagonally.  A
// necessary condition, used to reject impossible scenes.  For a periodic_3d box: the sites
// of the simple-cubic start, floor(L/1.001) per side (its pitch must exceed sigma).
long max_grains_that_fit(const BoxSettings& box);

}  // namespace shallowbox
