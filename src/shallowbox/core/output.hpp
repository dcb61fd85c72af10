#pragma once
// Writing results so that nothing is ever half-written: every file is written to a
// temporary beside its destination, flushed, then renamed over it (rename is atomic on
// POSIX file systems).  A run killed mid-write leaves the previous file or none.

#include <filesystem>
#include <string_view>

#include "shallowbox/core/scene.hpp"

namespace shallowbox {

// Throws std::runtime_error naming the path on any failure (and leaves no temporary).
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// A number for messages, tables and CSV: 12 significant digits, no trailing zeros (%.12g).
// The one formatter of every output but scene files, which use detail::shortest_number (the
// shortest text that reads back to the same double).
std::string number_text(double x);
// A number for the console, rounded to what it means: `digits` significant digits (%.4g by
// default); "-" when it is not finite.  Files keep number_text's 12.
std::string console_number(double x, int digits = 4);
// "1 burst", "3 bursts": a count with its noun (the plural by an s).
std::string counted(long long n, std::string_view noun);

// The resolved scene beside a command's results: DIR/scene.toml, after `preface` (comment lines,
// each starting with "# ", ending in a newline) when given.
std::filesystem::path write_resolved_scene(const std::filesystem::path& directory, const Scene& scene,
                                           const std::string& preface = {});

}  // namespace shallowbox
