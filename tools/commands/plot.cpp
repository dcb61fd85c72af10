// shallowbox plot INPUT: the figure of what another command wrote (continue, scan, lattice-scan,
// sweep, a run after analyze), drawn by the installed script shallowbox_plots.py.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../cli_common.hpp"
#include "shallowbox/core/scene.hpp"
#include "shallowbox/runs/run_files.hpp"

namespace shallowbox::cli {
namespace {

namespace fs = std::filesystem;

std::string column_name(const std::string& column) { return column.substr(0, column.find('[')); }

// What a table's first line says it is; "" when none of the kinds plot draws.
struct Table {
  std::string kind;
  std::vector<std::string> header, axes;  // axes: the scene keys (or launch coordinates) swept
};

Table read_table(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw BadInput(path.string() + ": cannot open");
  std::string first, second;
  std::getline(in, first);
  if (!first.empty() && first.back() == '\r') first.pop_back();
  Table t;
  t.header = split_fields(first, ',');
  auto index_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < t.header.size(); ++i)
      if (column_name(t.header[i]) == name) return static_cast<long>(i);
    return -1L;
  };
  if (first.rfind("branch,sequence,period,", 0) == 0 && t.header.size() > 4) {
    t.kind = "bifurcation";
    t.axes = {t.header[3]};
  } else if (first.rfind("curve,type,", 0) == 0 && t.header.size() > 3) {
    t.kind = "curves";
    t.axes = {t.header[2], t.header[3]};
  } else if (const long s = index_of("status"); s >= 1 && s <= 2 && index_of("period") == s + 1) {
    t.kind = "stability";
    t.axes.assign(t.header.begin(), t.header.begin() + s);
  } else if (const long b = index_of("bursts"); b >= 1 && b <= 2 && index_of("mean_period") > b && index_of("cv") > b) {
    t.kind = "regularity";
    t.axes.assign(t.header.begin(), t.header.begin() + b);
  } else if (first.rfind('#', 0) == 0 && path.extension() == ".csv") {
    throw BadInput(path.string() + ": opens with a comment line (written by an older shallowbox); rerun the command "
                   "that wrote it");
  } else {
    throw BadInput(path.string() + ": not a table plot draws; expected the CSV of continue (branch,sequence,period,KEY,...), "
                   "its FILE.curves.csv (curve,type,...), scan (KEY[,KEY],status,period[T],...) or lattice-scan "
                   "(KEY[,KEY],bursts,mean_period[T],cv,...); header: " + first.substr(0, 120));
  }
  if (!std::getline(in, second) || second.empty()) throw BadInput(path.string() + ": has a header but no rows: nothing to draw");
  return t;
}

// The meaning the scene key table gives KEY, for its axis ("box.height" -> "L_z/sigma"): the
// start of the parenthesis after the bound in `shallowbox keys`, when it is short.
std::string key_meaning(const std::string& key) {
  static const std::vector<SceneKeyInfo> keys = scene_keys();
  std::string generic = key;
  const auto parts = split_fields(key, '.');
  if (parts.size() == 3 && parts[0] == "species") generic = "species.NAME." + parts[2];
  for (const auto& k : keys) {
    if (k.key != generic) continue;
    const auto open = k.expected.find(" (");
    if (open == std::string::npos) return "";
    std::string m = k.expected.substr(open + 2);
    m = m.substr(0, m.find_first_of(":;)"));
    return m.size() <= 56 ? m : "";
  }
  return "";
}

}  // namespace

