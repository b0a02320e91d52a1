// Parameters of hrov_control/ControlNodelet (ROS layer): every key, its default and its
// physical bound, read by one function that the nodelet and test/config_files_test.cpp share
// (issue 16). The caller runs ParamLoader::finish() (unknown keys, bad values).
#pragma once

#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_common/thruster_layout.h"
#include "hrov_control/inner_loops.h"
#include "hrov_control/mission.h"
#include "hrov_control/outer_loop.h"
#include "hrov_control/thruster_monitor.h"

namespace hrov_control {

struct ControlOptions {
  InnerLoopParams inner;
  OuterLoopParams outer;
  MissionLimits limits;
  hrov::ThrusterLayout layout = hrov::ThrusterLayout::blueRovHeavy();
  ThrusterMonitorParams monitor;
  hrov::FrameIds frames;
};
ControlOptions readControlOptions(hrov::ParamLoader& p);

}  // namespace hrov_control
