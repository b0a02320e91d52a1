#include "hrov_nav/nav_filter.h"

#include <cmath>
#include <stdexcept>

#include "hrov_common/angles.h"

namespace hrov_nav {

void NavParams::validate() const {
  if (!(dvl_sigma_m_s > 0 && no_dvl_sigma_m_s > 0 && usbl_sigma_m > 0 && usbl_gate_sigma > 0 &&
        dvl_timeout_s > 0 && history_s > 0 && initial_sigma_m > 0 && usbl_timeout_s > 0 &&
        depth_check_window_s > 0 && depth_check_bound_m > 0 && depth_stuck_band_m >= 0 &&
        depth_frozen_s >= 0 && heading_check_window_s > 0 && heading_check_bound_rad > 0))
    throw std::invalid_argument(
        "nav filter: every sigma, gate, timeout, window, bound and history must be > 0");
}

NavFilter::NavFilter(const NavParams& p)
    : p_(p),
      depth_chk_(std::max(p.depth_check_window_s, 1e-3), std::max(p.depth_check_bound_m, 1e-3),
                 std::max(p.depth_stuck_band_m, 0.0), false),
      heading_chk_(std::max(p.heading_check_window_s, 1e-3),
                   std::max(p.heading_check_bound_rad, 1e-3), 0.0, true) {
  p_.validate();
}

void NavFilter::detect(double t, const char* kind, const char* target, bool active,
                       double confidence, double value, double bound, const char* response) {
  detections_.push_back({t, kind, target, active, confidence, value, bound, response});
}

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

void NavFilter::depth(double t, double d) {
  if (depth_faulty_ || !std::isfinite(d)) return;  // integrated from the heave speed in ahrs()
  depth_chk_.add(t, d, est_.w, dvlFresh(t));
  const RateConsistency::Verdict v = depth_chk_.verdict();
  // Frozen: a noisy pressure sensor never repeats its value for seconds, even at a steady depth
  // (where nothing else contradicts it).
  const bool frozen = p_.depth_frozen_s > 0 && depth_chk_.constantFor() >= p_.depth_frozen_s - 1e-9;
  if (v == RateConsistency::Verdict::kOk && !frozen) {
    est_.depth = d;
    return;
  }
  if (!p_.depth_substitute) {  // detect-only: reported once, the sensor still used
    est_.depth = d;
    if (depth_reported_) return;
    depth_reported_ = true;
  } else {
    depth_faulty_ = true;
    est_.depth = depth_chk_.predicted();
  }
  const char* response =
      p_.depth_substitute
          ? "depth integrated from the DVL heave speed"
          : "reported only (depth_check/substitute false): the sensor is still used";
  if (v == RateConsistency::Verdict::kOk) {
    detect(t, "depth_stuck", "depth", true, 1.0 - p_.depth_frozen_s / depth_chk_.constantFor(),
           depth_chk_.constantFor(), p_.depth_frozen_s, response);
    return;
  }
  const double r = std::abs(depth_chk_.residual());
  detect(t, v == RateConsistency::Verdict::kStuck ? "depth_stuck" : "depth_jump", "depth", true,
         1.0 - p_.depth_check_bound_m / r, r, p_.depth_check_bound_m, response);
}

const NavEstimate& NavFilter::ahrs(double t, double roll, double pitch, double yaw, double p,
                                   double q, double r) {
  const double dt = t - est_.t;
  if (std::isfinite(yaw) && std::isfinite(r)) {
    est_.roll = roll;
    est_.pitch = pitch;
    est_.p = p;
    est_.q = q;
    if (heading_faulty_) {
      if (dt > 0) est_.yaw = hrov::wrapPi(est_.yaw + 0.5 * (est_.r + r) * dt);
    } else {
      heading_chk_.add(t, yaw, r, true);
      if (heading_chk_.verdict() != RateConsistency::Verdict::kOk && !p_.heading_substitute) {
        est_.yaw = hrov::wrapPi(yaw);  // detect-only: reported once, the sensor still used
        if (!heading_reported_) {
          heading_reported_ = true;
          const double res = std::abs(heading_chk_.residual());
          detect(t, "heading_drift", "ahrs", true, 1.0 - p_.heading_check_bound_rad / res, res,
                 p_.heading_check_bound_rad,
                 "reported only (heading_check/substitute false): the sensor is still used");
        }
      } else if (heading_chk_.verdict() != RateConsistency::Verdict::kOk) {
        heading_faulty_ = true;
        const double res = std::abs(heading_chk_.residual());
        est_.yaw = heading_chk_.predicted();
        detect(t, "heading_drift", "ahrs", true, 1.0 - p_.heading_check_bound_rad / res, res,
               p_.heading_check_bound_rad, "heading integrated from the yaw rate");
      } else {
        est_.yaw = hrov::wrapPi(yaw);
      }
    }
    est_.r = r;
  }
  // A depth found faulty: integrated from the DVL heave speed (held while there is none).
  if (depth_faulty_ && dt > 0 && dvlFresh(t)) est_.depth += est_.w * dt;
  if (last_fix_rx_ >= 0 && !usbl_lost_ && t - last_fix_rx_ > p_.usbl_timeout_s) {
    usbl_lost_ = true;
    detect(t, "usbl_dropout", "usbl", true, 1.0, t - last_fix_rx_, p_.usbl_timeout_s,
           "dead reckoning without position fixes");
  }
  if (init_ && dt > 0) {
    const bool fresh = dvlFresh(t);
    if (was_fresh_ && !fresh && !dvl_lost_) {
      dvl_lost_ = true;
      detect(t, "dvl_lost", "dvl", true, 1.0, t - dvl_t_, p_.dvl_timeout_s,
             "dead reckoning on the heading with USBL fixes, position sigma growing");
    } else if (fresh && dvl_lost_) {
      dvl_lost_ = false;
      detect(t, "dvl_lost", "dvl", false, 1.0, 0.0, p_.dvl_timeout_s, "bottom lock back");
    }
    was_fresh_ = fresh;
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
  last_fix_rx_ = est_.t;
  if (usbl_lost_) {
    usbl_lost_ = false;
    detect(est_.t, "usbl_dropout", "usbl", false, 1.0, 0.0, p_.usbl_timeout_s, "fixes back");
  }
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
  const double d = innov.norm() / std::sqrt(s);  // Mahalanobis distance (isotropic covariance)
  if (d > p_.usbl_gate_sigma) {
    ++rejected_;
    // Confidence: the chi-square (2 dof) probability that a healthy fix falls within d.
    detect(est_.t, "usbl_outlier", "usbl", true, 1.0 - std::exp(-0.5 * d * d), d,
           p_.usbl_gate_sigma, "fix rejected");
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
