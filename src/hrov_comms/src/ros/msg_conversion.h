// Conversion between the ROS messages of the acoustic gateways and the ROS-free structs of
// hrov_comms/gateway_types.h (the pattern of cartographer_ros's msg_conversion). Frame ids come
// from hrov::FrameIds; times are seconds of ROS time.
//
// References (hrov_msgs/References) are stamped with the map_ned frame, as control, the
// references selection and avoidance stamp theirs: the message carries depth and yaw, which
// are map_ned coordinates, with surge, sway, heave and yaw_rate, which are body (FRD) rates
// the controllers track about the vehicle's current attitude in map_ned. A header names one
// frame; the world frame is the one every producer and consumer of the message shares.
#pragma once

#include <geometry_msgs/PointStamped.h>
#include <hrov_msgs/Alert.h>
#include <hrov_msgs/AlertResponse.h>
#include <hrov_msgs/FaultDetection.h>
#include <hrov_msgs/ImageRequest.h>
#include <hrov_msgs/LinkImage.h>
#include <hrov_msgs/LinkStats.h>
#include <hrov_msgs/Mission.h>
#include <hrov_msgs/ModeConfirmation.h>
#include <hrov_msgs/ModeRequest.h>
#include <hrov_msgs/NavState.h>
#include <hrov_msgs/OperationalMode.h>
#include <hrov_msgs/References.h>
#include <hrov_msgs/TaskStatus.h>
#include <hrov_msgs/Waypoint.h>
#include <sensor_msgs/Image.h>

#include "hrov_common/ros/frame_ids.h"
#include "hrov_comms/gateway_types.h"

namespace hrov_comms {

NavData fromMsg(const hrov_msgs::NavState& m);
ModeData fromMsg(const hrov_msgs::OperationalMode& m);
TaskData fromMsg(const hrov_msgs::TaskStatus& m);
AlertData fromMsg(const hrov_msgs::Alert& m);
AlertAnswer fromMsg(const hrov_msgs::AlertResponse& m);
ModeRequestData fromMsg(const hrov_msgs::ModeRequest& m);
ModeConfirmationData fromMsg(const hrov_msgs::ModeConfirmation& m);
RefsData fromMsg(const hrov_msgs::References& m);
WaypointData fromMsg(const hrov_msgs::Waypoint& m);
MissionData fromMsg(const hrov_msgs::Mission& m);
ImageRequestData fromMsg(const hrov_msgs::ImageRequest& m);
// Keeps `m` alive in the result instead of copying its pixels.
ImageData fromMsg(const sensor_msgs::Image::ConstPtr& m);

hrov_msgs::NavState toMsg(const NavData& d, const hrov::FrameIds& f);
hrov_msgs::OperationalMode toMsg(const ModeData& d);
hrov_msgs::TaskStatus toMsg(const TaskData& d, const hrov::FrameIds& f);
hrov_msgs::Alert toMsg(const AlertData& d);
hrov_msgs::AlertResponse toMsg(const AlertAnswer& d);
hrov_msgs::ModeRequest toMsg(const ModeRequestData& d);
hrov_msgs::ModeConfirmation toMsg(const ModeConfirmationData& d);
hrov_msgs::References toMsg(const RefsData& d, const hrov::FrameIds& f);
hrov_msgs::Waypoint toMsg(const WaypointData& d, const hrov::FrameIds& f);
hrov_msgs::Mission toMsg(const MissionData& d);
hrov_msgs::LinkStats toMsg(const LinkStatsData& d);
hrov_msgs::LinkImage toMsg(const LinkImageData& d);
geometry_msgs::PointStamped toMsg(const ShipPosition& d, const hrov::FrameIds& f);
hrov_msgs::FaultDetection toMsg(const FaultDetectionData& d);
// Stamped with the sonar or camera frame (by d.kind).
sensor_msgs::Image toMsg(const DecodedImage& d, const hrov::FrameIds& f);

}  // namespace hrov_comms
