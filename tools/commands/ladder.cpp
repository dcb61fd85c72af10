// shallowbox ladder SCENE: every tier on the same questions, with its cost and its error.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../cli_common.hpp"
#include "shallowbox/calibration/ladder.hpp"
#include "shallowbox/core/output.hpp"

namespace shallowbox::cli {

void register_ladder(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "ladder",
      "The speed/accuracy ladder: every tier on the same questions, with its wall time and its\n"
      "error against the reference tier. (1) The fixed-point vertical energy of one grain of\n"
      "--species (m_L (sigma omega)^2): closed form (no gravity), impact map without and with\n"
      "gravity (the reference), soft-contact grains (spring-dashpot matched to alpha) with\n"
      "SUNDIALS CVODE and Boost.Odeint at several stiffnesses, one grain in the event-driven\n"
      "simulator. (2) Burst regularity (mean period in T and CV, bursts found with the scene's\n"
      "[analysis] levels): the lattice model (the scene's [lattice], calibrated or not) at several\n"
      "run lengths on the scene of a simulator run given with --against RUN_DIR, against that\n"
      "run. Prints a table; --out FILE.csv writes it (units in the header), --json prints JSON.");
  struct Args {
    SceneArguments scene;
    std::string species = "heavy", out, against;
    bool json = false, force = false;
    long skip = -1;
  };
  auto a = std::make_shared<Args>();
  a->scene.add_to(*cmd);
  cmd->add_option("--species", a->species, "Species of the fixed-point question (default heavy)");
  cmd->add_option("--against", a->against, "A simulate run directory (regularity reference; its bursts are measured here)");
  cmd->add_option("--skip", a->skip, "Periods of the --against run left out (default 1000, or a tenth of a run shorter than 10000 periods)")->check(period_offset());
  cmd->add_option("--out", a->out, "CSV file for the table");
  add_force_flag(*cmd, a->force);
  cmd->add_flag("--json", a->json, "Print JSON");
  cmd->callback([&run, a] {
    run = [a] {
      if (!a->out.empty()) check_output_file(a->out, ".csv", a->force);
      const Scene scene = a->scene.load();
      const int sp = species_or_throw(scene, a->species);
      const calibration::LadderReport report = calibration::speed_accuracy_ladder(scene, sp, a->against, a->skip);
      const std::vector<calibration::LadderRung>& rungs = report.rungs;
      const std::string& ref_note = report.reference_note;
      std::ostringstream csv;
      // One header row; what the answers' units and the errors' reference are goes to FILE.json.
      csv << "question,tier,quantity,answer,wall_seconds[s],relative_error,note\n";
      nlohmann::json js = nlohmann::json::array();
      for (const auto& r : rungs) {
        csv << r.question << ",\"" << r.tier << "\"," << r.answer_name << "," << (std::isfinite(r.answer) ? number_text(r.answer) : "")
            << "," << number_text(r.wall) << "," << (std::isfinite(r.error) ? number_text(r.error) : "") << ",\"" << r.note << "\"\n";
        js.push_back({{"question", r.question}, {"tier", r.tier}, {"quantity", r.answer_name},
                      {"answer", std::isfinite(r.answer) ? nlohmann::json(r.answer) : nlohmann::json(nullptr)},
                      {"wall_seconds", r.wall},
                      {"relative_error", std::isfinite(r.error) ? nlohmann::json(r.error) : nlohmann::json(nullptr)},
                      {"note", r.note}});
      }
      const nlohmann::json meta = {{"scene", a->scene.path},
                                   {"units", {{"E_v", "m_L (sigma omega)^2"}, {"mean period [T]", "T"},
                                              {"wall_seconds", "s"}, {"relative_error", "1"}}},
                                   {"reference", "relative_error against the reference tier of each question (" + ref_note + ")"}};
      if (!a->out.empty()) {
        write_file_atomically(a->out, csv.str());
        write_file_atomically(std::filesystem::path(a->out).replace_extension(".json"), meta.dump(2) + "\n");
      }
      if (a->json) {
        std::cout << nlohmann::json{{"scene", a->scene.path}, {"rungs", js}}.dump(2) << "\n";
        return exit_ok;
      }
      // Columns as wide as their widest entry; numbers to 4 significant digits (the CSV and
      // --json have 12), the relative error to 3.
      std::vector<std::array<std::string, 6>> table = {{"question", "tier", "answer", "wall [s]", "rel. error", "note"}};
      for (const auto& r : rungs)
        table.push_back({r.question, r.tier, console_number(r.answer), console_number(r.wall, 3), console_number(r.error, 3),
                         r.note});
      std::array<std::size_t, 6> width{};
      for (const auto& row : table)
        for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
      for (const auto& row : table) {
        std::string line;
        for (std::size_t c = 0; c < row.size(); ++c) {
          const std::string pad(c + 1 < row.size() ? width[c] - row[c].size() : 0, ' ');
          // Text left-aligned, numbers right-aligned; two spaces between columns.
          line += (c >= 2 && c <= 4 ? pad + row[c] : row[c] + pad) + (c + 1 < row.size() ? "  " : "");
        }
        std::printf("%s\n", line.c_str());
      }
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
