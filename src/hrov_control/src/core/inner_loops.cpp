#include "hrov_control/inner_loops.h"

#include <cmath>
#include <stdexcept>

#include "hrov_common/angles.h"

namespace hrov_control {

void InnerLoopParams::validate() const {
  surge.validate("surge");
  sway.validate("sway");
  heave.validate("heave");
  depth.validate("depth");
  yaw.validate("yaw");
  yaw_rate.validate("yaw_rate");
  if (!(timeout_s > 0)) throw std::invalid_argument("inner loops: timeout_s must be > 0");
  if (!(depth_ref_rate_m_s > 0))
    throw std::invalid_argument("inner loops: depth_ref_rate_m_s must be > 0");
  if (!(depth_integral_band_m > 0))
    throw std::invalid_argument("inner loops: depth_integral_band_m must be > 0");
}

InnerLoops::InnerLoops(const InnerLoopParams& p)
    : p_(p),
      surge_(p.surge),
      sway_(p.sway),
      heave_(p.heave),
      depth_(p.depth),
      yaw_(p.yaw),
      yaw_rate_(p.yaw_rate) {
  p_.validate();
}

void InnerLoops::reset() {
  surge_.reset();
  sway_.reset();
  heave_.reset();
  depth_.reset();
  yaw_.reset();
  yaw_rate_.reset();
  active_ = LoopActivity();
}

void InnerLoops::resetSpeedIntegrators() {
  surge_.reset();
  sway_.reset();
  heave_.reset();
  yaw_rate_.reset();
}

bool InnerLoops::fresh(const Reference& r, double now) const {
  return r.valid && std::isfinite(r.value) && now - r.stamp <= p_.timeout_s &&
         now - r.stamp >= -p_.timeout_s;
}

Eigen::Matrix<double, 6, 1> InnerLoops::update(const InnerRefs& refs, const Measured& m, double now,
                                               double dt) {
  Eigen::Matrix<double, 6, 1> tau = Eigen::Matrix<double, 6, 1>::Zero();
  LoopActivity a;
  auto run = [&](bool on, Pid& pid, double e, double de, double ff, double& out, bool& flag) {
    flag = on;
    if (!on) {
      pid.reset();
      return;
    }
    out = pid.update(e, de, dt, ff);
  };
  auto ff = [](double x, double lin, double quad) { return (-lin - quad * std::abs(x)) * x; };
  run(fresh(refs.surge, now), surge_, refs.surge.value - m.u, 0.0,
      ff(refs.surge.value, p_.x_u, p_.x_uu), tau[0], a.surge);
  run(fresh(refs.sway, now), sway_, refs.sway.value - m.v, 0.0,
      ff(refs.sway.value, p_.y_v, p_.y_vv), tau[1], a.sway);
  const bool depth_on = fresh(refs.depth, now);
  if (depth_on) {
    if (!depth_was_active_) depth_cmd_ = m.depth;
    const double step = p_.depth_ref_rate_m_s * dt;
    const double w_cmd = hrov::clamp(refs.depth.value - depth_cmd_, -step, step) / dt;
    depth_cmd_ += w_cmd * dt;
    const double e = depth_cmd_ - m.depth;
    if (std::abs(e) > p_.depth_integral_band_m) depth_.reset();
    run(true, depth_, e, w_cmd - m.w, ff(w_cmd, p_.z_w, p_.z_ww), tau[2], a.depth);
  } else {
    depth_.reset();
  }
  depth_was_active_ = depth_on;
  if (!depth_on)
    run(fresh(refs.heave, now), heave_, refs.heave.value - m.w, 0.0,
        ff(refs.heave.value, p_.z_w, p_.z_ww), tau[2], a.heave);
  else
    heave_.reset();
  const bool rate_on = fresh(refs.yaw_rate, now);
  run(rate_on, yaw_rate_, refs.yaw_rate.value - m.r, 0.0, ff(refs.yaw_rate.value, p_.n_r, p_.n_rr),
      tau[5], a.yaw_rate);
  if (!rate_on)
    run(fresh(refs.yaw, now), yaw_, hrov::angleDiff(refs.yaw.value, m.yaw), -m.r, 0.0, tau[5],
        a.yaw);
  else
    yaw_.reset();
  active_ = a;
  return tau;
}

}  // namespace hrov_control
