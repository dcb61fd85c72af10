// The checkpoint reader against damaged checkpoints.  Bytes flipped in a sealed file must be
// caught by the seal (CheckpointError); bytes flipped and the file resealed (so that the
// reader's own checks are what stands between the damage and the engine) must be refused with
// a CheckpointError or InputError or give a run that stays sound for two more periods or stops
// with a clear error: never a crash, a sanitizer report or a hang.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz_inputs.hpp"
#include "shallowbox/core/errors.hpp"
#include "shallowbox/edmd/checkpoint_format.hpp"
#include "shallowbox/edmd/simulation.hpp"

namespace shallowbox {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void write(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

Scene small_s2() {
  return load_scene(SHALLOWBOX_MODELS_DIR "/S2_A0.062.toml", {"species.light.count=40", "species.heavy.count=20"});
}

struct Checkpoint {
  Scene scene = small_s2();
  edmd::SimulationOptions options;
  fs::path dir = fs::temp_directory_path() / ("shallowbox_fuzz_" + std::to_string(::getpid()));
  std::string bytes;
  Checkpoint() {
    options.checkpoint_every = 5;
    fs::create_directories(dir);
    edmd::Simulation sim(scene, 3, options);
    for (int k = 0; k < 5; ++k) sim.run_period();
    sim.write_checkpoint(dir / "good.bin");
    bytes = read(dir / "good.bin");
  }
  ~Checkpoint() { fs::remove_all(dir); }
};

// Flips 1-4 random bits of the body (leaving the length alone) so that the fields stay aligned
// and the damage reaches the values the reader must check.
std::string flip_bits(std::string body, std::mt19937_64& rng) {
  const int n = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < n; ++k) {
    const std::size_t i = rng() % body.size();
    body[i] = static_cast<char>(body[i] ^ (1 << (rng() % 8)));
  }
  return body;
}

TEST(CheckpointFuzz, DamageToASealedCheckpointIsCaughtByTheSeal) {
  Checkpoint c;
  std::mt19937_64 rng(7);
  const long n = fuzz::iterations(300) / 3 + 1;
  for (long k = 0; k < n; ++k) {
    const std::string damaged = k % 2 ? flip_bits(c.bytes, rng) : fuzz::mutate(c.bytes, rng);
    if (damaged == c.bytes) continue;
    write(c.dir / "bad.bin", damaged);
    EXPECT_THROW(edmd::Simulation(c.scene, c.dir / "bad.bin", c.options), edmd::CheckpointError) << "case " << k;
  }
}

TEST(CheckpointFuzz, ResealedDamageIsRefusedOrRunsSoundly) {
  Checkpoint c;
  std::mt19937_64 rng(11);
  const std::string body = c.bytes.substr(0, c.bytes.size() - sizeof(std::uint32_t));
  const long n = fuzz::iterations(300);
  long refused = 0, ran = 0, stopped = 0;
  for (long k = 0; k < n; ++k) {
    std::string damaged = flip_bits(body, rng);
    edmd::checkpoint::seal(damaged);
    write(c.dir / "bad.bin", damaged);
    try {
      edmd::Simulation sim(c.scene, c.dir / "bad.bin", c.options);
      try {
        sim.run_period();
        sim.run_period();
        ++ran;
      } catch (const std::exception&) {
        ++stopped;  // the engine's own checks (a state it cannot continue from), reported
      }
    } catch (const InputError&) {
      ++refused;
    }
  }
  std::printf("%ld resealed damaged checkpoints: %ld refused, %ld ran, %ld stopped with an error\n", n, refused, ran, stopped);
  EXPECT_EQ(refused + ran + stopped, n);
}

}  // namespace
}  // namespace shallowbox
