// ROS-side helpers of the avoidance nodelet (header-only, tested by test/ros_conversions_test.cpp):
// sonar obstacles (hrov_msgs/SonarObstacles, NED positions of the ping) re-expressed relative
// to the vehicle's current pose, the bearing of the target, and the occupancy-veto query over
// the OctoMap's occupied voxels. (The near-zone turn latch is in the core: Avoider.)
#ifndef HROV_AVOIDANCE_ROS_CONVERSIONS_H
#define HROV_AVOIDANCE_ROS_CONVERSIONS_H

#include <algorithm>
#include <cmath>
#include <vector>

#include <hrov_msgs/SonarObstacles.h>
#include <Eigen/Core>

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
/// by d_ping / d_now (small angles), and so are the bounding box's edges about the centroid
/// (bearing_min/max_rad, for the emergency corridor). Without a world position the ping's values
/// are used.
inline std::vector<Obstacle> obstaclesRelative(const hrov_msgs::SonarObstacles& msg,
                                               const Pose2& pose) {
  std::vector<Obstacle> out;
  out.reserve(msg.obstacles.size());
  for (const auto& o : msg.obstacles) {
    Obstacle a;
    const double width = std::max(0.0, o.bearing_max_rad - o.bearing_min_rad);
    if (std::isfinite(o.north) && std::isfinite(o.east)) {
      relative(pose, o.north, o.east, &a.bearing_rad, &a.distance_m);
      const double scale = a.distance_m > 1e-3 ? o.distance_m / a.distance_m : 1.0;
      a.extent_rad = std::min(width * scale, 2.0 * M_PI);
      // The bounding box about the re-expressed centroid, scaled alike (emergency corridor).
      if (std::isfinite(o.bearing_min_rad) && std::isfinite(o.bearing_max_rad) &&
          o.bearing_min_rad <= o.bearing_max_rad && std::isfinite(o.bearing_rad) &&
          a.extent_rad < 2.0 * M_PI) {
        a.bearing_min_rad = a.bearing_rad + (o.bearing_min_rad - o.bearing_rad) * scale;
        a.bearing_max_rad = a.bearing_rad + (o.bearing_max_rad - o.bearing_rad) * scale;
      }
    } else {
      a.bearing_rad = o.bearing_rad;
      a.distance_m = o.distance_m;
      a.extent_rad = width;
      if (std::isfinite(o.bearing_min_rad) && std::isfinite(o.bearing_max_rad) &&
          o.bearing_min_rad <= o.bearing_max_rad) {
        a.bearing_min_rad = o.bearing_min_rad;
        a.bearing_max_rad = o.bearing_max_rad;
      }
    }
    if (!std::isfinite(a.bearing_rad) || !std::isfinite(a.distance_m) ||
        !std::isfinite(a.extent_rad))
      continue;
    out.push_back(a);
  }
  return out;
}

/// The occupancy query of the gradual-manoeuvre veto (avoider.h OccupancyQuery) over voxel
/// centres (NED): true if a voxel within range_m (horizontal) lies in the bearing sector
/// [bmin, bmax] relative to the heading and within half_height_m of the vehicle depth.
/// Voxels closer than min_range_m (the vehicle's own surroundings) are ignored.
inline bool sectorOccupied(const std::vector<Eigen::Vector3d>& voxels_ned, const Pose2& pose,
                           double range_m, double bmin, double bmax, double half_height_m,
                           double min_range_m = 0.0) {
  for (const Eigen::Vector3d& v : voxels_ned) {
    if (std::abs(v.z() - pose.depth) > half_height_m) continue;
    double b, d;
    relative(pose, v.x(), v.y(), &b, &d);
    if (d > range_m || d < min_range_m) continue;
    if (b >= bmin && b <= bmax) return true;
  }
  return false;
}

}  // namespace ros_conv
}  // namespace hrov_avoidance

#endif  // HROV_AVOIDANCE_ROS_CONVERSIONS_H
