// Parameters of hrov_nav/NavNodelet (ROS layer): every key, its default and its physical
// bound, read by one function that the nodelet and test/config_files_test.cpp share (issue
// 16). The caller runs ParamLoader::finish() (unknown keys, bad values).
#pragma once

#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_nav/nav_filter.h"

namespace hrov_nav {

struct NavOptions {
  NavParams filter;
  bool use_ground_truth = false;  // debugging: pass /sim/ground_truth through
  bool publish_tf = true;
  // The surface GPS fix before the dive (initial/north_m and initial/east_m, both or none);
  // without it the first USBL fix initialises the filter.
  bool have_initial = false;
  double initial_north_m = 0.0, initial_east_m = 0.0;
  hrov::FrameIds frames;
};
NavOptions readNavOptions(hrov::ParamLoader& p);

}  // namespace hrov_nav
