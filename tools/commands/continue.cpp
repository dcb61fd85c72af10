// shallowbox continue SCENE --species NAME --param KEY --from A --to B: orbit branches.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <filesystem>
#include <fstream>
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
// followed.  A run ends where the next begins: at the special point where the stability changes
// (a flip, fold, branch point located on the branch, whose own orbit is marginal), else at the
// first point of the other stability.
nlohmann::json stable_segments(const maps::Branch& b) {
  nlohmann::json out = nlohmann::json::array();
  const auto& pts = b.points;
  double start = pts.empty() ? 0.0 : pts.front().param;
  for (std::size_t i = 0; i < pts.size();) {
    const bool stable = pts[i].orbit.stable();
    std::size_t j = i;
    while (j + 1 < pts.size() && pts[j + 1].orbit.stable() == stable) ++j;
    double to = pts[j].param;
    if (j + 1 < pts.size()) to = pts[j + 1].special < 0 && pts[j].special >= 0 ? pts[j].param : pts[j + 1].param;
    if (to != start || (i == 0 && j + 1 >= pts.size())) out.push_back({{"stable", stable}, {"from", start}, {"to", to}});
    start = to;
    i = j + 1;
  }
  return out;
}

// A row of continue's CSV named by its label (FILE:LABEL): the point to restart from.
struct RestartRow {
  std::string file, label, key, sequence, special;
  int period = 1;
  double value = 0.0, phase = 0.0, velocity = 0.0;
};

