// Stateful obstacle avoidance combining the BK-fuzzy method, the reactive potential field,
// the unbounded-obstacle rules, the gradual manoeuvre and the emergency/proximity latches
// (thesis section 6.3, flowchart Fig. 6.7). ROS-free: time is a double (simulation seconds)
// passed in by the caller.
//
// Decision per update (our reading of Fig. 6.7; the figure itself is not in the text):
//   0. closest = min distance of the detected obstacles (+inf if none).
//   1. Avoidance off, or a ROV (remote) mode: no avoidance (method none). If closest <=
//      proximity_alert_range_m the proximity alert fires (once, re-armed per rearm_latch.h).
//      [Section 3.2; the emergency is "exclusively when obstacle avoidance is activated and
//      the vehicle is operating in autonomous modes" (6.3.4). In an autonomous mode with
//      avoidance off we raise the proximity alert rather than stopping the vehicle.]
//   2. Autonomous + avoidance on:
//      a. an emergency is pending (fired, operator not yet answered): method emergency,
//         surge 0, yaw rate 0 (the vehicle stays stopped until acceptEmergency/decline).
//      b. closest <= emergency_range_m and the emergency latch is armed: the emergency
//         fires (emergency_request = true on this update), method emergency, stop.
//      c. closest <= reactive_range_m: reactive; all sections blocked -> unbounded (6.20),
//         else potential field of the closest obstacle (6.18)-(6.19). After a declined
//         emergency an obstacle within 10 m is handled here too.
//      d. closest <= bk_decision_range_m: BK; all sections blocked -> unbounded (6.17),
//         else the BK relation (6.7)-(6.14) picks a section, yaw rate from (6.15); target
//         outside the field of view handled with (6.16).
//      e. no obstacle within bk_decision_range_m ("the obstacle left the image"): if an
//         avoidance encounter was in progress the gradual manoeuvre starts (6.21): if the
//         reactive method (or the emergency) acted during the encounter, hold the heading
//         for gradual_hold_s_per_m * d seconds (d = closest distance when an obstacle was
//         last seen within the decision range), then turn toward the target at 1 deg/s;
//         after a BK-only encounter turn at 2 deg/s at once. The turn is vetoed (heading
//         held) while the occupancy query reports an occupied cell in the turning sector.
//         The manoeuvre ends when the target is within gradual_align_tolerance_deg of the
//         bow (or crosses it); then method none.
//      f. otherwise: method none.
// Surge reference: avoidance_surge_m_s while active, 0 in an emergency.
#ifndef HROV_AVOIDANCE_AVOIDER_H
#define HROV_AVOIDANCE_AVOIDER_H

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "hrov_avoidance/bk_fuzzy.h"
#include "hrov_avoidance/params.h"
#include "hrov_avoidance/rearm_latch.h"
#include "hrov_avoidance/sections.h"

namespace hrov_avoidance {

// A detected obstacle, relative to the vehicle (FRD: bearing from the bow, + to starboard).
struct Obstacle {
  double bearing_rad = 0.0;  // bearing of the centroid
  double distance_m = 0.0;   // range of the centroid (6.5)
  double extent_rad = 0.0;   // optional angular width (0: a point at the centroid)
  // Optional explicit set of covered sections (1-based); when non-empty it overrides
  // extent_rad for Table 6.1.
  std::vector<int> sections;
};

struct Target {
  double bearing_rad = 0.0;  // bearing of the target (waypoint / virtual target) from the bow
  // Whether the target is within the field of view; -1 = derive from the bearing
  // (|bearing| <= fov/2), 0 = outside, 1 = inside (the caller may know better).
  int in_fov = -1;
};

enum class Method { kNone, kBkFuzzy, kReactive, kUnbounded, kGradual, kEmergency };
// "none", "bk_fuzzy", "reactive", "unbounded", "gradual", "emergency".
const char* methodName(Method m);

struct AvoidanceOutput {
  bool active = false;  // avoidance references override the mission's
  Method method = Method::kNone;
  int section = 0;                // chosen section (BK), 1-based; 0 otherwise
  double yaw_rate_ref_rad_s = 0;  // yaw-rate reference (FRD, + to starboard)
  bool has_yaw_ref = false;       // true during the gradual hold: hold this heading
  double yaw_ref_rad = 0;         // NED heading to hold (valid when has_yaw_ref)
  double surge_ref_m_s = 0;
  double closest_distance_m = std::numeric_limits<double>::infinity();
  bool unbounded = false;         // all sections blocked
  bool reactive_zone = false;     // unbounded rule (6.20) (true) vs (6.17) (false)
  bool gradual_holding = false;   // gradual manoeuvre in its hold phase (or vetoed)
  bool vetoed = false;            // gradual turn vetoed by the occupancy query
  double alpha = std::numeric_limits<double>::quiet_NaN();  // BK alpha cut when BK ran
  std::vector<int> safety;        // Table 6.1 levels when BK ran
  std::vector<int> remoteness;    // Table 6.2 levels when BK ran
  bool emergency_request = false;  // the emergency fired on this update: stop and ask
  bool emergency_pending = false;  // waiting for the operator's answer
  bool proximity_alert = false;    // the proximity alert fired on this update
};

// "Is there an occupied cell within range_m in the bearing sector [bearing_min, bearing_max]
// (radians, relative to the bow, FRD, bearing_min <= bearing_max)?" (e.g. an OctoMap query).
using OccupancyQuery =
    std::function<bool(double range_m, double bearing_min_rad, double bearing_max_rad)>;

class Avoider {
 public:
  // Validates the parameters (std::invalid_argument on a bad one).
  explicit Avoider(const AvoidanceParams& params = AvoidanceParams());

