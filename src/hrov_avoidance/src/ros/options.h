// ROS parameters of hrov_avoidance/AvoidanceNodelet (config/avoidance_node.yaml), read by one
// function that the nodelet and test/config_files_test.cpp share (issue 16): every key is
// checked against its bound, an unknown key is refused (hrov::ParamLoader::finish()).
#ifndef HROV_AVOIDANCE_ROS_OPTIONS_H
#define HROV_AVOIDANCE_ROS_OPTIONS_H

#include <string>

#include "hrov_common/limits.h"
#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"

namespace hrov_avoidance {

struct NodeOptions {
  std::string config_file;           // the method parameters (config/avoidance.yaml)
  bool enabled = true;               // initial operator flag
  std::string lockstep_participant;  // "" = not a participant (hrov::LockstepParticipant reads it)
  double control_period_s = 0.05;
  double obstacle_timeout_s = 1.5;
  double veto_half_height_m = 3.0;
  double veto_min_range_m = 1.0;
  double alert_ack_timeout_s = 0.5;
  double emergency_confirm_timeout_s = 2.0;
  bool require_task = true;
  bool use_occupancy_veto = true;
  double max_obstacle_range_m = 45.0;
  double nav_wait_s = 0.5;
  double nav_stale_s = 1.0;
  hrov::FrameIds frames;
};

// Reads the node's keys from p (default_config: the method file when config_file is absent).
// Errors are collected in p; the caller calls p.finish().
inline NodeOptions readOptions(hrov::ParamLoader& p, const std::string& default_config) {
  NodeOptions o;
  o.config_file = p.text("config_file", default_config);
  if (o.config_file.empty())
    p.fail("~config_file is empty (the method parameters' YAML file is required)");
  o.enabled = p.flag("enabled", o.enabled);
  o.lockstep_participant = p.text("lockstep_participant", "");
  o.control_period_s = p.number("control_period_s", o.control_period_s, 0.0, 1.0, "s", true);
  o.obstacle_timeout_s = p.number("obstacle_timeout_s", o.obstacle_timeout_s, 0.0, 60.0, "s", true);
  o.veto_half_height_m = p.number("veto_half_height_m", o.veto_half_height_m, 0.0,
                                  hrov::limits::kDepthRatingM, "m", true);
  o.veto_min_range_m = p.number("veto_min_range_m", o.veto_min_range_m, 0.0, 100.0, "m");
  o.alert_ack_timeout_s = p.number("alert_ack_timeout_s", o.alert_ack_timeout_s, 0.0, 60.0, "s");
  o.emergency_confirm_timeout_s =
      p.number("emergency_confirm_timeout_s", o.emergency_confirm_timeout_s, 0.0, 600.0, "s", true);
  o.require_task = p.flag("require_task", o.require_task);
  o.use_occupancy_veto = p.flag("use_occupancy_veto", o.use_occupancy_veto);
  o.max_obstacle_range_m =
      p.number("max_obstacle_range_m", o.max_obstacle_range_m, 0.0, 1000.0, "m", true);
  o.nav_wait_s = p.number("nav_wait_s", o.nav_wait_s, 0.0, 60.0, "s");
  o.nav_stale_s = p.number("nav_stale_s", o.nav_stale_s, 0.0, 60.0, "s", true);
  if (p.has("near_turn_latch")) {
    p.allow("near_turn_latch");
    p.fail(
        "~near_turn_latch is no ROS parameter any more: it is the method parameter near_turn_latch "
        "of " +
        o.config_file);
  }
  o.frames = hrov::FrameIds::load(p);
  return o;
}

}  // namespace hrov_avoidance

#endif  // HROV_AVOIDANCE_ROS_OPTIONS_H
