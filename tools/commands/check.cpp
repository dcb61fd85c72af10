// shallowbox check SCENE: validate a scene and print it fully resolved.
#include <iostream>

#include "../cli_common.hpp"

namespace shallowbox::cli {

void register_check(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "check",
      "Validate a scene and print the fully resolved scene (every default filled in, derived\n"
      "quantities such as g, peak acceleration and packing fraction as comments) as TOML on\n"
      "standard output. Units: lengths sigma, masses m_L, times 1/omega. Writes no file.\n"
      "Bad input: one line per problem on stderr (file:line: key = value: expected ...), exit 2.");
  auto args = std::make_shared<SceneArguments>();
  args->add_to(*cmd);
  cmd->callback([&run, args] {
    run = [args] {
      const Scene scene = args->load();
      std::cout << to_toml(scene);
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
