#include "shallowbox/calibration/prediction.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>

#include "shallowbox/lattice/lattice_scene.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"

namespace shallowbox::calibration {

namespace {
double standard_error(const std::vector<double>& x) {
  if (x.size() < 2) return std::nan("");
  double m = 0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1) / static_cast<double>(x.size()));
}
}  // namespace

BurstStatisticsOptions burst_statistics_options(const Scene& scene) {
  const AnalysisSettings as = scene.analysis.value_or(AnalysisSettings{});
  BurstStatisticsOptions so;
  so.bursts.threshold = as.burst_threshold;
  so.bursts.hysteresis = as.burst_hysteresis;
  so.bursts.min_gap = as.burst_min_gap;
  so.fixed_point_reference = as.burst_reference == BurstReference::fixed_point;
  return so;
}

BurstStatisticsOptions for_scene(BurstStatisticsOptions options, const Scene& scene) {
  if (!options.fixed_point_reference) return options;
  const auto energy = maps::heavy_fixed_point_energy(scene);
  if (!energy)
    throw InputError("[analysis] burst_reference = \"fixed_point\": the scene's heavy species has no stable fixed point");
  options.bursts.baseline = *energy;
  options.bursts.size_above_median = true;  // the fixed point is a scale, not the quiet level
  return options;
}

Regularity regularity(const std::vector<double>& e, const Scene& scene, int surrogates) {
  const AnalysisSettings s = scene.analysis.value_or(AnalysisSettings{});
  const analysis::BurstOptions bo = for_scene(burst_statistics_options(scene), scene).bursts;
  const auto d = analysis::detect_bursts(e, bo);
  std::vector<double> t;
  for (const auto& b : d.bursts) t.push_back(static_cast<double>(b.peak));
  Regularity g;
  g.bursts = static_cast<long>(d.bursts.size());
  g.intervals = analysis::interval_statistics(t);
  // A spectral peak of a series without recurring bursts is noise: not sought.
  if (g.intervals.events < 3) {
    g.peak.message = "fewer than 3 bursts: no spectral peak sought";
    return g;
  }
  analysis::WelchOptions asked;
  asked.segment = s.welch_segment;
  const analysis::WelchOptions w = analysis::welch_options_for(asked, static_cast<long>(e.size()));
  analysis::PeakOptions po;
  po.surrogates = surrogates;
  g.peak = analysis::find_peak(analysis::welch_psd(e, 1.0, w), e, 1.0, w, po);
  return g;
}

BurstPrediction predict_bursts(const Scene& scene, const PredictionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const lattice::DerivedParameters d = lattice::lattice_parameters(scene);
  const LatticeSettings ls = scene.lattice.value_or(LatticeSettings{});
  const AnalysisSettings as = scene.analysis.value_or(AnalysisSettings{});
  const BurstStatisticsOptions so = for_scene(burst_statistics_options(scene), scene);
  const int R = options.replicates;
  std::vector<BurstSamples> samples(static_cast<std::size_t>(R));
  std::vector<analysis::Spectrum> spectra(static_cast<std::size_t>(R));
  std::vector<double> first;
  analysis::WelchOptions asked;
  asked.segment = as.welch_segment;
  const analysis::WelchOptions w = analysis::welch_options_for(asked, options.periods);
  long long updates = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : updates)
  for (int r = 0; r < R; ++r) {
    lattice::ChainReactionParameters p = d.parameters;
    p.seed = ls.seed + static_cast<std::uint64_t>(r);
    lattice::ChainReaction m(p);
    // Only the two series the statistics read, period by period (not every observable's row).
    std::vector<double> e(static_cast<std::size_t>(options.periods)), dl(e.size());
    for (std::size_t k = 0; k < e.size(); ++k) m.step(), e[k] = m.last().E_Hh, dl[k] = m.last().delta;
    samples[static_cast<std::size_t>(r)] = burst_samples(e, dl, so);
    spectra[static_cast<std::size_t>(r)] = analysis::welch_psd(e, 1.0, w);
    if (r == 0) first = std::move(e);
    updates += m.site_updates();
  }
  BurstPrediction out;
  BurstSamples pooled;
  std::vector<double> periods, cvs;
  for (const auto& s : samples) {
    pooled.append(s);
    if (s.intervals.size() >= 2) {
      const StatisticVector v = summarize(s);
      periods.push_back(v.mean_period()), cvs.push_back(v.cv());
    }
  }
  out.value = summarize(pooled);
  out.attempt_rate = pooled.attempt_rate();
  out.attempt_growth = pooled.attempt_growth();
  out.bursts = pooled.bursts();
  out.periods = pooled.periods;
  // Bursts recur: at least 3 per replicate on average (as a simulator run needs 3 in its
  // length).  A cluster that bursts once and never recompacts (a flat bottom) does not.
  out.occur = out.bursts >= 3L * R;
  out.period_error = standard_error(periods);
  out.cv_error = standard_error(cvs);
  analysis::Spectrum mean = spectra[0];
  for (int r = 1; r < R; ++r)
    for (std::size_t k = 0; k < mean.power.size(); ++k) mean.power[k] += spectra[static_cast<std::size_t>(r)].power[k];
  for (double& p : mean.power) p /= R;
  analysis::PeakOptions po;
  po.surrogates = 0;
  out.peak = analysis::find_peak(mean, first, 1.0, w, po);
  out.excitation_energy = d.parameters.excitation_energy;
  out.relaxation_rate = d.parameters.relaxation_rate;
  out.gathering_rate = d.parameters.gathering_rate;
  out.recompression_rate = d.parameters.recompression_rate;
  out.edge_trigger = d.parameters.edge_trigger;
  out.expansion = d.parameters.expansion;
  out.front_noise = d.parameters.front_noise, out.gas_exposure = d.parameters.gas_exposure, out.kick_response = d.kick_response;
  out.excited_weight = d.parameters.excited_weight;
  out.trap_intake = d.parameters.trap_intake, out.trap_release = d.parameters.trap_release;
  out.site_updates = updates;
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

