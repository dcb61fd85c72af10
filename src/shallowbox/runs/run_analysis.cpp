#include "shallowbox/runs/run_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "shallowbox/core/errors.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/maps/periodic_orbit.hpp"
#include "shallowbox/runs/run_directory.hpp"
#include "shallowbox/runs/run_files.hpp"

namespace shallowbox::runs {

namespace fs = std::filesystem;

namespace {
nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
}  // namespace

RunAnalysis run_analysis(const Scene& scene, const BurstLevels& levels, int surrogates) {
  const AnalysisSettings settings = scene.analysis.value_or(AnalysisSettings{});
  RunAnalysis a;
  a.reference = settings.burst_reference;
  analysis::BurstOptions& b = a.options.bursts;
  b.threshold = levels.threshold.value_or(settings.burst_threshold);
  b.hysteresis = levels.hysteresis.value_or(settings.burst_hysteresis);
  b.min_gap = levels.min_gap.value_or(settings.burst_min_gap);
  const bool median = a.reference == BurstReference::median;
  if (median && !(b.threshold > 1.0))
    throw InputError("--threshold " + number_text(b.threshold) + ": expected > 1 (a multiple of E_Hh's median)");
  if (!median && !(b.threshold > 0.0 && b.threshold <= 1.0 && b.hysteresis <= 1.0))
    throw InputError("--threshold " + number_text(b.threshold) + ", --hysteresis " + number_text(b.hysteresis) +
                   ": expected 0 < levels <= 1 (fractions of the heavy fixed point's vertical energy, burst_reference = "
                   "\"fixed_point\")");
  if (!(b.hysteresis > 0.0) || b.hysteresis > b.threshold)
    throw InputError("--hysteresis " + number_text(b.hysteresis) + ": expected 0 < hysteresis <= the threshold " +
                   number_text(b.threshold));
  a.fixed_point_energy = maps::heavy_fixed_point_energy(scene);  // reported whatever the reference
  if (!median) {
    if (!a.fixed_point_energy)
      throw InputError("[analysis] burst_reference = \"fixed_point\": the scene's heavy species has no stable fixed point");
    b.baseline = *a.fixed_point_energy;
    b.size_above_median = true;  // sizes above the quiet level, not the fixed point
  }
  if (const int h = scene.heavy_species(); h >= 0) a.options.heavy_count = scene.species[h].count;
  a.options.welch.segment = settings.welch_segment;
  a.options.peak.max_frequency = 1.0 / settings.psd_min_period;
  a.options.peak.surrogates = surrogates;
  return a;
}

namespace {
// `key` names the binned quantity ("area_fraction", "time_since_burst"); an infinite edge is null.
nlohmann::json hazard_json(const std::vector<analysis::HazardBin>& bins, const char* key) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& b : bins)
    out.push_back({{key, {number_or_null(b.lo), number_or_null(b.hi)}}, {"periods", b.periods}, {"bursts", b.bursts},
                   {"hazard", number_or_null(b.hazard())}});
  return out;
}
// Chain-reaction attempts: counts, rate per period and the share that grew into bursts (null
// when the attempt level is not defined or nothing was counted).
nlohmann::json attempts_json(bool defined, double level, long attempts, long grown, long periods) {
  using nlohmann::json;
  const bool any = defined && attempts > 0;
  return {{"attempt_level", defined ? json(level) : json(nullptr)},
          {"attempts", defined ? json(attempts) : json(nullptr)},
          {"grown_attempts", defined ? json(grown) : json(nullptr)},
          {"attempt_rate", defined && periods > 0 ? json(static_cast<double>(attempts) / static_cast<double>(periods)) : json(nullptr)},
          {"attempt_growth", any ? json(static_cast<double>(grown) / static_cast<double>(attempts)) : json(nullptr)}};
}
// `key` names the binned quantity ("area_fraction", "light_inside"); an infinite edge is null.
nlohmann::json attempt_bins_json(const std::vector<analysis::AttemptBin>& bins, const char* key) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& b : bins)
    out.push_back({{key, {number_or_null(b.lo), number_or_null(b.hi)}}, {"attempts", b.attempts}, {"grown", b.grown},
                   {"growth", number_or_null(b.growth())}});
  return out;
}
nlohmann::json cluster_after_burst_json(const std::vector<analysis::ClusterBin>& bins) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& b : bins)
    out.push_back({{"time_since_burst", {number_or_null(b.lo), number_or_null(b.hi)}}, {"periods", b.periods},
                   {"light_inside", number_or_null(b.mean_light_inside())},
                   {"area_fraction", number_or_null(b.mean_area_fraction())}});
  return out;
}
nlohmann::json gas_after_burst_json(const std::vector<analysis::GasBin>& bins) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& b : bins)
    out.push_back({{"time_since_burst", {number_or_null(b.lo), number_or_null(b.hi)}}, {"periods", b.periods},
                   {"E_Lh", number_or_null(b.mean_E_Lh())}, {"E_Hh", number_or_null(b.mean_E_Hh())},
                   {"attempts", b.attempts}, {"attempt_rate", number_or_null(b.attempt_rate())}});
  return out;
}
const char* const gas_after_burst_note =
    "the quiet periods by the time since the last burst's end [lo, hi) in T (null: no upper edge), the stretch after the "
    "last burst included: periods spent there, the mean E_Lh (light grains' horizontal energy; null in a run without "
    "light grains, e.g. the lattice's) and E_Hh there, in m_L (sigma omega)^2, and the chain-reaction attempts that "
    "started there, attempt_rate = attempts / periods (1/T): how the gas recovers from a burst";
