// The scene loader against mutated scene files: every bundled scene, mutated thousands of
// times, is either a valid scene (which then writes and reloads to itself) or refused with a
// SceneError; nothing else escapes, nothing crashes.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <fstream>
#include <sstream>

#include "fuzz_inputs.hpp"
#include "shallowbox/core/scene.hpp"

namespace shallowbox {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SceneFuzz, MutatedScenesLoadOrAreRefusedWithASceneError) {
  std::vector<std::string> seeds;
  for (const auto& f : std::filesystem::recursive_directory_iterator(SHALLOWBOX_MODELS_DIR))
    if (f.path().extension() == ".toml") seeds.push_back(read(f.path()));
  ASSERT_GE(seeds.size(), 4u);
  std::mt19937_64 rng(2026);
  const long n = fuzz::iterations(4000);
  long accepted = 0, refused = 0;
  for (long k = 0; k < n; ++k) {
    const std::string text = fuzz::mutate(seeds[static_cast<std::size_t>(k) % seeds.size()], rng);
    std::optional<Scene> s;
    try {
      s = parse_scene(text, "fuzz.toml");
      ++accepted;
    } catch (const SceneError& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find("fuzz.toml"), std::string::npos) << "the message names the file: " << e.what();
    }
    if (!s) continue;
    // What loads must write out and load back to the same scene.
    const std::string again = to_toml(*s);
    try {
      EXPECT_EQ(to_toml(parse_scene(again, "again.toml")), again) << "case " << k << ":\n" << text;
    } catch (const SceneError& e) {
      ADD_FAILURE() << "case " << k << ": its written form does not load: " << e.what() << "\n" << again;
    }
  }
  EXPECT_EQ(accepted + refused, n);
  EXPECT_GT(refused, n / 10);  // the mutations do reach the checks
  RecordProperty("accepted", static_cast<int>(accepted));
  RecordProperty("refused", static_cast<int>(refused));
  std::printf("%ld mutated scenes: %ld loaded, %ld refused\n", n, accepted, refused);
}

}  // namespace
}  // namespace shallowbox
