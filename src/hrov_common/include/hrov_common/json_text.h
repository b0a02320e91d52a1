// A string as the inside of a JSON string literal: quotes and backslashes escaped, control
// characters as \u00XX. ROS-free, header only; for the few hand-written JSON outputs of the
// tools and the simulator's lockstep profile.
#pragma once

#include <cstdio>
#include <string>

namespace hrov {

inline std::string jsonEscape(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", static_cast<unsigned>(ch));
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

}  // namespace hrov
