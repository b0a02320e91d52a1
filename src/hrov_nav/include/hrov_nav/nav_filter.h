// Navigation filter: a Kalman filter on the horizontal position in {I} (NED), propagated with
// the DVL bottom-track velocity rotated by the AHRS heading and corrected by USBL fixes that
// arrive late (their stamp is the time of measurement). Depth comes from the pressure sensor,
// attitude and rates from the AHRS, altitude from the DVL (or the altimeter).
//
// Delayed fixes: the filter keeps a short history of its estimates; the innovation is formed
// against the estimate at the fix's stamp. Because the propagation adds known displacements,
// the correction at that time shifts every later estimate by the same amount, so it is applied
// to the current state directly (the covariance uses the one at the stamp).
//
// Fault detection without the simulator's truth (issue 19): every USBL fix outside the gate
// (a Mahalanobis gate: the isotropic covariance makes it |innovation| / sqrt(S)) is rejected
// and reported; the DVL's loss (dead reckoning on the heading with USBL fixes, the variance
// growing at no_dvl_sigma^2 per second) and return, the USBL's silence; the depth sensor
// against the DVL's heave speed and the heading against the yaw rate (consistency.h), and a
// depth that repeats its value for depth_frozen_s (with the DVL on). A depth
// sensor found stuck or jumping is no longer used: the depth is then integrated from the DVL's
// heave speed (held without DVL); a heading found drifting is integrated from the yaw rate.
// Both are latched until the filter restarts.
#pragma once
#include <Eigen/Dense>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "hrov_nav/consistency.h"

namespace hrov_nav {

struct NavParams {
  double dvl_sigma_m_s = 0.02;    // process noise from the DVL velocity
  double no_dvl_sigma_m_s = 0.3;  // process noise while the DVL has no bottom lock
  double usbl_sigma_m = 1.0;      // USBL horizontal position noise (1 sigma)
  double usbl_gate_sigma = 5.0;   // fixes further than this many sigmas are rejected
  double dvl_timeout_s = 1.0;     // older DVL data counts as a dropout
  double history_s = 10.0;        // how far back a late fix may refer
  double initial_sigma_m = 2.0;
  double usbl_timeout_s = 5.0;        // no fix for this long (after a first one): USBL lost
  double depth_check_window_s = 2.0;  // depth vs DVL heave consistency window, s
  double depth_check_bound_m = 0.3;   // |residual| beyond this: depth fault, m
  double depth_stuck_band_m = 0.005;  // repeats within this of the previous depth: stuck, m
  double depth_frozen_s = 2.0;  // a depth repeated this long is stuck even at rest (0 = off), s
  double heading_check_window_s = 10.0;   // heading vs yaw rate consistency window, s
  double heading_check_bound_rad = 0.05;  // |residual| beyond this: heading drift, rad
  // What a depth / heading fault does: true = the sensor is replaced by the integrated rate
  // (simulation, where the thresholds were set); false = detected and reported once, the sensor
  // still used. vehicle.launch sets false: against ArduSub SITL both checks fired on healthy
  // sensors (EKF heading against the raw yaw rate) and the substitution then cost 9-13 m.
  bool depth_substitute = true;
  bool heading_substitute = true;
  void validate() const;
};

// A fault found by the filter (hrov_msgs/FaultDetection).
struct Detection {
  double t;
  std::string kind;  // usbl_outlier, usbl_dropout, dvl_lost, depth_stuck, depth_jump, heading_drift
  std::string target;
  bool active;
  double confidence, value, bound;
  std::string response;
};

struct NavEstimate {
  double t = 0;
  double north = 0, east = 0, depth = 0, altitude = std::numeric_limits<double>::quiet_NaN();
  double roll = 0, pitch = 0, yaw = 0;
  double u = 0, v = 0, w = 0, p = 0, q = 0, r = 0;
  double sigma_north = 0, sigma_east = 0;
  bool dvl_ok = false;
};

class NavFilter {
 public:
  explicit NavFilter(const NavParams& p = NavParams());
  void initialise(double t, double north, double east);
  bool initialised() const { return init_; }

  void dvl(double t, double u, double v, double w, double altitude, bool valid);
  void depth(double t, double depth);
  // Propagates to t with the last DVL velocity and the AHRS heading; returns the estimate.
  const NavEstimate& ahrs(double t, double roll, double pitch, double yaw, double p, double q,
                          double r);
  // Returns false when the fix is rejected (outside the gate, too old, not finite).
  bool usbl(double stamp, double north, double east);

  const NavEstimate& estimate() const { return est_; }
  unsigned rejectedFixes() const { return rejected_; }
  // Detections since the last call.
  std::vector<Detection> takeDetections() { return std::move(detections_); }
  bool depthFaulty() const { return depth_faulty_; }
  bool headingFaulty() const { return heading_faulty_; }
  unsigned acceptedFixes() const { return accepted_; }

 private:
  struct Past {
    double t;
    Eigen::Vector2d x;
    double var;
  };
  NavParams p_;
  bool init_ = false;
  NavEstimate est_;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  double var_ = 0;  // isotropic horizontal variance, m^2
  double dvl_t_ = -1e9;
  std::deque<Past> hist_;
  unsigned rejected_ = 0, accepted_ = 0;
  bool dvlFresh(double t) const { return est_.dvl_ok && t - dvl_t_ <= p_.dvl_timeout_s; }
  void detect(double t, const char* kind, const char* target, bool active, double confidence,
              double value, double bound, const char* response);
  RateConsistency depth_chk_, heading_chk_;
  bool depth_reported_ = false,
       heading_reported_ = false;  // detect-only (no substitution): said once
  bool depth_faulty_ = false, heading_faulty_ = false, was_fresh_ = false, dvl_lost_ = false,
       usbl_lost_ = false;
  double last_fix_rx_ = -1.0;
  std::vector<Detection> detections_;
};

}  // namespace hrov_nav