void register_plot(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "plot",
      "Draw what another command wrote, as PNG and SVG (publication defaults: labelled axes with\n"
      "units, legends, colour bars; SVG text kept as text).  INPUT is one of\n"
      "  continue's CSV       bifurcation diagram: each branch against the continued key, stable\n"
      "                       solid, unstable dashed, special points marked and labelled (fold1,\n"
      "                       flip1, ...); --y COLUMN picks the quantity (default vertical_energy)\n"
      "  continue's FILE.curves.csv   the fold/flip curves in two parameters\n"
      "  scan's CSV           stability diagram (or basins): attractor per cell and its energy\n"
      "  lattice-scan's CSV   regularity map: bursts, mean period, CV (grey: no bursts)\n"
      "  a sweep directory    burst rate, mean interval, CV, significant PSD(delta) peaks\n"
      "  a snapshot (.h5)     the top view of 'picture': axes in sigma, colour legend with counts\n"
      "  a run directory      after 'shallowbox analyze DIR': time series with the bursts shaded\n"
      "                       and the spectra; --window FROM:TO (periods): that stretch alone\n"
      "Writes BASE.png and BASE.svg (a run: BASE_timeseries.*, BASE_spectrum.*); BASE defaults to\n"
      "INPUT without .csv (a run: DIR/timeseries, DIR/spectrum, a window DIR/window_FROM_TO; a\n"
      "sweep: DIR/sweep).  Needs\n"
      "Debian's /usr/bin/python3 with python3-matplotlib (and python3-h5py for a run).");
  struct Args {
    std::string input, out, format = "png,svg", y, window;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("input", a->input, "A CSV of continue, scan or lattice-scan, a snapshot, or a run or sweep directory")->required();
  cmd->add_option("--out", a->out, "BASE of the files written (BASE.png, BASE.svg; an extension picks that format)");
  cmd->add_option("--format", a->format, "Comma-separated formats among png, svg, pdf (default png,svg)");
  cmd->add_option("--y", a->y, "continue: the column drawn against the key (default vertical_energy)");
  cmd->add_option("--window", a->window, "run: the periods FROM:TO drawn (default the whole run)");
  cmd->add_flag("--json", a->json, "Print {\"kind\", \"input\", \"written\"} as JSON on standard output");
  cmd->callback([&run, a] {
    run = [a] {
      const bool format_given = a->format != "png,svg";
      fs::path base = a->out;
      std::vector<std::string> formats;
      for (const auto& f : split_fields(a->format, ','))
        if (f == "png" || f == "svg" || f == "pdf") formats.push_back(f);
        else throw BadInput("--format " + a->format + ": expected png, svg or pdf, comma-separated (e.g. png,svg)");
      if (formats.empty()) throw BadInput("--format " + a->format + ": expected png, svg or pdf, comma-separated (e.g. png,svg)");
      if (const std::string ext = base.extension().string(); ext == ".png" || ext == ".svg" || ext == ".pdf") {
        if (!format_given) formats = {ext.substr(1)};
        base.replace_extension();
      }
      if (!base.empty() && base.has_parent_path() && !fs::is_directory(base.parent_path()))
        throw BadInput("--out " + a->out + ": no directory " + base.parent_path().string());

      const fs::path in(a->input);
      if (!fs::exists(in)) throw BadInput(a->input + ": no such file or directory");
      std::string kind;
      std::vector<std::string> axes, header;
      if (fs::is_directory(in)) {
        if (fs::exists(in / "sweep.json") && fs::exists(in / "sweep.csv")) {
          kind = "sweep";
          try {
            for (const auto& ax : nlohmann::json::parse(std::ifstream(in / "sweep.json")).at("axes"))
              axes.push_back(ax.at("key").get<std::string>());
          } catch (const nlohmann::json::exception& e) {
            throw BadInput((in / "sweep.json").string() + ": not a sweep's description (" + e.what() + ")");
          }
        } else if (fs::exists(in / "observables.h5")) {
          kind = "run";
          if (!fs::exists(in / "analysis.json") || !fs::exists(in / "spectrum.csv"))
            throw BadInput(a->input + ": a run not yet analysed (no analysis.json, spectrum.csv); run 'shallowbox analyze " +
                           a->input + "' first");
          std::ifstream spectrum(in / "spectrum.csv");
          std::string line;
          std::getline(spectrum, line);
          if (line.rfind("frequency[", 0) != 0)
            throw BadInput((in / "spectrum.csv").string() + ": written by an older analyze; run 'shallowbox analyze " + a->input +
                           "' again");
        } else if (fs::exists(in / "ensemble.json")) {
          throw BadInput(a->input + ": an ensemble (simulate --seeds); plot one of its runs, e.g. " +
                         (in / "seed_1").string() + " after analyze");
        } else {
          throw BadInput(a->input + ": neither a run (observables.h5) nor a sweep (sweep.csv, sweep.json) directory");
        }
      } else if (in.extension() == ".h5") {
        kind = "snapshot";
        try {
          (void)runs::read_snapshot(in);  // a snapshot's datasets, checked as picture checks them
        } catch (const std::runtime_error& e) {
          throw BadInput(e.what());
        }
      } else {
        const Table t = read_table(in);
        kind = t.kind;
        axes = t.axes;
        header = t.header;
      }
      if (!a->y.empty()) {
        if (kind != "bifurcation") throw BadInput("--y " + a->y + ": only for continue's CSV (this is a " + kind + " input)");
        std::string allowed;
        bool found = false;
        for (std::size_t i = 4; i < header.size(); ++i) {
          const std::string name = column_name(header[i]);
          if (name == "stable" || name == "classification" || name == "special" || name == "label") continue;
          found = found || name == a->y || header[i] == a->y;
          allowed += (allowed.empty() ? "" : ", ") + name;
        }
        if (!found) throw BadInput("--y " + a->y + ": expected a column of " + a->input + ": " + allowed);
      }
      if (!a->window.empty()) {
        if (kind != "run") throw BadInput("--window " + a->window + ": only for a run directory (this is a " + kind + " input)");
        long long from = 0, to = 0;
        char tail = 0;
        if (std::sscanf(a->window.c_str(), "%lld:%lld%c", &from, &to, &tail) != 2 || from < 0 || to <= from)
          throw BadInput("--window " + a->window + ": expected FROM:TO in periods, 0 <= FROM < TO");
      }
      nlohmann::json labels = nlohmann::json::object();
      for (const auto& key : axes) {
        for (const auto& k : split_fields(key, '+'))
          if (const std::string m = key_meaning(column_name(k)); !m.empty()) labels[column_name(k)] = m;
      }
      std::string format_list;
      for (const auto& f : formats) format_list += (format_list.empty() ? "" : ",") + f;
      std::vector<std::string> args = {kind, in.string(), "--format", format_list, "--labels", labels.dump()};
      if (!base.empty()) args.insert(args.end(), {"--out", base.string()});
      if (!a->y.empty()) args.insert(args.end(), {"--y", a->y});
      if (!a->window.empty()) args.insert(args.end(), {"--window", a->window});
      const ScriptResult r = run_plot_script_output("shallowbox_plots.py", args);
      if (r.status == -1) {
        std::cerr << "plot: needs Debian's /usr/bin/python3 with python3-matplotlib (and python3-h5py for a run): "
                     "apt-get install python3-matplotlib python3-h5py; and the script shallowbox_plots.py beside the "
                     "executable (tools/plots/) or installed (share/shallowbox/plots/)\n";
        return exit_failure;
      }
      if (r.status == 3) throw BadInput(r.err.substr(0, r.err.find_last_not_of('\n') + 1));
      if (r.status != 0) {
        std::cerr << "plot: drawing " << a->input << " failed (python3 exit " << r.status << "):\n" << r.err;
        return exit_failure;
      }
      // The script lists every file it wrote, one per line.
      const std::string listed = r.out.substr(0, r.out.find_last_not_of('\n') + 1);
      const std::vector<std::string> written = listed.empty() ? std::vector<std::string>{} : split_fields(listed, '\n');
      if (a->json) {
        std::cout << nlohmann::json{{"kind", kind}, {"input", a->input}, {"written", written}}.dump(2) << "\n";
      } else {
        std::printf("%s (%s): written: %s\n", a->input.c_str(), kind.c_str(), comma_list(written).c_str());
      }
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