  // One decision step. nav_yaw_rad: NED heading (used for the hold reference). time_s must
  // not decrease between calls (std::invalid_argument otherwise; call reset() after a clock
  // jump). Obstacles are validated (finite, distance >= 0, extent >= 0, sections in range).
  AvoidanceOutput update(const std::vector<Obstacle>& obstacles, const Target& target,
                         double nav_yaw_rad, double time_s);

  // Operator flag (Table A.2 "obstacle avoidance flag"). Switching clears the encounter
  // and gradual state.
  void setAvoidanceEnabled(bool enabled);
  // true in AUV-UNT / AUV-T, false in ROV-UNT / ROV-T. Leaving the autonomous modes while
  // an emergency is pending counts as accepting it.
  void setAutonomous(bool autonomous);
  bool avoidanceEnabled() const { return enabled_; }
  bool autonomous() const { return autonomous_; }

  // The operator's answer to the emergency mode-switch request (Table A.2 "obstacle emergency
  // response"). Accept: the vehicle goes to ROV mode (caller also calls setAutonomous(false));
  // the proximity alert is disarmed since the operator already knows. Decline: the task
  // resumes; the emergency stays disarmed until its re-arm rule re-arms it. Both are no-ops
  // when no emergency is pending.
  void acceptEmergency(double time_s);
  void declineEmergency(double time_s);
  bool emergencyPending() const { return emergency_pending_; }
  bool emergencyArmed() const { return emergency_latch_.armed(); }
  bool proximityArmed() const { return proximity_latch_.armed(); }

  void setOccupancyQuery(OccupancyQuery query) { occupancy_ = std::move(query); }

  // Forget all state (encounter, gradual manoeuvre, latches, clock).
  void reset();

  const AvoidanceParams& params() const { return params_; }
  const SectionGeometry& geometry() const { return geometry_; }

 private:
  struct Encounter {
    bool active = false;     // an obstacle was within the decision range since last clear
    bool near = false;       // the reactive method / emergency acted during it
    double last_distance_m = 0.0;
  };
  struct Gradual {
    bool active = false;
    bool near = false;
    double start_s = 0.0;
    double hold_s = 0.0;
    double hold_yaw_rad = 0.0;
    int last_dir = 0;
  };

  void clearManoeuvre();
  std::vector<bool> blockedSections(const std::vector<Obstacle>& obstacles) const;
  void runBk(const std::vector<bool>& blocked, double target_bearing, bool target_in_fov,
             AvoidanceOutput& out) const;
  void runGradual(double target_bearing, double time_s, AvoidanceOutput& out);

  AvoidanceParams params_;
  SectionGeometry geometry_;
  RearmLatch emergency_latch_;
  RearmLatch proximity_latch_;
  OccupancyQuery occupancy_;
  bool enabled_ = true;
  bool autonomous_ = true;
  bool emergency_pending_ = false;
  bool have_time_ = false;
  double last_time_s_ = 0.0;
  Encounter encounter_;
  Gradual gradual_;
};

}  // namespace hrov_avoidance

#endif  // HROV_AVOIDANCE_AVOIDER_H
