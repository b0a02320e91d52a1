// BlueROV2 Heavy dynamics (thesis sections 2.4-2.6): the nonlinear horizontal model of
// eq. (2.18), the decoupled heave of eqs. (2.16)-(2.17) and, on request, the linear model of
// eq. (2.20). Roll and pitch are kept at zero as the thesis assumes (section 2.4).
#pragma once
#include <Eigen/Dense>

namespace hrov_sim {

// Table 2.2 and section 2.5. Names follow SNAME; units in the comments.
struct VehicleParams {
  double m = 11.5;         // kg
  double iz = 0.245;       // kg m^2
  double x_udot = -27.08;  // kg
  double y_vdot = -25.95;  // kg
  double z_wdot = -29.91;  // kg
  // Table 2.2 prints N_rdot = +1.00 kg m^2. With m_r = Iz - N_rdot (eq. 2.15) that gives
  // m_r = -0.755 kg m^2, a negative yaw inertia whose yaw dynamics diverge. Added-mass
  // derivatives are negative like the other three, so we read the sign as a typo: -1.00.
  double n_rdot = -1.00;  // kg m^2
  double x_u = -1.17;     // kg/s
  double y_v = -1.17;     // kg/s
  double z_w = -1.11;     // kg/s
  double n_r = -0.5;      // kg m/s
  double x_uu = -46.27;   // kg/m
  double y_vv = -46.27;   // kg/m
  double z_ww = -50.28;   // kg/m
  double n_rr = -1.0;     // kg m
  // Net weight minus buoyancy g_w of eq. (2.16), N, positive = sinks. The thesis gives no
  // value; a BlueROV is trimmed slightly positive (rises when the thrusters stop).
  double net_weight_n = -0.5;
  bool linear = false;  // eq. (2.20) instead of eq. (2.18)

  // Coefficients of eq. (2.15) / (2.17).
  double mu() const { return m - x_udot; }
  double mv() const { return m - y_vdot; }
  double mr() const { return iz - n_rdot; }
  double mw() const { return m - z_wdot; }
  double muv() const { return mu() - mv(); }
  double du(double u) const { return -x_u - x_uu * std::abs(u); }
  double dv(double v) const { return -y_v - y_vv * std::abs(v); }
  double dr(double r) const { return -n_r - n_rr * std::abs(r); }
  double dw(double w) const { return -z_w - z_ww * std::abs(w); }

  void validate() const;  // throws std::invalid_argument naming the bad value
};

// State of the planar + heave model: position in {I} (NED), velocities in {B} (FRD).
struct VehicleState {
  double x = 0, y = 0, z = 0, psi = 0;  // m, m, m (down), rad
  double u = 0, v = 0, w = 0, r = 0;    // m/s, m/s, m/s, rad/s
  Eigen::Matrix<double, 8, 1> vec() const {
    return (Eigen::Matrix<double, 8, 1>() << x, y, z, psi, u, v, w, r).finished();
  }
  static VehicleState fromVec(const Eigen::Matrix<double, 8, 1>& s);
};

// Inputs held constant over one integration step.
struct VehicleInput {
  Eigen::Matrix<double, 6, 1> tau = Eigen::Matrix<double, 6, 1>::Zero();  // thrusters, {B}
  Eigen::Matrix<double, 6, 1> tau_ext =
      Eigen::Matrix<double, 6, 1>::Zero();                // e.g. tether, eq. (5.25)
  Eigen::Vector3d current_ned = Eigen::Vector3d::Zero();  // water velocity in {I}, m/s
};

class VehicleModel {
 public:
  explicit VehicleModel(const VehicleParams& p);
  const VehicleParams& params() const { return p_; }

  // Time derivative of the state (eq. 2.18 or 2.20, with eq. 2.13 kinematics). Hydrodynamic
  // damping and added-mass Coriolis terms act on the velocity relative to the water; the
  // kinematics integrate the velocity over ground.
  Eigen::Matrix<double, 8, 1> derivative(const Eigen::Matrix<double, 8, 1>& s,
                                         const VehicleInput& in) const;
  // Fixed-step classic RK4.
  VehicleState step(const VehicleState& s, const VehicleInput& in, double dt) const;

 private:
  VehicleParams p_;
};

}  // namespace hrov_sim
