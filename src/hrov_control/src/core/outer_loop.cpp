#include "hrov_control/outer_loop.h"

#include <cmath>
#include <stdexcept>

#include "hrov_common/angles.h"

namespace hrov_control {

void OuterLoopParams::validate() const {
  if (!(lookahead_m > 0)) throw std::invalid_argument("outer loop: lookahead_m must be > 0");
  if (!(k_along >= 0)) throw std::invalid_argument("outer loop: k_along must be >= 0");
  if (!(sideslip_filter_s > 0))
    throw std::invalid_argument("outer loop: sideslip_filter_s must be > 0");
  if (!(depth_tolerance_m > 0))
    throw std::invalid_argument("outer loop: depth_tolerance_m must be > 0");
  if (!(slow_down_distance_m >= 0))
    throw std::invalid_argument("outer loop: slow_down_distance_m must be >= 0");
}

const char* toString(OuterLoop::State s) {
  switch (s) {
    case OuterLoop::State::kIdle:
      return "idle";
    case OuterLoop::State::kRunning:
      return "running";
    case OuterLoop::State::kPaused:
      return "paused";
    case OuterLoop::State::kDone:
      return "done";
    case OuterLoop::State::kAborted:
      return "aborted";
  }
  return "?";
}

OuterLoop::OuterLoop(const OuterLoopParams& p) : p_(p) { p_.validate(); }

void OuterLoop::start(const Mission& m, double current_depth) {
  if (m.sections.empty()) throw std::invalid_argument("outer loop: empty mission");
  mission_ = m;
  idx_ = 0;
  s_ = 0.0;
  s_init_ = false;
  beta_ = 0.0;
  start_depth_ = current_depth;
  state_ = State::kRunning;
}

bool OuterLoop::isWaypointTask() const {
  return idx_ < mission_.sections.size() &&
         mission_.sections[idx_].kind == Section::Kind::kWaypoint;
}

void OuterLoop::advance() {
  ++idx_;
  s_ = 0.0;
  s_init_ = false;
  hold_yaw_set_ = false;
  if (idx_ >= mission_.sections.size()) state_ = State::kDone;
}

OuterOutput OuterLoop::update(const Kinematics& k, double dt) {
  if (state_ != State::kRunning) return OuterOutput();
  // Sideslip estimate (course minus heading), low-passed.
  if (k.u > p_.min_speed_for_sideslip) {
    const double a = dt / (p_.sideslip_filter_s + dt);
    beta_ += a * (std::atan2(k.v, k.u) - beta_);
  }
  const Section& sec = mission_.sections[idx_];
  OuterOutput o = sec.kind == Section::Kind::kWaypoint ? goTo(k) : followPath(k, dt);
  if (state_ == State::kDone) o.valid = false;
  return o;
}

OuterOutput OuterLoop::goTo(const Kinematics& k) {
  const Section& sec = mission_.sections[idx_];
  OuterOutput o;
  o.section = idx_;
  o.target = sec.end;
  const Eigen::Vector2d d = sec.end - k.pos;
  o.distance = d.norm();
  o.depth = depthOf(sec);
  o.depth_valid = true;
  // A waypoint with a depth is reached in 3D: inside the radius and at the depth; inside the
  // radius the vehicle stops and only changes depth.
  const bool depth_ok =
      std::isnan(sec.depth) || std::abs(k.depth - sec.depth) < p_.depth_tolerance_m;
  if (o.distance < sec.radius && depth_ok) {
    advance();
    o.valid = false;
    return o;
  }
  o.valid = true;
  if (o.distance < sec.radius) {
    if (!hold_yaw_set_) {
      hold_yaw_ = k.yaw;
      hold_yaw_set_ = true;
    }
    o.yaw = hold_yaw_;
    o.surge = 0.0;
    return o;
  }
  hold_yaw_set_ = false;
  o.yaw = hrov::wrapPi(std::atan2(d.y(), d.x()) - beta_);
  const double ramp = p_.slow_down_distance_m > 0 ? o.distance / p_.slow_down_distance_m : 1.0;
  o.surge = sec.speed * hrov::clamp(ramp, p_.min_approach_speed / sec.speed, 1.0);
  // Slow down while the heading error is large, so the vehicle turns on the spot first.
  const double herr = std::abs(hrov::angleDiff(o.yaw, k.yaw));
  o.surge *= hrov::clamp(std::cos(herr), 0.0, 1.0);
  return o;
}

OuterOutput OuterLoop::followPath(const Kinematics& k, double dt) {
  const Section* sec = &mission_.sections[idx_];
  if (!s_init_) {
    s_ = sec->project(k.pos);
    s_init_ = true;
  }
  // Virtual-target dynamics.
  const double psi_p0 = sec->heading(s_);
  const Eigen::Vector2d e0 = k.pos - sec->point(s_);
  const double s1 = std::cos(psi_p0) * e0.x() + std::sin(psi_p0) * e0.y();
  const double chi = k.yaw + std::atan2(k.v, k.u);
  const double speed = std::hypot(k.u, k.v);
  const double s_dot = std::max(0.0, speed * std::cos(chi - psi_p0) + p_.k_along * s1);
  s_ += s_dot * dt;
  // Section switching; the last section ends when the target reaches its end and the
  // vehicle has passed the end point (its projection is at the end) or is within radius.
  while (s_ >= sec->length()) {
    const bool last = idx_ + 1 >= mission_.sections.size();
    const bool next_is_path = !last && mission_.sections[idx_ + 1].kind != Section::Kind::kWaypoint;
    if (last || !next_is_path) {
      s_ = sec->length();
      const bool passed =
          sec->project(k.pos) >= sec->length() - 1e-6 || (k.pos - sec->end).norm() < sec->radius;
      if (passed) {
        advance();
        OuterOutput o;
        o.section = idx_;
        return o;  // done (or a waypoint comes next)
      }
      break;
    }
    const double over = s_ - sec->length();
    ++idx_;
    sec = &mission_.sections[idx_];
    s_ = over;
  }
  OuterOutput o;
  o.valid = true;
  o.section = idx_;
  const double psi_p = sec->heading(s_);
  o.target = sec->point(s_);
  const Eigen::Vector2d e = k.pos - o.target;
  o.along_track = std::cos(psi_p) * e.x() + std::sin(psi_p) * e.y();
  o.cross_track = -std::sin(psi_p) * e.x() + std::cos(psi_p) * e.y();
  o.distance = e.norm();
  const double chi_d = psi_p + std::atan(-o.cross_track / p_.lookahead_m);
  o.yaw = hrov::wrapPi(chi_d - beta_);
  o.surge = sec->speed;
  o.depth = depthOf(*sec);
  o.depth_valid = true;
  return o;
}

}  // namespace hrov_control
