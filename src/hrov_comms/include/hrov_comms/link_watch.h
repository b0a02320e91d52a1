// Link silence on the vehicle side (issue 19: the link as a fault kind). The topside gateway
// sends a frame every topside/period_s (3 s, thesis section 7.3.2) whether the operator does
// anything or not (it carries at least the support ship position), so a vehicle that hears no
// frame for `bound_s` has lost the link: a raised loss rate or a blackout (hrov_sim faults
// `{kind: loss, target: link}`), range, or a dead topside. Nothing of the simulator is used:
// only the frames that arrived. ROS-free.
#pragma once
#include <cmath>
#include <stdexcept>
#include <string>

namespace hrov_comms {

class LinkSilence {
 public:
  enum class Change { kNone, kSilent, kBack };
  explicit LinkSilence(double bound_s) : bound_(bound_s) {
    if (!(std::isfinite(bound_s) && bound_s > 0 && bound_s <= 3600))
      throw std::invalid_argument("link_silence_s = " + std::to_string(bound_s) +
                                  " outside (0, 3600] s");
  }
  double bound() const { return bound_; }
  bool silent() const { return silent_; }
  // A frame arrived (decoded and authenticated) at t.
  void heard(double t) { last_ = t; }
  // in_use: the acoustic link is the vehicle's link (untethered). While it is not, nothing is
  // silent and the clock restarts when it is used again. kSilent once when the silence passes
  // the bound, kBack once when a frame arrives after (or the link is no longer in use).
  Change check(double t, bool in_use) {
    if (!in_use) {
      started_ = false;
      if (silent_) {
        silent_ = false;
        return Change::kBack;
      }
      return Change::kNone;
    }
    if (!started_) {
      started_ = true;
      if (!(last_ > t - bound_)) last_ = t;  // counted from when the link came into use
    }
    const bool now_silent = t - last_ > bound_;
    if (now_silent == silent_) return Change::kNone;
    silent_ = now_silent;
    return silent_ ? Change::kSilent : Change::kBack;
  }
  double silentFor(double t) const { return t - last_; }

 private:
  double bound_;
  double last_ = -1e300;
  bool started_ = false, silent_ = false;
};

}  // namespace hrov_comms
