// Command-line numbers of the tether tools (tether_static, tether_bench): every number is parsed
// completely, must be finite and inside its physical bounds; otherwise the tool exits 2 with a
// message naming the option, the value and the bound (via the tool's usage()).
#pragma once

#include "hrov_tether/tether_cable.h"

#include <Eigen/Core>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace hrov_tether_cli {

using Usage = void (*)(const std::string& why);  // prints and exits 2, never returns

inline std::string boundText(double lo, double hi, const char* unit) {
  std::ostringstream os;
  os << "[" << lo << ", " << hi << "]" << (unit[0] ? " " : "") << unit;
  return os.str();
}

/// A finite number in [lo, hi].
inline double number(const std::string& s, const std::string& opt, double lo, double hi,
                     const char* unit, Usage usage) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
    usage("bad number '" + s + "' for " + opt + " (expected a finite number in " +
          boundText(lo, hi, unit) + ")");
  if (v < lo || v > hi) usage(opt + " = " + s + " is outside " + boundText(lo, hi, unit));
  return v;
}

/// An integer in [lo, hi] (checked before any conversion to int).
inline int integer(const std::string& s, const std::string& opt, int lo, int hi, Usage usage) {
  const double v = number(s, opt, lo, hi, "", usage);
  if (v != std::floor(v)) usage(opt + " must be an integer, got '" + s + "'");
  return static_cast<int>(v);
}

/// Three comma-separated numbers, component k in [lo[k], hi[k]].
inline Eigen::Vector3d vec3(const std::string& s, const std::string& opt, const Eigen::Vector3d& lo,
                            const Eigen::Vector3d& hi, const char* unit, Usage usage) {
  std::vector<std::string> items;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) items.push_back(item);
  if (items.size() != 3 || (!s.empty() && s.back() == ','))
    usage(opt + " needs three comma-separated numbers, got '" + s + "'");
  Eigen::Vector3d v;
  const char* axis[3] = {"[0]", "[1]", "[2]"};
  for (int k = 0; k < 3; ++k) v[k] = number(items[k], opt + axis[k], lo[k], hi[k], unit, usage);
  return v;
}

/// Prints "tool: what" and returns the exit status: 2 for a geometry the cable cannot have
/// (bad input), 1 for a failed computation.
inline int failure(const char* tool, const std::exception& e) {
  std::cerr << tool << ": " << e.what() << "\n";
  return dynamic_cast<const hrov_tether::GeometryError*>(&e) != nullptr ? 2 : 1;
}

}  // namespace hrov_tether_cli
