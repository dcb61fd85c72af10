#pragma once
// Mutations of valid inputs for the fuzz tests (tests/fuzz): the readers of scenes, checkpoints
// and HDF5 files must answer every mutated input with a result or their one error type, never
// a crash, a hang or a sanitizer report.  Iterations: SHALLOWBOX_FUZZ_ITERATIONS (the default
// run uses a few thousand; the `fuzz` label runs them ~100 times longer).
#include <cstdlib>
#include <random>
#include <string>

namespace shallowbox::fuzz {

inline long iterations(long fallback) {
  const char* env = std::getenv("SHALLOWBOX_FUZZ_ITERATIONS");
  return env ? std::max(1L, std::atol(env)) : fallback;
}

// One random mutation of `text`: flip, insert, delete or duplicate bytes, splice in a token
// that parsers find hard (huge, tiny, non-finite or negative numbers, quotes, brackets), or
// cut the text short.
inline std::string mutate(std::string text, std::mt19937_64& rng) {
  static const char* const tokens[] = {"1e308", "-1e308", "1e-320", "nan", "inf", "-inf", "-0", "0", "-1",
                                       "9223372036854775807", "-9223372036854775808", "18446744073709551616",
                                       "\"", "[", "]", "[[", "]]", "=", "\n", "#", "\\u0000", "{", "}", ",", "'''", "true"};
  std::uniform_int_distribution<int> kind(0, 6);
  const int rounds = 1 + static_cast<int>(rng() % 4);
  for (int r = 0; r < rounds && !text.empty(); ++r) {
    std::uniform_int_distribution<std::size_t> at(0, text.size() - 1);
    const std::size_t i = at(rng);
    switch (kind(rng)) {
      case 0: text[i] = static_cast<char>(text[i] ^ (1 << (rng() % 8))); break;
      case 1: text.insert(i, 1, static_cast<char>(rng() % 256)); break;
      case 2: text.erase(i, 1 + rng() % 8); break;
      case 3: text.insert(i, text.substr(at(rng) % text.size(), 1 + rng() % 32)); break;
      case 4: text.insert(i, tokens[rng() % (sizeof tokens / sizeof *tokens)]); break;
      case 5: text.resize(i); break;
      default: {  // replace a number-looking run of characters by a token
        std::size_t j = i;
        while (j < text.size() && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '.')) ++j;
        text.replace(i, j - i, tokens[rng() % 12]);
      }
    }
  }
  return text;
}

}  // namespace shallowbox::fuzz
