#include "hrov_tether/emergency_detector.h"

#include <cmath>
#include <stdexcept>

namespace hrov_tether {

void EmergencyConfig::validate() const {
  if (!std::isfinite(threshold_N) || threshold_N <= 0.0)
    throw std::invalid_argument("EmergencyConfig: threshold_N must be > 0");
  if (!std::isfinite(rearm_fraction) || rearm_fraction <= 0.0 || rearm_fraction > 1.0)
    throw std::invalid_argument("EmergencyConfig: rearm_fraction must be in (0, 1]");
  if (!std::isfinite(rearm_hold_s) || rearm_hold_s < 0.0)
    throw std::invalid_argument("EmergencyConfig: rearm_hold_s must be >= 0");
}

const char* toString(DetectorState s) {
  switch (s) {
    case DetectorState::kArmed:
      return "armed";
    case DetectorState::kAlerting:
      return "alerting";
    case DetectorState::kRearming:
      return "rearming";
    case DetectorState::kInactive:
      return "inactive";
  }
  return "?";
}

const char* toString(OperatorResponse r) {
  switch (r) {
    case OperatorResponse::kDisconnect:
      return "disconnect";
    case OperatorResponse::kSwitchToRov:
      return "switch_to_rov";
    case OperatorResponse::kDismiss:
      return "dismiss";
  }
  return "?";
}

TensionEmergencyDetector::TensionEmergencyDetector(const EmergencyConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
}

std::optional<EmergencyEvent> TensionEmergencyDetector::update(double t, double fx) {
  if (!std::isfinite(t) || !std::isfinite(fx))
    throw std::invalid_argument("TensionEmergencyDetector::update: non-finite sample");
  if (t < last_time_)
    throw std::invalid_argument("TensionEmergencyDetector::update: time went backwards");
  last_time_ = t;
  const double f = std::abs(fx);
  switch (state_) {
    case DetectorState::kArmed:
      if (f > cfg_.threshold_N) {  // section 5.5.2: alert when the force exceeds 50 N
        state_ = DetectorState::kAlerting;
        last_ = EmergencyEvent{t, fx};
        return last_;
      }
      break;
    case DetectorState::kRearming:
      if (f < cfg_.rearm_fraction * cfg_.threshold_N) {
        if (below_since_ < 0.0) below_since_ = t;
        if (t - below_since_ >= cfg_.rearm_hold_s) {
          state_ = DetectorState::kArmed;
          below_since_ = -1.0;
        }
      } else {
        below_since_ = -1.0;
      }
      break;
    case DetectorState::kAlerting:
    case DetectorState::kInactive:
      break;
  }
  return std::nullopt;
}

void TensionEmergencyDetector::acknowledge(OperatorResponse r, double /*time_s*/) {
  if (state_ != DetectorState::kAlerting)
    throw std::logic_error(
        std::string("TensionEmergencyDetector::acknowledge: no pending alert (state ") +
        toString(state_) + ")");
  below_since_ = -1.0;
  state_ = r == OperatorResponse::kDisconnect ? DetectorState::kInactive : DetectorState::kRearming;
}

void TensionEmergencyDetector::reset() {
  state_ = DetectorState::kArmed;
  below_since_ = -1.0;
}

}  // namespace hrov_tether
