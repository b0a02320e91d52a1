// Gradient-deficient ANCF beam element kernels (thesis section 5.1, 5.2.1; appendix C).
// Element nodal coordinates e = [r_l, r_l,x, r_r, r_r,x] (12) are viewed as a 3x4 matrix E whose
// columns are those four 3-vectors, so that r(x) = S(x) e = E s(xi) with s = [S1 S2 S3 S4]^T.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cmath>

namespace hrov_tether {

/// Axial constitutive law of the cable (the axial strain in the strain energy of (5.3)).
///  kEngineering (default, ours): eps = |r_x| - 1, tension EA eps: EA as a cable's axial stiffness
///    is specified (force per relative elongation), as in MoorDyn and Irvine's elastic catenary.
///  kGreen: the thesis's eps11 = (r_x^T r_x - 1) / 2 (5.3); its tension EA eps11 |r_x| is
///    (1 + eps)(1 + eps/2) times the engineering one, +3.0 % at 2 % stretch, +4.5 % at 3 %.
enum class AxialStrain { kEngineering, kGreen };

/// Axial point load of (5.3) divided by EA: the elastic force on r_x is -EA n r_x (integrated with
/// s_x^T), n = d(strain energy density / EA)/d(r_x) along r_x, plus the Kelvin-Voigt term
/// beta * strain rate on the same direction. rx2 = |r_x|^2, rx_rxd = r_x . r_x_dot.
inline double axialForceFactor(double rx2, double rx_rxd, double beta_s, AxialStrain law) {
  if (law == AxialStrain::kGreen) return 0.5 * (rx2 - 1.0) + beta_s * rx_rxd;  // eps11, d eps11/dt
  const double inv = 1.0 / std::sqrt(rx2);           // eps = |r_x| - 1, d eps/d r_x = r_x/|r_x|
  return (1.0 - inv) + beta_s * rx_rxd * inv * inv;  // (eps + beta eps_dot) / |r_x|
}

/// Axial strain energy density divided by EA: eps^2 / 2 of the chosen law.
inline double axialEnergyDensity(double rx2, AxialStrain law) {
  const double eps = law == AxialStrain::kGreen ? 0.5 * (rx2 - 1.0) : std::sqrt(rx2) - 1.0;
  return 0.5 * eps * eps;
}

using Vector4d = Eigen::Matrix<double, 4, 1>;
using Matrix34d = Eigen::Matrix<double, 3, 4>;
using Matrix4d = Eigen::Matrix<double, 4, 4>;

/// Gauss-Legendre rule on [-1, 1] (Table C.1); n in {3, 4, 5}.
struct GaussRule {
  int n = 0;
  std::array<double, 5> points{};
  std::array<double, 5> weights{};
  static GaussRule make(int n);
};

/// Shape functions (5.2) and their x-derivatives at xi = x / l.
struct ShapeValues {
  Vector4d s;    // S1..S4
  Vector4d sx;   // dS/dx
  Vector4d sxx;  // d2S/dx2
};
ShapeValues shapeFunctions(double xi, double l);

/// One quadrature point on an element of length l: shape values and weight (w * l / 2 already
/// includes the Jacobian of (C.2) from [-1,1] to [0,l]).
struct QuadPoint {
  ShapeValues sv;
  double w = 0.0;
};

/// Precomputed quadrature tables for an element of length l.
struct ElementQuadrature {
  std::array<QuadPoint, 5> pts{};
  int n = 0;
  static ElementQuadrature make(int n_points, double l);
};

/// Scalar consistent mass matrix m_ab = rho*A * int S_a S_b dx; the 12x12 element mass matrix
/// (5.18) is m (x) I3.
Matrix4d scalarMassMatrix(double mass_per_length, const ElementQuadrature& q);

/// Accumulates into Q (3x4 layout, same as E) the generalized elastic force Q^e of (5.3), i.e. the
/// gradient of the strain energy (it enters (5.20) with a minus sign): axial part with the
/// `axial` rule (5 points), bending part with the `bending` rule (3 points), plus the optional
/// Kelvin-Voigt axial damping beta*EA*eps_dot. Edot may be null when beta_s == 0.
void addElasticForce(const Matrix34d& E, const Matrix34d* Edot, double EA, double EI, double beta_s,
                     const ElementQuadrature& axial, const ElementQuadrature& bending, Matrix34d* Q,
                     AxialStrain law = AxialStrain::kEngineering);

/// Strain energy int EA/2 eps^2 + EI/2 k^2 dx with the same quadrature as the forces.
double elasticEnergy(const Matrix34d& E, double EA, double EI, const ElementQuadrature& axial,
                     const ElementQuadrature& bending, AxialStrain law = AxialStrain::kEngineering);

/// Curvature magnitude k = |r_x x r_xx| / |r_x|^3 (5.3).
double curvature(const Eigen::Vector3d& rx, const Eigen::Vector3d& rxx);

}  // namespace hrov_tether
