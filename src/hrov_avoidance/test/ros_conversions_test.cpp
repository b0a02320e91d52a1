// ROS-side helpers of the avoidance nodelet (src/ros/conversions.h).
#include <gtest/gtest.h>

#include <cmath>

#include "conversions.h"

using namespace hrov_avoidance;
using ros_conv::Pose2;

namespace {
hrov_msgs::SonarObstacle obstacle(double n, double e, double d_ping, double bmin, double bmax) {
  hrov_msgs::SonarObstacle o;
  o.north = n;
  o.east = e;
  o.depth = 20;
  o.distance_m = d_ping;
  o.bearing_min_rad = bmin;
  o.bearing_max_rad = bmax;
  o.bearing_rad = 0.5 * (bmin + bmax);
  return o;
}
}  // namespace

TEST(AvoidanceRosConversions, RelativeBearingAndDistance) {
  Pose2 p;
  p.north = 10;
  p.east = 5;
  p.yaw = M_PI / 2;  // heading east
  double b, d;
  ros_conv::relative(p, 10, 25, &b, &d);  // 20 m due east: dead ahead
  EXPECT_NEAR(b, 0.0, 1e-12);
  EXPECT_NEAR(d, 20.0, 1e-12);
  ros_conv::relative(p, 20, 5, &b, &d);  // due north: to port (-90 deg)
  EXPECT_NEAR(b, -M_PI / 2, 1e-12);
  ros_conv::relative(p, 0, 5, &b, &d);  // due south: starboard
  EXPECT_NEAR(b, M_PI / 2, 1e-12);
}

TEST(AvoidanceRosConversions, ObstaclesFollowTheVehiclesMotion) {
  hrov_msgs::SonarObstacles m;
  m.obstacles.push_back(obstacle(30, 0, 30, -0.05, 0.05));
  Pose2 p;  // at the origin heading north
  auto obs = ros_conv::obstaclesRelative(m, p);
  ASSERT_EQ(obs.size(), 1u);
  EXPECT_NEAR(obs[0].distance_m, 30, 1e-12);
  EXPECT_NEAR(obs[0].bearing_rad, 0, 1e-12);
  EXPECT_NEAR(obs[0].extent_rad, 0.1, 1e-12);
  p.north = 15;       // halfway: twice the angular width
  p.yaw = -M_PI / 6;  // turned 30 deg to port: the obstacle is now 30 deg to starboard
  obs = ros_conv::obstaclesRelative(m, p);
  EXPECT_NEAR(obs[0].distance_m, 15, 1e-12);
  EXPECT_NEAR(obs[0].bearing_rad, M_PI / 6, 1e-12);
  EXPECT_NEAR(obs[0].extent_rad, 0.2, 1e-12);
}

TEST(AvoidanceRosConversions, UnlocalisedObstaclesKeepThePingValues) {
  hrov_msgs::SonarObstacles m;
  auto o = obstacle(NAN, NAN, 12, 0.1, 0.3);
  m.obstacles.push_back(o);
  o = obstacle(NAN, NAN, NAN, 0.1, 0.3);  // garbage: dropped
  m.obstacles.push_back(o);
  Pose2 p;
  p.north = 100;
  const auto obs = ros_conv::obstaclesRelative(m, p);
  ASSERT_EQ(obs.size(), 1u);
  EXPECT_DOUBLE_EQ(obs[0].distance_m, 12);
  EXPECT_DOUBLE_EQ(obs[0].bearing_rad, 0.2);
  EXPECT_NEAR(obs[0].extent_rad, 0.2, 1e-12);
}

TEST(AvoidanceRosConversions, SectorOccupiedVeto) {
  Pose2 p;
  p.depth = 20;
  std::vector<Eigen::Vector3d> vox{{10, 10, 20}};  // 45 deg to starboard, 14.1 m
  EXPECT_TRUE(ros_conv::sectorOccupied(vox, p, 20, 0.0, 1.0, 3.0));
  EXPECT_FALSE(ros_conv::sectorOccupied(vox, p, 20, -1.0, 0.0, 3.0));  // port sector
  EXPECT_FALSE(ros_conv::sectorOccupied(vox, p, 10, 0.0, 1.0, 3.0));   // beyond range
  EXPECT_FALSE(ros_conv::sectorOccupied(vox, p, 20, 0.0, 0.5, 3.0));   // outside the sector
  vox[0].z() = 25;
  EXPECT_FALSE(ros_conv::sectorOccupied(vox, p, 20, 0.0, 1.0, 3.0));  // 5 m below
  vox = {{0.5, 0.5, 20}};
  EXPECT_FALSE(ros_conv::sectorOccupied(vox, p, 20, 0.0, 1.0, 3.0, 1.0));  // closer than min range
  EXPECT_FALSE(ros_conv::sectorOccupied({}, p, 20, -1.0, 1.0, 3.0));
}

TEST(AvoidanceRosConversions, BoundingBoxFollowsTheCentroid) {
  // Asymmetric box: centroid at 0, box [-0.02, 0.06] rad at 30 m.
  hrov_msgs::SonarObstacles m;
  auto o = obstacle(30, 0, 30, -0.02, 0.06);
  o.bearing_rad = 0.0;
  m.obstacles.push_back(o);
  Pose2 p;
  p.north = 15;
  p.yaw = -M_PI / 6;  // halfway, turned 30 deg to port: scale 2, centroid at +30 deg
  const auto obs = ros_conv::obstaclesRelative(m, p);
  ASSERT_EQ(obs.size(), 1u);
  EXPECT_NEAR(obs[0].bearing_min_rad, M_PI / 6 - 0.04, 1e-12);
  EXPECT_NEAR(obs[0].bearing_max_rad, M_PI / 6 + 0.12, 1e-12);
  EXPECT_NEAR(obs[0].extent_rad, 0.16, 1e-12);
  // Unlocalised: the ping's box as is.
  m.obstacles[0] = obstacle(NAN, NAN, 12, 0.1, 0.3);
  const auto un = ros_conv::obstaclesRelative(m, p);
  EXPECT_DOUBLE_EQ(un[0].bearing_min_rad, 0.1);
  EXPECT_DOUBLE_EQ(un[0].bearing_max_rad, 0.3);
}
