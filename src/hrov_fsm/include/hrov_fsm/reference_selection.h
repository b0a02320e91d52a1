// References selection of thesis Fig. 7.1 (section 7.1.1): decides which source's references
// reach the inner loops.
//   - a pending stopping alert -> STOP (hold: zero speeds, heading and depth held);
//   - autonomous modes: AVOIDANCE while it is active (its valid DOFs override the mission's),
//     else MISSION, else STOP;
//   - ROV modes: JOYSTICK while fresh, else STOP (the joystick drives only in ROV modes);
//   - a source is fresh while its last accepted references are younger than timeout_s;
//   - NaN, inf or out-of-range references are rejected whole and reported, never passed on;
//     the source's previous accepted references then age out normally;
//   - so are references stamped more than max_future_s ahead of their arrival (submitAt; e.g.
//     a wall-clock stamp under simulated time): they would not be selected for that long, in
//     practice never. A stamp less far ahead is stored as before and becomes fresh when the
//     clock is within timeout_s of it (processes on simulated time at rtf 0 differ by about a
//     second: measured 1.05 s ahead, 1.9 s behind in manual_mode_switch); a stale one
//     replaces the previous set and ages out (STOP), as before.
//
// Per DOF (issue 21, co-control; thesis section 8.1 future work). The four DOF groups are
// surge, sway, vertical (heave or depth) and yaw (heading or yaw rate); each is selected on
// its own and Selected::dof_source reports where each came from:
//   - an invalid value (NaN, inf, out of range) rejects that DOF only: the set's other DOFs
//     are stored, the rejected one keeps its previous value and stamp and ages out alone
//     (submit() still returns false and counts the rejection). A DOF whose stored value is
//     stale while its source is still fresh is held (below), not dropped;
//   - co-control (an AUV mode with a DOF mask, mode_machine.h): the DOF in the mask follow the
//     joystick while it is fresh and gives them, else they are held; the others follow the
//     autonomous composite (avoidance over mission, as in AUV), else they are held. So a
//     stale joystick holds only the operator's DOF; a missing mission holds only the others;
//   - avoidance never takes an operator's DOF: when active avoidance also commands a DOF in
//     the mask, the DOF stays the operator's and Selected::avoidance_conflict names it, so the
//     ROS layer raises an alert (the operator decides; as in ROV mode, where the thesis gives
//     the operator a proximity alert, section 3.2). Its other DOFs take precedence over the
//     mission's, as in AUV;
//   - the hold of a DOF: surge and sway 0 m/s, or in co-control station keeping on the
//     position of when the hold began (a proportional law on the NED position error turned
//     into body speeds, saturated at hold_max_speed; the issue's "autonomy keeps station on a
//     position from DVL/USBL"); depth and heading as they were when the hold began. A full
//     STOP (alert, no source in AUV/ROV) holds every DOF with zero speeds, as before.
//
// Surfacing (issue 19: an alert answered "surface", mode_machine.h). It overrides every source:
// zero surge and sway, the heading of when it began, and a depth reference going from the depth
// of when it began to 0 at surface_rate (m/s; a ramp, so the depth loop never sees a step), the
// vertical DOF's source reported as kSurface. It lasts until setSurfacing(false).
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include "hrov_fsm/mode_machine.h"

namespace hrov_fsm {

enum class Source : uint8_t {
  kNone = 0,
  kMission = 1,
  kJoystick = 2,
  kAvoidance = 3,
  kStop = 4,
  kSurface = 5
};
const char* sourceName(Source s);

struct Dof {
  double value = 0.0;
  bool valid = false;
  double stamp = -1e9;  // stored DOFs: when accepted (set by submit())
};

struct RefSet {
  Dof surge, sway, heave, depth, yaw, yaw_rate;
  double stamp = -1e9;  // when the source produced it
  bool any() const {
    return surge.valid || sway.valid || heave.valid || depth.valid || yaw.valid || yaw_rate.valid;
  }
};

struct RefLimits {
  double max_surge = 1.5, max_sway = 1.5, max_heave = 1.0;  // m/s
  double max_depth = 100.0;                                 // m
  double max_yaw_rate = 1.0;                                // rad/s
  double timeout_s = 1.0;
  double max_future_s = 5.0;    // s; >= timeout_s
  double hold_gain = 0.3;       // 1/s, co-control station keeping: speed per metre of error
  double hold_max_speed = 0.3;  // m/s, its saturation
  double surface_rate = 0.25;   // m/s, ascent rate of the depth reference when surfacing
};

// Navigation state used by the holds (NED, rad); NaN position: no station keeping (0 m/s).
struct NavSample {
  double north = std::numeric_limits<double>::quiet_NaN();
  double east = std::numeric_limits<double>::quiet_NaN();
  double depth = 0, yaw = 0;
};

struct Selected {
  Source source = Source::kStop;  // overall: the autonomous DOFs' source in co-control
  RefSet refs;
  std::array<Source, kDofCount> dof_source{};  // per DOF group (DofBit order); kNone: loop off
  uint8_t mask = 0;                            // the operator's DOF
  uint8_t avoidance_conflict = 0;              // operator's DOF that active avoidance also commands
};

class ReferenceSelector {
 public:
  explicit ReferenceSelector(const RefLimits& lim = RefLimits()) : lim_(lim) {}
  // Returns false (and fills why) when the set is rejected.
  bool submit(Source s, const RefSet& r, std::string* why = nullptr);
  // submit() for a set arriving at time now: also rejects (and counts) a stamp more than
  // max_future_s ahead of now.
  bool submitAt(double now, Source s, const RefSet& r, std::string* why = nullptr);
  // dof_mask: the operator's DOF (co-control); ignored outside the AUV modes.
  void setMode(Mode m, bool stopped, uint8_t dof_mask = 0);
  // Surfacing on or off (the mode machine's answer "surface"); the ramp starts at the next
  // select() from the navigation depth then.
  void setSurfacing(bool on);
  bool surfacing() const { return surfacing_; }
  // The depth reference of the ramp at the last select() while surfacing (NaN before).
  double surfaceDepthRef() const { return surface_ref_; }
  // now: current time; nav: the navigation state, held when a DOF's hold starts.
  Selected select(double now, const NavSample& nav);
  Selected select(double now, double depth, double yaw) {
    NavSample n;
    n.depth = depth;
    n.yaw = yaw;
    return select(now, n);
  }
  unsigned rejected() const { return rejected_; }
  const std::string& lastRejection() const { return last_rejection_; }

 private:
  bool reject(Source s, const std::string& err, std::string* why, bool prefix = true);
  bool usable(const Dof& d, double now) const {
    return d.valid && now - d.stamp <= lim_.timeout_s && d.stamp <= now + lim_.timeout_s;
  }
  // The set's usable DOFs (stale ones invalid); *stale gets the groups valid but stale.
  RefSet usableSet(const RefSet& r, double now, uint8_t* stale = nullptr) const;
  void hold(int g, const NavSample& nav, bool station, RefSet& out);
  RefLimits lim_;
  RefSet mission_, joystick_, avoidance_;
  Mode mode_ = Mode::kAuvT;
  bool stopped_ = false;
  uint8_t mask_ = 0;
  std::array<Source, kDofCount> last_{};
  double hold_depth_ = 0, hold_yaw_ = 0, hold_north_ = 0, hold_east_ = 0;
  bool surfacing_ = false, surface_started_ = false;
  double surface_from_ = 0, surface_t0_ = 0;
  double surface_ref_ = std::numeric_limits<double>::quiet_NaN();
  unsigned rejected_ = 0;
  std::string last_rejection_;
};

}  // namespace hrov_fsm
