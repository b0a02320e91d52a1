// Uplink bundles for exact repetition (a simulation harness part, like the recorder; issue 16).
//
// The scripted operator runs in its own process and reads /topside topics, each over its own
// TCP connection. How many of them have arrived when it looks at a tick depends on the
// machine's load, so without this its decisions (a mode request after "task done", the answer
// to an alert) landed a tick apart from run to run. This nodelet runs in the vehicle's manager
// and subscribes to the operator's /topside topics (whoever publishes them there: the wired
// link while the cable is connected, the acoustic topside gateway otherwise). On each tick
// mark it publishes on `bundle_topic` one hrov_msgs/UplinkBundle stamped with the mark's time,
// holding every message it received since the previous one, in order.
//
// Why the order is the same in every run: inside the manager a message is queued to its
// subscribers when it is published. The tick mark is published by the wired link
// (hrov_comms/WiredLinkNodelet, `tick_topic`) when it takes the simulator's /clock t out of
// its own queue, that is after it has relayed everything the vehicle published before the
// simulator advanced to t (the simulator advances only once the tick's thruster command and
// every lockstep participant's acknowledgement, the acoustic gateways' included, are in). So
// bundle t holds exactly the /topside messages of the ticks before t. The scripted operator
// (lockstep) reads only the bundles and acknowledges tick t once it has applied bundle t.
// What is not ordered: a vehicle nodelet that is neither the control loop nor a participant
// and publishes late, after the simulator has advanced. The mode machine is one: its answer to
// a mode request (stamped with the tick it handled it at) was measured landing in the bundle of
// the next tick or of the one after, from run to run. So the operator applies a message by its
// stamp, a fixed reaction time after it (scripted_operator ~reaction_s), not by the bundle it
// came in.
//
// Parameters (private; harness_options.h, read by hrov::ParamLoader: unknown keys refused):
//   topics        [names]  the /topside topics to carry (required, non-empty, no duplicates)
//   bundle_topic  string   default sim/uplink_bundle (relative: /sim/uplink_bundle in the root)
//   tick_topic    string   the tick marks (rosgraph_msgs/Clock), default sim/uplink_tick
//   max_held      int      messages held while nobody subscribes to the bundles yet (start-up;
//                          default 10000, 1..1000000); past it the oldest are dropped and counted
#include <hrov_msgs/UplinkBundle.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <topic_tools/shape_shifter.h>
#include <pluginlib/class_list_macros.hpp>

#include <deque>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "harness_options.h"

namespace hrov_bringup {

class UplinkBundleNodelet : public nodelet::Nodelet {
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    UplinkBundleOptions o;
    try {
      hrov::ParamLoader p(getPrivateNodeHandle(), "hrov_bringup/UplinkBundleNodelet");
      o = readUplinkBundleOptions(p);
      p.finish();
    } catch (const std::exception& e) {
      NODELET_FATAL("uplink_bundle: %s", e.what());
      throw std::runtime_error(std::string("hrov_bringup/UplinkBundleNodelet: ") + e.what());
    }
    max_held_ = static_cast<size_t>(o.max_held);
    // A subscriber that connects after the last tick mark (the operator's process starting
    // while the simulator holds t = 0 for its acknowledgement) gets a bundle at once.
    pub_ = nh.advertise<hrov_msgs::UplinkBundle>(
        o.bundle_topic, 1000, [this](const ros::SingleSubscriberPublisher& p) { onConnect(p); });
    // One callback queue (the nodelet's single-threaded one) for the topics and the tick marks:
    // the order of the callbacks is the order of publication inside the manager. A bundled
    // message carries its topic as listed (the operator dispatches on that name).
    for (const std::string& t : o.topics)
      subs_.push_back(nh.subscribe<topic_tools::ShapeShifter>(
          t, 100000,
          [this, t](const topic_tools::ShapeShifter::ConstPtr& m) { onMessage(t, *m); }));
    tick_sub_ = nh.subscribe(o.tick_topic, 1000, &UplinkBundleNodelet::onTick, this);
    NODELET_INFO("uplink_bundle: %zu topics -> %s at each tick mark of %s", o.topics.size(),
                 nh.resolveName(o.bundle_topic).c_str(), nh.resolveName(o.tick_topic).c_str());
  }

  void onMessage(const std::string& topic, const topic_tools::ShapeShifter& m) {
    std::lock_guard<std::mutex> lk(mu_);
    hrov_msgs::SerializedMessage s;
    s.topic = topic;
    s.type = m.getDataType();
    s.md5sum = m.getMD5Sum();
    s.data.resize(m.size());
    ros::serialization::OStream out(s.data.data(), static_cast<uint32_t>(s.data.size()));
    m.write(out);
    held_.push_back(std::move(s));
    if (held_.size() > max_held_) {
      held_.pop_front();
      if (++dropped_ % 1000 == 1)
        NODELET_WARN("uplink_bundle: nobody reads the bundles; %lu held messages dropped",
                     dropped_);
    }
  }

  void onTick(const rosgraph_msgs::Clock::ConstPtr& c) {
    std::lock_guard<std::mutex> lk(mu_);
    const bool repeat = marked_ && c->clock <= last_;
    marked_ = true;
    if (!repeat) last_ = c->clock;
    // Before the operator has subscribed, hold everything (latched start-up messages included).
    if (pub_.getNumSubscribers() == 0) return;
    // The simulator repeats /clock 0 while it waits at start-up: a bundle at each mark of it
    // (the operator acknowledges t = 0 once it has one), then one per tick.
    if (repeat && !c->clock.isZero()) return;
    pub_.publish(take());
  }

  void onConnect(const ros::SingleSubscriberPublisher& p) {
    std::lock_guard<std::mutex> lk(mu_);
    if (marked_) p.publish(take());
  }

  // The bundle of everything held, stamped with the last tick mark (mu_ held).
  hrov_msgs::UplinkBundle take() {
    hrov_msgs::UplinkBundle b;
    b.header.stamp = last_;
    b.sequence = static_cast<uint32_t>(sent_++);
    b.messages.assign(std::make_move_iterator(held_.begin()), std::make_move_iterator(held_.end()));
    held_.clear();
    return b;
  }

  std::vector<ros::Subscriber> subs_;
  ros::Subscriber tick_sub_;
  ros::Publisher pub_;
  std::mutex mu_;
  std::deque<hrov_msgs::SerializedMessage> held_;
  size_t max_held_ = 10000;
  unsigned long dropped_ = 0, sent_ = 0;
  ros::Time last_;       // the last tick mark
  bool marked_ = false;  // a tick mark has been seen
};

}  // namespace hrov_bringup

PLUGINLIB_EXPORT_CLASS(hrov_bringup::UplinkBundleNodelet, nodelet::Nodelet)
