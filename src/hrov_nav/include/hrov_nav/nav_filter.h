// Navigation filter: a Kalman filter on the horizontal position in {I} (NED), propagated with
// the DVL bottom-track velocity rotated by the AHRS heading and corrected by USBL fixes that
// arrive late (their stamp is the time of measurement). Depth comes from the pressure sensor,
// attitude and rates from the AHRS, altitude from the DVL (or the altimeter).
//
// Delayed fixes: the filter keeps a short history of its estimates; the innovation is formed
// against the estimate at the fix's stamp. Because the propagation adds known displacements,
// the correction at that time shifts every later estimate by the same amount, so it is applied
// to the current state directly (the covariance uses the one at the stamp).
#pragma once
#include <Eigen/Dense>
#include <deque>
#include <limits>

namespace hrov_nav {

struct NavParams {
  double dvl_sigma_m_s = 0.02;     // process noise from the DVL velocity
  double no_dvl_sigma_m_s = 0.3;   // process noise while the DVL has no bottom lock
  double usbl_sigma_m = 1.0;       // USBL horizontal position noise (1 sigma)
  double usbl_gate_sigma = 5.0;    // fixes further than this many sigmas are rejected
  double dvl_timeout_s = 1.0;      // older DVL data counts as a dropout
  double history_s = 10.0;         // how far back a late fix may refer
  double initial_sigma_m = 2.0;
  void validate() const;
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
  const NavEstimate& ahrs(double t, double roll, double pitch, double yaw, double p, double q, double r);
  // Returns false when the fix is rejected (outside the gate, too old, not finite).
  bool usbl(double stamp, double north, double east);

  const NavEstimate& estimate() const { return est_; }
  unsigned rejectedFixes() const { return rejected_; }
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
};

}  // namespace hrov_nav
