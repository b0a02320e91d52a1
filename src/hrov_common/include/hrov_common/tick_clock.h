// The simulation tick as a nodelet's own callback queue has seen it (ROS layer, header only).
//
// Under simulated time, ros::Time::now() is the process's clock, set by roscpp's own /clock
// subscription on another thread. At rtf 0 the simulator advances as soon as the lockstep
// allows, so two calls of ros::Time::now() in one callback can straddle a tick, and which tick
// a callback sees depends on the machine's load. Measured (issue 16): the mode machine logged
// a mode request at t = 130.25 s and stamped the resulting mode 130.30 s in one run, 130.25 s
// in the other. A TickClock subscribes to /clock on the nodelet's own (single-threaded) node
// handle: its now() is the last tick taken from that queue, so a message queued before the
// simulator advanced is handled at the tick it belongs to, in every run. Without simulated
// time (the real vehicle) it is ros::Time::now().
#pragma once

#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <functional>
#include <utility>

#include "hrov_common/tick_schedule.h"

namespace hrov {

class TickClock {
 public:
  // nh: the nodelet's getNodeHandle() (the queue whose order matters). on_tick, if given, is
  // called in that queue with each tick, after now() has moved to it.
  void start(ros::NodeHandle& nh, std::function<void(const ros::Time&)> on_tick = {}) {
    on_tick_ = std::move(on_tick);
    if (ros::Time::isSimTime()) sub_ = nh.subscribe("/clock", 1000, &TickClock::onClock, this);
  }
  ros::Time now() const { return seen_ ? last_ : ros::Time::now(); }
  double nowSec() const { return now().toSec(); }
  bool seen() const { return seen_; }  // a tick has been taken from the queue (simulated time)

  // An input that arrived now takes effect at the first tick after this one: pushed on
  // `schedule` with this tick as its stamp under simulated time; applied at once when no tick
  // has been seen (the real vehicle, wall time: no added latency).
  void afterThisTick(TickSchedule<std::function<void()>>& schedule,
                     std::function<void()> apply) const {
    if (seen_)
      schedule.push(last_.toSec(), std::move(apply));
    else
      apply();
  }

 private:
  void onClock(const rosgraph_msgs::Clock::ConstPtr& c) {
    last_ = c->clock;
    seen_ = true;
    if (on_tick_) on_tick_(last_);
  }
  std::function<void(const ros::Time&)> on_tick_;
  ros::Subscriber sub_;
  ros::Time last_;
  bool seen_ = false;
};

}  // namespace hrov
