// The wired tether link between /topside and /hrov (section 7.1.5): high bandwidth, negligible
// latency. While the cable is connected (mode AUV-T or ROV-T) every configured topic pair is
// relayed unchanged; untethered nothing crosses here (the acoustic link carries the virtual
// tether). Runs in the vehicle's nodelet manager, so relaying costs a pointer copy.
//
// Parameters (private):
//   downlink: [[topside_topic, vehicle_topic, type], ...]   operator -> vehicle
//   uplink:   [[vehicle_topic, topside_topic, type], ...]   vehicle -> operator
//   latched:  [destination topics published latched]
//   throttle_s: [[destination_topic, minimum period in simulation seconds], ...]
//               (a list, not a map: a map key starting with '/' would be loaded by rosparam
//               as a global parameter, and the throttle silently not apply)
//   always_connected: relay whatever the mode (bench tests), default false
//   lockstep_participant: "" (default, off) or the name under which each operator command is
//               acknowledged on /sim/command_ack as it arrives (commands_received), for the
//               simulator's exact repetition (`wired_link` in hrov_bringup/sim.launch). A topic
//               of its own, not /sim/step_ack: the scripted operator (another process) waits
//               for these and would otherwise receive every participant's ack of every tick
//               over TCP (issue 18)
//   tick_topic: when set (simulation, lockstep), each /clock message taken from this nodelet's
//               queue is published there again (rosgraph_msgs/Clock) after everything queued
//               before it was relayed: the tick marks of hrov_bringup/UplinkBundleNodelet.
//               Default empty (off).
#include <hrov_msgs/Alert.h>
#include <hrov_msgs/AlertResponse.h>
#include <hrov_msgs/AutopilotStatus.h>
#include <hrov_msgs/ImageRequest.h>
#include <hrov_msgs/LogEntry.h>
#include <hrov_msgs/Mission.h>
#include <hrov_msgs/ModeConfirmation.h>
#include <hrov_msgs/ModeRequest.h>
#include <hrov_msgs/NavState.h>
#include <hrov_msgs/OperationalMode.h>
#include <hrov_msgs/References.h>
#include <hrov_msgs/SelectionStatus.h>
#include <hrov_msgs/TaskStatus.h>
#include <hrov_msgs/Waypoint.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>
#include <pluginlib/class_list_macros.hpp>

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>

#include "gateway_params.h"
#include "hrov_common/ros/lockstep.h"
#include "hrov_common/ros/param_loader.h"

namespace hrov_comms {

class WiredLinkNodelet : public nodelet::Nodelet {
  struct Relay {
    ros::Subscriber sub;
    ros::Publisher pub;
    double period = 0.0;
    ros::Time last;
    unsigned long relayed = 0;
    std::function<void()>
        flush;  // latched topics: deliver the last value held back while disconnected
  };

