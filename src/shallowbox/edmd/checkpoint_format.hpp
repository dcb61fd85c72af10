#pragma once
// The raw binary format of the simulators' checkpoints (Simulation, GasSimulation): a
// 4-byte magic, a version, then fields as this machine stores them.  Checkpoints are for
// resuming on the machine that wrote them, not for exchange; every file is written
// atomically by the caller (core/output.hpp).

#include <cstdint>
#include <cstring>
#include <istream>
#include <string>

namespace shallowbox::edmd::checkpoint {

template <class T>
void put(std::string& out, const T& x) {
  out.append(reinterpret_cast<const char*>(&x), sizeof x);
}
template <class T>
void get(std::istream& in, T& x) {
  in.read(reinterpret_cast<char*>(&x), sizeof x);
}

inline std::string header(const char (&magic)[4], std::uint32_t version) {
  std::string out(magic, 4);
  put(out, version);
  return out;
}
// True if the stream starts with this magic and version.
inline bool read_header(std::istream& in, const char (&magic)[4], std::uint32_t version) {
  char m[4];
  std::uint32_t v = 0;
  in.read(m, 4);
  get(in, v);
  return in && std::memcmp(m, magic, 4) == 0 && v == version;
}

}  // namespace shallowbox::edmd::checkpoint
