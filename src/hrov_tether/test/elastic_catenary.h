// Reference elastic catenary (test-only): a perfectly flexible, extensible cable under its own
// submerged weight between two points in a vertical plane, no current. Independent of the ANCF
// code: it integrates the exact equilibrium along the unstretched arc length s:
//   tension vector T(s) = (H, V0 - w s)   (horizontal along the chord's horizontal direction,
//                                          vertical +down, w = submerged weight per unstretched m)
//   dX/ds = lambda H / |T|,  dz/ds = lambda V / |T|,  lambda = stretch from the constitutive law,
// and solves (H, V0) so that the end lands on the vehicle. With the linear law
// lambda = 1 + |T|/EA this is Irvine's elastic catenary; with kGreen the law of the ANCF axial
// strain eps11 = (lambda^2 - 1)/2, i.e. |T| = EA lambda (lambda^2 - 1)/2.
#pragma once

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace hrov_tether_test {

enum class StrainLaw { kLinear, kGreen };

struct CatenaryResult {
  double H = 0.0;         // horizontal tension (N), constant
  double V0 = 0.0;        // vertical tension at the upper (first) end, +down (N)
  double V_end = 0.0;     // V0 - w L
  double lowest_z = 0.0;  // largest z along the cable relative to the first end
  int iterations = 0;
};

class ElasticCatenary {
 public:
  ElasticCatenary(double length, double w, double EA, StrainLaw law)
      : L_(length), w_(w), EA_(EA), law_(law) {}

  double stretch(double T) const {
    if (law_ == StrainLaw::kLinear) return 1.0 + T / EA_;
    double lam = 1.0 + T / EA_;
    for (int i = 0; i < 50; ++i) {  // Newton on EA lam (lam^2 - 1)/2 - T = 0
      const double f = 0.5 * EA_ * lam * (lam * lam - 1.0) - T;
      const double df = 0.5 * EA_ * (3.0 * lam * lam - 1.0);
      const double d = f / df;
      lam -= d;
      if (std::abs(d) < 1e-15) break;
    }
    return lam;
  }

  /// End point (X, z) for given (H, V0), and the largest z on the way.
  Eigen::Vector2d endPoint(double H, double V0, double* zmax = nullptr) const {
    const double gp[5] = {-0.906179845938664, -0.538469310105683, 0.0, 0.538469310105683,
                          0.906179845938664};
    const double gw[5] = {0.236926885056189, 0.478628670499366, 0.568888888888889,
                          0.478628670499366, 0.236926885056189};
    const int panels = 400;
    const double ds = L_ / panels;
    Eigen::Vector2d p(0, 0);
    double zm = 0.0;
    for (int k = 0; k < panels; ++k) {
      for (int i = 0; i < 5; ++i) {
        const double s = (k + 0.5 * (gp[i] + 1.0)) * ds;
        const double V = V0 - w_ * s;
        const double T = std::hypot(H, V);
        const double lam = stretch(T);
        p += 0.5 * ds * gw[i] * lam * Eigen::Vector2d(H / T, V / T);
      }
      zm = std::max(zm, p.y());
    }
    if (zmax) *zmax = zm;
    return p;
  }

  /// h: horizontal distance (> 0), v: depth of the end below the start (may be negative).
  CatenaryResult solve(double h, double v) const {
    const double chord = std::hypot(h, v);
    double H, V0;
    if (chord < 0.999 * L_) {  // inextensible catenary guess
      const double target = std::sqrt(L_ * L_ - v * v) / h;
      double lo = 1e-9, hi = 1.0;
      while (std::sinh(hi) / hi < target) hi *= 2.0;
      for (int i = 0; i < 200; ++i) {
        const double m = 0.5 * (lo + hi);
        (std::sinh(m) / m < target ? lo : hi) = m;
      }
      const double a = h / (lo + hi);  // h / (2u)
      const double Xm = 0.5 * h + a * std::asinh(v / (2.0 * a * std::sinh(h / (2.0 * a))));
      H = w_ * a;
      V0 = H * std::sinh(Xm / a);
    } else {
      const double T = EA_ * std::max(1e-4, chord / L_ - 1.0);
      H = T * h / chord;
      V0 = T * v / chord + 0.5 * w_ * L_;
    }
    CatenaryResult r;
    Eigen::Vector2d x(H, V0), target(h, v);
    for (int it = 0; it < 100; ++it) {
      const Eigen::Vector2d f = endPoint(x(0), x(1)) - target;
      if (f.norm() < 1e-10) break;
      Eigen::Matrix2d J;
      for (int j = 0; j < 2; ++j) {
        Eigen::Vector2d xp = x, xm = x;
        const double d = 1e-7 * std::max(1.0, std::abs(x(j)));
        xp(j) += d;
        xm(j) -= d;
        J.col(j) = (endPoint(xp(0), xp(1)) - endPoint(xm(0), xm(1))) / (2 * d);
      }
      Eigen::Vector2d dx = J.fullPivLu().solve(-f);
      double alpha = 1.0;
      while (alpha > 1e-6) {
        Eigen::Vector2d xn = x + alpha * dx;
        if (xn(0) > 0 && (endPoint(xn(0), xn(1)) - target).norm() < f.norm()) {
          x = xn;
          break;
        }
        alpha *= 0.5;
      }
      if (alpha <= 1e-6) throw std::runtime_error("ElasticCatenary: Newton stalled");
      r.iterations = it + 1;
    }
    r.H = x(0);
    r.V0 = x(1);
    r.V_end = x(1) - w_ * L_;
    endPoint(r.H, r.V0, &r.lowest_z);
    return r;
  }

 private:
  double L_, w_, EA_;
  StrainLaw law_;
};

}  // namespace hrov_tether_test
