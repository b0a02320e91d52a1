// The one stand-alone node wrapper of the stack: runs a nodelet plugin in its own process,
// so that node and nodelet share one implementation (ROS-side header, not part of the core).
#pragma once
#include <nodelet/loader.h>
#include <ros/ros.h>

namespace hrov {

inline int runNodelet(int argc, char** argv, const char* node_name, const char* plugin) {
  ros::init(argc, argv, node_name);
  nodelet::Loader loader;
  nodelet::M_string remap(ros::names::getRemappings());
  nodelet::V_string nargv;
  for (int i = 1; i < argc; ++i) nargv.emplace_back(argv[i]);
  if (!loader.load(ros::this_node::getName(), plugin, remap, nargv)) {
    ROS_FATAL("could not load nodelet %s", plugin);
    return 1;
  }
  ros::spin();
  return 0;
}

}  // namespace hrov
