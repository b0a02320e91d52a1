// Parameters of hrov_fsm's nodelets (ROS layer): every key each reads, its default and its
// bound, one function per nodelet that the nodelet and test/config_files_test.cpp share
// (issue 16). The caller runs ParamLoader::finish() (unknown keys, bad values).
#pragma once

#include <string>
#include <vector>

#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_fsm/mode_machine.h"
#include "hrov_fsm/reference_selection.h"

namespace hrov_fsm {

// hrov_fsm/FsmNodelet (hrov_bringup/config/fsm.yaml plus initial_mode, logbook_path).
struct FsmOptions {
  Mode initial_mode = Mode::kAuvT;
  std::string logbook_path;  // "" = no logbook file
  ModeMachineConfig machine;
  double heartbeat_period_s = 0.25;  // wall clock, watched by the references selection
  // Lockstep participants whose acknowledgement of a tick precedes this one's (FsmNodelet).
  std::vector<std::string> lockstep_after;
};
FsmOptions readFsmOptions(hrov::ParamLoader& p);

// hrov_fsm/RefSelNodelet (hrov_bringup/config/refsel.yaml).
struct RefSelOptions {
  RefLimits limits;
  double mode_heartbeat_timeout_s = 2.0;  // wall clock (mode_watch.h)
  hrov::FrameIds frames;
};
RefSelOptions readRefSelOptions(hrov::ParamLoader& p);

}  // namespace hrov_fsm
