// Inner loops of the inner-outer architecture (thesis section 2.8, Fig. 2.3 / 7.1): surge,
// sway, heave, depth, yaw and yaw-rate controllers turning references into a generalised
// force in {B}. A reference older than the timeout (default 1 s) disables its loop: zero
// output and a reset integrator, so nothing keeps driving on stale commands.
#pragma once
#include <Eigen/Dense>

#include "hrov_control/pid.h"

namespace hrov_control {

struct Measured {  // from the navigation filter
  double depth = 0, yaw = 0, u = 0, v = 0, w = 0, r = 0;
};

struct Reference {
  double value = 0.0;
  bool valid = false;
  double stamp = -1e9;  // time the source produced it, s
};

struct InnerRefs {
  Reference surge, sway, heave, depth, yaw, yaw_rate;
};

struct InnerLoopParams {
  PidGains surge{40.0, 6.0, 0.0, -60.0, 60.0};
  PidGains sway{40.0, 6.0, 0.0, -60.0, 60.0};
  PidGains heave{40.0, 6.0, 0.0, -60.0, 60.0};
  PidGains depth{25.0, 1.5, 40.0, -50.0, 50.0};
  PidGains yaw{2.0, 0.05, 2.5, -8.0, 8.0};
  PidGains yaw_rate{4.0, 1.0, 0.0, -8.0, 8.0};
  double timeout_s = 1.0;
  // The depth loop follows a reference ramped at this rate towards the requested depth
  // (trajectory shaping: a 20 m step is flown at constant heave speed, without the integral
  // winding up and the overshoot that follow a raw step), and integrates only within
  // depth_integral_band_m of the ramped reference.
  double depth_ref_rate_m_s = 0.3;
  double depth_integral_band_m = 1.0;
  // Hydrodynamic feedforward d(x) x of the reference (eq. 2.15), from Table 2.2.
  double x_u = -1.17, x_uu = -46.27, y_v = -1.17, y_vv = -46.27, z_w = -1.11, z_ww = -50.28,
         n_r = -0.5, n_rr = -1.0;
  void validate() const;
};

struct LoopActivity {
  bool surge = false, sway = false, heave = false, depth = false, yaw = false, yaw_rate = false;
};

class InnerLoops {
 public:
  explicit InnerLoops(const InnerLoopParams& p);
  // Returns tau = [X, Y, Z, K, M, N] in {B}. Depth takes precedence over heave when both are
  // valid (and yaw rate over yaw): the joystick sends rates, autonomy sends positions.
  Eigen::Matrix<double, 6, 1> update(const InnerRefs& refs, const Measured& m, double now,
                                     double dt);
  const LoopActivity& active() const { return active_; }
  void reset();
  // Clears the integrators of the speed loops (surge, sway, heave, yaw rate) but keeps those
  // of depth and heading, which hold the vehicle's trim (net buoyancy, thruster asymmetry).
  // Called when the references change source: an integral wound up against, e.g., a taut
  // cable while the mission drove must not push the vehicle once another source takes over.
  void resetSpeedIntegrators();

 private:
  bool fresh(const Reference& r, double now) const;
  InnerLoopParams p_;
  Pid surge_, sway_, heave_, depth_, yaw_, yaw_rate_;
  LoopActivity active_;
  double depth_cmd_ = 0.0;  // ramped depth reference
  bool depth_was_active_ = false;
};

}  // namespace hrov_control
