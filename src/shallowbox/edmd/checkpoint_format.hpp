#pragma once
// The raw binary format of the simulators' checkpoints (Simulation, GasSimulation): a
// 4-byte magic, a version, then fields as this machine stores them.  Checkpoints are for
// resuming on the machine that wrote them, not for exchange; every file is written
// atomically by the caller (core/output.hpp).
//
// Version 2 files (Simulation) are sealed: a CRC-32 of everything before it ends the file,
// and they are read through `Reader`, which checks every length against what is left
// before allocating, so a truncated, corrupt or foreign file is refused with a reason
// instead of being read as garbage.

#include <boost/crc.hpp>
#include <cstdint>
#include <cstring>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace shallowbox::edmd::checkpoint {

template <class T>
void put(std::string& out, const T& x) {
  out.append(reinterpret_cast<const char*>(&x), sizeof x);
}
template <class T>
void get(std::istream& in, T& x) {
  in.read(reinterpret_cast<char*>(&x), sizeof x);
}
template <class T>
void put_vector(std::string& out, const std::vector<T>& v) {
  put(out, static_cast<std::uint64_t>(v.size()));
  if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
inline void put_string(std::string& out, std::string_view s) {
  put(out, static_cast<std::uint64_t>(s.size()));
  out.append(s);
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

inline std::uint32_t crc32(std::string_view bytes) {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}
// Appends the CRC-32 of `out` to it.
inline void seal(std::string& out) { put(out, crc32(out)); }
// True if `bytes` ends with the CRC-32 of what precedes it.
inline bool seal_intact(std::string_view bytes) {
  if (bytes.size() < sizeof(std::uint32_t)) return false;
  std::uint32_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
  return stored == crc32(bytes.substr(0, bytes.size() - sizeof stored));
}

// Reads fields back from a checkpoint's bytes; every read says whether it fitted.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  bool get(T& x) {
    if (bytes_.size() - at_ < sizeof x) return false;
    std::memcpy(&x, bytes_.data() + at_, sizeof x);
    at_ += sizeof x;
    return true;
  }
  // A length-prefixed vector of exactly `expected` elements (if given), refused before any
  // allocation when the file cannot hold it.
  template <class T>
  bool get_vector(std::vector<T>& v, std::optional<std::uint64_t> expected = std::nullopt) {
    std::uint64_t n = 0;
    if (!get(n) || (expected && n != *expected) || n > (bytes_.size() - at_) / sizeof(T)) return false;
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
    return true;
  }
  bool get_string(std::string& s) {
    std::uint64_t n = 0;
    if (!get(n) || n > bytes_.size() - at_) return false;
    s.assign(bytes_.data() + at_, n);
    at_ += n;
    return true;
  }
  std::size_t remaining() const { return bytes_.size() - at_; }

 private:
  std::string_view bytes_;
  std::size_t at_ = 0;
};

}  // namespace shallowbox::edmd::checkpoint
