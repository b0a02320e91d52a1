// Parameters of the simulator's nodelets (ROS layer): every key each nodelet reads, its
// default, its physical bound, in one function per nodelet that the nodelet and the
// configuration-files test (test/config_files_test.cpp) share (issue 16). The functions only
// read and check; the caller runs ParamLoader::finish() (unknown keys, bad values).
#pragma once

#include <string>
#include <vector>

#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_sim/camera_sim.h"
#include "hrov_sim/simulator.h"
#include "hrov_sim/sonar_sim.h"

namespace hrov_sim {

// hrov_sim/SimNodelet (hrov_bringup/config/sim.yaml plus what sim.launch sets).
struct SimOptions {
  SimConfig sim;  // faults come from faults_file, loaded by the nodelet
  double control_period_s = 0.05, rtf = 1.0, lockstep_timeout_s = 2.0, startup_timeout_s = 30.0;
  double startup_settle_s = 1.0;  // wall time after the start-up barrier, before t = 0
  double max_sim_time_s = 0.0;    // 0 = no limit
  bool lockstep = true;
  int give_up_misses = 15;
  int steps_per_tick = 5;
  std::vector<std::string> participants;      // lockstep_participants: who acknowledges each tick
  std::string command_relay;                  // lockstep_command_relay ("" = none)
  std::string wrench_participant = "tether";  // lockstep_wrench_participant ("" = none)
  std::string startup_manager;                // start-up barrier: this manager's ...
  std::vector<std::string> startup_nodelets;  // ... nodelets, loaded before t = 0
  std::string world_file, faults_file;
  std::string stop_topic = "topside/scenario";
  std::string
      tick_profile_path;  // the lockstep profile as JSON at the end of a run ("" = log only)
  hrov::FrameIds frames;
};
SimOptions readSimOptions(hrov::ParamLoader& p);

// hrov_sim/PerceptionNodelet (hrov_sonar/config/perception_sim.yaml plus perception.launch).
// lockstep_participant is read by hrov::LockstepParticipant (default "perception").
struct PerceptionOptions {
  std::string world_file;
  std::string lockstep_participant = "perception";  // for the log; hrov::LockstepParticipant acks
  int seed = 1;
  bool defer_ping_ack = false, sonar_on = true, display_on = true, camera_on = false;
  double camera_rate_hz = 1.0, camera_phase_s = 0.0, markers_period_s = 1.0;
  std::vector<std::string> camera_modes;  // operational-mode names; empty = every mode
  SonarConfig sonar;
  CameraConfig camera;
  hrov::FrameIds frames;
};
PerceptionOptions readPerceptionOptions(hrov::ParamLoader& p);

// The operational-mode names of hrov_msgs/OperationalMode (camera/modes).
const std::vector<std::string>& modeNames();

}  // namespace hrov_sim
