// See msg_conversion.h.
#include "msg_conversion.h"

namespace hrov_comms {

namespace {
double sec(const ros::Time& t) { return t.toSec(); }
ros::Time stamp(double s) { return ros::Time(s); }
}  // namespace

NavData fromMsg(const hrov_msgs::NavState& m) {
  NavData d;
  d.stamp = sec(m.header.stamp);
  d.north = m.north;
  d.east = m.east;
  d.depth = m.depth;
  d.altitude = m.altitude;
  d.roll = m.roll;
  d.pitch = m.pitch;
  d.yaw = m.yaw;
  d.u = m.u;
  d.v = m.v;
  d.w = m.w;
  d.r = m.r;
  return d;
}

ModeData fromMsg(const hrov_msgs::OperationalMode& m) {
  ModeData d;
  d.stamp = sec(m.header.stamp);
  d.mode = m.mode;
  d.name = m.name;
  d.stopped = m.stopped;
  d.pending_alert = m.pending_alert;
  d.dof_mask = m.dof_mask;
  return d;
}

TaskData fromMsg(const hrov_msgs::TaskStatus& m) {
  TaskData d;
  d.stamp = sec(m.header.stamp);
  d.type = m.type;
  d.state = m.state;
  d.name = m.name;
  d.section = m.section;
  d.sections = m.sections;
  d.target_north = m.target_north;
  d.target_east = m.target_east;
  d.target_depth = m.target_depth;
  d.distance_to_target = m.distance_to_target;
  d.cross_track_error = m.cross_track_error;
  d.along_track_error = m.along_track_error;
  return d;
}

AlertData fromMsg(const hrov_msgs::Alert& m) {
  AlertData d;
  d.stamp = sec(m.header.stamp);
  d.id = m.id;
  d.type = m.type;
  d.text = m.text;
  d.options = m.options;
  d.stops_vehicle = m.stops_vehicle;
  d.value = m.value;
  return d;
}

AlertAnswer fromMsg(const hrov_msgs::AlertResponse& m) {
  AlertAnswer d;
  d.stamp = sec(m.header.stamp);
  d.alert_id = m.alert_id;
  d.option = m.option;
  return d;
}

ModeRequestData fromMsg(const hrov_msgs::ModeRequest& m) {
  ModeRequestData d;
  d.stamp = sec(m.header.stamp);
  d.request_id = m.request_id;
  d.mode = m.mode;
  d.dof_mask = m.dof_mask;
  return d;
}

ModeConfirmationData fromMsg(const hrov_msgs::ModeConfirmation& m) {
  ModeConfirmationData d;
  d.stamp = sec(m.header.stamp);
  d.request_id = m.request_id;
  d.accepted = m.accepted;
  d.mode = m.mode;
  d.reason = m.reason;
  return d;
}

RefsData fromMsg(const hrov_msgs::References& m) {
  RefsData d;
  d.stamp = sec(m.header.stamp);
  d.source = m.source;
  d.source_stamp = sec(m.source_stamp);
  d.surge = m.surge;
  d.sway = m.sway;
  d.heave = m.heave;
  d.depth = m.depth;
  d.yaw = m.yaw;
  d.yaw_rate = m.yaw_rate;
  d.surge_valid = m.surge_valid;
  d.sway_valid = m.sway_valid;
  d.heave_valid = m.heave_valid;
  d.depth_valid = m.depth_valid;
  d.yaw_valid = m.yaw_valid;
  d.yaw_rate_valid = m.yaw_rate_valid;
  return d;
}

WaypointData fromMsg(const hrov_msgs::Waypoint& m) {
  WaypointData d;
  d.stamp = sec(m.header.stamp);
  d.name = m.name;
  d.north = m.north;
  d.east = m.east;
  d.depth = m.depth;
  d.speed = m.speed;
  d.radius = m.radius;
  return d;
}

MissionData fromMsg(const hrov_msgs::Mission& m) {
  MissionData d;
  d.stamp = sec(m.header.stamp);
  d.name = m.name;
  d.text = m.text;
  return d;
}

ImageRequestData fromMsg(const hrov_msgs::ImageRequest& m) {
  ImageRequestData d;
  d.source = m.source;
  d.compression_ratio = m.compression_ratio;
  d.roi_enabled = m.roi_enabled;
  d.x0 = m.x0;
  d.y0 = m.y0;
  d.x1 = m.x1;
  d.y1 = m.y1;
  d.roi_shift = m.roi_shift;
  return d;
}

ImageData fromMsg(const sensor_msgs::Image::ConstPtr& m) {
  ImageData d;
  d.stamp = sec(m->header.stamp);
  d.frame_id = m->header.frame_id;
  d.width = m->width;
  d.height = m->height;
  d.step = m->step;
  d.encoding = m->encoding;
  d.data = m->data.data();
  d.size = m->data.size();
  d.owner = std::shared_ptr<const void>(m.get(), [m](const void*) {});  // holds the message
  return d;
}

hrov_msgs::NavState toMsg(const NavData& d, const hrov::FrameIds& f) {
  hrov_msgs::NavState m;
  m.header.stamp = stamp(d.stamp);
  m.header.frame_id = f.map_ned;
  m.north = d.north;
  m.east = d.east;
  m.depth = d.depth;
  m.altitude = d.altitude;
  m.roll = d.roll;
  m.pitch = d.pitch;
  m.yaw = d.yaw;
  m.u = d.u;
  m.v = d.v;
  m.w = d.w;
  m.r = d.r;
  return m;
}

hrov_msgs::OperationalMode toMsg(const ModeData& d) {
  hrov_msgs::OperationalMode m;
  m.header.stamp = stamp(d.stamp);
  m.mode = d.mode;
  m.name = d.name;
  m.stopped = d.stopped;
  m.pending_alert = d.pending_alert;
  m.dof_mask = d.dof_mask;
  return m;
}

hrov_msgs::TaskStatus toMsg(const TaskData& d, const hrov::FrameIds& f) {
  hrov_msgs::TaskStatus m;
  m.header.stamp = stamp(d.stamp);
  m.header.frame_id = f.map_ned;
  m.type = d.type;
  m.state = d.state;
  m.name = d.name;
  m.section = d.section;
  m.sections = d.sections;
  m.target_north = d.target_north;
  m.target_east = d.target_east;
  m.target_depth = d.target_depth;
  m.distance_to_target = d.distance_to_target;
  m.cross_track_error = d.cross_track_error;
  m.along_track_error = d.along_track_error;
  return m;
}

hrov_msgs::Alert toMsg(const AlertData& d) {
  hrov_msgs::Alert m;
  m.header.stamp = stamp(d.stamp);
  m.id = d.id;
  m.type = d.type;
  m.text = d.text;
  m.options = d.options;
  m.stops_vehicle = d.stops_vehicle;
  m.value = d.value;
  return m;
}

hrov_msgs::AlertResponse toMsg(const AlertAnswer& d) {
  hrov_msgs::AlertResponse m;
  m.header.stamp = stamp(d.stamp);
  m.alert_id = d.alert_id;
  m.option = d.option;
  return m;
}

hrov_msgs::ModeRequest toMsg(const ModeRequestData& d) {
  hrov_msgs::ModeRequest m;
  m.header.stamp = stamp(d.stamp);
  m.request_id = d.request_id;
  m.mode = d.mode;
  m.dof_mask = d.dof_mask;
  return m;
}

hrov_msgs::ModeConfirmation toMsg(const ModeConfirmationData& d) {
  hrov_msgs::ModeConfirmation m;
  m.header.stamp = stamp(d.stamp);
  m.request_id = d.request_id;
  m.accepted = d.accepted;
  m.mode = d.mode;
  m.reason = d.reason;
  return m;
}

hrov_msgs::References toMsg(const RefsData& d, const hrov::FrameIds& f) {
  hrov_msgs::References m;
  m.header.stamp = stamp(d.stamp);
  m.header.frame_id = f.map_ned;
  m.source = d.source;
  m.source_stamp = stamp(d.source_stamp);
  m.surge = d.surge;
  m.sway = d.sway;
  m.heave = d.heave;
  m.depth = d.depth;
  m.yaw = d.yaw;
  m.yaw_rate = d.yaw_rate;
  // 0/1 only: a bool field of a ROS message is a uint8 in C++, and a reader comparing with
  // `true` takes any other value as false.
  m.surge_valid = d.surge_valid ? 1 : 0;
  m.sway_valid = d.sway_valid ? 1 : 0;
  m.heave_valid = d.heave_valid ? 1 : 0;
  m.depth_valid = d.depth_valid ? 1 : 0;
  m.yaw_valid = d.yaw_valid ? 1 : 0;
  m.yaw_rate_valid = d.yaw_rate_valid ? 1 : 0;
  return m;
}

hrov_msgs::Waypoint toMsg(const WaypointData& d, const hrov::FrameIds& f) {
  hrov_msgs::Waypoint m;
  m.header.stamp = stamp(d.stamp);
  m.header.frame_id = f.map_ned;
  m.name = d.name;
  m.north = d.north;
  m.east = d.east;
  m.depth = d.depth;
  m.speed = d.speed;
  m.radius = d.radius;
  return m;
}

hrov_msgs::Mission toMsg(const MissionData& d) {
  hrov_msgs::Mission m;
  m.header.stamp = stamp(d.stamp);
  m.name = d.name;
  m.text = d.text;
  return m;
}

hrov_msgs::LinkStats toMsg(const LinkStatsData& d) {
  hrov_msgs::LinkStats m;
  m.header.stamp = stamp(d.stamp);
  m.direction = d.direction;
  m.event = d.event;
  m.instant = d.instant;
  m.sequence = d.sequence;
  m.frame_bytes = d.frame_bytes;
  m.body_bits = d.body_bits;
  m.budget_bytes = d.budget_bytes;
  m.packets = d.packets;
  m.groups = d.groups;
  m.group_bits = d.group_bits;
  m.reason = d.reason;
  m.airtime_s = d.airtime_s;
  return m;
}

hrov_msgs::LinkImage toMsg(const LinkImageData& d) {
  hrov_msgs::LinkImage m;
  m.header.stamp = stamp(d.stamp);
  m.kind = d.kind;
  m.bits = d.bits;
  m.data = d.data;
  m.sequence = d.sequence;
  m.ratio = d.ratio;
  m.roi = d.roi;
  return m;
}

geometry_msgs::PointStamped toMsg(const ShipPosition& d, const hrov::FrameIds& f) {
  geometry_msgs::PointStamped m;
  m.header.stamp = stamp(d.stamp);
  m.header.frame_id = f.map_ned;
  m.point.x = d.north;
  m.point.y = d.east;
  return m;
}

hrov_msgs::FaultDetection toMsg(const FaultDetectionData& d) {
  hrov_msgs::FaultDetection m;
  m.header.stamp = stamp(d.stamp);
  m.kind = d.kind;
  m.target = d.target;
  m.active = d.active;
  m.confidence = d.confidence;
  m.value = d.value;
  m.bound = d.bound;
  m.response = d.response;
  m.detail = d.detail;
  return m;
}

sensor_msgs::Image toMsg(const DecodedImage& d, const hrov::FrameIds& f) {
  sensor_msgs::Image m;
  m.header.stamp = stamp(d.stamp);
  m.header.frame_id = d.kind == 0 ? f.sonar : f.camera;
  m.height = d.height;
  m.width = d.width;
  m.encoding = d.encoding;
  m.step = d.step;
  m.data = d.data;
  return m;
}

}  // namespace hrov_comms
