#include "hrov_sim/vehicle_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "hrov_common/angles.h"

namespace hrov_sim {

void VehicleParams::validate() const {
  auto fin = [](double v, const char* n) {
    if (!std::isfinite(v))
      throw std::invalid_argument(std::string("vehicle parameter '") + n + "' is not finite");
  };
  fin(m, "m");
  fin(iz, "iz");
  fin(x_udot, "x_udot");
  fin(y_vdot, "y_vdot");
  fin(z_wdot, "z_wdot");
  fin(n_rdot, "n_rdot");
  fin(x_u, "x_u");
  fin(y_v, "y_v");
  fin(z_w, "z_w");
  fin(n_r, "n_r");
  fin(x_uu, "x_uu");
  fin(y_vv, "y_vv");
  fin(z_ww, "z_ww");
  fin(n_rr, "n_rr");
  fin(net_weight_n, "net_weight_n");
  if (m <= 0) throw std::invalid_argument("vehicle parameter 'm' must be > 0");
  if (mu() <= 0 || mv() <= 0 || mw() <= 0)
    throw std::invalid_argument(
        "vehicle parameters: m - X_udot, m - Y_vdot, m - Z_wdot must be > 0");
  if (mr() <= 0)
    throw std::invalid_argument(
        "vehicle parameters: Iz - N_rdot must be > 0 (see the note on N_rdot in vehicle_model.h)");
  if (x_u > 0 || y_v > 0 || z_w > 0 || n_r > 0 || x_uu > 0 || y_vv > 0 || z_ww > 0 || n_rr > 0)
    throw std::invalid_argument(
        "vehicle parameters: damping derivatives (X_u, X_uu, ...) must be <= 0");
}

VehicleState VehicleState::fromVec(const Eigen::Matrix<double, 8, 1>& s) {
  VehicleState v;
  v.x = s[0];
  v.y = s[1];
  v.z = s[2];
  v.psi = s[3];
  v.u = s[4];
  v.v = s[5];
  v.w = s[6];
  v.r = s[7];
  return v;
}

VehicleModel::VehicleModel(const VehicleParams& p) : p_(p) { p_.validate(); }

Eigen::Matrix<double, 8, 1> VehicleModel::derivative(const Eigen::Matrix<double, 8, 1>& s,
                                                     const VehicleInput& in) const {
  const double psi = s[3], u = s[4], v = s[5], w = s[6], r = s[7];
  const double c = std::cos(psi), sn = std::sin(psi);
  // Water velocity in {B}: rotate the NED current by -psi (roll = pitch = 0).
  const double uc = c * in.current_ned.x() + sn * in.current_ned.y();
  const double vc = -sn * in.current_ned.x() + c * in.current_ned.y();
  const double wc = in.current_ned.z();
  const double ur = u - uc, vr = v - vc, wr = w - wc;
  const Eigen::Matrix<double, 6, 1> tau = in.tau + in.tau_ext;
  const double tu = tau[0], tv = tau[1], tw = tau[2], tr = tau[5];
  Eigen::Matrix<double, 8, 1> d;
  // Kinematics, eq. (2.13) plus z_dot = w.
  d[0] = u * c - v * sn;
  d[1] = u * sn + v * c;
  d[2] = w;
  d[3] = r;
  if (p_.linear) {
    // Eq. (2.20): linear damping only, no cross terms.
    const double du = -p_.x_u, dv = -p_.y_v, dr = -p_.n_r;
    d[4] = (tu - du * ur) / p_.mu();
    d[5] = (tv - dv * vr) / p_.mv();
    d[7] = (tr - dr * r) / p_.mr();
    d[6] = (tw - (-p_.z_w) * wr - p_.net_weight_n) / p_.mw();
  } else {
    // Eq. (2.18) with the heave of eqs. (2.16)-(2.17).
    d[4] = (tu + p_.mv() * vr * r - p_.du(ur) * ur) / p_.mu();
    d[5] = (tv - p_.mu() * ur * r - p_.dv(vr) * vr) / p_.mv();
    // Sway: eq. (2.14) prints "m_v v_dot - m_u u r" and eq. (2.18) "+ m_u u r" on the right.
    // With the surge row (- m_v v r) and the yaw row (- m_uv u v) as printed, the Coriolis
    // matrix is skew-symmetric (does no work: u(-m_v v r) + v(m_u u r) + r(m_v - m_u) u v = 0)
    // only with "+ m_u u r" on the left, as in Fossen's model. The printed sign would pump
    // energy into sway during every turn, so we use v_dot = (tau_v - m_u u r - d_v v) / m_v.
    d[7] = (tr + p_.muv() * ur * vr - p_.dr(r) * r) / p_.mr();
    d[6] = (tw - p_.dw(wr) * wr - p_.net_weight_n) / p_.mw();
  }
  return d;
}

VehicleState VehicleModel::step(const VehicleState& s0, const VehicleInput& in, double dt) const {
  const Eigen::Matrix<double, 8, 1> y = s0.vec();
  const Eigen::Matrix<double, 8, 1> k1 = derivative(y, in);
  const Eigen::Matrix<double, 8, 1> k2 = derivative(y + 0.5 * dt * k1, in);
  const Eigen::Matrix<double, 8, 1> k3 = derivative(y + 0.5 * dt * k2, in);
  const Eigen::Matrix<double, 8, 1> k4 = derivative(y + dt * k3, in);
  VehicleState s = VehicleState::fromVec(y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4));
  s.psi = hrov::wrapPi(s.psi);
  return s;
}

}  // namespace hrov_sim