Scene with_calibration(const Scene& target, const Scene& calibrated) {
  Scene s = target;
  s.lattice = calibrated.lattice;
  s.analysis = calibrated.analysis;
  return s;
}

std::vector<LatticeSettings::DomainRange> validated_domain(const std::vector<Scene>& scenes) {
  std::vector<LatticeSettings::DomainRange> out;
  for (const Scene& s : scenes)
    for (const auto& [key, value] : physics_numbers(s)) {
      auto it = std::find_if(out.begin(), out.end(), [&](const auto& r) { return r.key == key; });
      if (it == out.end()) out.push_back({key, value, value});
      else it->min = std::min(it->min, value), it->max = std::max(it->max, value);
    }
  // In key order, as a scene file reads them back ([lattice.domain] is a TOML table).
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
  return out;
}

namespace {
// The calibrated scene's settings as the records give them (each change's reference).
std::map<std::string, std::string> reference_settings(const std::vector<LatticeSettings::ValidationResult>& runs) {
  std::map<std::string, std::string> out;
  for (const auto& r : runs)
    for (const auto& c : r.changed_settings) out.emplace(c.key, c.reference);
  return out;
}
}  // namespace

std::vector<LatticeSettings::DomainValues> validated_settings(const std::vector<Scene>& scenes) {
  std::vector<LatticeSettings::DomainValues> out;
  for (const Scene& s : scenes)
    for (const auto& [key, value] : physics_settings(s)) {
      auto it = std::find_if(out.begin(), out.end(), [&](const auto& r) { return r.key == key; });
      if (it == out.end()) out.push_back({key, {value}});
      else if (std::find(it->values.begin(), it->values.end(), value) == it->values.end()) it->values.push_back(value);
    }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
  return out;
}

std::vector<DomainDeparture> outside_domain(const Scene& scene) {
  std::vector<DomainDeparture> out;
  if (!scene.lattice || (scene.lattice->domain.empty() && scene.lattice->domain_settings.empty())) return out;
  const auto& domain = scene.lattice->domain;
  for (const auto& [key, value] : physics_numbers(scene)) {
    auto it = std::find_if(domain.begin(), domain.end(), [&](const auto& r) { return r.key == key; });
    if (it == domain.end()) {
      out.push_back({key, value, value, value, true, {}});
      continue;
    }
    const double slack = 1e-9 * std::max(std::abs(it->min), std::abs(it->max));
    if (value < it->min - slack || value > it->max + slack) out.push_back({key, value, it->min, it->max, false, {}});
  }
  // Settings, when the domain records them: a value no validation scene had.
  const auto& settings = scene.lattice->domain_settings;
  if (settings.empty()) return out;
  for (const auto& [key, value] : physics_settings(scene)) {
    auto it = std::find_if(settings.begin(), settings.end(), [&](const auto& s) { return s.key == key; });
    if (it == settings.end() || std::find(it->values.begin(), it->values.end(), value) == it->values.end())
      out.push_back({key, 0, 0, 0, true, value});
  }
  return out;
}

