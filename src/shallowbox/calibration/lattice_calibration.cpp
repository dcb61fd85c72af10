#include "shallowbox/calibration/lattice_calibration.hpp"
#include "shallowbox/core/errors.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <nlopt.hpp>
#include <stdexcept>

#include "shallowbox/lattice/lattice_scene.hpp"

namespace shallowbox::calibration {

namespace {

// The keys that are optional in LatticeSettings (unset: derived).
void find_key(const std::string& key) {
  const auto& keys = fittable_keys();
  if (std::find(keys.begin(), keys.end(), key) != keys.end()) return;
  std::string names;
  for (const auto& f : keys) names += (names.empty() ? "" : ", ") + f;
  throw InputError("lattice." + key + ": not a fittable lattice parameter; fittable: " + names);
}

std::string text(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

}  // namespace

const std::vector<std::string>& fittable_keys() {
  static const std::vector<std::string> keys = {
      "edge_trigger",     "impurity_trigger", "propagation",        "compaction_threshold", "compaction_width",
      "impurity_damping", "expansion",        "recompression_rate", "impurity_fraction",    "hole_fraction",
      "relaxation_rate",  "excitation_share", "trigger_gating",     "gathering_rate",       "gathering_share",
      "light_trigger",    "light_kick_expansion", "dephasing",        "trap_intake",          "trap_release"};
  return keys;
}

std::vector<FreeParameter> default_free_parameters() {
  return {{"edge_trigger", 1e-6, 1e-2, true},
          {"recompression_rate", 1e-4, 0.05, true},
          {"propagation", 0.3, 1.0, false},
          {"expansion", 0.02, 0.9, false},
          {"excitation_share", 0.005, 1.0, true}};
}

// Through core's key table: the fittable keys are a choice among its [lattice] rows.
double lattice_value(const LatticeSettings& l, const std::string& key) {
  find_key(key);
  return lattice_number(l, key);
}

void set_lattice_value(LatticeSettings& l, const std::string& key, double value) {
  find_key(key);
  set_lattice_number(l, key, value);
}

void finish_target(CalibrationTarget& t) {
  t.value = summarize(t.samples);
  t.error = bootstrap_errors(t.samples);
}

LatticeObjective::LatticeObjective(std::vector<CalibrationTarget> targets, std::vector<FreeParameter> free,
                                   ObjectiveOptions options)
    : targets_(std::move(targets)), free_(std::move(free)), options_(options) {
  if (targets_.empty()) throw InputError("calibration: no target run");
  if (free_.empty()) throw InputError("calibration: no free parameter");
  if (options_.replicates < 1) throw InputError("calibration: replicates must be >= 1");
  for (std::size_t i = 0; i < free_.size(); ++i) {
    const FreeParameter& f = free_[i];
    find_key(f.key);
    for (std::size_t j = 0; j < i; ++j)
      if (free_[j].key == f.key) throw InputError("lattice." + f.key + ": given twice as a free parameter");
    const std::string where = "lattice." + f.key + " bounds " + text(f.lower) + ":" + text(f.upper);
    if (!(f.lower < f.upper)) throw InputError(where + ": expected lower < upper");
    // Each bound set on the first target's scene and loaded: what the loader refuses, with its words.
    for (const double bound : {f.lower, f.upper}) {
      Scene s = targets_.front().scene;
      if (!s.lattice) s.lattice = LatticeSettings{};
      set_lattice_value(*s.lattice, f.key, bound);
      try {
        parse_scene(to_toml(s), "bounds");
      } catch (const SceneError& e) {
        std::string why = e.messages().front();
        if (const auto at = why.find(": "); at != std::string::npos && why.rfind("bounds:", 0) == 0) why.erase(0, at + 2);
        throw InputError(where + ": outside the key's range: " + why);
      }
    }
    if (f.log_scale && f.lower <= 0) throw InputError(where + ": a logarithmic search needs lower > 0");
  }
  for (std::size_t t = 0; t < targets_.size(); ++t) {
    if (targets_[t].samples.bursts() < 3)
      throw InputError(targets_[t].name + ": " + std::to_string(targets_[t].samples.bursts()) +
                                  " bursts; calibration needs at least 3 in every run");
    lattice::lattice_parameters(scene_with(t, to_values(std::vector<double>(free_.size(), 0.5))));  // throws if not derivable
  }
}

std::vector<double> LatticeObjective::to_values(const std::vector<double>& u) const {
  std::vector<double> v(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    const FreeParameter& f = free_[i];
    const double x = std::clamp(u[i], 0.0, 1.0);
    v[i] = f.log_scale ? f.lower * std::pow(f.upper / f.lower, x) : f.lower + x * (f.upper - f.lower);
  }
  return v;
}

std::vector<double> LatticeObjective::to_unit(const std::vector<double>& values) const {
  std::vector<double> u(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const FreeParameter& f = free_[i];
    const double x = std::clamp(values[i], f.lower, f.upper);
    u[i] = f.log_scale ? std::log(x / f.lower) / std::log(f.upper / f.lower) : (x - f.lower) / (f.upper - f.lower);
  }
  return u;
}

Scene LatticeObjective::scene_with(std::size_t t, const std::vector<double>& values) const {
  const CalibrationTarget& target = targets_[t];
  Scene s = target.scene;
  if (!s.lattice) s.lattice = LatticeSettings{};
  for (std::size_t i = 0; i < free_.size(); ++i) set_lattice_value(*s.lattice, free_[i].key, values[i]);
  s.lattice->quiescent_energy = target.baseline;
  s.lattice->periods = options_.periods > 0 ? options_.periods : target.samples.periods;
  return s;
}

LatticeObjective LatticeObjective::with(std::vector<CalibrationTarget> targets, std::uint64_t seed) const {
  LatticeObjective o = *this;
  o.targets_ = std::move(targets);
  o.options_.seed = seed;
  return o;
}

std::vector<BurstSamples> run_jobs_here(long jobs, const std::function<BurstSamples(long)>& job) {
  std::vector<BurstSamples> out(static_cast<std::size_t>(jobs));
#pragma omp parallel for schedule(dynamic, 1)
  for (long j = 0; j < jobs; ++j) out[static_cast<std::size_t>(j)] = job(j);
  return out;
}

Evaluation LatticeObjective::evaluate_unit(const std::vector<double>& u) const {
  const std::vector<double> values = to_values(u);
  const long jobs = static_cast<long>(targets_.size()) * options_.replicates;
  std::vector<lattice::ChainReactionParameters> parameters;
  std::vector<long> periods;
  for (std::size_t t = 0; t < targets_.size(); ++t) {
    const Scene s = scene_with(t, values);
    parameters.push_back(lattice::lattice_parameters(s).parameters);
    periods.push_back(s.lattice->periods);
  }
  const std::vector<BurstSamples> samples = options_.runner(jobs, [&](long j) {
    const std::size_t t = static_cast<std::size_t>(j / options_.replicates);
    lattice::ChainReactionParameters p = parameters[t];
    p.seed = options_.seed + static_cast<std::uint64_t>(j % options_.replicates);
    lattice::ChainReaction model(p);
    // Only the two series the statistics read, period by period (not every observable's row).
    std::vector<double> e(static_cast<std::size_t>(periods[t])), d(e.size());
    for (std::size_t k = 0; k < e.size(); ++k) model.step(), e[k] = model.last().E_Hh, d[k] = model.last().delta;
    BurstStatisticsOptions so = options_.statistics;
    // Judged against what the run was: its quiet level, or its scene's fixed point.
    so.bursts.baseline = targets_[t].detection_baseline > 0 ? targets_[t].detection_baseline : targets_[t].baseline;
    so.bursts.size_above_median = options_.statistics.fixed_point_reference;
    return burst_samples(e, d, so);
  });
  Evaluation ev;
  std::vector<double> r;
  for (std::size_t t = 0; t < targets_.size(); ++t) {
    BurstSamples pooled;
    for (int k = 0; k < options_.replicates; ++k) pooled.append(samples[t * static_cast<std::size_t>(options_.replicates) + k]);
    const StatisticVector m = summarize(pooled);
    ev.model.push_back(m);
    ev.model_bursts.push_back(pooled.bursts());
    const CalibrationTarget& target = targets_[t];
    for (int k = 0; k < statistic_count; ++k) {
      if (!options_.use[k] || !std::isfinite(target.value[k])) continue;
      const double se = std::hypot(std::isfinite(target.error[k]) ? target.error[k] : 0.0,
                                   options_.relative_floor * target.value[k]);
      r.push_back(std::isfinite(m[k]) ? (m[k] - target.value[k]) / std::max(se, 1e-300) : options_.undefined_penalty);
    }
  }
  ev.residuals = Eigen::Map<Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
  ev.chi2 = ev.residuals.squaredNorm();
  return ev;
}

Method method_from_string(const std::string& name) {
  if (name == "bobyqa") return Method::bobyqa;
  if (name == "neldermead") return Method::nelder_mead;
  if (name == "crs2") return Method::crs2;
  if (name == "direct") return Method::direct;
  throw InputError("method " + name + ": expected bobyqa, neldermead (local) or crs2, direct (global)");
}

std::string to_string(Method m) {
  switch (m) {
    case Method::bobyqa: return "bobyqa";
    case Method::nelder_mead: return "neldermead";
    case Method::crs2: return "crs2";
    case Method::direct: return "direct";
  }
  return "?";
}

namespace {

nlopt::algorithm algorithm_of(Method m) {
  switch (m) {
    case Method::bobyqa: return nlopt::LN_BOBYQA;
    case Method::nelder_mead: return nlopt::LN_NELDERMEAD;
    case Method::crs2: return nlopt::GN_CRS2_LM;
    case Method::direct: return nlopt::GN_DIRECT_L;
  }
  return nlopt::LN_NELDERMEAD;
}

std::string result_text(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "objective below the stop value";
    case nlopt::FTOL_REACHED: return "objective converged (ftol)";
    case nlopt::XTOL_REACHED: return "parameters converged (xtol)";
    case nlopt::MAXEVAL_REACHED: return "evaluation budget used up";
    case nlopt::MAXTIME_REACHED: return "time budget used up";
    case nlopt::ROUNDOFF_LIMITED: return "stopped by round-off";
    case nlopt::FORCED_STOP: return "stopped";
    default: return "failure";
  }
}

// Minimise over the unit cube from u (in place); returns NLopt's status text.
struct Minimiser {
  Minimiser(const LatticeObjective& o, const CalibrationProgress* p)
      : objective(o), progress(p), dimension(static_cast<std::size_t>(o.dimension())) {}
  const LatticeObjective& objective;
  int evaluations = 0;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_u;
  const CalibrationProgress* progress = nullptr;

