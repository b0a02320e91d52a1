#include "hrov_nav/nav_filter.h"

#include <cmath>
#include <stdexcept>

#include "hrov_common/angles.h"

namespace hrov_nav {

void NavParams::validate() const {
  if (!(dvl_sigma_m_s > 0 && no_dvl_sigma_m_s > 0 && usbl_sigma_m > 0 && usbl_gate_sigma > 0 && dvl_timeout_s > 0 &&
        history_s > 0 && initial_sigma_m > 0))
    throw std::invalid_argument("nav filter: every sigma, gate, timeout and history must be > 0");
}

NavFilter::NavFilter(const NavParams& p) : p_(p) { p_.validate(); }

void NavFilter::initialise(double t, double north, double east) {
  x_ = {north, east};
  var_ = p_.initial_sigma_m * p_.initial_sigma_m;
  est_.t = t;
  hist_.clear();
  init_ = true;
}

void NavFilter::dvl(double t, double u, double v, double w, double altitude, bool valid) {
  if (!valid || !std::isfinite(u) || !std::isfinite(v) || !std::isfinite(w)) {
    est_.dvl_ok = false;
    return;
  }
  est_.u = u;
  est_.v = v;
  est_.w = w;
  est_.altitude = altitude;
  est_.dvl_ok = true;
  dvl_t_ = t;
}

void NavFilter::depth(double, double d) {
  if (std::isfinite(d)) est_.depth = d;
}

const NavEstimate& NavFilter::ahrs(double t, double roll, double pitch, double yaw, double p, double q, double r) {
  if (std::isfinite(yaw)) {
    est_.roll = roll;
    est_.pitch = pitch;
    est_.yaw = hrov::wrapPi(yaw);
    est_.p = p;
    est_.q = q;
    est_.r = r;
  }
  const double dt = t - est_.t;
  if (init_ && dt > 0) {
    const bool fresh = est_.dvl_ok && t - dvl_t_ <= p_.dvl_timeout_s;
    if (!fresh) {
      // Dropout: keep the last velocity for the timeout, then assume none; uncertainty grows.
      if (t - dvl_t_ > p_.dvl_timeout_s) est_.u = est_.v = est_.w = 0.0;
    }
    const double c = std::cos(est_.yaw), s = std::sin(est_.yaw);
    x_ += dt * Eigen::Vector2d(c * est_.u - s * est_.v, s * est_.u + c * est_.v);
    const double sig = fresh ? p_.dvl_sigma_m_s : p_.no_dvl_sigma_m_s;
    var_ += sig * sig * dt;
    hist_.push_back({t, x_, var_});
    while (!hist_.empty() && t - hist_.front().t > p_.history_s) hist_.pop_front();
  }
  est_.t = t;
  est_.north = x_.x();
  est_.east = x_.y();
  est_.sigma_north = est_.sigma_east = std::sqrt(var_);
  return est_;
}

bool NavFilter::usbl(double stamp, double north, double east) {
  if (!std::isfinite(north) || !std::isfinite(east) || !std::isfinite(stamp)) {
    ++rejected_;
    return false;
  }
  if (!init_) {
    initialise(stamp, north, east);
    ++accepted_;
    return true;
  }
  // The estimate at the fix's stamp (nearest stored sample at or before it).
  const Past now{est_.t, x_, var_};
  const Past* at = nullptr;
  for (auto it = hist_.rbegin(); it != hist_.rend(); ++it)
    if (it->t <= stamp + 1e-9) {
      at = &*it;
      break;
    }
  if (!at) {
    if (hist_.empty() && stamp <= est_.t + 1e-9) {
      at = &now;
    } else {
      ++rejected_;  // older than the history
      return false;
    }
  }
  const Eigen::Vector2d innov = Eigen::Vector2d(north, east) - at->x;
  const double s = at->var + p_.usbl_sigma_m * p_.usbl_sigma_m;
  if (innov.norm() > p_.usbl_gate_sigma * std::sqrt(s)) {
    ++rejected_;
    return false;
  }
  const double k = at->var / s;
  const Eigen::Vector2d dx = k * innov;
  x_ += dx;
  for (Past& h : hist_)
    if (h.t >= at->t) h.x += dx;
  var_ = std::max(1e-6, var_ - k * at->var);
  est_.north = x_.x();
  est_.east = x_.y();
  est_.sigma_north = est_.sigma_east = std::sqrt(var_);
  ++accepted_;
  return true;
}

}  // namespace hrov_nav