const char* const cluster_after_burst_note =
    "the gathered cluster (largest cluster holding the trigger hazard's share of the heavy grains) in the quiet periods "
    "by the time since the last burst's end [lo, hi) in T (null: no upper edge): periods spent there, its mean trapped "
    "light grains and mean area fraction; empty without the cluster columns";
std::string attempt_note(const analysis::RunStatisticsOptions& o) {
  return "chain-reaction attempts: excursions of E_Hh above attempt_level (" + number_text(o.attempt_share) +
         " x the burst threshold's level; about one heavy grain's worth of horizontal energy at 0.1 when the threshold is "
         "1 % of the fixed point's) after at least " + std::to_string(o.attempt_quiet) +
         " T below it, counted when that level is above 3x E_Hh's median; grown_attempts reached the burst threshold; "
         "attempt_rate per T; attempt_growth = grown / attempts; attempts_by_area_fraction: those that started while the "
         "largest cluster held >= " + number_text(o.hazard_min_cluster_share) +
         " of the heavy grains, by its area fraction in the period before (empty without the cluster columns); "
         "attempts_by_light_inside: of those, the ones from an area fraction in [" + number_text(o.light_inside_area[0]) +
         ", " + number_text(o.light_inside_area[1]) + "), by the light grains trapped in the cluster then (null: no upper edge); "
         "attempts_after_burst: by the time since the last burst's end [lo, hi) in T (attempts before the first burst left "
         "out; any run); attempts_by_light_inside_settled: those from the gathered cluster " +
         number_text(o.light_inside_settled[0]) + "-" + number_text(o.light_inside_settled[1]) +
         " T after a burst's end (recompacted, not yet closed), by its trapped light grains: the trapped count rises while "
         "the cluster recompacts, so attempts_by_light_inside mixes the two";
}
// The shape of the quiet stretches between bursts (runs pooled), as analysis.json's "quiet_stretches".
nlohmann::json quiet_stretches_json(const std::vector<analysis::QuietSeries>& runs) {
  const analysis::QuietStatistics q = analysis::quiet_statistics(runs);
  nlohmann::json quantiles = nlohmann::json::object();
  for (std::size_t k = 0; k < q.quantiles.size(); ++k) {
    char level[8];
    std::snprintf(level, sizeof level, "q%02.0f", 100 * analysis::QuietStatistics::quantile_levels[k]);
    quantiles[level] = number_or_null(q.quantiles[k]);
  }
  return {{"stretches", q.stretches},
          {"mean", number_or_null(q.mean)},
          {"sd", number_or_null(q.sd)},
          {"skewness", number_or_null(q.skewness)},
          {"quantiles", quantiles},
          {"serial_pairs", q.serial_pairs},
          {"serial_correlation", number_or_null(q.serial_correlation)},
          {"serial_correlation_se", number_or_null(q.serial_correlation_se)},
          {"expansion_pairs", q.expansion_pairs},
          {"expansion_mean", number_or_null(q.expansion_mean)},
          {"expansion_sd", number_or_null(q.expansion_sd)},
          {"expansion_correlation", number_or_null(q.expansion_correlation)},
          {"expansion_correlation_se", number_or_null(q.expansion_correlation_se)},
          {"expansion_slope", number_or_null(q.expansion_slope)},
          {"burst_duration_mean", number_or_null(q.duration_mean)},
          {"burst_duration_sd", number_or_null(q.duration_sd)},
          {"burst_size_cv", number_or_null(q.size_cv)},
          {"expansion_size_correlation", number_or_null(q.expansion_size_correlation)},
          {"expansion_size_correlation_se", number_or_null(q.expansion_size_correlation_se)},
          {"note", "quiet stretch k: from the end of burst k to the start of burst k + 1 (T); quantiles q05..q95 of the "
                   "stretches; serial_correlation: Pearson r of stretch k with stretch k + 1 (pairs within a run; 0 for a "
                   "renewal process, < 0 when a long wait is made up by a short one, > 0 when a slow variable carries over), "
                   "se (1 - r^2)/sqrt(n - 1); expansion_*: burst k's ln(delta_max^2 / delta_before^2), its spread, and its "
                   "correlation with the stretch after it and with its size, expansion_slope the stretch's least-squares slope on "
                   "it (T per unit of ln area); burst_duration, burst_size_cv: end - start (T) and the "
                   "sizes' sd / mean of the bursts that start a stretch"}};
}

