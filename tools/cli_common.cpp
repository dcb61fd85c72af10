#include "cli_common.hpp"

namespace shallowbox::cli {

void SceneArguments::add_to(CLI::App& command) {
  command.add_option("scene", path, "Scene file (TOML), e.g. models/S2_A0.062.toml")->required();
  command.add_option("--set", overrides,
                     "Override a scene key, validated like the file: KEY=VALUE with KEY dotted as\n"
                     "in the file (drive.amplitude=0.06, box.bottom=flat, species.heavy.count=100).\n"
                     "Repeatable; later ones win.")
      ->type_name("KEY=VALUE")
      ->take_all();
}

Scene SceneArguments::load() const { return load_scene(path, overrides); }

}  // namespace shallowbox::cli
