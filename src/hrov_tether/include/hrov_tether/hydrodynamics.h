// Hydrodynamic loads on the cable centreline (thesis section 5.2.3, eqs. 5.5-5.13).
// The per-point kernels are inline: they run 30 times per force evaluation (6 elements x 5 Gauss
// points, (5.13)) and inlining them into the element loop is a large part of the step's speed.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace hrov_tether {

namespace detail {
/// Throws std::invalid_argument naming the Reynolds number (kept out of line: cold path).
[[noreturn]] void throwBadReynolds(double re);
}  // namespace detail

/// Drag coefficient C_d(Re_n) of (5.11) with S from (5.12). Re_n must be > 0. Above 1e5 (out of
/// the thesis's range) the third branch is continued.
inline double dragCoefficient(double re) {
  if (!(re > 0.0)) detail::throwBadReynolds(re);
  if (re <= 1.0) {
    // Eq. (5.11) first branch with S of (5.12) (Stokes/Lamb regime).
    const double S = -0.077215665 + std::log(8.0 / re);
    return 8.0 * M_PI / (re * S) * (1.0 - 0.87 / (S * S));
  }
  if (re <= 30.0) return 1.45 + 8.55 / std::pow(re, 0.90);  // (5.11) second branch
  return 1.1 + 4.0 / std::sqrt(re);                         // (5.11) third branch (and beyond 1e5)
}

/// Loading functions (5.8) of the relative angle eta in [0, pi/2].
inline double loadingTangential(double eta) {
  // Eq. (5.8), f_t (Driscoll and Nahon), Horner form.
  return 0.01 * (2.008 +
                 eta * (-0.385 + eta * (1.9159 + eta * (-4.1615 + eta * (3.5064 - 1.1873 * eta)))));
}
double loadingNormal(double eta);

/// Relative angle (5.9) from |V_R,n| and |V_R,t| (both >= 0): atan2(vn, vt) in [0, pi/2],
/// polynomial approximation with |error| <= 2e-8 rad.
inline double relativeAngle(double vn, double vt) {
  // Abramowitz & Stegun 4.4.49 for atan on [0, 1] (|error| <= 2e-8 rad); ~5x cheaper than
  // std::atan2.
  auto atan01 = [](double x) {
    const double x2 = x * x;
    return x * (1.0 +
                x2 * (-0.3333314528 +
                      x2 * (0.1999355085 +
                            x2 * (-0.1420889944 +
                                  x2 * (0.1065626393 +
                                        x2 * (-0.0752896400 +
                                              x2 * (0.0429096138 +
                                                    x2 * (-0.0161657367 + x2 * 0.0028662257))))))));
  };
  if (vn <= 0.0 && vt <= 0.0) return 0.0;
  return vn <= vt ? atan01(vn / vt) : 0.5 * M_PI - atan01(vt / vn);
}

/// Drag law of the cable (ours, issue 15; TetherParams::drag_law, `cable.drag_law`).
///  kThesis (default): (5.6)-(5.12), a Reynolds-dependent C_d(Re_n) (5.11) and the loading
///    functions f_t, f_n (5.8) of the relative angle eta (Driscoll and Nahon).
///  kConstantCoefficients: MoorDyn's law (MoorDyn v2 Line::getStateDeriv, line-type columns Cd and
///    CdAx), two constant coefficients on the normal and tangential relative velocity,
///      f_D = -1/2 rho_w d_c (Cd |V_R,n| V_R,n + CdAx pi |V_R,t| V_R,t)
///    (the tangential drag acts on the wetted perimeter pi d_c, the normal one on the diameter).
///    Not the thesis's model: it is there to compare the two codes with the same physics.
enum class DragLaw { kThesis, kConstantCoefficients };

struct DragConstants {
  double water_density = 1023.0;
  double diameter = 0.004;
  double kinematic_viscosity = 9.1e-7;
  double reynolds_floor = 30.0;
  // dragCoefficient(reynolds_floor) if already known (> 0), so dragForceBatch need not evaluate
  // it (a pow() per call) every time; <= 0: computed.
  double cd_at_floor = 0.0;
  DragLaw law = DragLaw::kThesis;
  double cd_normal = 1.235;   // Cd of kConstantCoefficients (ignored by kThesis)
  double cd_axial = 0.01183;  // CdAx of kConstantCoefficients (ignored by kThesis)
};