// The runs' binned counts pooled: `add` sums one bin into another; runs with no bins add nothing.
template <class Bin, class Add>
void add_bins(std::vector<Bin>& sum, const std::vector<Bin>& run, Add add) {
  if (sum.empty()) sum = run;
  else if (sum.size() == run.size())
    for (std::size_t k = 0; k < run.size(); ++k) add(sum[k], run[k]);
}
void add_hazard(std::vector<analysis::HazardBin>& sum, const std::vector<analysis::HazardBin>& run) {
  add_bins(sum, run, [](auto& s, const auto& r) { s.periods += r.periods, s.bursts += r.bursts; });
}
void add_attempt_bins(std::vector<analysis::AttemptBin>& sum, const std::vector<analysis::AttemptBin>& run) {
  add_bins(sum, run, [](auto& s, const auto& r) { s.attempts += r.attempts, s.grown += r.grown; });
}
void add_cluster_bins(std::vector<analysis::ClusterBin>& sum, const std::vector<analysis::ClusterBin>& run) {
  add_bins(sum, run, [](auto& s, const auto& r) {
    s.periods += r.periods, s.light_inside += r.light_inside, s.area_fraction += r.area_fraction;
  });
}
void add_gas_bins(std::vector<analysis::GasBin>& sum, const std::vector<analysis::GasBin>& run) {
  add_bins(sum, run, [](auto& s, const auto& r) {
    s.periods += r.periods, s.attempts += r.attempts, s.E_Lh += r.E_Lh, s.E_Hh += r.E_Hh, s.light = s.light && r.light;
  });
}
}  // namespace

