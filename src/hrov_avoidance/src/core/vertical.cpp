// Vertical obstacle avoidance (vertical.h; issue 21, thesis section 8.1).
#include "hrov_avoidance/vertical.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hrov_avoidance/avoider.h"
#include "hrov_common/angles.h"

namespace hrov_avoidance {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kQuietS = 5.0;  // an encounter ends after this long without an obstacle in range
constexpr double kEdgeMarginRad = 2.0 * hrov::kDegToRad;  // "reaches the edge of the fan"

[[noreturn]] void bad(const char* key, double v, const char* need) {
  std::ostringstream os;
  os << "avoidance parameter vertical." << key << " = " << v << ": " << need;
  throw std::invalid_argument(os.str());
}
void positive(const char* key, double v) {
  if (!std::isfinite(v) || v <= 0.0) bad(key, v, "must be a finite number > 0");
}
void nonNegative(const char* key, double v) {
  if (!std::isfinite(v) || v < 0.0) bad(key, v, "must be a finite number >= 0");
}
}  // namespace

void VerticalParams::validate() const {
  positive("aperture_deg", aperture_deg);
  if (aperture_deg >= 90.0) bad("aperture_deg", aperture_deg, "must be < 90");
  positive("corridor_half_width_m", corridor_half_width_m);
  positive("lookahead_m", lookahead_m);
  nonNegative("keel_margin_m", keel_margin_m);
  nonNegative("seabed_margin_m", seabed_margin_m);
  nonNegative("min_depth_m", min_depth_m);
  positive("max_depth_m", max_depth_m);
  if (max_depth_m > 100.0)
    bad("max_depth_m", max_depth_m, "must be <= 100 (the depth rating, hrov::kDepthRatingM)");
  if (!(min_depth_m < max_depth_m)) bad("min_depth_m", min_depth_m, "must be < max_depth_m");
  positive("step_m", step_m);
  positive("depth_tolerance_m", depth_tolerance_m);
  nonNegative("clear_confirm_s", clear_confirm_s);
  nonNegative("vertical_cost_per_m", vertical_cost_per_m);
  nonNegative("around_unknown_penalty_m", around_unknown_penalty_m);
  nonNegative("pass_beyond_m", pass_beyond_m);
  nonNegative("pass_surge_m_s", pass_surge_m_s);
  if (pass_surge_m_s > 1.5)
    bad("pass_surge_m_s", pass_surge_m_s, "must be <= 1.5 (hrov::kVehicleMaxSpeedMS)");
  positive("layer_half_height_m", layer_half_height_m);
  positive("standoff_m", standoff_m);
}

const char* verticalDecisionName(VerticalDecision d) {
  switch (d) {
    case VerticalDecision::kNone:
      return "none";
    case VerticalDecision::kAround:
      return "around";
    case VerticalDecision::kUnder:
      return "under";
    case VerticalDecision::kOver:
      return "over";
  }
  return "unknown";
}

const char* verticalPhaseName(VerticalPhase p) {
  switch (p) {
    case VerticalPhase::kIdle:
      return "idle";
    case VerticalPhase::kHeave:
      return "heave";
    case VerticalPhase::kPass:
      return "pass";
  }
  return "unknown";
}

std::string verticalReportJson(const VerticalOutput& out, double time_s) {
  std::ostringstream os;
  os.precision(6);
  auto num = [&os](const char* key, double v) {
    os << ",\"" << key << "\":";
    if (std::isfinite(v))
      os << v;
    else
      os << "null";
  };
  os << "{\"t\":";
  os << (std::isfinite(time_s) ? time_s : 0.0);
  os << ",\"decision\":\"" << verticalDecisionName(out.decision) << "\",\"phase\":\""
     << verticalPhaseName(out.phase) << "\",\"active\":" << (out.active ? "true" : "false")
     << ",\"decided\":" << (out.decided ? "true" : "false");
  num("cost_around", out.cost_around);
  num("cost_under", out.cost_under);
  num("cost_over", out.cost_over);
  num("range_m", out.range_m);
  num("depth_ref_m", out.active ? out.depth_ref_m : std::numeric_limits<double>::quiet_NaN());
  num("clearance_m", out.clearance_m);
  os << ",\"note\":\"";
  for (const char c : out.note) {
    if (c == '"' || c == '\\')
      os << '\\' << c;
    else if (static_cast<unsigned char>(c) < 0x20)
      os << ' ';
    else
      os << c;
  }
  os << "\"}";
  return os.str();
}

VerticalAvoider::VerticalAvoider(const VerticalParams& p) : p_(p) { p_.validate(); }

void VerticalAvoider::reset() {
  decision_ = VerticalDecision::kNone;
  phase_ = VerticalPhase::kIdle;
  under_failed_ = over_failed_ = false;
  clear_since_ = quiet_since_ = -1.0;
  clearance_ = std::numeric_limits<double>::quiet_NaN();
}

