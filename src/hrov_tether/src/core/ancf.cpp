#include "hrov_tether/ancf.h"

#include <Eigen/Geometry>

#include <cmath>
#include <stdexcept>
#include <string>

namespace hrov_tether {

GaussRule GaussRule::make(int n) {
  // Table C.1 (the closed forms printed there, evaluated in double precision).
  GaussRule g;
  g.n = n;
  if (n == 3) {
    const double p = std::sqrt(3.0 / 5.0);
    g.points = {-p, 0.0, p, 0.0, 0.0};
    g.weights = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0, 0.0, 0.0};
  } else if (n == 4) {
    const double a = std::sqrt(3.0 / 7.0 - 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
    const double b = std::sqrt(3.0 / 7.0 + 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
    const double wa = (18.0 + std::sqrt(30.0)) / 36.0;
    const double wb = (18.0 - std::sqrt(30.0)) / 36.0;
    g.points = {-b, -a, a, b, 0.0};
    g.weights = {wb, wa, wa, wb, 0.0};
  } else if (n == 5) {
    const double a = std::sqrt(5.0 - 2.0 * std::sqrt(10.0 / 7.0)) / 3.0;
    const double b = std::sqrt(5.0 + 2.0 * std::sqrt(10.0 / 7.0)) / 3.0;
    const double wa = (322.0 + 13.0 * std::sqrt(70.0)) / 900.0;
    const double wb = (322.0 - 13.0 * std::sqrt(70.0)) / 900.0;
    g.points = {-b, -a, 0.0, a, b};
    g.weights = {wb, wa, 128.0 / 225.0, wa, wb};
  } else {
    throw std::invalid_argument("GaussRule: only 3, 4 or 5 points (Table C.1), got " +
                                std::to_string(n));
  }
  return g;
}

ShapeValues shapeFunctions(double xi, double l) {
  // Thesis eq. (5.2) and its derivatives with d/dx = (1/l) d/dxi.
  const double x2 = xi * xi, x3 = x2 * xi;
  ShapeValues v;
  v.s << 1.0 - 3.0 * x2 + 2.0 * x3, l * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, l * (-x2 + x3);
  v.sx << (-6.0 * xi + 6.0 * x2) / l, 1.0 - 4.0 * xi + 3.0 * x2, (6.0 * xi - 6.0 * x2) / l,
      -2.0 * xi + 3.0 * x2;
  v.sxx << (-6.0 + 12.0 * xi) / (l * l), (-4.0 + 6.0 * xi) / l, (6.0 - 12.0 * xi) / (l * l),
      (-2.0 + 6.0 * xi) / l;
  return v;
}

ElementQuadrature ElementQuadrature::make(int n_points, double l) {
  const GaussRule g = GaussRule::make(n_points);
  ElementQuadrature q;
  q.n = n_points;
  for (int i = 0; i < n_points; ++i) {
    // Eq. (C.2) on [0, l]: x = l/2 (x_i + 1), dx = l/2 dx_i.
    const double xi = 0.5 * (g.points[i] + 1.0);
    q.pts[i].sv = shapeFunctions(xi, l);
    q.pts[i].w = 0.5 * l * g.weights[i];
  }
  return q;
}

Matrix4d scalarMassMatrix(double mass_per_length, const ElementQuadrature& q) {
  // Eq. (5.18): M_i = int rho_c A S^T S dx = (int rho_c A s s^T dx) (x) I3.
  Matrix4d m = Matrix4d::Zero();
  for (int i = 0; i < q.n; ++i)
    m += q.pts[i].w * mass_per_length * q.pts[i].sv.s * q.pts[i].sv.s.transpose();
  return m;
}

double curvature(const Eigen::Vector3d& rx, const Eigen::Vector3d& rxx) {
  const double n = rx.norm();
  return rx.cross(rxx).norm() / (n * n * n);
}

void addElasticForce(const Matrix34d& E, const Matrix34d* Edot, double EA, double EI, double beta_s,
                     const ElementQuadrature& axial, const ElementQuadrature& bending, Matrix34d* Q,
                     AxialStrain law) {
  // Axial term of (5.3): int EA eps (d eps/de)^T dx. Thesis (kGreen): eps11 = (r_x.r_x - 1)/2,
  // d eps11/de = r_x^T S_x, so the contribution to the 3x4 layout is EA eps r_x s_x^T; with
  // eps = |r_x| - 1 (kEngineering) d eps/de = r_x^T S_x / |r_x| (axialForceFactor).
  for (int i = 0; i < axial.n; ++i) {
    const QuadPoint& p = axial.pts[i];
    const Eigen::Vector3d rx = E * p.sv.sx;
    const double rxd = (Edot != nullptr && beta_s > 0.0) ? rx.dot(*Edot * p.sv.sx) : 0.0;
    const double n = axialForceFactor(rx.squaredNorm(), rxd, beta_s, law);
    Q->noalias() += (p.w * EA * n) * rx * p.sv.sx.transpose();
  }
  // Bending term of (5.3): int EI k (dk/de)^T dx = int EI/2 d(k^2)/de dx. Working with k^2 avoids
  // the 0/0 of dk/de at k = 0. With a = r_x, b = r_xx, g = a x b, G = |g|^2, A2 = |a|^2,
  // k^2 = G / A2^3,  dG/da = 2 b x g,  dG/db = 2 g x a, so
  // d(k^2)/da = 2/A2^3 (b x g - 3 G a / A2),  d(k^2)/db = 2/A2^3 (g x a),
  // and a = E s_x, b = E s_xx give the 3x4 layout d(k^2)/da s_x^T + d(k^2)/db s_xx^T.
  for (int i = 0; i < bending.n; ++i) {
    const QuadPoint& p = bending.pts[i];
    const Eigen::Vector3d a = E * p.sv.sx;
    const Eigen::Vector3d b = E * p.sv.sxx;
    const Eigen::Vector3d g = a.cross(b);
    const double A2 = a.squaredNorm();
    const double G = g.squaredNorm();
    const double inv3 = 1.0 / (A2 * A2 * A2);
    const double c = p.w * EI * inv3;  // EI/2 * 2/A2^3 * w
    const Eigen::Vector3d da = c * (b.cross(g) - (3.0 * G / A2) * a);
    const Eigen::Vector3d db = c * g.cross(a);
    Q->noalias() += da * p.sv.sx.transpose() + db * p.sv.sxx.transpose();
  }
}

double elasticEnergy(const Matrix34d& E, double EA, double EI, const ElementQuadrature& axial,
                     const ElementQuadrature& bending, AxialStrain law) {
  double u = 0.0;
  for (int i = 0; i < axial.n; ++i) {
    const Eigen::Vector3d rx = E * axial.pts[i].sv.sx;
    u += axial.pts[i].w * EA * axialEnergyDensity(rx.squaredNorm(), law);
  }
  for (int i = 0; i < bending.n; ++i) {
    const Eigen::Vector3d a = E * bending.pts[i].sv.sx;
    const Eigen::Vector3d b = E * bending.pts[i].sv.sxx;
    const double A2 = a.squaredNorm();
    u += bending.pts[i].w * 0.5 * EI * a.cross(b).squaredNorm() / (A2 * A2 * A2);
  }
  return u;
}

}  // namespace hrov_tether
