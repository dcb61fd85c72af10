// shallowbox picture SNAPSHOT.h5 --out FILE.svg: top view of a simulate snapshot.
#include <cstdio>

#include <iostream>
#include <nlohmann/json.hpp>
#include "../cli_common.hpp"
#include "shallowbox/core/output.hpp"
#include "shallowbox/runs/run_files.hpp"

namespace shallowbox::cli {

void register_picture(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "picture",
      "Top view (SVG) of a snapshot written by 'shallowbox simulate' (DIR/snapshots/\n"
      "snapshot_PPPPPPPP.h5 or DIR/failure_state.h5): grains as discs of diameter sigma seen\n"
      "from above the lid, heavy blue and light red as in the paper's Figure 1, any other\n"
      "species grey; dashed outline for periodic sides; axes in sigma, a colour legend with the\n"
      "counts and a caption. Default output: the snapshot's name with .svg; --out FILE.png draws\n"
      "a PNG instead (with Debian's python3-matplotlib, as 'shallowbox plot SNAPSHOT.h5').");
  struct Args {
    std::string snapshot, out;
    double scale = 12.0;
    bool force = false, json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("snapshot", a->snapshot, "Snapshot file (HDF5)")->required();
  cmd->add_option("--out", a->out, "SVG (or PNG) file to write");
  add_force_flag(*cmd, a->force);
  cmd->add_option("--scale", a->scale, "Pixels per sigma (default 12)")->check(real_range(1.0, 200.0));
  cmd->add_flag("--json", a->json, "Print {\"out\", \"period\", \"grains\"} as JSON on standard output instead of the line");
  cmd->callback([&run, a] {
    run = [a] {
      namespace fs = std::filesystem;
      const bool png = fs::path(a->out).extension() == ".png";
      if (!a->out.empty()) check_output_file(a->out, png ? ".png" : ".svg", a->force);
      if (!fs::exists(a->snapshot)) throw BadInput(a->snapshot + ": no such snapshot file");
      runs::Snapshot s;
      try {
        s = runs::read_snapshot(a->snapshot);
      } catch (const std::runtime_error& e) {
        throw BadInput(e.what());
      }
      const fs::path out = a->out.empty() ? fs::path(a->snapshot).replace_extension(".svg") : fs::path(a->out);
      if (png) {
        fs::path base = out;
        const ScriptResult r = run_plot_script_output("shallowbox_plots.py", {"snapshot", a->snapshot, "--out",
                                                                             base.replace_extension().string(), "--format", "png"});
        if (r.status != 0) {
          std::cerr << "picture: a PNG needs Debian's /usr/bin/python3 with python3-matplotlib and python3-h5py"
                    << (r.err.empty() ? std::string() : ":\n" + r.err) << "\n";
          return exit_failure;
        }
      } else {
        write_file_atomically(out, runs::top_view_svg(s, a->scale));
      }
      if (a->json)
        std::cout << nlohmann::json{{"out", out.string()}, {"period", s.period}, {"grains", s.position.size()}}.dump(2) << "\n";
      else
        std::printf("%s: period %lld, %zu grains\n", out.c_str(), static_cast<long long>(s.period), s.position.size());
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
