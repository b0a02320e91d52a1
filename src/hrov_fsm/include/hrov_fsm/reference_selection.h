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
#pragma once
#include <cstdint>
#include <string>

#include "hrov_fsm/mode_machine.h"

namespace hrov_fsm {

enum class Source : uint8_t { kNone = 0, kMission = 1, kJoystick = 2, kAvoidance = 3, kStop = 4 };
const char* sourceName(Source s);

struct Dof {
  double value = 0.0;
  bool valid = false;
};

struct RefSet {
  Dof surge, sway, heave, depth, yaw, yaw_rate;
  double stamp = -1e9;  // when the source produced it
  bool any() const { return surge.valid || sway.valid || heave.valid || depth.valid || yaw.valid || yaw_rate.valid; }
};

struct RefLimits {
  double max_surge = 1.5, max_sway = 1.5, max_heave = 1.0;  // m/s
  double max_depth = 100.0;                                 // m
  double max_yaw_rate = 1.0;                                // rad/s
  double timeout_s = 1.0;
  double max_future_s = 5.0;  // s; >= timeout_s
};

struct Selected {
  Source source = Source::kStop;
  RefSet refs;
};

class ReferenceSelector {
 public:
  explicit ReferenceSelector(const RefLimits& lim = RefLimits()) : lim_(lim) {}
  // Returns false (and fills why) when the set is rejected.
  bool submit(Source s, const RefSet& r, std::string* why = nullptr);
  // submit() for a set arriving at time now: also rejects (and counts) a stamp more than
  // max_future_s ahead of now.
  bool submitAt(double now, Source s, const RefSet& r, std::string* why = nullptr);
  void setMode(Mode m, bool stopped);
  // now: current time; depth/yaw: the navigation state, held when the STOP source starts.
  Selected select(double now, double depth, double yaw);
  unsigned rejected() const { return rejected_; }
  const std::string& lastRejection() const { return last_rejection_; }

 private:
  bool reject(Source s, const std::string& err, std::string* why);
  bool fresh(const RefSet& r, double now) const { return r.any() && now - r.stamp <= lim_.timeout_s && r.stamp <= now + lim_.timeout_s; }
  RefLimits lim_;
  RefSet mission_, joystick_, avoidance_;
  Mode mode_ = Mode::kAuvT;
  bool stopped_ = false;
  Source last_ = Source::kNone;
  double hold_depth_ = 0, hold_yaw_ = 0;
  unsigned rejected_ = 0;
  std::string last_rejection_;
};

}  // namespace hrov_fsm
