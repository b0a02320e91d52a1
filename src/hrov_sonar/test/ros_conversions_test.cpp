// Conversions of the hrov_sonar ROS layer (src/ros/conversions.h): image views, message
// filling, NED <-> ENU point clouds, closest-stamp selection.
#include <gtest/gtest.h>

#include <deque>

#include "conversions.h"

using namespace hrov_sonar;

TEST(RosConversions, MonoViewRejectsBadImages) {
  sensor_msgs::Image img;
  img.encoding = "bgr8";
  img.width = 4;
  img.height = 2;
  img.step = 12;
  img.data.resize(24);
  EXPECT_THROW(ros_conv::monoView(img), std::invalid_argument);
  img.encoding = "mono8";
  img.step = 3;  // < width
  EXPECT_THROW(ros_conv::monoView(img), std::invalid_argument);
  img.step = 4;
  img.data.resize(7);  // short
  EXPECT_THROW(ros_conv::monoView(img), std::invalid_argument);
  img.data.assign(8, 0);
  img.data[5] = 200;
  const cv::Mat m = ros_conv::monoView(img);
  ASSERT_EQ(m.rows, 2);
  ASSERT_EQ(m.cols, 4);
  EXPECT_EQ(m.at<uint8_t>(1, 1), 200);
  img.width = 0;
  EXPECT_TRUE(ros_conv::monoView(img).empty());
}

TEST(RosConversions, MonoViewHonoursPaddedStep) {
  sensor_msgs::Image img;
  img.encoding = "mono8";
  img.width = 3;
  img.height = 2;
  img.step = 5;
  img.data = {1, 2, 3, 9, 9, 4, 5, 6, 9, 9};
  const cv::Mat m = ros_conv::monoView(img);
  EXPECT_EQ(m.at<uint8_t>(1, 0), 4);
  EXPECT_EQ(m.at<uint8_t>(1, 2), 6);
}

TEST(RosConversions, CloudRoundTripNedEnu) {
  const std::vector<Eigen::Vector3d> ned{{10, -5, 20}, {0.5, 0.25, -1}};
  const sensor_msgs::PointCloud2 c = ros_conv::cloudEnu(ned);
  EXPECT_EQ(c.width, 2u);
  EXPECT_EQ(c.header.frame_id, "map");
  float x, y, z;
  std::memcpy(&x, &c.data[0], 4);
  std::memcpy(&y, &c.data[4], 4);
  std::memcpy(&z, &c.data[8], 4);
  EXPECT_FLOAT_EQ(x, -5.f);   // ENU x = east
  EXPECT_FLOAT_EQ(y, 10.f);   // ENU y = north
  EXPECT_FLOAT_EQ(z, -20.f);  // ENU z = -down
  const auto back = ros_conv::cloudToNed(c);
  ASSERT_EQ(back.size(), 2u);
  for (int i = 0; i < 2; ++i) EXPECT_LT((back[i] - ned[i]).norm(), 1e-5);
  sensor_msgs::PointCloud2 bad = c;
  bad.fields.pop_back();
  EXPECT_THROW(ros_conv::cloudToNed(bad), std::invalid_argument);
  bad = c;
  bad.data.resize(13);
  EXPECT_THROW(ros_conv::cloudToNed(bad), std::invalid_argument);
}

TEST(RosConversions, ClosestStampPicksNearestAndEarlierOnTies) {
  std::deque<hrov_msgs::NavState> buf;
  EXPECT_EQ(ros_conv::closestStamp(buf, 1.0), -1);
  for (double t : {1.0, 1.05, 1.10, 1.15}) {
    hrov_msgs::NavState n;
    n.header.stamp.fromSec(t);
    buf.push_back(n);
  }
  EXPECT_EQ(ros_conv::closestStamp(buf, 1.10), 2);
  EXPECT_EQ(ros_conv::closestStamp(buf, 1.12), 2);
  EXPECT_EQ(ros_conv::closestStamp(buf, 5.0), 3);
  EXPECT_EQ(ros_conv::closestStamp(buf, 0.0), 0);
}

TEST(RosConversions, DetectionToMessage) {
  DetectionResult r;
  r.status = DetectionStatus::kOk;
  r.threshold = 17;
  r.n20 = 12;
  Obstacle o;
  o.centroid_row = 256;
  o.centroid_col = 128;
  o.area_px = 40;
  o.min_col = 120;
  o.max_col = 135;
  o.distance_m = 30;
  o.bearing_rad = -0.26;
  o.side = Side::kLeft;
  o.has_world_position = true;
  o.position_ned = {30, -8, 25};
  r.obstacles.push_back(o);
  o.has_world_position = false;
  o.side = Side::kRight;
  o.distance_m = 40;
  r.obstacles.push_back(o);
  SonarImageGeometry g;
  g.width = 512;
  g.height = 512;
  hrov_msgs::SonarObstacles m;
  ros_conv::toMsg(r, g, m);
  EXPECT_EQ(m.status, "ok");
  EXPECT_EQ(m.threshold, 17);
  ASSERT_EQ(m.obstacles.size(), 2u);
  EXPECT_DOUBLE_EQ(m.closest_distance_m, 30.0);
  EXPECT_EQ(m.obstacles[0].side, hrov_msgs::SonarObstacle::SIDE_LEFT);
  EXPECT_EQ(m.obstacles[1].side, hrov_msgs::SonarObstacle::SIDE_RIGHT);
  EXPECT_NEAR(m.obstacles[0].bearing_min_rad, g.colToBearing(120), 1e-12);
  EXPECT_NEAR(m.obstacles[0].bearing_max_rad, g.colToBearing(136), 1e-12);
  EXPECT_LT(m.obstacles[0].bearing_min_rad, m.obstacles[0].bearing_max_rad);
  EXPECT_DOUBLE_EQ(m.obstacles[0].east, -8.0);
  EXPECT_TRUE(std::isnan(m.obstacles[1].north));
  DetectionResult none;
  none.status = DetectionStatus::kUniformImage;
  ros_conv::toMsg(none, g, m);
  EXPECT_EQ(m.status, "uniform_image");
  EXPECT_TRUE(m.obstacles.empty());
  EXPECT_TRUE(std::isinf(m.closest_distance_m));
}
