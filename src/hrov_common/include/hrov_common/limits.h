// Physical bounds of every number a user can type (mission and world files, waypoints,
// scenarios, CLI arguments, configuration), in one place (ROS-free).
//
// This header is the single source: the Python tools read the `constexpr double k... = ...;`
// lines below (hrov_bringup/limits.py parses this file), so keep one constant per line in
// that form. Values are for a BlueROV2 Heavy operated from a support ship:
//  - operating area: the thesis's waypoint field (Table A.2) spans 2 km of easting; the
//    stack works in a local NED frame about the origin, so every horizontal position
//    (mission points, waypoints, world objects, initial state) lies within +-5 km of it;
//  - depth rating: the BlueROV2's standard enclosures are rated to 100 m (Blue Robotics);
//  - top speed: about 1.5 m/s (3 knots) forward for the Heavy configuration;
//  - worlds may hold things deeper than the vehicle can go (the seabed, a wreck), but not
//    deeper than 1000 m, and nothing higher than 100 m above the surface (ice, a ship).
#pragma once
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

namespace hrov {
namespace limits {

constexpr double kAreaHalfWidthM = 5000.0;  // |north|, |east| of every position, m
constexpr double kDepthRatingM = 100.0;     // vehicle depth (missions, waypoints, initial), m
constexpr double kWorldMaxDepthM = 1000.0;  // deepest world object or seabed, m
constexpr double kWorldMinDepthM = -100.0;  // highest world object (above the surface), m
constexpr double kMaxObjectSizeM = 1000.0;  // any dimension of a world object, m
constexpr double kVehicleMaxSpeedMS = 1.5;  // BlueROV2 Heavy top speed, m/s
constexpr double kMovingObstacleMaxSpeedMS = 20.0;  // ships in a world, m/s
constexpr double kMaxCurrentMS = 3.0;               // ocean current component or sigma, m/s
constexpr double kMinArrivalRadiusM = 0.1;          // waypoint arrival radius, m
constexpr double kMaxArrivalRadiusM = 100.0;        // m
constexpr double kMaxPathLengthM = 50000.0;         // one mission's path, m (about 9 h at 1.5 m/s)
constexpr double kMaxDurationS = 86400.0;           // any time in a scenario or world (one day), s
constexpr double kMaxRealTimeFactor = 1000.0;       // simulation pace, x real time
constexpr double kMaxInputFileBytes = 1048576.0;    // mission, world, scenario files, bytes (1 MiB)
constexpr double kMaxBulkFileBytes = 67108864.0;    // meshes, images, codebooks, bytes (64 MiB)
constexpr double kMaxReportedErrors = 20.0;  // errors listed for one file; the rest are counted

// Empty when v is finite and in [lo, hi] ((lo, hi] with lo_open); else
// "FIELD = V is outside [LO, HI] UNIT" (or "is not finite"): the field, its value and the bound.
inline std::string rangeError(const std::string& field, double v, double lo, double hi,
                              const std::string& unit = "", bool lo_open = false) {
  if (std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi) return "";
  std::ostringstream os;
  os.precision(6);
  os << field << " = " << v;
  if (!std::isfinite(v)) {
    os << " is not finite";
  } else {
    os << " is outside " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
    if (!unit.empty()) os << " " << unit;
  }
  return os.str();
}

// Reads the whole file into *out unless it is larger than max_bytes (reads at most one byte
// more, so a device such as /dev/zero or a huge file is refused without reading it all).
// Returns "" on success, else why not ("cannot be read", "is larger than N bytes").
inline std::string readFileBounded(const std::string& path, double max_bytes, std::string* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return "cannot be read";
  const size_t cap = static_cast<size_t>(max_bytes);
  out->assign(cap + 1, '\0');
  f.read(&(*out)[0], static_cast<std::streamsize>(out->size()));
  out->resize(static_cast<size_t>(f.gcount()));
  if (f.bad()) return "cannot be read";
  if (out->size() > cap) {
    out->clear();
    return "is larger than " + std::to_string(cap) + " bytes";
  }
  return "";
}

}  // namespace limits
}  // namespace hrov