  double operator()(const std::vector<double>& u) {
    const double f = objective.evaluate_unit(u).chi2;
    ++evaluations;
    if (f < best) best = f, best_u = u;
    if (progress && *progress) (*progress)(evaluations, best);
    return f;
  }
  std::string run(Method m, std::vector<double>& u, int max_evaluations, double xtol) {
    const unsigned n = static_cast<unsigned>(u.size());
    nlopt::opt opt(algorithm_of(m), n);
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    opt.set_maxeval(max_evaluations);
    opt.set_xtol_rel(xtol);
    if (m == Method::bobyqa || m == Method::nelder_mead) opt.set_initial_step(std::vector<double>(n, 0.15));
    opt.set_min_objective(
        [](unsigned, const double* x, double*, void* data) {
          auto* self = static_cast<Minimiser*>(data);
          return (*self)(std::vector<double>(x, x + self->dimension));
        },
        this);
    double f = 0;
    std::string status;
    try {
      status = result_text(opt.optimize(u, f));
    } catch (const nlopt::roundoff_limited&) {
      status = "stopped by round-off";
    } catch (const std::exception& e) {
      status = std::string("NLopt failure: ") + e.what();
    }
    if (!best_u.empty()) u = best_u;
    return status;
  }
  std::size_t dimension;
};

}  // namespace

CalibrationResult calibrate(const LatticeObjective& objective, const CalibrationOptions& options,
                            const CalibrationProgress& progress) {
  const auto start_time = std::chrono::steady_clock::now();
  const int n = objective.dimension();
  CalibrationResult result;
  std::vector<double> start_values = options.start;
  if (start_values.empty()) {
    const Scene& s = objective.targets().front().scene;
    const LatticeSettings l = s.lattice.value_or(LatticeSettings{});
    for (const auto& f : objective.free()) {
      double v = lattice_value(l, f.key);
      if (!std::isfinite(v)) v = f.log_scale ? std::sqrt(f.lower * f.upper) : 0.5 * (f.lower + f.upper);
      start_values.push_back(v);
    }
  }
  if (static_cast<int>(start_values.size()) != n) throw InputError("calibrate: start has the wrong size");
  std::vector<double> u = objective.to_unit(start_values);
  Minimiser minimiser(objective, &progress);
  result.chi2_start = minimiser(u);
  const bool global = options.method == Method::crs2 || options.method == Method::direct;
  result.status = minimiser.run(options.method, u, options.max_evaluations, options.relative_tolerance);
  // A local simplex or trust region collapses in the curved, slightly rough valleys of a
  // stochastic objective: restart it from the best point while that still pays and the
  // budget lasts.
  for (int restart = 0; !global && restart < options.restarts; ++restart) {
    const double before = minimiser.best;
    const int left = options.max_evaluations - minimiser.evaluations;
    if (left < 4 * n) break;
    minimiser.run(options.method, u, left, options.relative_tolerance);
    if (!(minimiser.best < before * (1 - 1e-3))) break;
    result.status += "; restarted";
  }
  if (global && options.polish) {
    result.status += "; polished by neldermead: " +
                     minimiser.run(Method::nelder_mead, u, options.polish_evaluations, options.relative_tolerance);
  }
  u = minimiser.best_u;
  result.best = objective.evaluate_unit(u);
  result.evaluations = minimiser.evaluations;
  result.degrees_of_freedom = static_cast<int>(result.best.residuals.size()) - n;

  // Gauss-Newton covariance in the unit cube from central differences of the residuals.
  const Eigen::Index m = result.best.residuals.size();
  Eigen::MatrixXd J(m, n);
  for (int i = 0; i < n; ++i) {
    std::vector<double> up = u, down = u;
    up[i] = std::min(1.0, u[i] + options.difference_step);
    down[i] = std::max(0.0, u[i] - options.difference_step);
    J.col(i) = (objective.evaluate_unit(up).residuals - objective.evaluate_unit(down).residuals) / (up[i] - down[i]);
    result.evaluations += 2;
  }
  const Eigen::MatrixXd H = J.transpose() * J;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n, n);
  std::vector<bool> unfixed(static_cast<std::size_t>(n), false);
  for (int k = 0; k < n; ++k) {
    const double lambda = eig.eigenvalues()(k);
    const Eigen::VectorXd v = eig.eigenvectors().col(k);
    if (lambda > 1e-10 * largest && lambda > 0) cov += v * v.transpose() / lambda;
    else
      for (int i = 0; i < n; ++i)
        if (std::abs(v(i)) > 0.1) unfixed[static_cast<std::size_t>(i)] = true;
  }
  result.correlation = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j && cov(i, i) > 0 && cov(j, j) > 0) result.correlation(i, j) = cov(i, j) / std::sqrt(cov(i, i) * cov(j, j));

  const std::vector<double> values = objective.to_values(u);
  for (int i = 0; i < n; ++i) {
    const FreeParameter& f = objective.free()[static_cast<std::size_t>(i)];
    ParameterEstimate e{f.key, values[static_cast<std::size_t>(i)], f.lower, f.upper, 0, 0, 0};
    const double se_u = std::sqrt(std::max(0.0, cov(i, i)));
    const double scale = f.log_scale ? e.value * std::log(f.upper / f.lower) : f.upper - f.lower;
    e.standard_error = unfixed[static_cast<std::size_t>(i)] ? std::numeric_limits<double>::infinity() : se_u * scale;
    e.bootstrap_low = e.bootstrap_high = e.value;
    result.parameters.push_back(e);
  }

  // Bootstrap: resampled targets, fresh common random numbers, a short local refit.
  if (options.bootstrap > 0) {
    std::vector<std::vector<double>> draws(static_cast<std::size_t>(n));
    for (int b = 0; b < options.bootstrap; ++b) {
      std::vector<CalibrationTarget> resampled = objective.targets();
      for (auto& t : resampled) {
        t.samples = resample(t.samples, 1000 + static_cast<std::uint64_t>(b));
        t.value = summarize(t.samples);  // errors kept: the same weights
      }
      const LatticeObjective o = objective.with(std::move(resampled), objective.options().seed + 7919 * (b + 1));
      Minimiser refit(o, nullptr);
      std::vector<double> ub = u;
      refit(ub);
      refit.run(Method::nelder_mead, ub, options.bootstrap_evaluations, options.relative_tolerance);
      result.evaluations += refit.evaluations;
      const std::vector<double> vb = o.to_values(refit.best_u);
      for (int i = 0; i < n; ++i) draws[static_cast<std::size_t>(i)].push_back(vb[static_cast<std::size_t>(i)]);
      ++result.bootstrap_done;
      if (progress) progress(result.evaluations, minimiser.best);
    }
    for (int i = 0; i < n; ++i) {
      auto& d = draws[static_cast<std::size_t>(i)];
      std::sort(d.begin(), d.end());
      auto quantile = [&d](double q) {
        const double pos = q * static_cast<double>(d.size() - 1);
        const std::size_t k = static_cast<std::size_t>(pos);
        const double w = pos - static_cast<double>(k);
        return k + 1 < d.size() ? (1 - w) * d[k] + w * d[k + 1] : d[k];
      };
      result.parameters[static_cast<std::size_t>(i)].bootstrap_low = quantile(0.16);
      result.parameters[static_cast<std::size_t>(i)].bootstrap_high = quantile(0.84);
    }
  }
  result.message = "chi2 " + text(result.chi2_start) + " -> " + text(result.best.chi2) + " in " +
                   std::to_string(result.evaluations) + " evaluations (" + to_string(options.method) + ")";
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

