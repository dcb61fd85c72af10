#include <cmath>
#include "shallowbox/core/output.hpp"

#include "shallowbox/core/errors.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>
#include <unistd.h>

namespace shallowbox {

std::string counted(long long n, std::string_view noun) {
  return std::to_string(n) + " " + std::string(noun) + (n == 1 ? "" : "s");
}

std::string console_number(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", x);
  return buf;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  namespace fs = std::filesystem;
  const fs::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  auto fail = [&](const std::string& what) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error(path.string() + ": " + what);
  };
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) {  // the path the user named: no such directory, no permission (exit 2, not a run-time failure)
    const std::string why = std::strerror(errno);
    throw InputError(path.string() + ": cannot create file (" + why + ")");
  }
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size() &&
                       std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  if (std::fclose(f) != 0 || !written) fail("write failed (disk full?)");
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fail("cannot rename into place: " + ec.message());
}

std::filesystem::path write_resolved_scene(const std::filesystem::path& directory, const Scene& scene,
                                           const std::string& preface) {
  std::filesystem::create_directories(directory);
  const auto path = directory / "scene.toml";
  write_file_atomically(path, preface + to_toml(scene));
  return path;
}

}  // namespace shallowbox
