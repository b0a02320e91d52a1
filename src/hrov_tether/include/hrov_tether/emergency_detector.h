// Tether-force emergency detector (thesis section 5.5), ROS-free.
//
// Fires when the longitudinal body-frame cable force exceeds the threshold (50 N, section 5.5.1).
// The caller (mode state machine) stops the vehicle and asks the operator, who answers with
// acknowledge(): disconnect the cable, switch to ROV mode, or dismiss.
//
// Re-arm rule (ours; the thesis does not say what happens after a dismissal): after kDismiss or
// kSwitchToRov the detector does not fire again until |Fx| has stayed below
// rearm_fraction * threshold (default 80 % = 40 N) continuously for rearm_hold_s (default 5 s).
// Only then can a new crossing of the threshold fire. So a cable that stays above 50 N after a
// dismissal raises no alert storm, but a new, separate pull does. After kDisconnect the detector
// is inactive (the force is zero) until reset() is called on reconnection.
#pragma once

#include <optional>
#include <string>

namespace hrov_tether {

struct EmergencyConfig {
  double threshold_N = 50.0;    // section 5.5.1
  double rearm_fraction = 0.8;  // hysteresis: re-arm below this fraction of the threshold...
  double rearm_hold_s = 5.0;    // ...held for this long
  void validate() const;        // throws std::invalid_argument
};

enum class OperatorResponse { kDisconnect, kSwitchToRov, kDismiss };
enum class DetectorState {
  kArmed,     // watching; the next sample with |Fx| > threshold fires
  kAlerting,  // fired, waiting for acknowledge()
  kRearming,  // dismissed / ROV: waiting for |Fx| < rearm level during rearm_hold_s
  kInactive   // cable disconnected
};
const char* toString(DetectorState s);
const char* toString(OperatorResponse r);

struct EmergencyEvent {
  double time_s = 0.0;
  double fx_body_N = 0.0;  // signed force that triggered it
};

class TensionEmergencyDetector {
 public:
  explicit TensionEmergencyDetector(const EmergencyConfig& cfg = EmergencyConfig());

  /// Feed one sample (time must not decrease). Returns the event on the sample that fires.
  std::optional<EmergencyEvent> update(double time_s, double fx_body_N);
  /// Operator answer to the pending alert. Throws std::logic_error if no alert is pending.
  void acknowledge(OperatorResponse r, double time_s);
  /// Back to kArmed (e.g. after the cable is reconnected).
  void reset();

  DetectorState state() const { return state_; }
  bool armed() const { return state_ == DetectorState::kArmed; }
  bool alerting() const { return state_ == DetectorState::kAlerting; }
  const std::optional<EmergencyEvent>& lastEvent() const { return last_; }
  const EmergencyConfig& config() const { return cfg_; }

 private:
  EmergencyConfig cfg_;
  DetectorState state_ = DetectorState::kArmed;
  double below_since_ = -1.0;  // start of the current run below the re-arm level, <0 if none
  double last_time_ = -1e300;
  std::optional<EmergencyEvent> last_;
};

}  // namespace hrov_tether
