// Updates applied at the first control tick after their stamp (ROS-free, header only).
//
// A nodelet outside the control loop (the mode machine) answers an input of tick t with a
// message stamped t while the loop may be computing tick t too. Applied on arrival, the update
// took effect at t in one run and at t + one tick in another, depending on which thread ran
// first (measured, issue 16: `tether_emergency`, "task 'survey' paused" at 130.25 or 130.30 s).
// A consumer that pushes each update with its stamp and applies, at each tick T, what due(T)
// returns -- every update stamped strictly before T, in arrival order -- applies it at the same
// tick whether it arrived before or after the loop's tick t. The producer must get it to the
// consumer before tick t + one tick starts (the mode machine is a lockstep participant that
// acknowledges t after publishing: hrov_fsm/FsmNodelet).
//
// Nothing is dropped: an update waits only for ticks to pass its stamp, and one stamped more
// than kMaxAheadS ahead of the tick (another clock: a restarted simulation, a wall-clock stamp
// under simulated time) or not finite is due at once, so a queue cannot block behind it. Updates
// never overtake each other (the first not yet due holds the ones behind it).
#pragma once

#include <cmath>
#include <deque>
#include <utility>
#include <vector>

namespace hrov {

template <typename T>
class TickSchedule {
 public:
  // s; a stamp further ahead of the tick than this is from another clock (applied at once).
  static constexpr double kMaxAheadS = 5.0;
  // Half a nanosecond of ros::Time is far below this; ticks are 0.05 s apart.
  static constexpr double kEpsS = 1e-6;

  void push(double stamp, T update) { queue_.emplace_back(stamp, std::move(update)); }

  // The updates to apply at the tick stamped `tick`, in arrival order, removed from the queue.
  std::vector<T> due(double tick) {
    std::vector<T> out;
    while (!queue_.empty()) {
      const double s = queue_.front().first;
      const bool waits = std::isfinite(s) && s >= tick - kEpsS && s <= tick + kMaxAheadS;
      if (waits) break;
      out.push_back(std::move(queue_.front().second));
      queue_.pop_front();
    }
    return out;
  }

  std::size_t pending() const { return queue_.size(); }

 private:
  std::deque<std::pair<double, T>> queue_;
};

}  // namespace hrov