Scene calibrated_scene(const Scene& scene, const LatticeObjective& objective, const CalibrationResult& result,
                       const std::string& provenance) {
  Scene calibrated = scene;
  if (!calibrated.lattice) calibrated.lattice = LatticeSettings{};
  const auto& free = objective.free();
  std::vector<double> values;
  for (const auto& p : result.parameters) values.push_back(p.value);
  for (std::size_t i = 0; i < free.size(); ++i) set_lattice_value(*calibrated.lattice, free[i].key, values[i]);
  std::vector<double> shares;
  for (std::size_t t = 0; t < objective.targets().size(); ++t) {
    const double excitation = lattice::lattice_parameters(objective.scene_with(t, values)).parameters.excitation_energy;
    shares.push_back(objective.targets()[t].baseline / excitation);
  }
  std::sort(shares.begin(), shares.end());
  if (!calibrated.lattice->quiescent_energy && !shares.empty()) calibrated.lattice->quiescent_share = shares[shares.size() / 2];
  calibrated.lattice->calibration = provenance;
  // The detection the statistics were matched with, so predictions use the same.
  AnalysisSettings detection = scene.analysis.value_or(AnalysisSettings{});
  const analysis::BurstOptions& b = objective.options().statistics.bursts;
  detection.burst_threshold = b.threshold;
  detection.burst_hysteresis = b.hysteresis;
  detection.burst_min_gap = b.min_gap;
  calibrated.analysis = detection;
  calibrated.lattice->expected_period_error.reset();  // set only by held-out validation
  calibrated.lattice->expected_cv_error.reset();
  calibrated.lattice->expected_period_error_regular.reset();
  calibrated.lattice->expected_cv_error_regular.reset();
  calibrated.lattice->regular_scenes.reset();
  parse_scene(to_toml(calibrated), "the calibrated scene");  // what is written must load
  return calibrated;
}

}  // namespace shallowbox::calibration
