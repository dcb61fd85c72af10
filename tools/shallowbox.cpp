// shallowbox: command-line front end.  Each subcommand lives in tools/commands/ and
// registers itself here; main owns the exit-status convention.
#include <filesystem>
#include <iostream>

#include "cli_common.hpp"
#include "mpi_ranks.hpp"

int main(int argc, char** argv) {
  using namespace shallowbox::cli;
  MpiRanks ranks(&argc, &argv);  // one rank unless launched by mpirun
  set_mpi_ranks(&ranks);
  // Under mpirun only rank 0 speaks (every rank finds the same bad input).
  if (!ranks.root()) {
    std::cerr.setstate(std::ios::failbit);
    if (!std::freopen("/dev/null", "w", stdout)) return exit_failure;
  }
  CLI::App app{
      "shallowbox " SHALLOWBOX_VERSION
      ": vibrated shallow granular mixtures (Rivas et al., PRL 106, 088001, 2011).\n"
      "Tiers: impact maps (fixed points), lattice chain-reaction model, event-driven simulator.\n"
      "Units everywhere: length sigma, mass m_L, time 1/omega (period T = 2 pi), energy\n"
      "m_L (sigma omega)^2. Scenes are TOML files; see models/README.md and docs/scenes.md.",
      "shallowbox"};
  app.set_version_flag("--version", SHALLOWBOX_VERSION);
  app.require_subcommand(1);
  CommandRunner run;
  register_check(app, run);
  register_keys(app, run);
  register_fixed_point(app, run);
  register_continue(app, run);
  register_scan(app, run);
  register_simulate(app, run);
  register_picture(app, run);
  register_analyze(app, run);
  register_lattice(app, run);
  register_lattice_scan(app, run);
  register_ladder(app, run);
  register_calibrate(app, run);
  register_predict(app, run);
  register_validate(app, run);
  register_sweep(app, run);
  register_probe(app, run);
  register_plot(app, run);
  if (argc > 1 && argv[1][0] != '-') {  // name an unknown command instead of "subcommand required"
    const std::string name = argv[1];
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known = known || sub->get_name() == name;
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "shallowbox: unknown command '" << name << "'; commands: " << names
                << " (run 'shallowbox --help')\n";
      return exit_bad_input;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "shallowbox: " << e.what() << "\n(run 'shallowbox --help' or 'shallowbox COMMAND --help')\n";
    return exit_bad_input;
  }
  if (ranks.size() > 1) {
    bool split = false;
    for (const char* name : {"scan", "lattice-scan", "simulate", "calibrate", "sweep"}) split = split || app.got_subcommand(name);
    if (!split) {
      std::cerr << "shallowbox: under mpirun only scan, lattice-scan, simulate --seeds, sweep and calibrate split their work "
                   "across ranks; run this command without mpirun\n";
      return exit_bad_input;
    }
  }
  const int status = [&] {
    try {
      return run ? run() : exit_ok;
    } catch (const shallowbox::SceneError& e) {
      std::cerr << e.what() << "\n";
      return exit_bad_input;
    } catch (const shallowbox::InputError& e) {  // the libraries' and the commands' bad input alike
      std::cerr << "shallowbox: " << e.what() << "\n";
      return exit_bad_input;
    } catch (const std::filesystem::filesystem_error& e) {
      // A path the user gave that cannot be made or read (no such parent, no permission).
      std::cerr << "shallowbox: " << (e.path1().empty() ? std::string() : e.path1().string() + ": ") << e.code().message()
                << "\n";
      return exit_bad_input;
    } catch (const std::exception& e) {
      // A run-time failure may hit one rank only: every rank says it.
      std::cerr.clear();
      std::cerr << "shallowbox" << (ranks.size() > 1 ? " (rank " + std::to_string(ranks.rank()) + ")" : std::string())
                << ": error: " << e.what() << "\n";
      return exit_failure;
    }
  }();
  // A failed rank must not wait in MPI_Finalize for ranks waiting for it.
  if (status != exit_ok && ranks.size() > 1) ranks.abort(status);
  return status;
}
