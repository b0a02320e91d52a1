// Conversions between the hrov_sonar core and ROS messages (header-only, tested by
// test/ros_conversions_test.cpp). Frames: the core works in NED ({I}, map_ned); RViz topics
// (markers, point clouds) are in map (ENU): (x, y, z)_ENU = (east, north, -down).
#ifndef HROV_SONAR_ROS_CONVERSIONS_H
#define HROV_SONAR_ROS_CONVERSIONS_H

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <hrov_msgs/NavState.h>
#include <hrov_msgs/SonarObstacles.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "hrov_common/frames.h"
#include "hrov_sonar/detection.h"
#include "hrov_sonar/geometry.h"

namespace hrov_sonar {
namespace ros_conv {

/// A read-only cv::Mat view of a mono8 image message (no copy: valid while msg lives).
/// Throws std::invalid_argument naming what is wrong (encoding, sizes).
inline cv::Mat monoView(const sensor_msgs::Image& msg) {
  if (msg.encoding != "mono8" && msg.encoding != "8UC1")
    throw std::invalid_argument("sonar image encoding must be mono8, got '" + msg.encoding + "'");
  if (msg.width == 0 || msg.height == 0) return cv::Mat();
  if (msg.step < msg.width)
    throw std::invalid_argument("sonar image step " + std::to_string(msg.step) + " < width " +
                                std::to_string(msg.width));
  if (msg.data.size() < static_cast<size_t>(msg.step) * msg.height)
    throw std::invalid_argument("sonar image has " + std::to_string(msg.data.size()) +
                                " bytes, expected " +
                                std::to_string(static_cast<size_t>(msg.step) * msg.height));
  return cv::Mat(static_cast<int>(msg.height), static_cast<int>(msg.width), CV_8UC1,
                 const_cast<uint8_t*>(msg.data.data()), msg.step);
}

inline VehiclePose poseFromNav(const hrov_msgs::NavState& n) {
  VehiclePose p;
  p.x = n.north;
  p.y = n.east;
  p.z = n.depth;
  p.roll = std::isfinite(n.roll) ? n.roll : 0.0;
  p.pitch = std::isfinite(n.pitch) ? n.pitch : 0.0;
  p.yaw = n.yaw;
  return p;
}

/// The index of the state whose stamp is closest to t (-1 for an empty buffer).
template <class Buffer>
int closestStamp(const Buffer& buf, double t) {
  int best = -1;
  double bd = std::numeric_limits<double>::infinity();
  int i = 0;
  for (const auto& n : buf) {
    const double d = std::abs(n.header.stamp.toSec() - t);
    if (d < bd) {  // strict: the earlier of two equally close stamps
      bd = d;
      best = i;
    }
    ++i;
  }
  return best;
}

/// Fills the message from a detection (the world positions only when localised).
inline void toMsg(const DetectionResult& r, const SonarImageGeometry& g,
                  hrov_msgs::SonarObstacles& out) {
  out.status = toString(r.status);
  out.threshold = r.threshold;
  out.n20 = r.n20;
  out.max_range_m = g.max_range_m;
  out.fov_rad = g.fov_rad;
  out.closest_distance_m = r.closestDistance();
  out.obstacles.clear();
  out.obstacles.reserve(r.obstacles.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Obstacle& o : r.obstacles) {
    hrov_msgs::SonarObstacle m;
    m.centroid_row = o.centroid_row;
    m.centroid_col = o.centroid_col;
    m.area_px = o.area_px;
    m.min_col = o.min_col;
    m.max_col = o.max_col;
    m.distance_m = o.distance_m;
    m.bearing_rad = o.bearing_rad;
    m.bearing_min_rad = g.colToBearing(o.min_col);
    m.bearing_max_rad = g.colToBearing(o.max_col + 1);
    m.side = o.side == Side::kLeft ? hrov_msgs::SonarObstacle::SIDE_LEFT
                                   : hrov_msgs::SonarObstacle::SIDE_RIGHT;
    m.north = o.has_world_position ? o.position_ned.x() : nan;
    m.east = o.has_world_position ? o.position_ned.y() : nan;
    m.depth = o.has_world_position ? o.position_ned.z() : nan;
    out.obstacles.push_back(m);
  }
}

/// NED point <-> ENU (map) point: the shared ones (hrov_common/frames.h).
using hrov::enuToNed;
using hrov::nedToEnu;

/// PointCloud2 (x, y, z float32, dense) of NED points, written in ENU (frame_id: the map
/// frame, hrov::FrameIds::map).
inline sensor_msgs::PointCloud2 cloudEnu(const std::vector<Eigen::Vector3d>& points_ned,
                                         const std::string& frame_id = "map") {
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = frame_id;
  c.height = 1;
  c.width = static_cast<uint32_t>(points_ned.size());
  const char* names[3] = {"x", "y", "z"};
  for (uint32_t i = 0; i < 3; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.is_bigendian = false;
  c.point_step = 12;
  c.row_step = c.point_step * c.width;
  c.is_dense = true;
  c.data.resize(c.row_step);
  for (size_t i = 0; i < points_ned.size(); ++i) {
    const Eigen::Vector3d e = nedToEnu(points_ned[i]);
    const float v[3] = {static_cast<float>(e.x()), static_cast<float>(e.y()),
                        static_cast<float>(e.z())};
    std::memcpy(&c.data[i * 12], v, 12);
  }
  return c;
}

/// Inverse of cloudEnu for clouds with float32 x, y, z fields (any offsets): NED points.
/// Throws std::invalid_argument when a field is missing or the data is short.
inline std::vector<Eigen::Vector3d> cloudToNed(const sensor_msgs::PointCloud2& c) {
  int off[3] = {-1, -1, -1};
  for (const auto& f : c.fields)
    for (int i = 0; i < 3; ++i)
      if (f.name == std::string(1, "xyz"[i])) {
        if (f.datatype != sensor_msgs::PointField::FLOAT32)
          throw std::invalid_argument("point cloud field " + f.name + " is not float32");
        off[i] = static_cast<int>(f.offset);
      }
  for (int i = 0; i < 3; ++i)
    if (off[i] < 0)
      throw std::invalid_argument(std::string("point cloud has no field ") + "xyz"[i]);
  const size_t n = static_cast<size_t>(c.width) * c.height;
  if (c.is_bigendian) throw std::invalid_argument("big-endian point clouds are not supported");
  if (c.point_step < 12 || c.data.size() < n * c.point_step)
    throw std::invalid_argument("point cloud data is shorter than width x height x point_step");
  std::vector<Eigen::Vector3d> out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    float v[3];
    for (int k = 0; k < 3; ++k) std::memcpy(&v[k], &c.data[i * c.point_step + off[k]], 4);
    out.push_back(enuToNed(Eigen::Vector3d(v[0], v[1], v[2])));
  }
  return out;
}

}  // namespace ros_conv
}  // namespace hrov_sonar

#endif  // HROV_SONAR_ROS_CONVERSIONS_H
