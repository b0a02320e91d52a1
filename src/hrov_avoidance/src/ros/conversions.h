// ROS-side helpers of the avoidance nodelet (header-only, tested by test/ros_conversions_test.cpp):
// sonar obstacles (hrov_msgs/SonarObstacles, NED positions of the ping) re-expressed relative
// to the vehicle's current pose, the bearing of the target, and the occupancy-veto query over
// the OctoMap's occupied voxels.
#ifndef HROV_AVOIDANCE_ROS_CONVERSIONS_H
#define HROV_AVOIDANCE_ROS_CONVERSIONS_H

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <hrov_msgs/SonarObstacles.h>

#include "hrov_avoidance/avoider.h"
#include "hrov_avoidance/sections.h"

namespace hrov_avoidance {
namespace ros_conv {

struct Pose2 {
  double north = 0.0, east = 0.0, depth = 0.0, yaw = 0.0;  // NED, rad
};

/// Bearing (FRD, + to starboard, in ]-pi, pi]) and horizontal distance of a NED point from a pose.
inline void relative(const Pose2& p, double north, double east, double* bearing, double* distance) {
  const double dn = north - p.north, de = east - p.east;
  *distance = std::hypot(dn, de);
  *bearing = wrapPi(std::atan2(de, dn) - p.yaw);
}

/// The obstacles of the last ping relative to the current pose. An obstacle with a world
/// position (eq. 6.4) gets its bearing and distance recomputed from the pose (the vehicle
/// moved and turned since the ping); its angular width is the ping's bounding-box width scaled
/// by d_ping / d_now (small angles). Without a world position the ping's values are used.
inline std::vector<Obstacle> obstaclesRelative(const hrov_msgs::SonarObstacles& msg, const Pose2& pose) {
  std::vector<Obstacle> out;
  out.reserve(msg.obstacles.size());
  for (const auto& o : msg.obstacles) {
    Obstacle a;
    const double width = std::max(0.0, o.bearing_max_rad - o.bearing_min_rad);
    if (std::isfinite(o.north) && std::isfinite(o.east)) {
      relative(pose, o.north, o.east, &a.bearing_rad, &a.distance_m);
      const double scale = a.distance_m > 1e-3 ? o.distance_m / a.distance_m : 1.0;
      a.extent_rad = std::min(width * scale, 2.0 * M_PI);
    } else {
      a.bearing_rad = o.bearing_rad;
      a.distance_m = o.distance_m;
      a.extent_rad = width;
    }
    if (!std::isfinite(a.bearing_rad) || !std::isfinite(a.distance_m) || !std::isfinite(a.extent_rad)) continue;
    out.push_back(a);
  }
  return out;
}

/// The occupancy query of the gradual-manoeuvre veto (avoider.h OccupancyQuery) over voxel
/// centres (NED): true if a voxel within range_m (horizontal) lies in the bearing sector
/// [bmin, bmax] relative to the heading and within half_height_m of the vehicle depth.
/// Voxels closer than min_range_m (the vehicle's own surroundings) are ignored.
inline bool sectorOccupied(const std::vector<Eigen::Vector3d>& voxels_ned, const Pose2& pose, double range_m,
                           double bmin, double bmax, double half_height_m, double min_range_m = 0.0) {
  for (const Eigen::Vector3d& v : voxels_ned) {
    if (std::abs(v.z() - pose.depth) > half_height_m) continue;
    double b, d;
    relative(pose, v.x(), v.y(), &b, &d);
    if (d > range_m || d < min_range_m) continue;
    if (b >= bmin && b <= bmax) return true;
  }
  return false;
}

/// Near-zone turn latch (optional, AvoidanceNodelet param near_turn_latch). (6.19) takes the
/// sign of the reactive turn from the side of the closest obstacle's centroid, (6.17)/(6.20)
/// from the side of the target; with a wide hull or the target dead ahead both flip from ping
/// to ping and disagree with each other, and the vehicle weaves without turning away
/// (measured in avoid_waypoint: straight into the 10 m emergency). The latch keeps the first
/// turn direction of the reactive / unbounded methods for the rest of the encounter (while
/// any avoidance method other than gradual / emergency / none runs); the magnitude stays the
/// thesis's law. It post-processes the Avoider's output and leaves its state untouched.
class TurnLatch {
 public:
  /// Returns the (possibly sign-corrected) yaw-rate reference for this tick.
  double apply(Method m, double yaw_rate) {
    const bool near = m == Method::kReactive || m == Method::kUnbounded;
    const bool encounter = near || m == Method::kBkFuzzy;
    if (!encounter) {
      dir_ = 0;
      return yaw_rate;
    }
    if (!near || yaw_rate == 0.0) return yaw_rate;
    const int d = yaw_rate > 0 ? 1 : -1;
    if (dir_ == 0) dir_ = d;
    return dir_ * std::fabs(yaw_rate);
  }
  int direction() const { return dir_; }
  void reset() { dir_ = 0; }

 private:
  int dir_ = 0;
};

}  // namespace ros_conv
}  // namespace hrov_avoidance

#endif  // HROV_AVOIDANCE_ROS_CONVERSIONS_H
