#include "hrov_avoidance/avoider.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "hrov_avoidance/yaw_rate_laws.h"
#include "hrov_common/angles.h"

namespace hrov_avoidance {

namespace {
const AvoidanceParams& validated(const AvoidanceParams& p) {
  p.validate();
  return p;
}
}  // namespace

const char* methodName(Method m) {
  switch (m) {
    case Method::kNone:
      return "none";
    case Method::kBkFuzzy:
      return "bk_fuzzy";
    case Method::kReactive:
      return "reactive";
    case Method::kUnbounded:
      return "unbounded";
    case Method::kGradual:
      return "gradual";
    case Method::kEmergency:
      return "emergency";
  }
  return "unknown";
}

bool inEmergencyCorridor(const Obstacle& o, double w) {
  if (!std::isfinite(w) || w < 0.0) {
    std::ostringstream os;
    os << "inEmergencyCorridor: half width must be finite and >= 0, got " << w;
    throw std::invalid_argument(os.str());
  }
  const bool bounds = std::isfinite(o.bearing_min_rad) && std::isfinite(o.bearing_max_rad);
  double lo = bounds ? o.bearing_min_rad : o.bearing_rad - 0.5 * o.extent_rad;
  double hi = bounds ? o.bearing_max_rad : o.bearing_rad + 0.5 * o.extent_rad;
  if (hi < -0.5 * M_PI || lo > 0.5 * M_PI) return false;  // entirely behind the beam
  lo = std::max(lo, -0.5 * M_PI);
  hi = std::min(hi, 0.5 * M_PI);
  // Lateral offsets of the interval at the obstacle's range (sin is monotonic on +-90 deg).
  const double y_lo = o.distance_m * std::sin(lo), y_hi = o.distance_m * std::sin(hi);
  return y_hi >= -w && y_lo <= w;
}

Avoider::Avoider(const AvoidanceParams& params)
    : params_(validated(params)),
      geometry_(params_.fov_deg * hrov::kDegToRad, params_.sections),
      emergency_latch_(params_.emergency_range_m, params_.emergency_rearm),
      proximity_latch_(params_.proximity_alert_range_m, params_.proximity_rearm) {}

void Avoider::clearManoeuvre() {
  encounter_ = Encounter();
  gradual_ = Gradual();
  turn_dir_ = 0;
  have_reactive_ = false;  // the emergency counts every obstacle within range again
}

void Avoider::reset() {
  clearManoeuvre();
  emergency_latch_.reset();
  proximity_latch_.reset();
  emergency_pending_ = false;
  have_time_ = false;
  last_time_s_ = 0.0;
}

void Avoider::setAvoidanceEnabled(bool enabled) {
  if (enabled == enabled_) return;
  enabled_ = enabled;
  clearManoeuvre();
  // Switching avoidance off while the emergency waits for an answer: the operator chose to
  // go on without avoidance; treated as a decline (the latch stays disarmed).
  if (!enabled) emergency_pending_ = false;
}

void Avoider::setAutonomous(bool autonomous) {
  if (autonomous == autonomous_) return;
  autonomous_ = autonomous;
  clearManoeuvre();
  // Leaving the autonomous modes while the request is pending is the accepted mode switch.
  if (!autonomous && emergency_pending_) acceptEmergency(last_time_s_);
}

void Avoider::acceptEmergency(double time_s) {
  if (!emergency_pending_) return;
  emergency_pending_ = false;
  proximity_latch_.disarm(time_s);  // the operator already knows about this obstacle
}

void Avoider::declineEmergency(double /*time_s*/) {
  // The task resumes; the emergency latch was disarmed when it fired and re-arms by its rule.
  emergency_pending_ = false;
}

std::vector<bool> Avoider::blockedSections(const std::vector<Obstacle>& obstacles) const {
  std::vector<bool> blocked(geometry_.count(), false);
  for (const Obstacle& o : obstacles) {
    if (o.distance_m > params_.safety_range_m) continue;
    if (!o.sections.empty()) {
      for (int s : o.sections) blocked[s - 1] = true;
    } else {
      for (int s : geometry_.sectionsCovered(o.bearing_rad, o.extent_rad)) blocked[s - 1] = true;
    }
  }
  return blocked;
}

void Avoider::runBk(const std::vector<bool>& blocked, double tb, bool target_in_fov,
                    AvoidanceOutput& out) const {
  out.method = Method::kBkFuzzy;
  const int target_section = geometry_.targetSection(tb);                // (6.16) outside the FOV
  out.safety = safetyLevels(blocked);                                    // Table 6.1
  out.remoteness = remotenessLevels(geometry_.count(), target_section);  // Table 6.2
  if (params_.outside_fov_direct && !target_in_fov) {
    out.section = target_section;  // (6.16) read literally
  } else {
    const BkResult r = bkFuzzy(out.safety, out.remoteness, target_section,
                               geometry_.sectionPosition(tb), params_.bk_membership_decimals);
    out.section = r.section;
    out.alpha = r.alpha;
  }
  out.yaw_rate_ref_rad_s =
      sectionYawRateDegS(out.section, params_.bk_yaw_rate_deg_s) * hrov::kDegToRad;
}

void Avoider::runGradual(double tb, double t, AvoidanceOutput& out) {
  const double dt = t - gradual_.start_s;
  const int dir = tb > 0.0 ? 1 : (tb < 0.0 ? -1 : 0);
  const bool holding = gradual_.near && dt <= gradual_.hold_s;
  if (!holding) {
    // End of the manoeuvre: target (nearly) ahead, or it crossed the bow since last turn.
    if (std::fabs(tb) <= params_.gradual_align_tolerance_deg * hrov::kDegToRad || dir == 0 ||
        (gradual_.last_dir != 0 && dir != gradual_.last_dir)) {
      gradual_ = Gradual();
      return;  // out stays "none"
    }
  }
  out.active = true;
  out.method = Method::kGradual;
  out.surge_ref_m_s = params_.avoidance_surge_m_s;
  if (holding) {
    // Thesis eq. (6.21), dt <= d_Obstacle: keep the heading at which the obstacle left.
    out.gradual_holding = true;
    out.has_yaw_ref = true;
    out.yaw_ref_rad = gradual_.hold_yaw_rad;
    out.yaw_rate_ref_rad_s = 0.0;
    return;
  }
  if (occupancy_) {
    // Veto: do not turn back toward an obstacle that has just left the field of view.
    const double ext = std::min(std::fabs(tb) + params_.veto_sector_margin_deg * hrov::kDegToRad,
                                params_.veto_sector_max_deg * hrov::kDegToRad);
    const double lo = dir > 0 ? 0.0 : -ext;
    const double hi = dir > 0 ? ext : 0.0;
    if (occupancy_(params_.veto_range_m, lo, hi)) {
      out.vetoed = true;
      out.gradual_holding = true;
      out.yaw_rate_ref_rad_s = 0.0;
      return;
    }
  }
  const double rate =
      gradual_.near ? params_.gradual_near_yaw_rate_deg_s : params_.gradual_far_yaw_rate_deg_s;
  const double hold = gradual_.near ? gradual_.hold_s : -1.0;  // far: no hold
  out.yaw_rate_ref_rad_s = gradualYawRateDegS(dt, hold, tb, rate) * hrov::kDegToRad;  // (6.21)
  gradual_.last_dir = dir;
}

AvoidanceOutput Avoider::update(const std::vector<Obstacle>& obstacles, const Target& target,
                                double nav_yaw_rad, double t) {
  AvoidanceOutput out = decide(obstacles, target, nav_yaw_rad, t);
  applyTurnLatch(out);
  return out;
}

void Avoider::applyTurnLatch(AvoidanceOutput& out) {
  // Turn latch (header comment): post-processes the decision of this update.
  if (!params_.near_turn_latch || !out.active || out.has_yaw_ref) {
    turn_dir_ = 0;
    return;
  }
  const bool near = out.method == Method::kReactive || out.method == Method::kUnbounded;
  const bool encounter = near || out.method == Method::kBkFuzzy;
  if (!encounter) {
    turn_dir_ = 0;
    return;
  }
  if (near && out.yaw_rate_ref_rad_s != 0.0) {
    const int d = out.yaw_rate_ref_rad_s > 0.0 ? 1 : -1;
    if (turn_dir_ == 0) turn_dir_ = d;
    out.turn_corrected = d != turn_dir_;
    out.yaw_rate_ref_rad_s = turn_dir_ * std::fabs(out.yaw_rate_ref_rad_s);
  }
  out.turn_direction = turn_dir_;
}

AvoidanceOutput Avoider::decide(const std::vector<Obstacle>& obstacles, const Target& target,
                                double nav_yaw_rad, double t) {
  // ---- input validation ----
  if (!std::isfinite(t)) throw std::invalid_argument("Avoider::update: time is not finite");
  if (have_time_ && t < last_time_s_) {
    std::ostringstream os;
    os << "Avoider::update: time went backwards (" << t << " s after " << last_time_s_
       << " s); call reset() after a clock jump";
    throw std::invalid_argument(os.str());
  }
  if (!std::isfinite(nav_yaw_rad))
    throw std::invalid_argument("Avoider::update: navigation yaw is not finite");
  if (!std::isfinite(target.bearing_rad))
    throw std::invalid_argument("Avoider::update: target bearing is not finite");
  if (target.in_fov < -1 || target.in_fov > 1)
    throw std::invalid_argument("Avoider::update: target.in_fov must be -1, 0 or 1");
  double closest = std::numeric_limits<double>::infinity();
  std::size_t ci = 0;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    std::ostringstream where;
    where << "Avoider::update: obstacle " << i << ": ";
    if (!std::isfinite(o.bearing_rad) || std::fabs(o.bearing_rad) > M_PI)
      throw std::invalid_argument(where.str() + "bearing must be finite and within [-pi, pi]");
    if (!std::isfinite(o.distance_m) || o.distance_m < 0.0)
      throw std::invalid_argument(where.str() + "distance must be finite and >= 0");
    if (!std::isfinite(o.extent_rad) || o.extent_rad < 0.0 || o.extent_rad > 2.0 * M_PI)
      throw std::invalid_argument(where.str() + "extent must be within [0, 2*pi]");
    const bool has_min = !std::isnan(o.bearing_min_rad), has_max = !std::isnan(o.bearing_max_rad);
    if (has_min != has_max ||
        (has_min && !(std::isfinite(o.bearing_min_rad) && std::isfinite(o.bearing_max_rad) &&
                      o.bearing_min_rad <= o.bearing_max_rad)))
      throw std::invalid_argument(
          where.str() +
          "bearing_min_rad/bearing_max_rad must both be NaN or finite with min <= max");
    for (int s : o.sections)
      if (s < 1 || s > geometry_.count()) {
        std::ostringstream os;
        os << where.str() << "section " << s << " outside 1.." << geometry_.count();
        throw std::invalid_argument(os.str());
      }
    if (o.distance_m < closest) {
      closest = o.distance_m;
      ci = i;
    }
  }
  // Obstacles that count for the emergency (6.3.4, our corridor reading; header comment): only
  // those in the corridor ahead while the reactive method is steering clear (it acted within
  // the memory), all of them otherwise (an obstacle emerging inside the danger zone).
  const bool corridor_only = params_.emergency_corridor && have_reactive_ &&
                             t - last_reactive_s_ <= params_.emergency_reactive_memory_s;
  double threat = std::numeric_limits<double>::infinity();
  for (const Obstacle& o : obstacles)
    if (o.distance_m < threat &&
        (!corridor_only || inEmergencyCorridor(o, params_.emergency_corridor_half_width_m)))
      threat = o.distance_m;
  have_time_ = true;
  last_time_s_ = t;

