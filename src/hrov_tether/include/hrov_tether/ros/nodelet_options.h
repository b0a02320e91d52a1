// The parameters of the two hrov_tether nodelets, read through hrov::ParamLoader (issue 16): every
// key is validated (field, value, bound) and an unknown key is refused. The nodelets and the
// config_files_test share these functions, so every shipped YAML is checked without a master.
// ROS layer (hrov_common_ros, xmlrpcpp); no node handle needed.
#pragma once

#include <Eigen/Core>

#include <string>

#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_common/thruster_layout.h"
#include "hrov_sim/vehicle_model.h"
#include "hrov_tether/force_observer.h"
#include "hrov_tether/tether_config.h"
#include "hrov_tether/thruster_residual.h"

namespace hrov_tether {

/// TetherNodelet (launch/tether.launch). The cable, emergency, start-up and node settings live in
/// one file (config_file, config/tether.yaml), validated by its own loader (tether_config.h);
/// its errors are reported through the ParamLoader.
struct TetherNodeOptions {
  std::string config_file;  // "" = the built-in defaults (Table 5.1, section 7.1.5)
  std::string world_file;   // its support_ship is the ship end of the cable; "" = the origin
  std::string sim_namespace = "/sim";  // the simulator's private namespace (initial pose, current)
  std::string lockstep_participant = "tether";
  std::string
      emergency_source;  // "" = node.emergency_source of the file, else measured | estimated
  std::string estimate_topic = "hrov/tether/force_estimate";
  hrov::FrameIds frames;
  TetherConfig config;  // the file, with emergency_source applied
  Eigen::Vector3d ship_ned =
      Eigen::Vector3d::Zero();  // world file's support_ship, z = node.ship_depth_m
};
TetherNodeOptions readTetherOptions(hrov::ParamLoader& p);

/// ForceObserverNodelet (launch/force_observer.launch, config/force_observer.yaml).
struct ForceObserverOptions {
  hrov_sim::VehicleParams vehicle;
  hrov::ThrusterLayout layout = hrov::ThrusterLayout::blueRovHeavy();
  ForceObserverParams observer;
  double thrust_substep_s = 0.01;
  double max_gap_s = 1.0;
  std::string nav_topic = "hrov/nav/state";
  std::string command_topic = "hrov/thrusters/command";
  std::string output_topic = "hrov/tether/force_estimate";
  std::string lockstep_participant;  // "" = not a participant (the real vehicle)
  hrov::FrameIds frames;
  bool residual_enabled = true;     // thruster_residual/enabled (issue 19)
  ThrusterResidualParams residual;  // thruster_residual/*
};
ForceObserverOptions readForceObserverOptions(hrov::ParamLoader& p);

}  // namespace hrov_tether
