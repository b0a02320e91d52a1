// Conversions between hrov_msgs / std ROS messages and the ROS-free TetherSupervisor structs
// (issue 16, the msg_conversion module of the tether nodelet). Pure functions, no node handle, so
// each mapping has a gtest (test/msg_conversion_test.cpp). ROS layer (hrov_tether_ros).
#pragma once

#include <geometry_msgs/WrenchStamped.h>
#include <hrov_msgs/Alert.h>
#include <hrov_msgs/NavState.h>
#include <hrov_msgs/OperationalMode.h>
#include <hrov_msgs/TetherState.h>
#include <hrov_msgs/Wrench6.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>
#include <std_msgs/Float64.h>
#include <visualization_msgs/Marker.h>

#include "hrov_common/ros/frame_ids.h"
#include "hrov_tether/tether_supervisor.h"

namespace hrov_tether {

/// hrov/mode sample -> the supervisor's input (the mode number is hrov_msgs/OperationalMode's).
ModeInput toModeInput(const hrov_msgs::OperationalMode& m);

/// sim/ground_truth -> the vehicle end condition of the tick (NED position, FRD body velocity).
VehicleSample toVehicleSample(const hrov_msgs::NavState& g);

/// The alert request of a firing emergency (section 5.5.1): TYPE_TETHER_FORCE, stops the vehicle,
/// value = body-x force; the options are left to the mode machine.
hrov_msgs::Alert toAlert(const AlertRequest& a, const ros::Time& stamp);

/// The per-tick outputs, all stamped with the tick; the body wrench in frames.base_frd.
struct TickMessages {
  hrov_msgs::Wrench6 external_wrench;   // sim/external_wrench, eq. (5.25)
  geometry_msgs::WrenchStamped wrench;  // hrov/tether/wrench
  std_msgs::Float64 tension;            // hrov/tether/tension, |F|
  hrov_msgs::TetherState state;         // hrov/tether/state
};
TickMessages toTickMessages(const TickResult& r, const ros::Time& stamp,
                            const hrov::FrameIds& frames);

/// The cable shape (TickResult::shape, NED): a Path in frames.map_ned for plots and an ENU
/// LINE_STRIP marker in frames.map for RViz (orange when connected, grey when not).
nav_msgs::Path toShapePath(const TickResult& r, const ros::Time& stamp,
                           const hrov::FrameIds& frames);
visualization_msgs::Marker toShapeMarker(const TickResult& r, const ros::Time& stamp,
                                         const hrov::FrameIds& frames);

}  // namespace hrov_tether