nlohmann::json run_statistics_json(const analysis::RunStatistics& s, const RunAnalysis& a, long skip) {
  using nlohmann::json;
  auto opt = [](bool ok, double x) { return ok ? number_or_null(x) : json(nullptr); };
  json list = json::array();
  for (const auto& b : s.detection.bursts)
    list.push_back({{"start", b.start + skip}, {"peak", b.peak + skip}, {"end", b.end + skip}, {"peak_E_Hh", b.peak_value},
                    {"size", b.size}});
  const bool cv = s.cv_defined();
  const json hazard = hazard_json(s.trigger_hazard, "area_fraction");
  const json after = hazard_json(s.hazard_after_burst, "time_since_burst");
  json out = {
      {"periods", s.periods},
      {"skipped_periods", skip},
      {"units", {{"time", "T"}, {"energy", "m_L (sigma omega)^2"}, {"length", "sigma"}, {"rate", "1/T"}}},
      {"burst_reference", a.reference == BurstReference::median ? "median" : "fixed_point"},
      {"burst_threshold", a.options.bursts.threshold},
      {"burst_hysteresis", a.options.bursts.hysteresis},
      {"burst_min_gap", a.options.bursts.min_gap},
      {"E_Hh_baseline", s.detection.baseline},
      {"bursts", static_cast<long>(s.detection.bursts.size())},
      {"burst_rate", s.burst_rate},
      {"burst_list", list},
      {"mean_period", opt(cv, s.intervals.mean)},
      {"cv", opt(cv, s.intervals.cv)},
      {"lv", opt(s.intervals.events >= 4, s.intervals.lv)},
      {"fano", opt(cv && s.intervals.fano > 0, s.intervals.fano)},
      {"fano_window", s.intervals.fano_window},
      {"psd_segment", s.psd_delta.segment},
      {"psd_segments", s.psd_delta.segments},
      {"psd_min_period", 1.0 / a.options.peak.max_frequency},
      {"psd_peak_period", opt(s.peak_E_Hh.found, s.peak_E_Hh.period)},
      {"psd_peak_q", opt(s.peak_E_Hh.found, s.peak_E_Hh.q)},
      {"psd_peak_p_value", opt(s.peak_E_Hh.found, s.peak_E_Hh.surrogate_p)},
      {"psd_peak_significant", s.peak_E_Hh.found && s.peak_E_Hh.surrogate_p < 0.05},
      {"psd_delta_peak_period", opt(s.peak_delta.found, s.peak_delta.period)},
      {"psd_delta_peak_q", opt(s.peak_delta.found, s.peak_delta.q)},
      {"psd_delta_peak_p_value", opt(s.peak_delta.found, s.peak_delta.surrogate_p)},
      {"psd_delta_peak_significant", s.psd_delta_significant()},
      {"psd_note", "Welch PSD (Hann, 50% overlap); the peak is the highest bin with period in [psd_min_period, segment/1.5], "
                   "its p-value against " + std::to_string(a.options.peak.surrogates) +
                   " AR(1) surrogates at that bin; significant when p < 0.05"},
      {"xcorr_lag", s.xcorr_lag},
      {"xcorr_max", s.xcorr_max},
      {"xcorr_note", "corr(E_Hh(t), sigma_Hz(t + lag)), lag in T, largest |r| within +-" + std::to_string(a.options.max_lag)},
      {"E_Hv_between_bursts", number_or_null(s.E_Hv_between)},
      {"E_Hv_in_bursts", number_or_null(s.E_Hv_in)},
      {"fixed_point_energy", a.fixed_point_energy ? json(*a.fixed_point_energy) : json(nullptr)},
      {"fixed_point_note", "stable period-1 bt orbit of one heavy grain (maps tier, with gravity if the scene has it)"},
      {"sigma_Hz_between_bursts", number_or_null(s.sigma_Hz_between)},
      {"sigma_Hz_in_bursts", number_or_null(s.sigma_Hz_in)},
      {"sigma_Hz_jump", number_or_null(s.sigma_Hz_jump)},
      {"delta_between_bursts", number_or_null(s.delta_between)},
      {"E_Lh_before_bursts", number_or_null(s.E_Lh_before)},
      {"E_Hh_before_bursts", number_or_null(s.E_Hh_before)},
      {"before_window", a.options.before_window},
      {"cluster_size_between_bursts", number_or_null(s.cluster_size_between)},
      {"cluster_area_fraction_between_bursts", number_or_null(s.cluster_area_fraction_between)},
      {"cluster_offset_between_bursts", number_or_null(s.cluster_offset_between)},
      {"light_inside_between_bursts", number_or_null(s.light_inside_between)},
      {"cluster_area_fraction_before_bursts", number_or_null(s.cluster_area_fraction_before)},
      {"light_inside_before_bursts", number_or_null(s.light_inside_before)},
      {"recompaction_time", number_or_null(s.recompaction_time)},
      {"wait_after_recompaction", number_or_null(s.wait_after_recompaction)},
      {"bursts_before_recompaction", s.bursts_before_recompaction},
      {"burst_expansion", number_or_null(s.burst_expansion)},
      {"burst_expansion_note", "ln(delta_max^2 / delta_before^2): the log of the cluster's area growth in a burst "
                               "(delta_max the largest delta before the next burst), mean over bursts"},
      {"trigger_hazard", hazard},
      {"trigger_hazard_note",
       "quiet periods (from " + std::to_string(a.options.hazard_settle) +
           " T after a burst's end to the next burst's start, before the first burst and after the last) while the "
           "largest heavy cluster holds >= " +
           number_text(a.options.hazard_min_cluster_share) +
           " of the heavy grains, by its area fraction [lo, hi): periods spent there, bursts started from there, "
           "hazard = bursts / periods (1/T); empty without the cluster columns"},
      {"hazard_after_burst", after},
      {"hazard_after_burst_note",
       "quiet periods by the time since the last burst's end [lo, hi) in T (null: no upper edge), the stretch after the "
       "last burst counted without a burst: periods spent there, bursts started there, hazard = bursts / periods (1/T)"},
      {"attempt_note", attempt_note(a.options)},
      {"recompaction_note", "after a burst's peak, periods until delta is back within " +
                                number_text(a.options.recompaction_level) +
                                " of its jump above its level before the burst; then the wait for the next burst"}};
  out.update(attempts_json(s.attempts_defined(), s.attempt_level, s.attempts, s.grown_attempts, s.periods));
  out["attempts_by_area_fraction"] = attempt_bins_json(s.attempts_by_area_fraction, "area_fraction");
  out["attempts_by_light_inside"] = attempt_bins_json(s.attempts_by_light_inside, "light_inside");
  out["attempts_after_burst"] = attempt_bins_json(s.attempts_after_burst, "time_since_burst");
  out["attempts_by_light_inside_settled"] = attempt_bins_json(s.attempts_by_light_inside_settled, "light_inside");
  out["cluster_after_burst"] = cluster_after_burst_json(s.cluster_after_burst);
  out["cluster_after_burst_note"] = cluster_after_burst_note;
  out["gas_after_burst"] = gas_after_burst_json(s.gas_after_burst);
  out["gas_after_burst_note"] = gas_after_burst_note;
  out["quiet_stretches"] = quiet_stretches_json({s.quiet});
  return out;
}

