#include "hrov_fsm/mode_watch.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hrov_fsm {

ModeWatch::ModeWatch(double timeout_s) : timeout_(timeout_s) {
  if (!(std::isfinite(timeout_s) && timeout_s > 0 && timeout_s <= 60))
    throw std::invalid_argument("mode_heartbeat_timeout_s = " + std::to_string(timeout_s) +
                                " outside (0, 60] s");
}

void ModeWatch::beat(double now) {
  if (!std::isfinite(now)) return;
  seen_ = true;
  last_ = now;
  if (lost_) {
    lost_ = false;
    recovered_ = true;
  }
}

double ModeWatch::age(double now) const {
  return seen_ ? now - last_ : std::numeric_limits<double>::infinity();
}

ModeWatch::Change ModeWatch::check(double now) {
  if (recovered_) {
    recovered_ = false;
    return Change::kRecovered;
  }
  if (seen_ && !lost_ && age(now) > timeout_) {
    lost_ = true;
    return Change::kLost;
  }
  return Change::kNone;
}

}  // namespace hrov_fsm
