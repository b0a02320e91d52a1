#include "hrov_fsm/reference_selection.h"

#include <cmath>
#include <cstdio>

#include "hrov_common/angles.h"

namespace hrov_fsm {

const char* sourceName(Source s) {
  switch (s) {
    case Source::kMission: return "mission";
    case Source::kJoystick: return "joystick";
    case Source::kAvoidance: return "avoidance";
    case Source::kStop: return "stop";
    case Source::kNone:
    default: return "none";
  }
}

bool ReferenceSelector::submit(Source s, const RefSet& r, std::string* why) {
  std::string err;
  auto check = [&](const Dof& d, const char* name, double lo, double hi) {
    if (!err.empty() || !d.valid) return;
    if (!std::isfinite(d.value)) err = std::string(name) + " is not finite";
    else if (d.value < lo || d.value > hi)
      err = std::string(name) + " = " + std::to_string(d.value) + " outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  };
  check(r.surge, "surge", -lim_.max_surge, lim_.max_surge);
  check(r.sway, "sway", -lim_.max_sway, lim_.max_sway);
  check(r.heave, "heave", -lim_.max_heave, lim_.max_heave);
  check(r.depth, "depth", 0.0, lim_.max_depth);
  check(r.yaw, "yaw", -2 * hrov::kPi, 2 * hrov::kPi);
  check(r.yaw_rate, "yaw_rate", -lim_.max_yaw_rate, lim_.max_yaw_rate);
  if (err.empty() && !std::isfinite(r.stamp)) err = "stamp is not finite";
  if (!err.empty()) return reject(s, err, why);
  RefSet c = r;
  if (c.yaw.valid) c.yaw.value = hrov::wrapPi(c.yaw.value);
  switch (s) {
    case Source::kMission: mission_ = c; break;
    case Source::kJoystick: joystick_ = c; break;
    case Source::kAvoidance: avoidance_ = c; break;
    default:
      ++rejected_;
      last_rejection_ = std::string("references from source '") + sourceName(s) + "' are not accepted";
      if (why) *why = last_rejection_;
      return false;
  }
  return true;
}

bool ReferenceSelector::reject(Source s, const std::string& err, std::string* why) {
  ++rejected_;
  last_rejection_ = std::string(sourceName(s)) + ": " + err;
  if (why) *why = last_rejection_;
  return false;
}

bool ReferenceSelector::submitAt(double now, Source s, const RefSet& r, std::string* why) {
  if (r.any() && std::isfinite(now) && std::isfinite(r.stamp) && r.stamp > now + lim_.max_future_s) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "stamp %.3f s is %.3f s in the future (now %.3f s, max_future_stamp_s %.3f s)",
                  r.stamp, r.stamp - now, now, lim_.max_future_s);
    return reject(s, buf, why);
  }
  return submit(s, r, why);
}

void ReferenceSelector::setMode(Mode m, bool stopped) {
  mode_ = m;
  stopped_ = stopped;
}

Selected ReferenceSelector::select(double now, double depth, double yaw) {
  Selected out;
  if (!stopped_) {
    if (isAutonomous(mode_)) {
      if (fresh(avoidance_, now)) {
        out.source = Source::kAvoidance;
        out.refs = fresh(mission_, now) ? mission_ : RefSet();
        const RefSet& a = avoidance_;
        // Avoidance DOFs take precedence; a yaw-rate command replaces the mission's heading.
        if (a.surge.valid) out.refs.surge = a.surge;
        if (a.sway.valid) out.refs.sway = a.sway;
        if (a.heave.valid) out.refs.heave = a.heave;
        if (a.depth.valid) out.refs.depth = a.depth;
        if (a.yaw_rate.valid) {
          out.refs.yaw_rate = a.yaw_rate;
          out.refs.yaw.valid = false;
        }
        if (a.yaw.valid) {
          out.refs.yaw = a.yaw;
          out.refs.yaw_rate.valid = false;
        }
        out.refs.stamp = a.stamp;
      } else if (fresh(mission_, now)) {
        out.source = Source::kMission;
        out.refs = mission_;
      }
    } else if (fresh(joystick_, now)) {
      out.source = Source::kJoystick;
      out.refs = joystick_;
    }
  }
  if (out.source == Source::kStop) {
    if (last_ != Source::kStop) {  // entering the hold: keep depth and heading of now
      hold_depth_ = depth;
      hold_yaw_ = yaw;
    }
    out.refs = RefSet();
    out.refs.surge = {0.0, true};
    out.refs.sway = {0.0, true};
    out.refs.depth = {hold_depth_, std::isfinite(hold_depth_)};
    out.refs.yaw = {hold_yaw_, std::isfinite(hold_yaw_)};
    out.refs.stamp = now;
  }
  last_ = out.source;
  return out;
}

}  // namespace hrov_fsm
