// One-shot alarm with a re-arm rule, used for the obstacle emergency (thesis 6.3.4 / 3.2)
// and the ROV-mode proximity alert, so that neither fires again on every sonar ping.
//
// Rule: the latch starts armed. It fires when it is armed, firing is allowed by the caller,
// the closest obstacle is within trigger_range_m and at least min_interval_s have passed
// since the previous firing; firing disarms it. A disarmed latch re-arms once the scene has
// been "clear" continuously for hold_s seconds, where clear means the closest obstacle is
// farther than trigger_range_m + margin_m (no obstacle at all counts as clear). If
// rearm_when_fov_empty is set, an update with no detected obstacle at all re-arms it at once.
// Re-arm bookkeeping runs on every update, whether or not firing is allowed, so a decision
// taken in one mode carries over a mode change.
#ifndef HROV_AVOIDANCE_REARM_LATCH_H
#define HROV_AVOIDANCE_REARM_LATCH_H

namespace hrov_avoidance {

struct RearmRule {
  double margin_m = 2.0;              // hysteresis beyond the trigger range [m]
  double hold_s = 5.0;                // how long the scene must stay clear [s]
  bool rearm_when_fov_empty = false;  // an empty detection list re-arms immediately
  double min_interval_s = 0.0;        // minimum time between two firings [s]
  // Throws std::invalid_argument naming the offending field (prefix names the owner).
  void validate(const char* prefix) const;
};

class RearmLatch {
 public:
  RearmLatch(double trigger_range_m, const RearmRule& rule);

  // closest_m: distance to the closest detected obstacle (+inf when none); any_obstacle:
  // whether anything is detected; may_fire: whether the caller's mode allows this alarm.
  // Returns true exactly when the alarm fires on this update.
  bool update(double closest_m, bool any_obstacle, double time_s, bool may_fire);

  // Disarms without firing (e.g. the operator already knows about the obstacle).
  void disarm(double time_s);
  void reset();  // armed, no history

  bool armed() const { return armed_; }
  double triggerRangeM() const { return range_; }
  // Time of the last firing (NaN if never fired).
  double lastFireTime() const { return last_fire_; }

 private:
  double range_;
  RearmRule rule_;
  bool armed_ = true;
  bool clear_running_ = false;
  double clear_since_ = 0.0;
  double last_fire_;
};

}  // namespace hrov_avoidance

#endif  // HROV_AVOIDANCE_REARM_LATCH_H