// Closest current detection whose bearing interval reaches into the corridor ahead.
double VerticalAvoider::aheadDistance(const VerticalInput& in) const {
  double best = kInf;
  if (!in.obstacles) return best;
  for (const Obstacle& o : *in.obstacles)
    if (o.distance_m <= p_.lookahead_m && o.distance_m < best &&
        inEmergencyCorridor(o, p_.corridor_half_width_m))
      best = o.distance_m;
  return best;
}

void VerticalAvoider::costs(const VerticalInput& in, double r, VerticalOutput& out) const {
  const double half = 0.5 * p_.aperture_deg * hrov::kDegToRad;
  const double edge = 0.5 * in.fov_rad - kEdgeMarginRad;
  // Around: lateral extent of the remembered obstacle on each side (vehicle frame, y to
  // starboard) from the OctoMap layer at the vehicle's depth and the current detections.
  double port = 0.0, stbd = 0.0;
  bool port_edge = false, stbd_edge = false;
  const double c = std::cos(in.yaw), s = std::sin(in.yaw);
  if (in.voxels)
    for (const Eigen::Vector3d& v : *in.voxels) {
      if (std::fabs(v.z() - in.depth) > p_.layer_half_height_m) continue;
      const double dn = v.x() - in.north, de = v.y() - in.east;
      const double x = c * dn + s * de, y = -s * dn + c * de;
      if (x <= 0.0 || x > p_.lookahead_m) continue;
      port = std::max(port, -y);
      stbd = std::max(stbd, y);
      const double b = std::atan2(y, x);
      port_edge = port_edge || b <= -edge;
      stbd_edge = stbd_edge || b >= edge;
    }
  if (in.obstacles)
    for (const Obstacle& o : *in.obstacles) {
      if (o.distance_m > p_.lookahead_m) continue;
      const bool bounds = std::isfinite(o.bearing_min_rad) && std::isfinite(o.bearing_max_rad);
      const double lo = bounds ? o.bearing_min_rad : o.bearing_rad - 0.5 * o.extent_rad;
      const double hi = bounds ? o.bearing_max_rad : o.bearing_rad + 0.5 * o.extent_rad;
      port = std::max(port, -o.distance_m * std::sin(std::max(lo, -0.5 * hrov::kPi)));
      stbd = std::max(stbd, o.distance_m * std::sin(std::min(hi, 0.5 * hrov::kPi)));
      port_edge = port_edge || lo <= -edge;
      stbd_edge = stbd_edge || hi >= edge;
    }
  const double w = p_.corridor_half_width_m;
  auto detour = [&](double y, bool unseen) {
    return 2.0 * (std::hypot(r, y + w) - r) + (unseen ? p_.around_unknown_penalty_m : 0.0);
  };
  out.cost_around = std::min(detour(port, port_edge), detour(stbd, stbd_edge));
  // Under / over: the least depth change the fan's aperture allows, within the limits.
  const double dz = r * std::tan(half) + p_.keel_margin_m;
  double deepest = p_.max_depth_m;
  if (std::isfinite(in.altitude))
    deepest = std::min(deepest, in.depth + in.altitude - p_.seabed_margin_m);
  out.cost_under =
      (!under_failed_ && in.depth + dz <= deepest) ? p_.vertical_cost_per_m * 2.0 * dz : kInf;
  out.cost_over =
      (!over_failed_ && in.depth - dz >= p_.min_depth_m) ? p_.vertical_cost_per_m * 2.0 * dz : kInf;
}

