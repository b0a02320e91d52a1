// Mission files (plain text). One command per line, '#' starts a comment, keywords are
// case-insensitive, coordinates are NED metres (north, east), angles in degrees:
//
//   SPEED <m/s>                          speed of the following sections (default 0.5)
//   DEPTH <m>                            depth of the following sections (default: the
//                                        depth when the mission starts)
//   RADIUS <m>                           arrival radius of the following waypoints (default 1)
//   WAYPOINT <n> <e>                     go to a point (a task of its own)
//   LINE <n1> <e1> <n2> <e2>             straight section; starts where the previous section
//                                        ends (within 0.5 m) unless it is the first of a path
//   ARC <nc> <ec> <n2> <e2> CW|CCW       circular section about (nc, ec) from the previous end
//                                        point to (n2, e2), clockwise seen from above
//   LAWNMOWER <n0> <e0> <heading_deg> <leg_m> <spacing_m> <legs> LEFT|RIGHT
//                                        legs of leg_m joined by half circles; the first leg
//                                        starts at (n0, e0) along heading; turns to the side given
//
// A malformed file is rejected whole with its errors and their line numbers (the first 20;
// the rest are counted); nothing is run. Every number has a physical bound
// (hrov_common/limits.h): positions within the operating area, depth and speed within
// MissionLimits (themselves within the vehicle's depth rating and top speed), radius, the
// derived geometry of arcs and lawnmowers, and the total path length. An error names the
// command, the field, its value and the bound. Files above 1 MiB are refused unread.
#pragma once
#include <Eigen/Dense>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hrov_control {

struct Section {
  enum class Kind { kLine, kArc, kWaypoint };
  Kind kind = Kind::kLine;
  Eigen::Vector2d start = Eigen::Vector2d::Zero(), end = Eigen::Vector2d::Zero(),
                  center = Eigen::Vector2d::Zero();
  bool clockwise = true;
  double speed = 0.5;
  double depth = std::numeric_limits<double>::quiet_NaN();  // NaN: keep the current depth
  double radius = 1.0;  // arrival radius (waypoints and the end of a path)
  int line = 0;         // source line number

  double length() const;
  // Point, tangent heading (NED, rad) and curvature at arc length s in [0, length()].
  Eigen::Vector2d point(double s) const;
  double heading(double s) const;
  // Arc length of the closest point to p (clamped to [0, length()]).
  double project(const Eigen::Vector2d& p) const;
};

struct Mission {
  std::string name;
  std::vector<Section> sections;
};

struct MissionError : std::runtime_error {
  // errs: the reported errors; total: how many there were (>= errs.size()).
  explicit MissionError(const std::vector<std::string>& errs, size_t total = 0);
  std::vector<std::string> errors;
  size_t total_errors = 0;
};

struct MissionLimits {
  double max_speed = 1.0;    // m/s, in (0, hrov::limits::kVehicleMaxSpeedMS]
  double max_depth = 100.0;  // m, in (0, hrov::limits::kDepthRatingM]
};

// Empty when the limits are within the vehicle's (hrov_common/limits.h), else the error.
std::string checkLimits(const MissionLimits& limits);
// A single go-to task (the live /hrov/control/waypoint): empty when valid, else the first
// bad field with its value and bound. depth NaN keeps the current depth.
std::string checkWaypoint(double north, double east, double depth, double speed, double radius,
                          const MissionLimits& limits);

Mission parseMission(const std::string& text, const std::string& name = "mission",
                     const MissionLimits& limits = MissionLimits());  // throws MissionError
Mission loadMissionFile(const std::string& path, const MissionLimits& limits = MissionLimits());

}  // namespace hrov_control