RestartRow read_restart_row(const std::string& spec) {
  const auto colon = spec.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == spec.size())
    throw BadInput("--from-point " + spec + ": expected FILE:LABEL, e.g. branch.csv:fold1 (a CSV of continue and a label "
                   "of its label column)");
  RestartRow r;
  r.file = spec.substr(0, colon);
  r.label = spec.substr(colon + 1);
  std::ifstream in(r.file);
  if (!in) throw BadInput("--from-point " + spec + ": cannot open " + r.file);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split_fields(line, ',');
  if (line.rfind("branch,sequence,period,", 0) != 0 || header.size() < 17 || header.back() != "label")
    throw BadInput("--from-point " + spec + ": " + r.file + " is not a CSV of shallowbox continue (its header starts " +
                   "branch,sequence,period,KEY,... and ends with label)");
  r.key = header[3];
  std::string labels;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split_fields(line, ',');
    if (f.size() != header.size() || f.back().empty()) continue;
    if (f.back() != r.label) {
      if (labels.size() < 300) labels += (labels.empty() ? "" : ", ") + f.back();
      continue;
    }
    try {
      r.sequence = f[1];
      r.period = std::stoi(f[2]);
      r.value = std::stod(f[3]);
      r.phase = std::stod(f[4]);
      r.velocity = std::stod(f[5]);
    } catch (const std::exception&) {
      throw BadInput("--from-point " + spec + ": the row of " + r.label + " in " + r.file + " does not hold numbers");
    }
    r.special = f[f.size() - 2];
    return r;
  }
  throw BadInput("--from-point " + spec + ": no point labelled " + r.label + " in " + r.file +
                 (labels.empty() ? std::string(" (it has no labelled points)") : "; its labels: " + labels));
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
      "maps.initial_step, maps.min_step, maps.max_step (arclength in the scaled (t0, v0, KEY));\n"
      "--direction up/down/both for the first step; a branch stops where KEY leaves [A, B].\n"
      "Restart: --from-point FILE.csv:LABEL continues a labelled point of an earlier run (fold1,\n"
      "flip2, ...; SCENE should be FILE.scene.toml, the scene it was computed in), both ways by\n"
      "default, in the same KEY or another (its window [A, B] must hold the point), with\n"
      "--switch-branches switching there, with --curve-param as a two-parameter curve.");
  struct Args {
    SceneArguments scene;
    std::string species, param, curve_param;
    double from = 0.0, to = 0.0, curve_from = 0.0, curve_to = 0.0;
    bool no_gravity = false, json = false, switch_branches = false;
    int period = 1;
    std::vector<std::string> sequences;
    std::string out, from_point, direction = "auto";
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
  cmd->add_option("--direction", a->direction,
                  "First step: up (KEY increasing), down, both (one branch each way; at a fold: its two halves), "
                  "or toward B (default; with --from-point: both)")
      ->check(CLI::IsMember({"auto", "toward", "up", "down", "both"}));
  cmd->add_option("--from-point", a->from_point,
                  "FILE.csv:LABEL: restart from the special point LABEL (fold1, flip2, ...) of an earlier continue's CSV");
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
      const bool window_start_given = from_given || a->param.find('=') != std::string::npos;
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
      } else if (!to_given || (!from_given && a->from_point.empty())) {
        throw BadInput("--param " + a->param + ": give the range as --param KEY=FROM:TO, or --from and --to" +
                       (a->from_point.empty() ? "" : " (or --to alone: the window then starts at the point)"));
      }
      if (!a->out.empty()) check_output_file(a->out, ".csv", a->force);
      std::optional<RestartRow> restart;
      if (!a->from_point.empty()) restart = read_restart_row(a->from_point);
      std::vector<std::string> sets = a->scene.overrides;
      // The orbits are found at FROM, or a restart is at its point's value of the file's key.
      sets.push_back(restart ? restart->key + "=" + number_text(restart->value) : a->param + "=" + number_text(a->from));
      Scene scene = load_scene(a->scene.path, sets);  // --from (or the point's value) validated like any key
      const int sp = species_or_throw(scene, a->species);
      maps::SingleGrainModel model = maps::single_grain_model(scene, sp, !a->no_gravity && scene.drive.gravity);
      std::optional<maps::ModelParameter> param, param2;
      param.emplace(a->param, scene, sp, a->scene.path);
      std::optional<maps::SpecialPoint> restart_point;
      if (restart) {
        const double start = param->get(model);
        if (!window_start_given) a->from = start;
        if (const std::string why = param->why_not(a->from); !why.empty()) throw BadInput("--from:\n" + why);
        if (start < std::min(a->from, a->to) || start > std::max(a->from, a->to))
          throw BadInput("--param " + a->param + ": the window [" + number_text(std::min(a->from, a->to)) + ", " +
                         number_text(std::max(a->from, a->to)) + "] does not hold the point " + restart->label + ", at " +
                         a->param + " = " + number_text(start));
        // A flip or fold is one in any parameter (a multiplier at -1 or +1); a branch point only
        // in the parameter it was found in.  Any other point restarts as a plain point: the type
        // given is then one that nothing switches at or follows in two parameters (grazing).
        maps::SpecialPointType type = maps::special_point_type(restart->special).value_or(maps::SpecialPointType::grazing);
        if (type == maps::SpecialPointType::branch_point && a->param != restart->key) type = maps::SpecialPointType::grazing;
        const maps::ImpactPoint guess{restart->phase, restart->velocity, maps::Plate::bottom};
        restart_point = maps::special_point_at(model, *param, restart->sequence, restart->period, guess, type,
                                               maps::continuation_options(scene));
        if (!restart_point || std::abs(maps::wrap_phase(restart_point->orbit.bottom_impact_phase() - restart->phase)) > 1e-6 ||
            std::abs(restart_point->orbit.impacts[0].velocity - restart->velocity) > 1e-6)
          throw BadInput("--from-point " + a->from_point + ": the point (" + restart->sequence + ", " + restart->key + " = " +
                         number_text(restart->value) + ") is not an orbit of " + a->scene.path + " for species " +
                         a->species + "; give the scene it was computed in, " +
                         std::filesystem::path(restart->file).replace_extension(".scene.toml").string() +
                         " (and the same --species, --no-gravity)");
      }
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
      request.from = a->from;
      request.restart = restart_point;
      const std::string dir = a->direction == "auto" ? (restart ? "both" : "toward") : a->direction;
      request.direction = dir == "up"     ? maps::Direction::up
                          : dir == "down" ? maps::Direction::down
                          : dir == "both" ? maps::Direction::both
                                          : maps::Direction::toward_to;
      request.switch_branches = a->switch_branches;
      if (param2) request.param2 = &*param2, request.p2_from = a->curve_from, request.p2_to = a->curve_to;
      const maps::Diagram diagram = maps::bifurcation_diagram(model, *param, request, copt);
      const std::vector<maps::Branch>& branches = diagram.branches;
      const std::vector<maps::Curve>& curves = diagram.curves;

      std::vector<std::string> written;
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
          written.push_back(cpath.string());
        }
        Scene resolved = scene;
        if (!resolved.maps) resolved.maps = MapsSettings{};
        std::filesystem::path spath = out;
        write_file_atomically(spath.replace_extension(".scene.toml"), to_toml(resolved));
        written.insert(written.begin(), {out.string(), spath.string()});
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
        std::cout << nlohmann::json{{"param", a->param}, {"special_points", sp_list}, {"branches", br}, {"curves", cv}, {"notes", diagram.notes},
                                   {"direction", maps::to_string(request.direction)},
                                   {"written", written},
                                   {"restart", restart ? nlohmann::json{{"file", restart->file}, {"label", restart->label},
                                                                        {"key", restart->key}, {"value", restart->value}}
                                                       : nlohmann::json(nullptr)}}.dump(2)
                  << "\n";
      } else {
        if (restart)
          std::printf("restart from %s:%s (%s, %s = %s), %s\n", restart->file.c_str(), restart->label.c_str(),
                      restart->sequence.c_str(), restart->key.c_str(), number_text(restart->value).c_str(),
                      request.direction == maps::Direction::both ? "both ways" : maps::to_string(request.direction).c_str());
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
        for (const auto& n : diagram.notes) std::printf("note: %s\n", n.c_str());
        if (!written.empty()) std::printf("written: %s\n", comma_list(written).c_str());
        if (branches.empty()) std::printf("no periodic orbit at %s = %s to continue\n", a->param.c_str(), number_text(a->from).c_str());
      }
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
