// shallowbox predict SCENE [--json]: the user's questions about a scene answered by the
// fast tiers, each answer with the tier that gave it and its expected error.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "../cli_common.hpp"
#include "shallowbox/analysis/spectrum.hpp"
#include "shallowbox/calibration/scene_answer.hpp"

namespace shallowbox::cli {

namespace {
namespace fs = std::filesystem;


// A relative error as "+16%" or "-92%" (2 significant digits), "-" when not recorded.
std::string signed_percent(const std::optional<double>& e) {
  if (!e) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%+.2g%%", 100 * *e);
  return b;
}

// x rounded to its error: the error's leading digit sets the last one kept, with 2 to 3
// significant digits (480 for 478 +- 23 %, 0.10 for 0.0971 +- 40 %).
std::string rounded(double x, double error) {
  if (!std::isfinite(x)) return "-";
  if (x == 0) return "0";
  const double e = std::isfinite(error) && error > 0 ? error : std::abs(x) * 0.01;
  const int lead = static_cast<int>(std::floor(std::log10(std::abs(x))));
  const int digits = std::clamp(lead - static_cast<int>(std::floor(std::log10(e))) + 1, 2, 3);
  const int last = lead - digits + 1;  // decade of the last digit kept
  char b[48];
  if (last >= 0) std::snprintf(b, sizeof b, "%.0f", std::round(x / std::pow(10.0, last)) * std::pow(10.0, last));
  else std::snprintf(b, sizeof b, "%.*f", -last, x);
  return b;
}

}  // namespace

void register_predict(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "predict",
      "Answer a scene's questions from the fast tiers, in seconds: (1) each species' vertical fixed\n"
      "point (the stable period-1 bottom-lid orbit of one grain, maps tier, with gravity if the\n"
      "scene has it): energy [m_L (sigma omega)^2], impact phase, multipliers, classification;\n"
      "(2) whether the heavy cluster bursts, the expected mean burst period [T], its CV and the\n"
      "PSD peak of E_Hh, from the lattice model with the scene's [lattice] values (calibrated by\n"
      "'shallowbox calibrate' when its calibration key says so) over --replicates runs of --periods.\n"
      "Every answer names its tier and its expected error: the statistical error of the replicates\n"
      "and, for a calibrated scene, the model error measured on held-out scenes (the [lattice]\n"
      "expected_period_error / expected_cv_error keys, docs/VALIDATION.md; and, where the scene\n"
      "records them, the same over the held-out scenes whose simulator bursts are regular,\n"
      "expected_*_error_regular). Those error bars are\n"
      "printed only inside the calibration's validated domain ([lattice.domain], written by\n"
      "'shallowbox validate --write-scene'); outside it the keys that lie outside come first.\n"
      "For each physics key SCENE changes from the calibrated scene, the validation runs nearest\n"
      "it on that key ([[lattice.validation]]) and their errors are listed at the end; when they\n"
      "show the model missing by more than 25 % on the period, that is said first too.\n"
      "--json prints JSON.");
  struct Args {
    SceneArguments scene;
    std::string calibration;
    bool json = false;
    long periods = 100000;
    int replicates = 8;
  };
  auto a = std::make_shared<Args>();
  a->scene.add_to(*cmd);
  cmd->add_flag("--json", a->json, "Print the answers as JSON");
  cmd->add_option("--calibration", a->calibration,
                  "A calibrated scene (from shallowbox calibrate) whose [lattice] and [analysis] to use for SCENE");
  cmd->add_option("--periods", a->periods, "Periods T per lattice run (default 100000)")->check(CLI::Range(100L, 100000000L));
  cmd->add_option("--replicates", a->replicates, "Lattice runs with seeds 1..R (default 8)")->check(CLI::Range(1, 100000));
  cmd->callback([&run, a] {
    run = [a] {
      const auto start = std::chrono::steady_clock::now();
      Scene scene = a->scene.load();
      if (!a->calibration.empty()) scene = calibration::with_calibration(scene, load_scene(a->calibration));
      if (!scene.box.has_plates()) throw BadInput(a->scene.path + ": a periodic_3d gas has no plates, fixed points or bursts");
      const calibration::SceneAnswer answer = calibration::answer_scene(scene, {a->periods, a->replicates});
      const auto& outside = answer.outside;
      const auto& nearby = answer.nearby;
      const LatticeSettings ls = scene.lattice.value_or(LatticeSettings{});
      // The record: every answer with its tier, units and errors.
      nlohmann::json out = {{"scene", a->scene.path},
                            {"calibration_file", a->calibration.empty() ? nlohmann::json(nullptr) : nlohmann::json(a->calibration)},
                            {"units", {{"time", "T"}, {"energy", "m_L (sigma omega)^2"}, {"phase", "rad, drive phase"}}}};
      nlohmann::json fps = nlohmann::json::array();
      for (const calibration::FixedPointAnswer& fp : answer.fixed_points) {
        nlohmann::json f = {{"species", fp.species},
                            {"tier", std::string("impact map") + (scene.drive.gravity ? " with gravity" : " without gravity")},
                            {"expected_error", "Newton residual <= " + number_text(answer.newton_tolerance) +
                                                   "; the simulator's lone grain agrees to 1e-14 (shallowbox ladder)"}};
        if (!fp.found) {
          f["found"] = false;
          f["note"] = "no period-1 bottom-lid orbit at these parameters";
        } else {
          f["found"] = true;
          f["stable"] = fp.stable;
          f["vertical_energy"] = fp.vertical_energy;
          f["bottom_impact_phase"] = fp.bottom_impact_phase;
          f["bottom_impact_velocity"] = fp.bottom_impact_velocity;
          f["classification"] = fp.classification;
          f["transverse_classification"] = fp.transverse_classification;
          f["largest_multiplier"] = fp.largest_multiplier;
          f["largest_transverse_multiplier"] = fp.largest_transverse_multiplier;
          f["orbits_found"] = fp.orbits_found;
        }
        f["wall_seconds"] = fp.wall_seconds;
        fps.push_back(f);
      }
      out["fixed_points"] = fps;
      nlohmann::json domain = {{"recorded", answer.domain_recorded}, {"inside", answer.errors_apply}};
      nlohmann::json departures = nlohmann::json::array();
      for (const auto& d : outside)
        departures.push_back(!d.setting.empty() ? nlohmann::json{{"key", d.key}, {"value", d.setting}, {"validated", nullptr}}
                             : d.unvalidated    ? nlohmann::json{{"key", d.key}, {"value", d.value}, {"validated", nullptr}}
                                                : nlohmann::json{{"key", d.key}, {"value", d.value}, {"validated", {d.min, d.max}}});
      domain["outside"] = departures;
      out["domain"] = domain;
      nlohmann::json near = nlohmann::json::array();
      for (const auto& n : nearby) {
        nlohmann::json list = nlohmann::json::array();
        for (std::size_t k = 0; k < n.nearest.size(); ++k) {
          const auto& r = n.nearest[k];
          list.push_back({{"run", r.run}, {"training", r.training},
                          {"value", n.setting ? nlohmann::json(n.value_text) : nlohmann::json(n.nearest_value[k])},
                          {"simulator_bursts", r.simulator_bursts}, {"model_bursts", r.model_bursts},
                          {"period_error", r.period_error ? nlohmann::json(*r.period_error) : nlohmann::json(nullptr)},
                          {"cv_error", r.cv_error ? nlohmann::json(*r.cv_error) : nlohmann::json(nullptr)}});
        }
        near.push_back({{"key", n.key},
                        {"value", n.setting ? nlohmann::json(n.value_text) : nlohmann::json(n.value)},
                        {"calibrated_value", n.setting ? nlohmann::json(n.reference_text) : nlohmann::json(n.reference)},
                        {"nearest_runs", list}});
      }
      out["nearest_validation"] = near;
      const bool calibrated = answer.calibrated, errors_apply = answer.errors_apply;
      nlohmann::json b;
      if (answer.burst_tier == calibration::BurstTier::none) {
        b = {{"occur", nullptr}, {"tier", "none"}, {"note", answer.no_burst_note}};
      } else if (answer.burst_tier == calibration::BurstTier::impact_map) {
        b = {{"occur", false}, {"tier", "impact map"}, {"note", answer.no_burst_note}};
      } else {
        const calibration::BurstPrediction& pr = answer.bursts;
        const calibration::StatisticVector& v = pr.value;
        b = {{"occur", pr.occur},
             {"tier", std::string("lattice chain reaction, ") +
                          (calibrated ? "calibrated ([lattice] calibration)" : "uncalibrated (defaults and [lattice] values; run shallowbox calibrate)")},
             {"calibration", calibrated ? nlohmann::json(ls.calibration) : nlohmann::json(nullptr)},
             {"bursts_found", pr.bursts},
             {"periods_simulated", pr.periods},
             {"replicates", a->replicates},
             {"site_updates", pr.site_updates}};
        if (pr.occur) {
          b["mean_period"] = v.mean_period();
          b["cv"] = number_or_null(v.cv());
          b["statistical_error"] = {{"mean_period", number_or_null(pr.period_error)}, {"cv", number_or_null(pr.cv_error)},
                                    {"note", "standard error over the replicates"}};
          b["psd_peak_period"] = pr.peak.found ? nlohmann::json(pr.peak.period) : nlohmann::json(nullptr);
          b["psd_peak_q"] = pr.peak.found ? nlohmann::json(pr.peak.q) : nlohmann::json(nullptr);
          b["regularity"] = !std::isfinite(v.cv()) ? "unknown" : v.cv() < 0.3 ? "almost periodic" : v.cv() < 0.7 ? "irregular" : "random (Poisson-like)";
          b["mean_peak_E_Hh"] = number_or_null(v.mean_peak());
          b["delta_jump"] = number_or_null(v.delta_jump());
        } else {
          b["mean_period_lower_bound"] = static_cast<double>(pr.periods) / (static_cast<double>(pr.bursts) + 1.0);
          b["note"] = "fewer than 3 bursts per run of " + std::to_string(a->periods) + " periods (" + std::to_string(pr.bursts) +
                      " in " + std::to_string(a->replicates) + " runs): bursts do not recur";
          if (pr.gathering_rate == 0 && pr.recompression_rate == 0)
            b["note"] = b["note"].get<std::string>() +
                        "; nothing recompacts the cluster after a burst (no bowl to gather it, recompression_rate 0)";
        }
        if ((ls.expected_period_error || ls.expected_cv_error) && errors_apply) {
          b["expected_model_error"] = {{"mean_period", number_or_null(ls.expected_period_error.value_or(std::nan("")))},
                                       {"cv", number_or_null(ls.expected_cv_error.value_or(std::nan("")))},
                                       {"relative", true},
                                       {"source", "held-out scenes against the simulator (docs/VALIDATION.md)"}};
          if (ls.expected_period_error && ls.expected_period_error_regular && ls.regular_scenes)
            b["expected_model_error"]["regular"] = {
                {"mean_period", *ls.expected_period_error_regular},
                {"cv", number_or_null(ls.expected_cv_error_regular.value_or(std::nan("")))},
                {"scenes", *ls.regular_scenes},
                {"note", "over the held-out scenes whose simulator bursts are regular (CV < 1), the frozen spells left out"}};
        } else if (ls.expected_period_error || ls.expected_cv_error)
          b["expected_model_error"] = {
              {"mean_period", nullptr}, {"cv", nullptr},
              {"source", ls.domain.empty() ? "unknown: the calibration records no validated domain ([lattice.domain])"
                                           : "unknown: the scene lies outside the validated domain (its keys are listed first; in --json under domain.outside)"}};
        else
          b["expected_model_error"] = {{"mean_period", nullptr}, {"cv", nullptr},
                                       {"source", "unknown: no held-out validation recorded in [lattice] expected_*_error"}};
        const AnalysisSettings as = scene.analysis.value_or(AnalysisSettings{});
        b["detection"] = {{"reference", as.burst_reference == BurstReference::median ? "median" : "fixed_point"},
                          {"threshold", as.burst_threshold}, {"hysteresis", as.burst_hysteresis}, {"min_gap", as.burst_min_gap}};
        b["excitation_energy"] = pr.excitation_energy;
        b["relaxation_rate"] = pr.relaxation_rate;
        b["gathering_rate"] = pr.gathering_rate;
        b["recompression_rate"] = pr.recompression_rate;
        b["edge_trigger"] = pr.edge_trigger;
        b["expansion"] = pr.expansion;
        if (pr.front_noise > 0)
          b["dephasing"] = {{"front_noise", pr.front_noise}, {"gas_exposure", pr.gas_exposure}, {"kick_response", pr.kick_response},
                            {"excited_weight", pr.excited_weight},
                            {"trap_intake", pr.trap_intake}, {"trap_release", pr.trap_release},
                            {"note", "fronts pass times 1 - 1/sqrt(1 + 2 V), V = front_noise (trapped light grains + "
                                     "gas_exposure + excited_weight x excited heavy grains) / heavy grains (docs/lattice.md, "
                                     "Dephasing); trap_release per period"}};
        b["rates_unit"] = "per period T";
        b["wall_seconds"] = pr.wall_seconds;
      }
      out["bursts"] = b;
      out["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();  // with loading
      if (a->json) {
        std::cout << out.dump(2) << "\n";
        return exit_ok;
      }
      std::printf("%s\n", a->scene.path.c_str());
      if (!outside.empty()) {
        std::printf("OUTSIDE THE VALIDATED DOMAIN: the burst answer below is the model's, without error bars:\n");
        for (const auto& d : outside) {
          if (d.unvalidated) {
            std::printf("  %s = %s: never validated\n", d.key.c_str(),
                        d.setting.empty() ? number_text(d.value).c_str() : ("\"" + d.setting + "\"").c_str());
            continue;
          }
          const double edge = d.value < d.min ? d.min : d.max, by = edge != 0 ? (d.value - edge) / std::abs(edge) : 0.0;
          std::printf("  %s = %s: %s%% %s the validated %s%s\n", d.key.c_str(), number_text(d.value).c_str(),
                      number_text(std::round(std::abs(by) * 1000) / 10).c_str(), d.value < d.min ? "below" : "above",
                      number_text(d.min).c_str(), d.min == d.max ? " (never varied)" : (" to " + number_text(d.max)).c_str());
        }
      }
      // Said first, like the domain: where the validation runs nearest this scene show the model
      // missing by more than 25 % on the period, or wrong about whether bursts come.
      for (const auto& n : nearby) {
        std::string missed;
        for (std::size_t k = 0; k < n.nearest.size(); ++k) {
          const auto& r = n.nearest[k];
          const bool wrong = r.simulator_bursts != r.model_bursts || (r.period_error && std::abs(*r.period_error) > 0.25);
          if (wrong)
            missed += (missed.empty() ? "" : ", ") + (n.setting ? n.value_text : number_text(n.nearest_value[k])) + " (" +
                      (r.simulator_bursts != r.model_bursts ? std::string("occurrence wrong") : "period " + signed_percent(r.period_error)) +
                      ")";
        }
        if (!missed.empty())
          std::printf("NEAR WHERE THE MODEL FAILS: %s = %s; the validation runs nearest it, at %s, show the model missing the "
                      "simulator by more than 25%% (listed at the end)\n",
                      n.key.c_str(), (n.setting ? n.value_text : number_text(n.value)).c_str(), missed.c_str());
      }
      std::printf("Fixed points (%s):\n", fps.empty() ? "-" : fps.front()["tier"].get<std::string>().c_str());
      for (const auto& f : fps) {
        if (!f["found"].get<bool>()) {
          std::printf("  %-8s none (%s)\n", f["species"].get<std::string>().c_str(), f["note"].get<std::string>().c_str());
          continue;
        }
        std::printf("  %-8s E_v = %.6g m_L (sigma omega)^2, bottom impact at phase %.4f rad, %s, %s (|lambda| %.3g, transverse %.3g)\n",
                    f["species"].get<std::string>().c_str(), f["vertical_energy"].get<double>(),
                    f["bottom_impact_phase"].get<double>(), f["stable"].get<bool>() ? "stable" : "unstable",
                    f["classification"].get<std::string>().c_str(), f["largest_multiplier"].get<double>(),
                    f["largest_transverse_multiplier"].get<double>());
      }
      std::printf("Bursts (%s):\n", b["tier"].get<std::string>().c_str());
      if (b["occur"].is_boolean() && b["occur"].get<bool>()) {
        // Each number rounded to its error: the held-out model error where it applies, else the
        // replicates' statistical error (the model's own scatter, not its distance from the simulator).
        const auto& me = b["expected_model_error"];
        const auto& se = b["statistical_error"];
        const double period = b["mean_period"].get<double>(), cv = b["cv"].is_number() ? b["cv"].get<double>() : std::nan("");
        auto absolute = [](const nlohmann::json& rel, const nlohmann::json& stat, double x) {
          return rel.is_number() ? rel.get<double>() * x : stat.is_number() ? stat.get<double>() : std::nan("");
        };
        const double ep = absolute(me["mean_period"], se["mean_period"], period), ec = absolute(me["cv"], se["cv"], cv);
        std::printf("  yes: mean period %s T, CV %s, %s\n", rounded(period, ep).c_str(), rounded(cv, ec).c_str(),
                    b["regularity"].get<std::string>().c_str());
        auto percent = [](const nlohmann::json& x) { return number_text(std::round(100 * x.get<double>())); };
        if (me["mean_period"].is_number() && me.contains("regular"))
          std::printf("  expected error (held-out scenes, docs/VALIDATION.md): period +- %s%%, CV +- %s%% where the\n"
                      "  simulator's bursts are regular (%s scenes); +- %s%%, +- %s%% over all, frozen spells included\n",
                      percent(me["regular"]["mean_period"]).c_str(), percent(me["regular"]["cv"]).c_str(),
                      number_text(me["regular"]["scenes"].get<double>()).c_str(), percent(me["mean_period"]).c_str(),
                      percent(me["cv"]).c_str());
        else if (me["mean_period"].is_number())
          std::printf("  expected error (held-out scenes, docs/VALIDATION.md): period +- %s%%, CV +- %s%%\n",
                      percent(me["mean_period"]).c_str(), percent(me["cv"]).c_str());
        else
          std::printf("  expected model error: %s; statistical: period +- %s T, CV +- %s\n", me["source"].get<std::string>().c_str(),
                      rounded(ep, ep / 10).c_str(), rounded(ec, ec / 10).c_str());
        if (b["psd_peak_period"].is_number())
          std::printf("  PSD peak of E_Hh at %s T (Q %.2g)\n", rounded(b["psd_peak_period"].get<double>(), ep).c_str(),
                      b["psd_peak_q"].get<double>());
      } else {
        std::printf("  %s%s\n", b["occur"].is_boolean() ? "no: " : "", b["note"].get<std::string>().c_str());
      }
      if (!nearby.empty()) {
        std::printf("What the validation measured nearest this scene (errors: (model - simulator) / simulator):\n");
        for (const auto& n : nearby) {
          if (n.setting)
            std::printf("  %s = \"%s\" (calibrated scene: \"%s\"):", n.key.c_str(), n.value_text.c_str(), n.reference_text.c_str());
          else
            std::printf("  %s = %s (calibrated scene: %s):", n.key.c_str(), number_text(n.value).c_str(), number_text(n.reference).c_str());
          if (n.nearest.empty()) std::printf(" no validation run had this value");
          for (std::size_t k = 0; k < n.nearest.size(); ++k) {
            const auto& r = n.nearest[k];
            std::string found;
            if (r.simulator_bursts != r.model_bursts)
              found = r.simulator_bursts ? "the simulator bursts, the model does not" : "the model bursts, the simulator does not";
            else if (!r.simulator_bursts)
              found = "neither bursts (right)";
            else
              found = "period " + signed_percent(r.period_error) + ", CV " + signed_percent(r.cv_error);
            std::printf("%s at %s: %s%s", k ? ";" : "", n.setting ? ("\"" + n.value_text + "\"").c_str() : number_text(n.nearest_value[k]).c_str(),
                        found.c_str(), r.training ? " (training)" : "");
          }
          std::printf("\n");
        }
      }
      std::printf("Answered in %.2f s.\n", out["wall_seconds"].get<double>());
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