VerticalOutput VerticalAvoider::update(const VerticalInput& in) {
  VerticalOutput out;
  if (!p_.enabled) return out;
  if (!std::isfinite(in.north) || !std::isfinite(in.east) || !std::isfinite(in.depth) ||
      !std::isfinite(in.yaw) || !std::isfinite(in.target_bearing_rad) || !std::isfinite(in.time_s))
    throw std::invalid_argument(
        "VerticalAvoider::update: pose, target bearing and time must be finite");
  out.ahead_m = aheadDistance(in);
  // End of the encounter: no obstacle within the decision range for kQuietS (idle only).
  if (in.encounter) {
    quiet_since_ = -1.0;
  } else if (quiet_since_ < 0.0) {
    quiet_since_ = in.time_s;
  }
  if (phase_ == VerticalPhase::kIdle && decision_ != VerticalDecision::kNone &&
      quiet_since_ >= 0.0 && in.time_s - quiet_since_ >= kQuietS) {
    decision_ = VerticalDecision::kNone;
    under_failed_ = over_failed_ = false;
  }
  double deepest = p_.max_depth_m;
  if (std::isfinite(in.altitude))
    deepest = std::min(deepest, in.depth + in.altitude - p_.seabed_margin_m);

  if (phase_ == VerticalPhase::kIdle && decision_ == VerticalDecision::kNone &&
      in.horizontally_blocked) {
    const double r = std::isfinite(out.ahead_m) ? out.ahead_m : in.closest_m;
    costs(in, r, out);
    last_cost_around_ = out.cost_around;
    last_cost_under_ = out.cost_under;
    last_cost_over_ = out.cost_over;
    out.decided = true;
    out.range_m = r;
    const double v = std::min(out.cost_under, out.cost_over);
    std::ostringstream os;
    os.precision(3);
    os << "horizontal way blocked at " << r << " m: cost around " << out.cost_around << ", under "
       << out.cost_under << ", over " << out.cost_over;
    if (std::isfinite(v) && v < out.cost_around) {
      decision_ =
          out.cost_under <= out.cost_over ? VerticalDecision::kUnder : VerticalDecision::kOver;
      const double dir = decision_ == VerticalDecision::kUnder ? 1.0 : -1.0;
      goal_depth_ = in.depth + dir * (r * std::tan(0.5 * p_.aperture_deg * hrov::kDegToRad) +
                                      p_.keel_margin_m);
      hold_yaw_ = hrov::wrapPi(in.yaw + in.target_bearing_rad);
      obstacle_range_ = r;
      clear_since_ = -1.0;
      clearance_ = std::numeric_limits<double>::quiet_NaN();
      phase_ = VerticalPhase::kHeave;
    } else {
      decision_ = VerticalDecision::kAround;
    }
    os << ": " << verticalDecisionName(decision_);
    out.note = os.str();
  } else {
    out.cost_around = last_cost_around_;
    out.cost_under = last_cost_under_;
    out.cost_over = last_cost_over_;
  }

  const double dir = decision_ == VerticalDecision::kUnder ? 1.0 : -1.0;
  if (phase_ == VerticalPhase::kPass && std::isfinite(out.ahead_m)) {
    // Something ahead again at the passage depth: stop and probe further.
    phase_ = VerticalPhase::kHeave;
    obstacle_range_ = out.ahead_m;
    clear_since_ = -1.0;
    clearance_ = std::numeric_limits<double>::quiet_NaN();  // no longer proven
    out.note = "obstacle ahead while passing: probing further";
  }
  if (phase_ == VerticalPhase::kHeave) {
    if (std::isfinite(out.ahead_m)) obstacle_range_ = out.ahead_m;
    if (std::fabs(in.depth - goal_depth_) <= p_.depth_tolerance_m) {
      if (std::isfinite(out.ahead_m)) {
        clear_since_ = -1.0;
        const double next = goal_depth_ + dir * p_.step_m;
        if (next > deepest || next < p_.min_depth_m) {
          (decision_ == VerticalDecision::kUnder ? under_failed_ : over_failed_) = true;
          std::ostringstream os;
          os << verticalDecisionName(decision_) << " given up: the way is still blocked at "
             << in.depth << " m and the next probe depth " << next << " m is beyond the limit ("
             << (dir > 0 ? deepest : p_.min_depth_m) << " m); around";
          out.note = os.str();
          decision_ = VerticalDecision::kAround;
          phase_ = VerticalPhase::kIdle;
        } else {
          goal_depth_ = next;
        }
      } else {
        if (clear_since_ < 0.0) clear_since_ = in.time_s;
        if (in.time_s - clear_since_ >= p_.clear_confirm_s) {
          // The fan sees the corridor free: the obstacle ends >= r tan(aperture/2) away in depth.
          const double seen = obstacle_range_ * std::tan(0.5 * p_.aperture_deg * hrov::kDegToRad);
          goal_depth_ += dir * std::max(0.0, p_.keel_margin_m - seen);
          goal_depth_ = std::min(std::max(goal_depth_, p_.min_depth_m), deepest);
          clearance_ = seen + dir * (goal_depth_ - in.depth);
          pass_n_ = in.north;
          pass_e_ = in.east;
          pass_length_ = obstacle_range_ + p_.pass_beyond_m;
          phase_ = VerticalPhase::kPass;
          std::ostringstream os;
          os << "way free at " << in.depth << " m: passing " << verticalDecisionName(decision_)
             << " at " << goal_depth_ << " m for " << pass_length_ << " m";
          out.note = os.str();
        }
      }
    } else {
      clear_since_ = -1.0;
    }
  }
  if (phase_ == VerticalPhase::kPass &&
      std::hypot(in.north - pass_n_, in.east - pass_e_) >= pass_length_) {
    phase_ = VerticalPhase::kIdle;
    decision_ = VerticalDecision::kNone;  // a new obstacle gets a new decision
    clearance_ = std::numeric_limits<double>::quiet_NaN();
    out.note = "passed: the mission's depth resumes";
  }
  out.decision = decision_;
  out.phase = phase_;
  if (phase_ != VerticalPhase::kIdle) {
    out.range_m = obstacle_range_;
    out.clearance_m = clearance_;
    out.active = true;
    out.depth_ref_m = goal_depth_;
    out.yaw_ref_rad = hold_yaw_;
    // Probing: close to the standoff while the obstacle is seen farther, else stop.
    const bool closing = phase_ == VerticalPhase::kHeave && std::isfinite(out.ahead_m) &&
                         out.ahead_m > p_.standoff_m;
    out.surge_ref_m_s = phase_ == VerticalPhase::kPass || closing ? p_.pass_surge_m_s : 0.0;
  }
  return out;
}

}  // namespace hrov_avoidance