RunReport analyze_run(const RunDirectory& run, long skip, const BurstLevels& levels, int surrogates) {
  if (!fs::exists(run.observables())) throw InputError(run.dir.string() + ": no observables.h5 (not a simulate run directory?)");
  const Scene scene = load_scene(run.scene());
  if (!scene.box.has_plates()) throw InputError(run.dir.string() + ": a periodic_3d gas run has no bursts to analyse");
  if (skip < 0) skip = default_skip(static_cast<long>(read_column(run.observables(), "E_Hh").size()));
  RunReport r;
  r.setup = run_analysis(scene, levels, surrogates);
  r.skip = skip;
  r.statistics = analysis::run_statistics(read_series(run, skip), r.setup.options);
  std::vector<double> sizes;
  for (const auto& b : r.statistics.detection.bursts) sizes.push_back(b.size);
  if (sizes.size() >= 20) r.size_power_law = analysis::fit_power_law(sizes, 0, 100, 1, 10);
  if (fs::exists(run.snapshots()))
    for (const auto& entry : std::vector<fs::directory_entry>(fs::directory_iterator(run.snapshots()), {})) {
      if (entry.path().extension() != ".h5") continue;
      const Snapshot s = read_snapshot(entry.path());
      std::vector<std::uint8_t> is_heavy;
      for (int k : s.species) is_heavy.push_back(s.species_roles[k] == "heavy");
      r.segregation.push_back({s.period, analysis::segregation_index(s.position, is_heavy, s.box(0), s.box(1), s.periodic_xy)});
    }
  std::sort(r.segregation.begin(), r.segregation.end(), [](const auto& x, const auto& y) { return x.period < y.period; });
  return r;
}

