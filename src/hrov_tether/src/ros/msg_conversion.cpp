#include "hrov_tether/ros/msg_conversion.h"

#include <geometry_msgs/PoseStamped.h>

#include "hrov_common/frames.h"

namespace hrov_tether {

namespace {

geometry_msgs::Vector3 vec(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

}  // namespace

ModeInput toModeInput(const hrov_msgs::OperationalMode& m) {
  return {m.header.stamp.toSec(), static_cast<OperationalMode>(m.mode),
          static_cast<bool>(m.stopped), m.pending_alert};
}

VehicleSample toVehicleSample(const hrov_msgs::NavState& g) {
  VehicleSample v;
  v.position_ned = Eigen::Vector3d(g.north, g.east, g.depth);
  v.velocity_body = Eigen::Vector3d(g.u, g.v, g.w);
  v.roll_rad = g.roll;
  v.pitch_rad = g.pitch;
  v.yaw_rad = g.yaw;
  v.yaw_rate_rad_s = g.r;
  return v;
}

hrov_msgs::Alert toAlert(const AlertRequest& r, const ros::Time& stamp) {
  hrov_msgs::Alert a;
  a.header.stamp = stamp;
  a.type = hrov_msgs::Alert::TYPE_TETHER_FORCE;
  a.text = r.text;
  a.stops_vehicle = true;
  a.value = r.fx_body_N;
  return a;
}

TickMessages toTickMessages(const TickResult& r, const ros::Time& stamp,
                            const hrov::FrameIds& frames) {
  TickMessages m;
  m.external_wrench.header.stamp = stamp;
  m.external_wrench.header.frame_id = frames.base_frd;
  for (int i = 0; i < 6; ++i) m.external_wrench.tau[i] = r.wrench_body[i];
  m.wrench.header = m.external_wrench.header;
  m.wrench.wrench.force = vec(r.wrench_body.head<3>());
  m.wrench.wrench.torque = vec(r.wrench_body.tail<3>());
  m.tension.data = r.tension_N;
  hrov_msgs::TetherState& st = m.state;
  st.header = m.external_wrench.header;
  st.connected = r.connected;
  st.force_body = m.wrench.wrench.force;
  st.moment_body = m.wrench.wrench.torque;
  st.force_ned = vec(r.force_ned);
  st.tension = r.tension_N;
  st.ship_tension = r.ship_tension_N;
  st.lowest_depth = r.lowest_depth_m;
  st.span = r.span_m;
  st.detector_state = r.detector_state;
  return m;
}

nav_msgs::Path toShapePath(const TickResult& r, const ros::Time& stamp,
                           const hrov::FrameIds& frames) {
  nav_msgs::Path path;
  path.header.stamp = stamp;
  path.header.frame_id = frames.map_ned;
  path.poses.reserve(r.shape.size());
  for (const Eigen::Vector3d& p : r.shape) {
    geometry_msgs::PoseStamped ps;
    ps.header = path.header;
    ps.pose.position.x = p.x();
    ps.pose.position.y = p.y();
    ps.pose.position.z = p.z();
    ps.pose.orientation.w = 1.0;
    path.poses.push_back(ps);
  }
  return path;
}

visualization_msgs::Marker toShapeMarker(const TickResult& r, const ros::Time& stamp,
                                         const hrov::FrameIds& frames) {
  visualization_msgs::Marker mk;
  mk.header.stamp = stamp;
  mk.header.frame_id = frames.map;
  mk.ns = "tether";
  mk.id = 0;
  mk.type = visualization_msgs::Marker::LINE_STRIP;
  mk.action = visualization_msgs::Marker::ADD;
  mk.pose.orientation.w = 1.0;
  mk.scale.x = 0.08;
  mk.color.a = 1.0;
  mk.color.r = 1.0;
  mk.color.g = r.connected ? 0.55 : 0.2;
  mk.color.b = r.connected ? 0.0 : 0.2;
  mk.points.reserve(r.shape.size());
  for (const Eigen::Vector3d& p : r.shape) {
    const Eigen::Vector3d q = hrov::nedToEnu(p);
    geometry_msgs::Point pt;
    pt.x = q.x();
    pt.y = q.y();
    pt.z = q.z();
    mk.points.push_back(pt);
  }
  return mk;
}

}  // namespace hrov_tether
