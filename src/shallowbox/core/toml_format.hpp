#pragma once
// Formatting of TOML values, shared by the resolved-scene writer and the error messages
// (internal to core): numbers in their shortest round-trip form, strings double-quoted.

#include <charconv>
#include <cstdio>
#include <string>
#include <string_view>

namespace shallowbox::detail {

// Shortest text that reads back as exactly x ("0.3", "1e-05", "2").
inline std::string shortest_number(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// As shortest_number, but always a TOML float ("2.0", never "2").
inline std::string toml_float(double x) {
  std::string s = shortest_number(x);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

inline std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace shallowbox::detail
