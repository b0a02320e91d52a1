// Stand-alone node running the same code as the hrov_sim/SimNodelet plugin.
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim");
  nodelet::Loader loader;
  nodelet::M_string remap(ros::names::getRemappings());
  nodelet::V_string nargv;
  if (!loader.load(ros::this_node::getName(), "hrov_sim/SimNodelet", remap, nargv)) return 1;
  ros::spin();
  return 0;
}
