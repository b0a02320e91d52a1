// Hydrodynamic loads on the cable centreline (thesis section 5.2.3, eqs. 5.5-5.13).
#pragma once

#include <Eigen/Core>

namespace hrov_tether {

/// Drag coefficient C_d(Re_n) of (5.11) with S from (5.12). Re_n must be > 0. Above 1e5 (out of
/// the thesis's range) the third branch is continued.
double dragCoefficient(double reynolds_normal);

/// Loading functions (5.8) of the relative angle eta in [0, pi/2].
double loadingTangential(double eta);
double loadingNormal(double eta);

/// Relative angle (5.9) from |V_R,n| and |V_R,t| (both >= 0): atan2(vn, vt) in [0, pi/2],
/// polynomial approximation with |error| <= 2e-8 rad.
double relativeAngle(double vn, double vt);

struct DragConstants {
  double water_density = 1023.0;
  double diameter = 0.004;
  double kinematic_viscosity = 9.1e-7;
  double reynolds_floor = 30.0;
};

/// Drag force per unit length f_D (5.7) at a point with slope r_x and relative velocity
/// V_R = r_dot - U (5.6). Returns zero for a vanishing relative velocity.
Eigen::Vector3d dragForcePerLength(const Eigen::Vector3d& rx, const Eigen::Vector3d& v_rel,
                                   const DragConstants& c);

}  // namespace hrov_tether
