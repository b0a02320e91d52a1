// msg_conversion (src/ros): every field of each message survives the trip through the core
// struct; the constants of gateway_types.h are the messages'; frames come from FrameIds.
#include <gtest/gtest.h>

#include <boost/make_shared.hpp>

#include <cmath>

#include "msg_conversion.h"

namespace hrov_comms {
namespace {

TEST(MsgConversion, ConstantsAreTheMessages) {
  EXPECT_EQ(mode::kAuvUnt, hrov_msgs::OperationalMode::AUV_UNT);
  EXPECT_EQ(mode::kRovUnt, hrov_msgs::OperationalMode::ROV_UNT);
  EXPECT_EQ(mode::kAuvT, hrov_msgs::OperationalMode::AUV_T);
  EXPECT_EQ(mode::kRovT, hrov_msgs::OperationalMode::ROV_T);
  EXPECT_EQ(alert_type::kOther, hrov_msgs::Alert::TYPE_OTHER);
  EXPECT_EQ(alert_type::kTetherForce, hrov_msgs::Alert::TYPE_TETHER_FORCE);
  EXPECT_EQ(alert_type::kObstacleEmergency, hrov_msgs::Alert::TYPE_OBSTACLE_EMERGENCY);
  EXPECT_EQ(alert_type::kProximity, hrov_msgs::Alert::TYPE_PROXIMITY);
  EXPECT_EQ(task::kTypeWaypoint, hrov_msgs::TaskStatus::TYPE_WAYPOINT);
  EXPECT_EQ(task::kTypePath, hrov_msgs::TaskStatus::TYPE_PATH);
  EXPECT_EQ(task::kStateRunning, hrov_msgs::TaskStatus::STATE_RUNNING);
  EXPECT_EQ(image_source::kSonar, hrov_msgs::ImageRequest::SONAR);
  EXPECT_EQ(image_source::kCamera, hrov_msgs::ImageRequest::CAMERA);
  EXPECT_EQ(link_event::kSent, hrov_msgs::LinkStats::SENT);
  EXPECT_EQ(link_event::kReceived, hrov_msgs::LinkStats::RECEIVED);
  EXPECT_EQ(link_event::kRejected, hrov_msgs::LinkStats::REJECTED);
  EXPECT_EQ(link_event::kDelivered, hrov_msgs::LinkStats::DELIVERED);
  EXPECT_EQ(link_event::kFailed, hrov_msgs::LinkStats::FAILED);
  EXPECT_EQ(kSourceJoystick, hrov_msgs::References::SOURCE_JOYSTICK);
}

TEST(MsgConversion, NavStateRoundTripInMapNed) {
  hrov_msgs::NavState m;
  m.header.stamp = ros::Time(12.5);
  m.north = 1;
  m.east = 2;
  m.depth = 3;
  m.altitude = 4;
  m.roll = 0.1;
  m.pitch = 0.2;
  m.yaw = 0.3;
  m.u = 0.4;
  m.v = 0.5;
  m.w = 0.6;
  m.r = 0.7;
  hrov::FrameIds f;
  f.map_ned = "world_ned";
  const hrov_msgs::NavState b = toMsg(fromMsg(m), f);
  EXPECT_EQ(b.header.stamp, m.header.stamp);
  EXPECT_EQ(b.header.frame_id, "world_ned");
  EXPECT_EQ(std::make_tuple(b.north, b.east, b.depth, b.altitude, b.roll, b.pitch, b.yaw, b.u, b.v,
                            b.w, b.r),
            std::make_tuple(m.north, m.east, m.depth, m.altitude, m.roll, m.pitch, m.yaw, m.u, m.v,
                            m.w, m.r));
}

TEST(MsgConversion, ReferencesStampedMapNedWithZeroOneFlags) {
  hrov_msgs::References m;
  m.header.stamp = ros::Time(3.25);
  m.source = hrov_msgs::References::SOURCE_JOYSTICK;
  m.source_stamp = ros::Time(3.0);
  m.surge = 0.1;
  m.sway = 0.2;
  m.heave = 0.3;
  m.depth = 4;
  m.yaw = 0.5;
  m.yaw_rate = 0.6;
  m.surge_valid = true;
  m.yaw_rate_valid = 2;  // a flag stored as 2 by a careless writer is still "set"
  const hrov_msgs::References b = toMsg(fromMsg(m), hrov::FrameIds{});
  EXPECT_EQ(b.header.frame_id, "map_ned");
  EXPECT_EQ(b.header.stamp, m.header.stamp);
  EXPECT_EQ(b.source_stamp, m.source_stamp);
  EXPECT_EQ(b.source, m.source);
  EXPECT_EQ(std::make_tuple(b.surge, b.sway, b.heave, b.depth, b.yaw, b.yaw_rate),
            std::make_tuple(m.surge, m.sway, m.heave, m.depth, m.yaw, m.yaw_rate));
  EXPECT_EQ(b.surge_valid, 1);
  EXPECT_EQ(b.yaw_rate_valid, 1);
  EXPECT_EQ(b.sway_valid + b.heave_valid + b.depth_valid + b.yaw_valid, 0);
}

TEST(MsgConversion, CommandsAndStatusRoundTrip) {
  hrov_msgs::OperationalMode om;
  om.header.stamp = ros::Time(1.0);
  om.mode = 2;
  om.name = "ROV-UNT";
  om.stopped = true;
  om.pending_alert = 9;
  om.dof_mask = 5;
  const auto om2 = toMsg(fromMsg(om));
  EXPECT_EQ(std::make_tuple(om2.header.stamp, om2.mode, om2.name, om2.stopped, om2.pending_alert,
                            om2.dof_mask),
            std::make_tuple(om.header.stamp, om.mode, om.name, om.stopped, om.pending_alert,
                            om.dof_mask));
  hrov_msgs::Alert a;
  a.id = 3;
  a.type = 2;
  a.text = "t";
  a.options = {"x", "y"};
  a.stops_vehicle = true;
  a.value = 4.5;
  const auto a2 = toMsg(fromMsg(a));
  EXPECT_EQ(std::make_tuple(a2.id, a2.type, a2.text, a2.options, a2.stops_vehicle, a2.value),
            std::make_tuple(a.id, a.type, a.text, a.options, a.stops_vehicle, a.value));
  hrov_msgs::Waypoint w;
  w.name = "w";
  w.north = 1;
  w.east = 2;
  w.depth = NAN;
  w.speed = 0.5;
  w.radius = 1;
  const auto w2 = toMsg(fromMsg(w), hrov::FrameIds{});
  EXPECT_EQ(w2.header.frame_id, "map_ned");
  EXPECT_EQ(std::make_tuple(w2.name, w2.north, w2.east, w2.speed, w2.radius),
            std::make_tuple(w.name, w.north, w.east, w.speed, w.radius));
  EXPECT_TRUE(std::isnan(w2.depth));
  hrov_msgs::TaskStatus t;
  t.type = 1;
  t.state = 3;
  t.name = "n";
  t.section = 2;
  t.sections = 5;
  t.target_north = 1;
  t.cross_track_error = 0.5;
  const auto t2 = toMsg(fromMsg(t), hrov::FrameIds{});
  EXPECT_EQ(std::make_tuple(t2.type, t2.state, t2.name, t2.section, t2.sections, t2.target_north,
                            t2.cross_track_error),
            std::make_tuple(t.type, t.state, t.name, t.section, t.sections, t.target_north,
                            t.cross_track_error));
  hrov_msgs::ModeRequest q;
  q.request_id = 11;
  q.mode = 3;
  q.dof_mask = 8;
  const auto q2 = toMsg(fromMsg(q));
  EXPECT_EQ(std::make_tuple(q2.request_id, q2.mode, q2.dof_mask),
            std::make_tuple(q.request_id, q.mode, q.dof_mask));
  hrov_msgs::ModeConfirmation c;
  c.request_id = 11;
  c.accepted = true;
  c.mode = 3;
  c.reason = "r";
  const auto c2 = toMsg(fromMsg(c));
  EXPECT_EQ(std::make_tuple(c2.request_id, c2.accepted, c2.mode, c2.reason),
            std::make_tuple(c.request_id, c.accepted, c.mode, c.reason));
  hrov_msgs::AlertResponse r;
  r.alert_id = 4;
  r.option = "continue";
  const auto r2 = toMsg(fromMsg(r));
  EXPECT_EQ(std::make_tuple(r2.alert_id, r2.option), std::make_tuple(r.alert_id, r.option));
  hrov_msgs::Mission ms;
  ms.name = "m";
  ms.text = "x";
  const auto ms2 = toMsg(fromMsg(ms));
  EXPECT_EQ(std::make_tuple(ms2.name, ms2.text), std::make_tuple(ms.name, ms.text));
}

TEST(MsgConversion, LinkMessagesAndImages) {
  LinkStatsData s;
  s.stamp = 2.5;
  s.direction = 1;
  s.event = link_event::kDelivered;
  s.instant = true;
  s.sequence = 7;
  s.frame_bytes = 100;
  s.body_bits = 700;
  s.budget_bytes = 1800;
  s.packets = 1;
  s.groups = {"hrov_state"};
  s.group_bits = {200};
  s.reason = "";
  s.airtime_s = 0.1;
  const auto m = toMsg(s);
  EXPECT_EQ(m.header.stamp, ros::Time(2.5));
  EXPECT_EQ(std::make_tuple(m.direction, m.event, m.instant, m.sequence, m.frame_bytes, m.body_bits,
                            m.budget_bytes, m.packets, m.groups, m.group_bits, m.airtime_s),
            std::make_tuple(s.direction, s.event, static_cast<uint8_t>(s.instant), s.sequence,
                            s.frame_bytes, s.body_bits, s.budget_bytes, s.packets, s.groups,
                            s.group_bits, s.airtime_s));
  DecodedImage d;
  d.kind = 0;
  d.width = 2;
  d.height = 1;
  d.step = 6;
  d.encoding = "bgr8";
  d.data = {1, 2, 3, 4, 5, 6};
  hrov::FrameIds f;
  EXPECT_EQ(toMsg(d, f).header.frame_id, "sonar_link");
  d.kind = 1;
  EXPECT_EQ(toMsg(d, f).header.frame_id, "camera_link");
  EXPECT_EQ(toMsg(d, f).data, d.data);
  // a received image is not copied: the struct points into the message it keeps
  auto im = boost::make_shared<sensor_msgs::Image>();
  im->width = 2;
  im->height = 1;
  im->step = 6;
  im->encoding = "rgb8";
  im->data = {9, 8, 7, 6, 5, 4};
  sensor_msgs::Image::ConstPtr cim = im;
  const ImageData id = fromMsg(cim);
  EXPECT_EQ(id.data, im->data.data());
  EXPECT_EQ(id.size, 6u);
  EXPECT_EQ(id.encoding, "rgb8");
  ShipPosition p;
  p.north = 3;
  p.east = 4;
  const auto pm = toMsg(p, f);
  EXPECT_EQ(pm.header.frame_id, "map_ned");
  EXPECT_EQ(pm.point.x, 3);
  EXPECT_EQ(pm.point.y, 4);
}

}  // namespace
}  // namespace hrov_comms