  template <class M>
  void add(const std::string& src, const std::string& dst, bool latched, double period,
           bool downlink) {
    auto r = std::make_shared<Relay>();
    r->period = period;
    ros::NodeHandle& nh = getNodeHandle();
    r->pub = nh.advertise<M>(dst, 100, latched);
    auto held = std::make_shared<typename M::ConstPtr>();
    if (latched)
      r->flush = [r, held]() {
        if (*held) r->pub.publish(*held);
        held->reset();
      };
    r->sub = nh.subscribe<M>(
        src, 100,
        [this, r, held, latched, downlink](const typename M::ConstPtr& m) {
          std::lock_guard<std::mutex> lk(mu_);
          // Lockstep: whatever happens to it below, the command has arrived (relayed first, then
          // acknowledged, so that it is queued at the vehicle before the next tick).
          struct AckOnExit {
            WiredLinkNodelet* self;
            bool on;
            ~AckOnExit() {
              if (on) self->ackCommand();
            }
          } ack{this, downlink && lockstep_.active()};
          if (!connected()) {
            ++dropped_;
            if (latched) *held = m;
            return;
          }
          if (r->period > 0) {
            const ros::Time now = ros::Time::now();
            if (!r->last.isZero() && (now - r->last).toSec() < r->period) return;
            r->last = now;
          }
          r->pub.publish(m);
          ++r->relayed;
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    relays_.push_back(r);
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    using Adder = std::function<void(const std::string&, const std::string&, bool, double, bool)>;
    const std::map<std::string, Adder> types{
        {"hrov_msgs/Alert", [this](auto& a, auto& b, bool l, double p,
                                   bool d) { add<hrov_msgs::Alert>(a, b, l, p, d); }},
        {"hrov_msgs/AlertResponse",
         [this](auto& a, auto& b, bool l, double p, bool d) {
           add<hrov_msgs::AlertResponse>(a, b, l, p, d);
         }},
        {"hrov_msgs/AutopilotStatus",
         [this](auto& a, auto& b, bool l, double p, bool d) {
           add<hrov_msgs::AutopilotStatus>(a, b, l, p, d);
         }},
        {"hrov_msgs/LogEntry", [this](auto& a, auto& b, bool l, double p,
                                      bool d) { add<hrov_msgs::LogEntry>(a, b, l, p, d); }},
        {"hrov_msgs/Mission", [this](auto& a, auto& b, bool l, double p,
                                     bool d) { add<hrov_msgs::Mission>(a, b, l, p, d); }},
        {"hrov_msgs/ModeConfirmation",
         [this](auto& a, auto& b, bool l, double p, bool d) {
           add<hrov_msgs::ModeConfirmation>(a, b, l, p, d);
         }},
        {"hrov_msgs/ModeRequest", [this](auto& a, auto& b, bool l, double p,
                                         bool d) { add<hrov_msgs::ModeRequest>(a, b, l, p, d); }},
        {"hrov_msgs/NavState", [this](auto& a, auto& b, bool l, double p,
                                      bool d) { add<hrov_msgs::NavState>(a, b, l, p, d); }},
        {"hrov_msgs/OperationalMode",
         [this](auto& a, auto& b, bool l, double p, bool d) {
           add<hrov_msgs::OperationalMode>(a, b, l, p, d);
         }},
        {"hrov_msgs/References", [this](auto& a, auto& b, bool l, double p,
                                        bool d) { add<hrov_msgs::References>(a, b, l, p, d); }},
        {"hrov_msgs/SelectionStatus",
         [this](auto& a, auto& b, bool l, double p, bool d) {
           add<hrov_msgs::SelectionStatus>(a, b, l, p, d);
         }},
        {"hrov_msgs/TaskStatus", [this](auto& a, auto& b, bool l, double p,
                                        bool d) { add<hrov_msgs::TaskStatus>(a, b, l, p, d); }},
        {"hrov_msgs/Waypoint", [this](auto& a, auto& b, bool l, double p,
                                      bool d) { add<hrov_msgs::Waypoint>(a, b, l, p, d); }},
        {"hrov_msgs/ImageRequest", [this](auto& a, auto& b, bool l, double p,
                                          bool d) { add<hrov_msgs::ImageRequest>(a, b, l, p, d); }},
        {"nav_msgs/Path", [this](auto& a, auto& b, bool l, double p,
                                 bool d) { add<nav_msgs::Path>(a, b, l, p, d); }},
        {"std_msgs/Bool", [this](auto& a, auto& b, bool l, double p,
                                 bool d) { add<std_msgs::Bool>(a, b, l, p, d); }},
        {"std_msgs/Float64", [this](auto& a, auto& b, bool l, double p,
                                    bool d) { add<std_msgs::Float64>(a, b, l, p, d); }},
        {"std_msgs/String", [this](auto& a, auto& b, bool l, double p,
                                   bool d) { add<std_msgs::String>(a, b, l, p, d); }},
    };
    std::vector<std::string> names;
    for (const auto& t : types) names.push_back(t.first);
    try {
      hrov::ParamLoader p(pnh, "hrov_comms/WiredLinkNodelet");
      const WiredLinkOptions o = readWiredLinkOptions(p, names);
      lockstep_.init(nh, p, "", "/sim/command_ack");
      p.finish();
      always_ = o.always_connected;
      for (const auto& pr : o.pairs)
        types.at(pr.type)(pr.from, pr.to, pr.latched, pr.throttle_s, pr.downlink);
      mode_sub_ = nh.subscribe("hrov/mode", 10, &WiredLinkNodelet::onMode, this);
      if (!o.tick_topic.empty()) {
        // Same queue as the relays (getNodeHandle(): single-threaded), so the mark follows them.
        tick_pub_ = nh.advertise<rosgraph_msgs::Clock>(o.tick_topic, 1000);
        clock_sub_ = nh.subscribe<rosgraph_msgs::Clock>(
            "/clock", 1000,
            [this](const rosgraph_msgs::Clock::ConstPtr& c) { tick_pub_.publish(c); });
      }
    } catch (const std::exception& e) {
      NODELET_FATAL("wired_link: %s", e.what());
      throw std::runtime_error(std::string("wired_link: ") + e.what());
    }
    NODELET_INFO("wired_link: %zu topic pairs%s", relays_.size(),
                 always_ ? " (always connected)" : "");
  }

  void onMode(const hrov_msgs::OperationalMode::ConstPtr& m) {
    std::lock_guard<std::mutex> lk(mu_);
    const bool was = connected();
    tethered_ = m->mode == hrov_msgs::OperationalMode::AUV_T ||
                m->mode == hrov_msgs::OperationalMode::ROV_T;
    if (was == connected()) return;
    NODELET_INFO("wired_link: cable %s", connected() ? "connected" : "disconnected");
    if (connected())
      for (auto& r : relays_)
        if (r->flush) r->flush();
  }

  bool connected() const { return always_ || tethered_; }

  // Called with mu_ held, after the command was relayed (or dropped).
  void ackCommand() {
    lockstep_.ack(ros::Time::now(), 0, static_cast<uint32_t>(++commands_received_));
  }

  std::vector<std::shared_ptr<Relay>> relays_;
  ros::Subscriber mode_sub_, clock_sub_;
  ros::Publisher tick_pub_;
  std::mutex mu_;  // the relays run on the manager's threads
  bool tethered_ = false;
  bool always_ = false;
  hrov::LockstepParticipant lockstep_;
  unsigned long commands_received_ = 0;
  unsigned long dropped_ = 0;
};

}  // namespace hrov_comms

PLUGINLIB_EXPORT_CLASS(hrov_comms::WiredLinkNodelet, nodelet::Nodelet)
