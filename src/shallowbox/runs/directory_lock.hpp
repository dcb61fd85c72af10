#pragma once
// An exclusive claim on a directory for the life of a command (flock on DIR/.lock): a second
// process that would write into the same run or sweep directory is refused instead of mixing
// its files with the first one's.  The lock is released when the process ends, however it
// ends (kill -9 included), so a stale lock never blocks a rerun.
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/file.h>
#include <unistd.h>

#include "shallowbox/core/errors.hpp"

namespace shallowbox::runs {

class DirectoryLock {
 public:
  // Creates `dir` if needed.  InputError if another process holds it.
  DirectoryLock(const std::filesystem::path& dir, const char* what) {
    std::filesystem::create_directories(dir);
    fd_ = ::open((dir / ".lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(dir.string() + ": cannot create its lock file (" + std::strerror(errno) + ")");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError(dir.string() + ": another " + what + " is writing into this directory");
    }
  }
  ~DirectoryLock() { ::close(fd_); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  // True when the directory holds nothing but the lock file.
  static bool empty_but_the_lock(const std::filesystem::path& dir) {
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().filename() != ".lock") return false;
    return true;
  }

 private:
  int fd_ = -1;
};

}  // namespace shallowbox::runs