  AvoidanceOutput out;
  out.closest_distance_m = closest;
  out.emergency_distance_m = threat;
  const bool any = !obstacles.empty();
  const bool auto_active = enabled_ && autonomous_;

  // Latches (bookkeeping on every update; firing only where the mode allows it).
  const bool emergency_fired =
      emergency_latch_.update(threat, any, t, auto_active && !emergency_pending_);
  out.proximity_alert = proximity_latch_.update(closest, any, t, !auto_active);  // section 3.2

  if (!auto_active) return out;  // Fig. 6.7: avoidance only when on and autonomous

  const double tb = wrapPi(target.bearing_rad);
  const bool target_in_fov = target.in_fov < 0 ? geometry_.inFov(tb) : target.in_fov == 1;

  if (emergency_fired) {  // Section 6.3.4: obstacle within 10 m (in the corridor) -> stop and ask
    emergency_pending_ = true;
    out.emergency_request = true;
  }
  if (emergency_pending_) {
    out.active = true;
    out.method = Method::kEmergency;
    out.emergency_pending = true;
    out.surge_ref_m_s = 0.0;
    out.yaw_rate_ref_rad_s = 0.0;
    encounter_.active = true;
    encounter_.near = true;
    if (any) encounter_.last_distance_m = closest;
    have_reactive_ = true;  // the emergency acted: the operator knows this obstacle
    last_reactive_s_ = t;
    gradual_ = Gradual();
    return out;
  }

