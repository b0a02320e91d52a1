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
//
// Emergency corridor (our reading of 6.3.4, params emergency_corridor /
// emergency_corridor_half_width_m). The thesis invokes the emergency "when an obstacle is
// detected within a 10-meter range, as this distance is considered a critical danger zone",
// arising "when dynamic obstacles emerge in the vehicle's forward path or when the vehicle tries
// to navigate through narrow passages". Read literally (any obstacle within 10 m at any bearing)
// a 15 m gap between two hulls, which puts the vehicle 7.5 m from each, always stops it, although
// the avoidance is steering clear of both. We read the danger zone as a threat to the vehicle:
// an obstacle within emergency_range_m counts for the emergency (step 2b)
//   - always unless the reactive method (or the emergency) acted within the last
//     emergency_reactive_memory_s (30 s): the obstacle emerged inside the danger zone and
//     nothing has been steering clear of it (the thesis's dynamic ship, Fig. 7.24, which appears
//     at 9.4 m at the edge of the field of view in dynamic_obstacle_emergency);
//   - while the reactive method (< 20 m) is steering clear (it acted within that memory), only
//     when it reaches into the corridor ahead: its lateral extent d * sin(bearing) over its
//     bearing interval (clamped to +-90 deg) overlaps [-w, w], w =
//     emergency_corridor_half_width_m. An obstacle abeam within 10 m is then left to the
//     reactive method. The memory spans the gradual manoeuvre after a near obstacle (hold <=
//     20 s, then the first 10 deg of the turn back, when the hull just passed shows again at the
//     edge of the field of view: measured in campaign world 0, seed 1, 0.5 s after the reactive
//     method acted); a mode or avoidance-flag change clears it.
// As with the literal reading only what the sonar sees counts; the corridor
// lies inside the 60 deg field of view from w / tan(30 deg) = 4.3 m ahead on (w = 2.5 m). A
// passage narrower than about 2 w (an obstacle reaching into the corridor within 10 m) still
// fires, as does any obstacle moving into the path within 10 m. The re-arm rule uses the same
// distance. The ROV-mode proximity alert and the method selection (steps 2c-2d) keep the
// closest obstacle at any bearing.
//
// Turn latch (our addition, param near_turn_latch, applied after the decision): (6.19) takes the
// sign of the reactive turn from the side of the closest obstacle's centroid, (6.17)/(6.20) from
// the side of the target; with a wide hull or the target dead ahead both flip from ping to ping
// and disagree, and the vehicle weaves without turning away (measured in avoid_waypoint:
// straight into the 10 m emergency). The latch keeps the first non-zero turn direction of the
// reactive / unbounded methods while the encounter lasts (while BK / reactive / unbounded run;
// any other method, an inactive output or a heading hold releases it); the magnitude stays the
// thesis's law. BK's own section choice (6.15) is never changed.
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
  // Optional bearing interval of the detection (e.g. its bounding box), FRD, min <= max; NaN:
  // bearing_rad -+ extent_rad / 2. Used by the emergency corridor test only.
  double bearing_min_rad = std::numeric_limits<double>::quiet_NaN();
  double bearing_max_rad = std::numeric_limits<double>::quiet_NaN();
};

// Emergency corridor test (our reading of 6.3.4, see above; used while the reactive method is
// steering clear): does the obstacle's lateral
// extent ahead, distance * sin(bearing) over its bearing interval clamped to [-90, 90] deg,
// overlap [-half_width_m, half_width_m]? An obstacle
// entirely behind the beam does not. Throws std::invalid_argument for a negative or
// non-finite half width.
bool inEmergencyCorridor(const Obstacle& o, double half_width_m);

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
  bool unbounded = false;        // all sections blocked
  bool reactive_zone = false;    // unbounded rule (6.20) (true) vs (6.17) (false)
  bool gradual_holding = false;  // gradual manoeuvre in its hold phase (or vetoed)
  bool vetoed = false;           // gradual turn vetoed by the occupancy query
  double alpha = std::numeric_limits<double>::quiet_NaN();  // BK alpha cut when BK ran
  std::vector<int> safety;                                  // Table 6.1 levels when BK ran
  std::vector<int> remoteness;                              // Table 6.2 levels when BK ran
  bool emergency_request = false;  // the emergency fired on this update: stop and ask
  bool emergency_pending = false;  // waiting for the operator's answer
  bool proximity_alert = false;    // the proximity alert fired on this update
  // Distance of the closest obstacle that counts for the emergency (those in the corridor while
  // the reactive method is steering clear, any otherwise or with emergency_corridor false);
  // +inf if none.
  double emergency_distance_m = std::numeric_limits<double>::infinity();
  int turn_direction = 0;       // turn latch: latched direction (+1 starboard, -1 port, 0 none)
  bool turn_corrected = false;  // turn latch: the law's sign was overridden on this update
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
  // Turn latch state (+1 starboard, -1 port, 0 released).
  int latchedTurnDirection() const { return turn_dir_; }

  // Forget all state (encounter, gradual manoeuvre, latches, clock).
  void reset();

  const AvoidanceParams& params() const { return params_; }
  const SectionGeometry& geometry() const { return geometry_; }

 private:
  struct Encounter {
    bool active = false;  // an obstacle was within the decision range since last clear
    bool near = false;    // the reactive method / emergency acted during it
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

  AvoidanceOutput decide(const std::vector<Obstacle>& obstacles, const Target& target,
                         double nav_yaw_rad, double time_s);
  void applyTurnLatch(AvoidanceOutput& out);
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
  int turn_dir_ = 0;              // turn latch
  bool have_reactive_ = false;    // emergency corridor: the reactive method (or the emergency)
  double last_reactive_s_ = 0.0;  //   acted, last at this time
};

}  // namespace hrov_avoidance

#endif  // HROV_AVOIDANCE_AVOIDER_H
