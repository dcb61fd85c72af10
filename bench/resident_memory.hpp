#pragma once
// Resident memory of this process (bytes), from /proc/self/statm: the benchmarks' memory
// per grain is the difference across building an engine.
#include <fstream>
#include <unistd.h>

inline double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  double pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<double>(::sysconf(_SC_PAGESIZE));
}
