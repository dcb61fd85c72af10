// shallowbox continue SCENE --species NAME --param KEY --from A --to B: orbit branches.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../cli_common.hpp"
#include "maps_common.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/maps/closed_form.hpp"
#include "shallowbox/maps/continuation.hpp"

namespace shallowbox::cli {

namespace {

nlohmann::json multipliers_json(const maps::Stability& s) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& z : s.multipliers) out.push_back({z.real(), z.imag()});
  return out;
}

// The runs of equal stability along a branch: [{"stable", "from", "to"}, ...] in the order
// followed (a segment ends where the next begins, at the point where the stability changes).
nlohmann::json stable_segments(const maps::Branch& b) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < b.points.size();) {
    const bool stable = b.points[i].orbit.stable();
    std::size_t j = i;
    while (j + 1 < b.points.size() && b.points[j + 1].orbit.stable() == stable) ++j;
    const double to = j + 1 < b.points.size() ? b.points[j + 1].param : b.points[j].param;
    out.push_back({{"stable", stable}, {"from", b.points[i].param}, {"to", to}});
    i = j + 1;
  }
  return out;
}

}  // namespace

void register_continue(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "continue",
      "Continue the periodic orbits of one grain in a scene parameter (pseudo-arclength): find\n"
      "every orbit of the period at KEY = A, follow each branch until KEY leaves [A, B], and\n"
      "locate folds, flips, Neimark-Sacker and branch points, grazing, border collisions\n"
      "(biparabolic switch) and stick/slip changes. --out FILE.csv: one row per branch point\n"
      "(units in the header), special points flagged; FILE.scene.toml beside it; with\n"
      "--curve-param, fold and flip curves in two parameters go to FILE.curves.csv.\n"
      "--json prints {\"special_points\": [...], \"branches\": [...]} on standard output.\n"
      "Steering (scene keys, e.g. --set maps.max_points=200): maps.max_points per branch,\n"
      "maps.initial_step, maps.min_step, maps.max_step (arclength in the scaled (t0, v0, KEY)).");
  struct Args {
    SceneArguments scene;
    std::string species, param, curve_param;
    double from = 0.0, to = 0.0, curve_from = 0.0, curve_to = 0.0;
    bool no_gravity = false, json = false, switch_branches = false;
    int period = 1;
    std::vector<std::string> sequences;
    std::string out;
    bool force = false;
  };
  auto a = std::make_shared<Args>();
  a->scene.add_to(*cmd);
  cmd->add_option("--species", a->species, "Species name in the scene (e.g. heavy)")->required();
  cmd->add_option("--param", a->param,
                  "Scene key to vary: drive.amplitude, drive.frequency, box.height, or\n"
                  "species.NAME.{restitution, tangential_restitution, static_friction, dynamic_friction, mass};\n"
                  "KEY=FROM:TO as in scan and sweep (the same as --param KEY --from FROM --to TO)")
      ->required();
  auto* from = cmd->add_option("--from", a->from, "Start value (the orbits are found there)")->check(finite_real());
  auto* to = cmd->add_option("--to", a->to, "End value")->check(finite_real());
  cmd->add_flag("--no-gravity", a->no_gravity, "Drop gravity");
  cmd->add_option("--period", a->period, "Drive periods of the orbits (default 1)")->check(CLI::Range(1, 16));
  cmd->add_option("--sequence", a->sequences, "Only these impact sequences (e.g. bt)")->take_all();
  cmd->add_flag("--switch-branches", a->switch_branches,
                "Also follow the period-doubled branch born at each flip and the second branch at each branch point");
  cmd->add_option("--curve-param", a->curve_param, "Second parameter: continue every fold and flip in (KEY, KEY2)");
  cmd->add_option("--curve-from", a->curve_from, "Second parameter's range start")->check(finite_real());
  cmd->add_option("--curve-to", a->curve_to, "Second parameter's range end")->check(finite_real());
  cmd->add_option("--out", a->out, "CSV file of the branches");
  add_force_flag(*cmd, a->force);
  cmd->add_flag("--json", a->json, "Print JSON on standard output");
  cmd->callback([&run, a, from, to] {
    const bool from_given = from->count() > 0, to_given = to->count() > 0;
    run = [a, from_given, to_given] {
      // --param KEY=FROM:TO (the sweeping commands' syntax) or --param KEY --from FROM --to TO.
      if (const auto eq = a->param.find('='); eq != std::string::npos) {
        if (from_given || to_given)
          throw BadInput("--param " + a->param + ": give the range once, as KEY=FROM:TO or with --from and --to");
        const std::string range = a->param.substr(eq + 1);
        double lo = 0, hi = 0;
        char tail = 0;
        if (std::sscanf(range.c_str(), "%lf:%lf%c", &lo, &hi, &tail) != 2 || !std::isfinite(lo) || !std::isfinite(hi))
          throw BadInput("--param " + a->param + ": expected KEY=FROM:TO, e.g. drive.amplitude=0.062:0.004");
        a->param.resize(eq);
        a->from = lo, a->to = hi;
      } else if (!from_given || !to_given) {
        throw BadInput("--param " + a->param + ": give the range as --param KEY=FROM:TO, or --from and --to");
      }
      if (!a->out.empty()) check_output_file(a->out, ".csv", a->force);
      std::vector<std::string> sets = a->scene.overrides;
      sets.push_back(a->param + "=" + number_text(a->from));
      Scene scene = load_scene(a->scene.path, sets);  // --from validated like any key
      const int sp = species_or_throw(scene, a->species);
      const maps::SingleGrainModel model = maps::single_grain_model(scene, sp, !a->no_gravity && scene.drive.gravity);
      std::optional<maps::ModelParameter> param, param2;
      param.emplace(a->param, scene, sp, a->scene.path);
      if (!a->curve_param.empty()) param2.emplace(a->curve_param, scene, sp, a->scene.path);
      // The loader's own rules and message for the other end (--from was loaded above).
      if (const std::string why = param->why_not(a->to); !why.empty()) throw BadInput("--to:\n" + why);
      if (param2)
        for (double v : {a->curve_from, a->curve_to})
          if (const std::string why = param2->why_not(v); !why.empty()) throw BadInput("--curve-from/--curve-to:\n" + why);
      if (a->param == "drive.frequency" && model.gravity == 0.0)
        throw BadInput("--param drive.frequency: the frequency matters only with gravity (drop --no-gravity)");

      const maps::ContinuationOptions copt = maps::continuation_options(scene);
      maps::DiagramRequest request;
      request.period = a->period;
      request.sequences = a->sequences;
      request.to = a->to;
      request.switch_branches = a->switch_branches;
      if (param2) request.param2 = &*param2, request.p2_from = a->curve_from, request.p2_to = a->curve_to;
      const maps::Diagram diagram = maps::bifurcation_diagram(model, *param, request, copt);
      const std::vector<maps::Branch>& branches = diagram.branches;
      const std::vector<maps::Curve>& curves = diagram.curves;

      if (!a->out.empty()) {
        std::ostringstream csv;
        csv << "branch,sequence,period," << a->param
            << ",bottom_impact_phase[rad],bottom_impact_velocity[sigma*omega],vertical_energy[m_L*(sigma*omega)^2],"
               "multiplier1_re,multiplier1_im,multiplier2_re,multiplier2_im,transverse_modulus1,transverse_modulus2,"
               "stable,classification,special,label\n";
        for (std::size_t k = 0; k < branches.size(); ++k)
          for (const auto& p : branches[k].points) {
            const auto& o = p.orbit;
            const auto& m = o.vertical.multipliers;
            csv << k << "," << branches[k].sequence << "," << branches[k].period << "," << number_text(p.param) << ","
                << number_text(o.bottom_impact_phase()) << "," << number_text(o.impacts[0].velocity) << "," << number_text(o.vertical_energy) << ","
                << number_text(m[0].real()) << "," << number_text(m[0].imag()) << "," << number_text(m[1].real()) << "," << number_text(m[1].imag()) << ","
                << number_text(std::abs(o.transverse.multipliers[0])) << "," << number_text(std::abs(o.transverse.multipliers[1])) << ","
                << (o.stable() ? 1 : 0) << "," << maps::to_string(o.vertical.type) << ","
                << (p.special >= 0 ? maps::to_string(branches[k].special_points[p.special].type) : "") << ","
                << (p.special >= 0 ? branches[k].special_points[p.special].label : "") << "\n";
          }
        const std::filesystem::path out(a->out);
        write_file_atomically(out, csv.str());
        if (!curves.empty()) {
          std::ostringstream cc;
          cc << "curve,type," << a->param << "," << a->curve_param << ",bottom_impact_phase[rad],vertical_energy[m_L*(sigma*omega)^2]\n";
          for (std::size_t k = 0; k < curves.size(); ++k)
            for (const auto& p : curves[k].points)
              cc << k << "," << maps::to_string(curves[k].type) << "," << number_text(p.param) << "," << number_text(p.param2) << ","
                 << number_text(p.orbit.bottom_impact_phase()) << "," << number_text(p.orbit.vertical_energy) << "\n";
          std::filesystem::path cpath = out;
          write_file_atomically(cpath.replace_extension(".curves.csv"), cc.str());
        }
        Scene resolved = scene;
        if (!resolved.maps) resolved.maps = MapsSettings{};
        std::filesystem::path spath = out;
        write_file_atomically(spath.replace_extension(".scene.toml"), to_toml(resolved));
      }
      if (a->json) {
        nlohmann::json sp_list = nlohmann::json::array(), br = nlohmann::json::array(), cv = nlohmann::json::array();
        for (std::size_t k = 0; k < branches.size(); ++k) {
          for (const auto& s : branches[k].special_points)
            sp_list.push_back({{"type", maps::to_string(s.type)},
                               {"label", s.label},
                               {"param", s.param},
                               {"branch", k},
                               {"sequence", branches[k].sequence},
                               {"bottom_impact_phase", s.orbit.bottom_impact_phase()},
                               {"vertical_energy", s.orbit.vertical_energy},
                               {"multipliers", multipliers_json(s.orbit.vertical)},
                               {"transverse_multipliers", multipliers_json(s.orbit.transverse)}});
          // Every point of the branch with its stability (the special points by label).
          nlohmann::json pts = nlohmann::json::array();
          for (const auto& p : branches[k].points)
            pts.push_back({{"param", p.param},
                           {"bottom_impact_phase", p.orbit.bottom_impact_phase()},
                           {"vertical_energy", p.orbit.vertical_energy},
                           {"stable", p.orbit.stable()},
                           {"special", p.special >= 0 ? nlohmann::json(branches[k].special_points[p.special].label) : nlohmann::json(nullptr)}});
          br.push_back({{"sequence", branches[k].sequence}, {"period", branches[k].period},
                        {"points", branches[k].points.size()}, {"stop_reason", branches[k].stop_reason},
                        {"stable_segments", stable_segments(branches[k])}, {"branch_points", pts}});
        }
        for (const auto& c : curves) {
          nlohmann::json pts = nlohmann::json::array();
          for (const auto& p : c.points) pts.push_back({p.param, p.param2});
          cv.push_back({{"type", maps::to_string(c.type)}, {"points", pts}, {"stop_reason", c.stop_reason}});
        }
        std::cout << nlohmann::json{{"param", a->param}, {"special_points", sp_list}, {"branches", br}, {"curves", cv}}.dump(2)
                  << "\n";
      } else {
        for (std::size_t k = 0; k < branches.size(); ++k) {
          std::printf("branch %zu (%s, period %d): %zu points; %s\n", k, branches[k].sequence.c_str(), branches[k].period,
                      branches[k].points.size(), branches[k].stop_reason.c_str());
          // Where the branch is stable and where not, as ranges of the parameter along it.
          for (const auto& seg : stable_segments(branches[k]))
            std::printf("  %-8s %s from %s to %s\n", seg["stable"].get<bool>() ? "stable" : "unstable", a->param.c_str(),
                        number_text(seg["from"].get<double>()).c_str(), number_text(seg["to"].get<double>()).c_str());
          for (const auto& s : branches[k].special_points)
            std::printf("  %-18s %-16s %s = %.12g  E_v = %.6g\n", s.label.c_str(), maps::to_string(s.type).c_str(), a->param.c_str(),
                        s.param, s.orbit.vertical_energy);
        }
        for (const auto& c : curves)
          std::printf("%s curve: %zu points; %s\n", maps::to_string(c.type).c_str(), c.points.size(), c.stop_reason.c_str());
        if (branches.empty()) std::printf("no periodic orbit at %s = %s to continue\n", a->param.c_str(), number_text(a->from).c_str());
      }
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