  const std::vector<bool> blocked = blockedSections(obstacles);
  bool all_blocked = true;
  for (bool b : blocked) all_blocked = all_blocked && b;

  if (closest <= params_.bk_decision_range_m) {
    encounter_.active = true;
    encounter_.last_distance_m = closest;
    gradual_ = Gradual();
    out.active = true;
    out.surge_ref_m_s = params_.avoidance_surge_m_s;
    out.unbounded = all_blocked;
    if (closest <= params_.reactive_range_m) {  // Section 6.3.2
      encounter_.near = true;
      have_reactive_ = true;
      last_reactive_s_ = t;
      out.reactive_zone = true;
      if (all_blocked) {
        out.method = Method::kUnbounded;
        out.yaw_rate_ref_rad_s =
            unboundedYawRateDegS(tb, params_.reactive_unbounded_yaw_rate_deg_s) *
            hrov::kDegToRad;  // (6.20)
      } else {
        out.method = Method::kReactive;
        out.yaw_rate_ref_rad_s =
            reactiveYawRateDegS(obstacles[ci].bearing_rad, closest, params_.reactive_gain,
                                params_.reactive_saturation_deg_s) *
            hrov::kDegToRad;  // (6.18)-(6.19)
      }
    } else if (all_blocked) {  // Section 6.3.1, unbounded
      out.method = Method::kUnbounded;
      out.yaw_rate_ref_rad_s = unboundedYawRateDegS(tb, params_.bk_unbounded_yaw_rate_deg_s) *
                               hrov::kDegToRad;  // (6.17)
    } else {
      runBk(blocked, tb, target_in_fov, out);  // (6.7)-(6.16)
    }
    return out;
  }

  // No obstacle within the decision range: the avoided obstacle has left (6.3.3).
  if (encounter_.active) {
    gradual_ = Gradual();
    gradual_.active = true;
    gradual_.near = encounter_.near;
    gradual_.start_s = t;
    gradual_.hold_s =
        encounter_.near ? params_.gradual_hold_s_per_m * encounter_.last_distance_m : 0.0;
    gradual_.hold_yaw_rad = nav_yaw_rad;
    encounter_ = Encounter();
  }
  if (gradual_.active) runGradual(tb, t, out);
  return out;
}

}  // namespace hrov_avoidance
