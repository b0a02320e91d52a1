#include "harness_options.h"

#include <set>

namespace hrov_bringup {

RecorderOptions readRecorderOptions(hrov::ParamLoader& p) {
  RecorderOptions o;
  o.bag = p.text("bag", o.bag);
  if (o.bag.empty()) p.fail("~bag is required (the path of the bag to write)");
  o.topics = p.texts("topics", o.topics);
  if (o.topics.empty()) p.fail("~topics is required and must not be empty (the topics to record)");
  for (size_t i = 0; i < o.topics.size(); ++i)
    if (o.topics[i].empty()) p.fail("~topics[" + std::to_string(i) + "] is empty");
  o.queue_size = p.integer("queue_size", o.queue_size, 1, 10000000);
  o.stop_topic = p.text("stop_topic", o.stop_topic);
  o.compression = p.choice("compression", o.compression, {"none", "lz4", "bz2"});
  return o;
}

UplinkBundleOptions readUplinkBundleOptions(hrov::ParamLoader& p) {
  UplinkBundleOptions o;
  o.topics = p.texts("topics", o.topics);
  if (o.topics.empty())
    p.fail("~topics (the /topside topics to bundle) is required and must not be empty");
  std::set<std::string> seen;
  for (size_t i = 0; i < o.topics.size(); ++i) {
    const std::string& t = o.topics[i];
    if (t.empty())
      p.fail("~topics[" + std::to_string(i) + "] is empty");
    else if (!seen.insert(t).second)
      p.fail("~topics: '" + t + "' is listed twice");
  }
  o.bundle_topic = p.text("bundle_topic", o.bundle_topic);
  if (o.bundle_topic.empty()) p.fail("~bundle_topic is empty");
  o.tick_topic = p.text("tick_topic", o.tick_topic);
  if (o.tick_topic.empty()) p.fail("~tick_topic is empty");
  o.max_held = p.integer("max_held", o.max_held, 1, 1000000);
  return o;
}

}  // namespace hrov_bringup
