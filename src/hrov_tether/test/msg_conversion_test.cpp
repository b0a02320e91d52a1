// The message <-> TetherSupervisor conversions of the tether nodelet (msg_conversion.h): every
// field of each mapping, the frames and stamps, and the NED -> ENU marker.
#include <gtest/gtest.h>

#include "hrov_tether/ros/msg_conversion.h"

namespace hrov_tether {
namespace {

TEST(MsgConversion, ModeInputCarriesStampModeStopAndPendingAlert) {
  hrov_msgs::OperationalMode m;
  m.header.stamp = ros::Time(12.5);
  m.mode = hrov_msgs::OperationalMode::ROV_T;
  m.stopped = true;
  m.pending_alert = 7;
  const ModeInput in = toModeInput(m);
  EXPECT_DOUBLE_EQ(in.stamp, 12.5);
  EXPECT_EQ(in.mode, OperationalMode::kRovTethered);
  EXPECT_TRUE(in.stopped);
  EXPECT_EQ(in.pending_alert, 7u);
  // The enum is numbered as the message.
  m.mode = hrov_msgs::OperationalMode::AUV_UNT;
  m.stopped = false;
  EXPECT_EQ(toModeInput(m).mode, OperationalMode::kAuvUntethered);
  EXPECT_FALSE(toModeInput(m).stopped);
}

TEST(MsgConversion, VehicleSampleFromGroundTruth) {
  hrov_msgs::NavState g;
  g.north = 1.0;
  g.east = 2.0;
  g.depth = 3.0;
  g.u = 0.1;
  g.v = 0.2;
  g.w = 0.3;
  g.roll = 0.01;
  g.pitch = 0.02;
  g.yaw = -1.5;
  g.r = 0.05;
  const VehicleSample v = toVehicleSample(g);
  EXPECT_EQ(v.position_ned, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(v.velocity_body, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_DOUBLE_EQ(v.roll_rad, 0.01);
  EXPECT_DOUBLE_EQ(v.pitch_rad, 0.02);
  EXPECT_DOUBLE_EQ(v.yaw_rad, -1.5);
  EXPECT_DOUBLE_EQ(v.yaw_rate_rad_s, 0.05);
}

TEST(MsgConversion, AlertIsATetherForceAlertThatStopsTheVehicle) {
  const hrov_msgs::Alert a = toAlert({-612.5, "tether force"}, ros::Time(3.0));
  EXPECT_EQ(a.header.stamp, ros::Time(3.0));
  EXPECT_EQ(a.type, hrov_msgs::Alert::TYPE_TETHER_FORCE);
  EXPECT_TRUE(a.stops_vehicle);
  EXPECT_DOUBLE_EQ(a.value, -612.5);
  EXPECT_EQ(a.text, "tether force");
  EXPECT_TRUE(a.options.empty());  // left to the mode machine
}

TickResult sampleTick() {
  TickResult r;
  r.connected = true;
  r.wrench_body << 1, 2, 3, 4, 5, 6;
  r.force_ned = Eigen::Vector3d(7, 8, 9);
  r.tension_N = 3.7416573867739413;
  r.ship_tension_N = 11.0;
  r.span_m = 40.0;
  r.lowest_depth_m = 12.0;
  r.detector_state = "armed";
  r.shape = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 20, 5)};
  return r;
}

TEST(MsgConversion, TickMessagesCarryTheWrenchInTheBodyFrdFrame) {
  hrov::FrameIds f;
  f.base_frd = "custom_frd";
  const TickMessages m = toTickMessages(sampleTick(), ros::Time(4.0), f);
  EXPECT_EQ(m.external_wrench.header.frame_id, "custom_frd");
  EXPECT_EQ(m.external_wrench.header.stamp, ros::Time(4.0));
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(m.external_wrench.tau[i], i + 1.0);
  EXPECT_EQ(m.wrench.header.frame_id, "custom_frd");
  EXPECT_DOUBLE_EQ(m.wrench.wrench.force.x, 1.0);
  EXPECT_DOUBLE_EQ(m.wrench.wrench.force.z, 3.0);
  EXPECT_DOUBLE_EQ(m.wrench.wrench.torque.x, 4.0);
  EXPECT_DOUBLE_EQ(m.wrench.wrench.torque.z, 6.0);
  EXPECT_DOUBLE_EQ(m.tension.data, 3.7416573867739413);
  EXPECT_EQ(m.state.header.stamp, ros::Time(4.0));
  EXPECT_TRUE(m.state.connected);
  EXPECT_DOUBLE_EQ(m.state.force_body.y, 2.0);
  EXPECT_DOUBLE_EQ(m.state.moment_body.y, 5.0);
  EXPECT_DOUBLE_EQ(m.state.force_ned.x, 7.0);
  EXPECT_DOUBLE_EQ(m.state.force_ned.z, 9.0);
  EXPECT_DOUBLE_EQ(m.state.tension, 3.7416573867739413);
  EXPECT_DOUBLE_EQ(m.state.ship_tension, 11.0);
  EXPECT_DOUBLE_EQ(m.state.span, 40.0);
  EXPECT_DOUBLE_EQ(m.state.lowest_depth, 12.0);
  EXPECT_EQ(m.state.detector_state, "armed");
}

TEST(MsgConversion, ShapePathIsNedAndMarkerIsEnu) {
  const hrov::FrameIds f;  // REP-105 defaults
  const TickResult r = sampleTick();
  const nav_msgs::Path p = toShapePath(r, ros::Time(5.0), f);
  EXPECT_EQ(p.header.frame_id, "map_ned");
  ASSERT_EQ(p.poses.size(), 2u);
  EXPECT_DOUBLE_EQ(p.poses[1].pose.position.x, 10.0);
  EXPECT_DOUBLE_EQ(p.poses[1].pose.position.y, 20.0);
  EXPECT_DOUBLE_EQ(p.poses[1].pose.position.z, 5.0);
  EXPECT_EQ(p.poses[1].header.stamp, ros::Time(5.0));
  const visualization_msgs::Marker mk = toShapeMarker(r, ros::Time(5.0), f);
  EXPECT_EQ(mk.header.frame_id, "map");
  EXPECT_EQ(mk.type, visualization_msgs::Marker::LINE_STRIP);
  ASSERT_EQ(mk.points.size(), 2u);
  EXPECT_DOUBLE_EQ(mk.points[1].x, 20.0);  // east
  EXPECT_DOUBLE_EQ(mk.points[1].y, 10.0);  // north
  EXPECT_DOUBLE_EQ(mk.points[1].z, -5.0);  // up
  EXPECT_FLOAT_EQ(mk.color.g, 0.55f);      // connected: orange
  TickResult off = r;
  off.connected = false;
  EXPECT_FLOAT_EQ(toShapeMarker(off, ros::Time(5.0), f).color.g, 0.2f);  // grey
}

}  // namespace
}  // namespace hrov_tether
