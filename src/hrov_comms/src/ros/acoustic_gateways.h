// ROS layer of the acoustic gateways: subscriptions feed the ROS-free cores (hrov_comms/
// gateway.h) through msg_conversion.h, and each step's outputs are published in order. One
// mutex per gateway: the subscription callbacks run on the manager's threads, tick(now) on the
// owner's.
#pragma once

#include <ros/ros.h>

#include <memory>
#include <mutex>
#include <vector>

#include "gateway_params.h"
#include "hrov_common/ros/frame_ids.h"
#include "hrov_comms/gateway.h"

namespace hrov_comms {

// Prints a core step's log lines.
void printLogs(const std::vector<LogLine>& logs);

class VehicleGatewayRos {
 public:
  VehicleGatewayRos(ros::NodeHandle& nh, const VehicleRosOptions& o, const hrov::FrameIds& frames,
                    std::shared_ptr<GatewayShared> shared, ModemLink& modem);
  void tick(double now);

 private:
  void publish(const StepOutput& out);

  std::mutex mu_;
  VehicleGateway core_;
  hrov::FrameIds frames_;
  ros::Publisher stats_pub_, wp_pub_, mission_pub_, task_cmd_pub_, joy_pub_, mode_req_pub_,
      conf_refuse_pub_, answer_pub_, ship_pub_, avoid_pub_, detect_pub_;
  std::vector<ros::Subscriber> subs_;
};

class TopsideGatewayRos {
 public:
  TopsideGatewayRos(ros::NodeHandle& nh, const TopsideRosOptions& o, const hrov::FrameIds& frames,
                    std::shared_ptr<GatewayShared> shared, ModemLink& modem);
  void tick(double now);
  void setShip(const Vec3& ship_ned);

 private:
  void publish(const StepOutput& out);

  std::mutex mu_;
  TopsideGateway core_;
  hrov::FrameIds frames_;
  ros::Publisher stats_pub_, nav_pub_, mode_pub_, confirm_pub_, alerts_pub_, task_pub_, errors_pub_,
      obstacle_pub_, sonar_image_pub_, camera_image_pub_, raw_image_pub_;
  std::vector<ros::Subscriber> subs_;
};

}  // namespace hrov_comms