nlohmann::json run_report_json(const RunReport& r) {
  nlohmann::json out = run_statistics_json(r.statistics, r.setup, r.skip);
  if (r.size_power_law) {
    const analysis::PowerLawFit& f = *r.size_power_law;
    out["burst_size_power_law"] = {{"fitted", f.fitted}, {"alpha", f.alpha}, {"alpha_error", f.alpha_error},
                                   {"s_min", f.s_min}, {"tail", f.tail}, {"ks", f.ks}, {"p_value", f.p_value}};
  } else {
    out["burst_size_power_law"] = {{"fitted", false}, {"reason", "fewer than 20 bursts"}};
  }
  nlohmann::json seg = nlohmann::json::array();
  for (const auto& p : r.segregation) seg.push_back({{"period", p.period}, {"index", p.index}});
  out["segregation"] = seg;
  out["segregation_note"] = "(f - f0)/(1 - f0), f the fraction of like neighbours closer than 1.3 sigma: 0 mixed, 1 segregated";
  return out;
}

EnsembleReport analyze_ensemble(const fs::path& dir, long skip, const BurstLevels& levels, int surrogates) {
  EnsembleRuns found = ensemble_runs(dir);
  EnsembleReport e;
  e.seeds = std::move(found.seeds);
  e.dirs = std::move(found.dirs);
  std::vector<double> pooled, means, cvs;
  for (const fs::path& run : e.dirs) {
    e.runs.push_back(analyze_run(RunDirectory{run}, skip, levels, surrogates));
    const analysis::RunStatistics& st = e.runs.back().statistics;
    for (std::size_t k = 1; k < st.peak_times.size(); ++k) pooled.push_back(st.peak_times[k] - st.peak_times[k - 1]);
    if (st.cv_defined()) means.push_back(st.intervals.mean), cvs.push_back(st.intervals.cv);
    e.significant_delta_peaks += st.psd_delta_significant() ? 1 : 0;
    add_hazard(e.trigger_hazard, st.trigger_hazard);
    add_hazard(e.hazard_after_burst, st.hazard_after_burst);
    if (st.attempts_defined()) e.attempts += st.attempts, e.grown_attempts += st.grown_attempts, e.attempt_periods += st.periods;
    add_attempt_bins(e.attempts_by_area_fraction, st.attempts_by_area_fraction);
    add_attempt_bins(e.attempts_by_light_inside, st.attempts_by_light_inside);
    add_attempt_bins(e.attempts_after_burst, st.attempts_after_burst);
    add_attempt_bins(e.attempts_by_light_inside_settled, st.attempts_by_light_inside_settled);
    add_cluster_bins(e.cluster_after_burst, st.cluster_after_burst);
    add_gas_bins(e.gas_after_burst, st.gas_after_burst);
  }
  auto mean_sd = [](const std::vector<double>& x) {
    double m = 0, v = 0;
    for (double y : x) m += y;
    m /= static_cast<double>(x.size());
    for (double y : x) v += (y - m) * (y - m);
    return std::pair{m, x.size() > 1 ? std::sqrt(v / static_cast<double>(x.size() - 1)) : analysis::RunStatistics::undefined};
  };
  e.intervals = static_cast<long>(pooled.size());
  if (pooled.size() >= 2) {
    const auto [m, sd] = mean_sd(pooled);
    const double n = static_cast<double>(pooled.size());
    e.mean_period = m;
    e.mean_period_se = sd / std::sqrt(n);
    e.cv = sd / m;
    e.cv_se = e.cv * std::sqrt((1.0 + 2.0 * e.cv * e.cv) / (2.0 * n));
  }
  if (means.size() >= 2) e.seed_mean_period_sd = mean_sd(means).second, e.seed_cv_sd = mean_sd(cvs).second;
  return e;
}

