// The parameters of the simulation-harness nodelets (RecorderNodelet, UplinkBundleNodelet),
// read through the validating loader (hrov_common/ros/param_loader.h, issue 16): unknown keys
// refused, bounds named. One reading function per nodelet, shared with
// test/config_files_test.cpp.
#pragma once

#include <string>
#include <vector>

#include "hrov_common/ros/param_loader.h"

namespace hrov_bringup {

struct RecorderOptions {
  std::string bag;  // output path (required); written as <bag>.active, renamed at the end
  std::vector<std::string> topics;  // topics to record (required, non-empty)
  int queue_size = 100000;          // per-topic subscriber queue [1, 10000000]
  std::string stop_topic =
      "topside/scenario";           // the bag is closed when the scenario ends; "" = never
  std::string compression = "lz4";  // none, lz4 or bz2
};
RecorderOptions readRecorderOptions(hrov::ParamLoader& p);

struct UplinkBundleOptions {
  std::vector<std::string>
      topics;  // the /topside topics to carry (required, non-empty, no duplicates)
  std::string bundle_topic = "sim/uplink_bundle";
  std::string tick_topic = "sim/uplink_tick";  // the tick marks (rosgraph_msgs/Clock)
  int max_held = 10000;  // messages held while nobody subscribes to the bundles [1, 1000000]
};
UplinkBundleOptions readUplinkBundleOptions(hrov::ParamLoader& p);

}  // namespace hrov_bringup