LatticeSettings::ValidationResult validation_result(const std::string& run, bool training, const Scene& run_scene,
                                                    const Scene& calibrated, bool simulator_bursts, bool model_bursts,
                                                    double period_error, double cv_error) {
  LatticeSettings::ValidationResult r;
  r.run = run;
  r.training = training;
  r.simulator_bursts = simulator_bursts;
  r.model_bursts = model_bursts;
  if (std::isfinite(period_error)) r.period_error = period_error;
  if (std::isfinite(cv_error)) r.cv_error = cv_error;
  const auto reference = physics_numbers(calibrated);
  for (const auto& [key, value] : physics_numbers(run_scene)) {
    auto it = std::find_if(reference.begin(), reference.end(), [&](const auto& p) { return p.first == key; });
    const double ref = it == reference.end() ? std::nan("") : it->second;
    if (!(std::abs(value - ref) <= 1e-12 * std::max(std::abs(value), std::abs(ref)))) r.changed.push_back({key, value, ref});
  }
  const auto reference_text = physics_settings(calibrated);
  for (const auto& [key, value] : physics_settings(run_scene)) {
    auto it = std::find_if(reference_text.begin(), reference_text.end(), [&](const auto& p) { return p.first == key; });
    if (it == reference_text.end() || it->second != value) r.changed_settings.push_back({key, value, it == reference_text.end() ? "" : it->second});
  }
  return r;
}

std::vector<NearbyValidation> nearest_validation(const Scene& scene) {
  std::vector<NearbyValidation> out;
  if (!scene.lattice) return out;
  const auto& runs = scene.lattice->validation_runs;
  std::vector<std::pair<std::string, double>> reference;  // the calibrated scene's values, as the records give them
  for (const auto& r : runs)
    for (const auto& c : r.changed)
      if (std::isfinite(c.reference) &&
          std::none_of(reference.begin(), reference.end(), [&](const auto& p) { return p.first == c.key; }))
        reference.emplace_back(c.key, c.reference);
  const auto numbers = physics_numbers(scene);
  for (const auto& [key, ref] : reference) {
    auto it = std::find_if(numbers.begin(), numbers.end(), [&](const auto& p) { return p.first == key; });
    if (it == numbers.end()) continue;
    const double value = it->second;
    const double slack = 1e-9 * std::max(std::abs(value), std::abs(ref));
    if (std::abs(value - ref) <= slack) continue;
    NearbyValidation n{key, value, ref, {}, {}, false, {}, {}};
    // Each run's value of `key`: the one it changed it to, or the calibrated scene's for a run of
    // that scene itself (nothing changed); runs that changed other numbers only are not on this line.
    auto value_of = [&](const LatticeSettings::ValidationResult& r) -> std::optional<double> {
      if (r.changed.empty() && r.changed_settings.empty()) return ref;
      for (const auto& c : r.changed)
        if (c.key == key) return c.value;
      return std::nullopt;
    };
    // The nearest values at or below and at or above this one, then every run at either.
    std::optional<double> below, above;
    for (const auto& r : runs)
      if (const auto v = value_of(r)) {
        if (*v <= value + slack && (!below || *v > *below)) below = *v;
        if (*v >= value - slack && (!above || *v < *above)) above = *v;
      }
    for (const auto& r : runs)
      if (const auto v = value_of(r); v && ((below && *v == *below) || (above && *v == *above)))
        n.nearest.push_back(r), n.nearest_value.push_back(*v);
    out.push_back(std::move(n));
  }
  // Settings this scene changed: the runs that had the same value.
  const auto settings = physics_settings(scene);
  for (const auto& [key, ref] : reference_settings(runs)) {
    auto it = std::find_if(settings.begin(), settings.end(), [&](const auto& p) { return p.first == key; });
    if (it == settings.end() || it->second == ref) continue;
    NearbyValidation n;
    n.key = key;
    n.setting = true;
    n.value_text = it->second;
    n.reference_text = ref;
    for (const auto& r : runs)
      for (const auto& c : r.changed_settings)
        if (c.key == key && c.value == it->second) n.nearest.push_back(r);
    out.push_back(std::move(n));
  }
  return out;
}

}  // namespace shallowbox::calibration