nlohmann::json ensemble_report_json(const EnsembleReport& e) {
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t k = 0; k < e.runs.size(); ++k) {
    const analysis::RunStatistics& st = e.runs[k].statistics;
    runs.push_back({{"seed", e.seeds[k]},
                    {"run", e.dirs[k].string()},
                    {"periods", st.periods},
                    {"skipped_periods", e.runs[k].skip},
                    {"bursts", st.detection.bursts.size()},
                    {"mean_period", st.cv_defined() ? number_or_null(st.intervals.mean) : nullptr},
                    {"cv", st.cv_defined() ? number_or_null(st.intervals.cv) : nullptr},
                    {"psd_delta_peak_period", st.peak_delta.found ? number_or_null(st.peak_delta.period) : nullptr},
                    {"psd_delta_significant", st.psd_delta_significant()}});
  }
  nlohmann::json out = {{"ensemble", true},
          {"runs", runs},
          {"seeds", e.seeds.size()},
          {"pooled_intervals", e.intervals},
          {"mean_period", number_or_null(e.mean_period)},
          {"mean_period_se", number_or_null(e.mean_period_se)},
          {"cv", number_or_null(e.cv)},
          {"cv_se", number_or_null(e.cv_se)},
          {"seed_mean_period_sd", number_or_null(e.seed_mean_period_sd)},
          {"seed_cv_sd", number_or_null(e.seed_cv_sd)},
          {"psd_delta_significant_runs", e.significant_delta_peaks},
          {"trigger_hazard", hazard_json(e.trigger_hazard, "area_fraction")},
          {"hazard_after_burst", hazard_json(e.hazard_after_burst, "time_since_burst")},
          {"units", {{"mean_period", "T"}, {"cv", "1"}, {"trigger_hazard", "1/T"}, {"hazard_after_burst", "1/T"}, {"attempt_rate", "1/T"}}},
          {"note", "pooled: the burst intervals of every run together; se of the mean sd/sqrt(n), of the CV "
                   "CV sqrt((1 + 2 CV^2) / (2 n)); seed_*_sd: the spread of the runs' own values over seeds; trigger_hazard, hazard_after_burst: every run's "
                   "periods and bursts per bin summed (analysis.json of a run explains them); attempts: summed over the runs "
                   "that define them"}};
  out.update(attempts_json(e.attempt_periods > 0, analysis::RunStatistics::undefined, e.attempts, e.grown_attempts,
                           e.attempt_periods));
  out.erase("attempt_level");
  out["attempts_by_area_fraction"] = attempt_bins_json(e.attempts_by_area_fraction, "area_fraction");
  out["attempts_by_light_inside"] = attempt_bins_json(e.attempts_by_light_inside, "light_inside");
  out["attempts_after_burst"] = attempt_bins_json(e.attempts_after_burst, "time_since_burst");
  out["attempts_by_light_inside_settled"] = attempt_bins_json(e.attempts_by_light_inside_settled, "light_inside");
  out["cluster_after_burst"] = cluster_after_burst_json(e.cluster_after_burst);
  out["cluster_after_burst_note"] = cluster_after_burst_note;
  out["gas_after_burst"] = gas_after_burst_json(e.gas_after_burst);
  out["gas_after_burst_note"] = gas_after_burst_note;
  std::vector<analysis::QuietSeries> quiet;
  for (const RunReport& r : e.runs) quiet.push_back(r.statistics.quiet);
  out["quiet_stretches"] = quiet_stretches_json(quiet);
  const analysis::RunStatisticsOptions used = e.runs.empty() ? analysis::RunStatisticsOptions{} : e.runs.front().setup.options;
  out["attempt_note"] = attempt_note(used);
  return out;
}

std::string spectrum_csv(const analysis::RunStatistics& st) {
  std::ostringstream csv;
  csv << "frequency[1/T],power[(m_L*(sigma*omega)^2)^2*T],power_delta[sigma^2*T]\n";  // Welch PSD of E_Hh and of delta
  for (std::size_t k = 0; k < st.psd_E_Hh.power.size(); ++k)
    csv << st.psd_E_Hh.frequency[k] << ',' << st.psd_E_Hh.power[k] << ',' << st.psd_delta.power[k] << '\n';
  return csv.str();
}

}  // namespace shallowbox::runs
