// The parameters of the ardusub and dvl nodes (config/ardusub.yaml, launch/vehicle.launch),
// read through the validating loader (hrov_common/ros/param_loader.h, issue 16): unknown keys
// are refused, every number is checked against its bound, and the core's validate() does the
// cross-field checks. One reading function per node, shared with test/config_files_test.cpp.
#pragma once

#include <string>

#include "hrov_ardusub/dvl_a50.h"
#include "hrov_ardusub/vehicle_interface.h"
#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_common/thruster_layout.h"

namespace hrov_ardusub {

struct ArdusubNodeOptions {
  InterfaceConfig interface;
  // The thruster curve (thrusters/*): the PWM scale in both modes, wrench mode's full authority.
  hrov::ThrusterLayout layout = hrov::ThrusterLayout::blueRovHeavy();
  hrov::FrameIds frames;  // base_frd: the AHRS and depth
};

// home: the default state file's directory parent ($HOME).
ArdusubNodeOptions readArdusubOptions(hrov::ParamLoader& p, const std::string& home);

struct DvlNodeOptions {
  std::string host = "192.168.194.95";  // the DVL-A50's factory address
  int port = 16171;
  DvlConfig dvl;
  hrov::FrameIds frames;  // base_frd: the velocities; base: the altimeter (REP 117 Range)
};

DvlNodeOptions readDvlOptions(hrov::ParamLoader& p);

}  // namespace hrov_ardusub
