// shallowbox check SCENE: validate a scene and print it fully resolved.
// shallowbox keys [--markdown | --json]: every key a scene file may hold.
#include <iostream>
#include <nlohmann/json.hpp>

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

void register_keys(CLI::App& app, CommandRunner& run) {
  auto* cmd = app.add_subcommand(
      "keys",
      "Every key a scene file may hold, as the loader checks it: the dotted key (species.NAME.KEY\n"
      "for any species), its type, its default ('required'; 'unset': derived or unused when\n"
      "absent) and what it expects (bound, meaning and units, in the words of its error message).\n"
      "--markdown prints the key reference of docs/scenes.md (a test checks the two agree).");
  auto markdown = std::make_shared<bool>(false), json = std::make_shared<bool>(false);
  cmd->add_flag("--markdown", *markdown, "A Markdown table (docs/scenes.md's key reference)");
  cmd->add_flag("--json", *json, "JSON: one object per key");
  cmd->callback([&run, markdown, json] {
    run = [markdown, json] {
      const std::vector<SceneKeyInfo> keys = scene_keys();
      if (*json) {
        nlohmann::json out = nlohmann::json::array();
        for (const auto& k : keys)
          out.push_back({{"key", k.key}, {"type", k.type}, {"default", k.default_value}, {"expected", k.expected}});
        std::cout << out.dump(2) << "\n";
      } else if (*markdown) {
        std::cout << "| key | type | default | expected |\n|---|---|---|---|\n";
        auto cell = [](std::string t) {  // a table cell: | escaped
          for (std::size_t at = 0; (at = t.find('|', at)) != std::string::npos; at += 2) t.insert(at, "\\");
          return t;
        };
        for (const auto& k : keys)
          std::cout << "| `" << k.key << "` | " << k.type << " | " << cell(k.default_value) << " | " << cell(k.expected) << " |\n";
      } else {
        for (const auto& k : keys)
          std::cout << k.key << "  (" << k.type << ", default " << k.default_value << "): " << k.expected << "\n";
      }
      return exit_ok;
    };
  });
}

}  // namespace shallowbox::cli
