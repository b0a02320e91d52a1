#include "hrov_avoidance/rearm_latch.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hrov_avoidance {

void RearmRule::validate(const char* prefix) const {
  auto bad = [&](const char* field, double v, const char* need) {
    std::ostringstream os;
    os << prefix << "." << field << " = " << v << ": " << need;
    throw std::invalid_argument(os.str());
  };
  if (!std::isfinite(margin_m) || margin_m < 0.0) bad("margin_m", margin_m, "must be >= 0");
  if (!std::isfinite(hold_s) || hold_s < 0.0) bad("hold_s", hold_s, "must be >= 0");
  if (!std::isfinite(min_interval_s) || min_interval_s < 0.0)
    bad("min_interval_s", min_interval_s, "must be >= 0");
}

RearmLatch::RearmLatch(double trigger_range_m, const RearmRule& rule)
    : range_(trigger_range_m), rule_(rule), last_fire_(std::numeric_limits<double>::quiet_NaN()) {
  if (!std::isfinite(trigger_range_m) || trigger_range_m <= 0.0) {
    std::ostringstream os;
    os << "RearmLatch: trigger range must be > 0, got " << trigger_range_m;
    throw std::invalid_argument(os.str());
  }
  rule_.validate("RearmLatch rule");
}

bool RearmLatch::update(double closest_m, bool any_obstacle, double t, bool may_fire) {
  if (std::isnan(closest_m) || !std::isfinite(t))
    throw std::invalid_argument("RearmLatch::update: closest distance is NaN or time not finite");
  if (!armed_) {
    if (rule_.rearm_when_fov_empty && !any_obstacle) {
      armed_ = true;
      clear_running_ = false;
    } else if (closest_m > range_ + rule_.margin_m) {
      if (!clear_running_) {
        clear_running_ = true;
        clear_since_ = t;
      }
      if (t - clear_since_ >= rule_.hold_s) {
        armed_ = true;
        clear_running_ = false;
      }
    } else {
      clear_running_ = false;
    }
  }
  if (armed_ && may_fire && closest_m <= range_ &&
      (std::isnan(last_fire_) || t - last_fire_ >= rule_.min_interval_s)) {
    armed_ = false;
    clear_running_ = false;
    last_fire_ = t;
    return true;
  }
  return false;
}

void RearmLatch::disarm(double /*time_s*/) {
  armed_ = false;
  clear_running_ = false;
}

void RearmLatch::reset() {
  armed_ = true;
  clear_running_ = false;
  last_fire_ = std::numeric_limits<double>::quiet_NaN();
}

}  // namespace hrov_avoidance