/// MoorDyn's constant-coefficient drag per unit length (DragLaw::kConstantCoefficients) at a point
/// with slope r_x and relative velocity V_R = r_dot - U: V_R,t = r_x r_x^T / |r_x|^2 V_R as (5.6),
/// V_R,n = V_R - V_R,t, f_D = -1/2 rho_w d_c (Cd |V_R,n| V_R,n + CdAx pi |V_R,t| V_R,t).
template <typename RX, typename VR>
inline Eigen::Vector3d constantCoefficientDrag(const Eigen::MatrixBase<RX>& rx,
                                               const Eigen::MatrixBase<VR>& vr,
                                               const DragConstants& c) {
  const Eigen::Vector3d vt = (rx.dot(vr) / rx.squaredNorm()) * rx;
  const Eigen::Vector3d vn = vr - vt;
  const double h = -0.5 * c.water_density * c.diameter;
  return (h * c.cd_normal * vn.norm()) * vn + (h * M_PI * c.cd_axial * vt.norm()) * vt;
}

/// Drag force per unit length f_D (5.7) at a point with slope r_x and relative velocity
/// V_R = r_dot - U (5.6). Returns zero for a vanishing relative velocity. With
/// c.law == kConstantCoefficients: constantCoefficientDrag (MoorDyn's law) instead.
template <typename RX, typename VR>
inline Eigen::Vector3d dragForcePerLength(const Eigen::MatrixBase<RX>& rx,
                                          const Eigen::MatrixBase<VR>& vr, const DragConstants& c) {
  if (c.law == DragLaw::kConstantCoefficients) return constantCoefficientDrag(rx, vr, c);
  const double vr2 = vr.squaredNorm();
  if (vr2 < 1e-24) return Eigen::Vector3d::Zero();
  // Eq. (5.6): V_R,t = r_x r_x^T / |r_x|^2 V_R, V_R,n = V_R - V_R,t.
  const Eigen::Vector3d vt = (rx.dot(vr) / rx.squaredNorm()) * rx;
  const Eigen::Vector3d vn = vr - vt;
  const double vr_n = std::sqrt(vr2);
  const double vt_n = vt.norm();
  const double vn_n = vn.norm();
  // Eq. (5.9): cos(eta) = V_R,t . V_R / (|V_R,t||V_R|) = |V_R,t| / |V_R| since V_R,t.V_R =
  // |V_R,t|^2. atan2(|V_R,n|, |V_R,t|) gives the same angle in [0, pi/2] without the loss of
  // accuracy of acos near 0.
  const double eta = relativeAngle(vn_n, vt_n);
  const double cos_e = vt_n / vr_n, sin_e = vn_n / vr_n;
  const double ft = loadingTangential(eta);
  // f_n of (5.8) written with cos(eta), sin(eta) already known (no trig calls):
  // cos 2eta = c^2 - s^2, sin 2eta = 2 s c.
  const double fn =
      0.5 + 0.1 * (sin_e - cos_e) - 0.4 * (cos_e * cos_e - sin_e * sin_e) - 0.22 * sin_e * cos_e;
  // Eq. (5.12) with the floor documented in TetherParams::reynolds_floor. (A NaN Re_n is passed
  // on to dragCoefficient, which refuses it.)
  const double re_raw = c.diameter * vn_n / c.kinematic_viscosity;
  const double re = re_raw < c.reynolds_floor ? c.reynolds_floor : re_raw;
  // Eq. (5.10): D_f = -1/2 rho_w C_d d_c |V_R|^2 (negative: the force opposes V_R).
  const double Df = -0.5 * c.water_density * dragCoefficient(re) * c.diameter * vr2;
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  // Eq. (5.7): f_D = D_f f_t t_hat + D_f f_n n_hat.
  if (vt_n > 1e-12 * vr_n) f += (Df * ft / vt_n) * vt;
  if (vn_n > 1e-12 * vr_n) f += (Df * fn / vn_n) * vn;
  return f;
}

/// Batch form of dragForcePerLength for n points given as structure of arrays (rx*, vr*: slope
/// and relative velocity components; f*: output). Same formulas ((5.6)-(5.12)) arranged without
/// branches so that the compiler vectorises the loop (the divisions and square roots of the drag
/// law dominate the cable's force evaluation). Results agree with dragForcePerLength to rounding
/// (tested). Requires reynolds_floor > 0. c.law == kConstantCoefficients: constantCoefficientDrag
/// at every point (its own loop, also branch-free).
void dragForceBatch(int n, const double* rx_x, const double* rx_y, const double* rx_z,
                    const double* vr_x, const double* vr_y, const double* vr_z,
                    const DragConstants& c, double* f_x, double* f_y, double* f_z);

}  // namespace hrov_tether
