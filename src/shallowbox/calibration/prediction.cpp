#include "shallowbox/calibration/prediction.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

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
  analysis::WelchOptions w;
  w.segment = std::min<long>(as.welch_segment, std::max<long>(8, options.periods / 4));
  long long updates = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : updates)
  for (int r = 0; r < R; ++r) {
    lattice::ChainReactionParameters p = d.parameters;
    p.seed = ls.seed + static_cast<std::uint64_t>(r);
    lattice::ChainReaction m(p);
    std::vector<lattice::LatticeObservables> rows;
    m.run(options.periods, &rows);
    std::vector<double> e(rows.size()), dl(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) e[k] = rows[k].E_Hh, dl[k] = rows[k].delta;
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
      periods.push_back(v[0]), cvs.push_back(v[1]);
    }
  }
  out.value = summarize(pooled);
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
  return out;
}

std::vector<DomainDeparture> outside_domain(const Scene& scene) {
  std::vector<DomainDeparture> out;
  if (!scene.lattice || scene.lattice->domain.empty()) return out;
  const auto& domain = scene.lattice->domain;
  for (const auto& [key, value] : physics_numbers(scene)) {
    auto it = std::find_if(domain.begin(), domain.end(), [&](const auto& r) { return r.key == key; });
    if (it == domain.end()) {
      out.push_back({key, value, value, value, true});
      continue;
    }
    const double slack = 1e-9 * std::max(std::abs(it->min), std::abs(it->max));
    if (value < it->min - slack || value > it->max + slack) out.push_back({key, value, it->min, it->max, false});
  }
  return out;
}

}  // namespace shallowbox::calibration
