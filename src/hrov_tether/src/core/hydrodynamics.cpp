// Out-of-line parts of the hydrodynamic loads (the per-point kernels are inline in
// hydrodynamics.h).
#include "hrov_tether/hydrodynamics.h"
#include "cpu_dispatch.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hrov_tether {

namespace detail {
void throwBadReynolds(double re) {
  throw std::invalid_argument("dragCoefficient: Reynolds number must be > 0, got " +
                              std::to_string(re) + " (a non-finite cable state?)");
}
}  // namespace detail

double loadingNormal(double eta) {
  // Eq. (5.8), f_n.
  return 0.5 + 0.1 * (std::sin(eta) - std::cos(eta)) - 0.4 * std::cos(2.0 * eta) -
         0.11 * std::sin(2.0 * eta);
}

namespace {

// dragForceBatch's body, inlined into its baseline and AVX2 builds (cpu_dispatch.h).
HROV_TETHER_INLINE void dragBatchBody(int n, const double* __restrict rx_x,
                                      const double* __restrict rx_y, const double* __restrict rx_z,
                                      const double* __restrict vr_x, const double* __restrict vr_y,
                                      const double* __restrict vr_z, const DragConstants& c,
                                      double* __restrict f_x, double* __restrict f_y,
                                      double* __restrict f_z) {
  if (c.law == DragLaw::kConstantCoefficients) {
    // MoorDyn's law (hydrodynamics.h, constantCoefficientDrag), same arithmetic per point.
    const double hn = -0.5 * c.water_density * c.diameter * c.cd_normal;
    const double ht = -0.5 * c.water_density * c.diameter * M_PI * c.cd_axial;
    for (int i = 0; i < n; ++i) {
      const double rx = rx_x[i], ry = rx_y[i], rz = rx_z[i];
      const double vx = vr_x[i], vy = vr_y[i], vz = vr_z[i];
      const double k = (rx * vx + ry * vy + rz * vz) / (rx * rx + ry * ry + rz * rz);
      const double tx = k * rx, ty = k * ry, tz = k * rz;
      const double nx = vx - tx, ny = vy - ty, nz = vz - tz;
      const double cn = hn * std::sqrt(nx * nx + ny * ny + nz * nz);
      const double ct = ht * std::sqrt(tx * tx + ty * ty + tz * tz);
      f_x[i] = cn * nx + ct * tx;
      f_y[i] = cn * ny + ct * ty;
      f_z[i] = cn * nz + ct * tz;
    }
    return;
  }
  const double floor = c.reynolds_floor;
  const double cd_floor =
      c.cd_at_floor > 0.0 ? c.cd_at_floor : dragCoefficient(floor);  // C_d at the floor
  const double re_per_v = c.diameter / c.kinematic_viscosity;
  const double half_rho_d = 0.5 * c.water_density * c.diameter;
  // Pass 1 (vectorisable): points with Re_n <= floor take C_d(floor); above it the third branch
  // of (5.11) (Re_n > 30). Points with floor < Re_n <= 30 (only possible when the floor is set
  // below 30) are redone exactly in pass 2.
  // Every division has a denominator that is > 0 (selected before dividing), so the loop has no
  // control flow and no trapping operation under a condition: it is if-converted and vectorised.
  for (int i = 0; i < n; ++i) {
    const double rx = rx_x[i], ry = rx_y[i], rz = rx_z[i];
    const double vx = vr_x[i], vy = vr_y[i], vz = vr_z[i];
    const double vr2 = vx * vx + vy * vy + vz * vz;
    const bool moving = vr2 >= 1e-24;
    // (5.6)
    const double k = (rx * vx + ry * vy + rz * vz) / (rx * rx + ry * ry + rz * rz);
    const double tx = k * rx, ty = k * ry, tz = k * rz;
    const double nx = vx - tx, ny = vy - ty, nz = vz - tz;
    const double vr_n = std::sqrt(vr2);
    const double vt_n = std::sqrt(tx * tx + ty * ty + tz * tz);
    const double vn_n = std::sqrt(nx * nx + ny * ny + nz * nz);
    // (5.9), relativeAngle without branches: atan of min/max on [0, 1].
    const double lo = vn_n < vt_n ? vn_n : vt_n, hi = vn_n < vt_n ? vt_n : vn_n;
    const double x = lo / (hi > 0.0 ? hi : 1.0);
    const double x2 = x * x;
    const double at =
        x *
        (1.0 + x2 * (-0.3333314528 +
                     x2 * (0.1999355085 +
                           x2 * (-0.1420889944 +
                                 x2 * (0.1065626393 +
                                       x2 * (-0.0752896400 +
                                             x2 * (0.0429096138 +
                                                   x2 * (-0.0161657367 + x2 * 0.0028662257))))))));
    const double eta = vn_n <= vt_n ? at : 0.5 * M_PI - at;
    const double inv_vr = 1.0 / (vr_n > 0.0 ? vr_n : 1.0);
    const double cos_e = vt_n * inv_vr, sin_e = vn_n * inv_vr;
    const double ft = loadingTangential(eta);
    const double fn =
        0.5 + 0.1 * (sin_e - cos_e) - 0.4 * (cos_e * cos_e - sin_e * sin_e) - 0.22 * sin_e * cos_e;
    // (5.12) with the floor, (5.11) third branch, (5.10)
    const double re_raw = re_per_v * vn_n;
    const double re = re_raw < floor ? floor : re_raw;
    const double cd_fast = 1.1 + 4.0 / std::sqrt(re);
    const double cd = re > floor ? cd_fast : cd_floor;
    const double Df = moving ? -half_rho_d * cd * vr2 : 0.0;
    // (5.7)
    const double ct_raw = Df * ft / (vt_n > 0.0 ? vt_n : 1.0);
    const double cn_raw = Df * fn / (vn_n > 0.0 ? vn_n : 1.0);
    const double ct = vt_n > 1e-12 * vr_n ? ct_raw : 0.0;
    const double cn = vn_n > 1e-12 * vr_n ? cn_raw : 0.0;
    f_x[i] = ct * tx + cn * nx;
    f_y[i] = ct * ty + cn * ny;
    f_z[i] = ct * tz + cn * nz;
  }
  if (floor >= 30.0) return;     // then Re_n > floor implies the third branch: pass 1 was exact
  for (int i = 0; i < n; ++i) {  // pass 2: the points with floor < Re_n <= 30, exactly
    // Same arithmetic as pass 1 for the decision, so that the same points are selected.
    const double rx = rx_x[i], ry = rx_y[i], rz = rx_z[i];
    const double vx = vr_x[i], vy = vr_y[i], vz = vr_z[i];
    const double k = (rx * vx + ry * vy + rz * vz) / (rx * rx + ry * ry + rz * rz);
    const double nx = vx - k * rx, ny = vy - k * ry, nz = vz - k * rz;
    const double re_raw = re_per_v * std::sqrt(nx * nx + ny * ny + nz * nz);
    const double re = re_raw < floor ? floor : re_raw;
    if (re > floor && re <= 30.0) {
      const Eigen::Vector3d f =
          dragForcePerLength(Eigen::Vector3d(rx, ry, rz), Eigen::Vector3d(vx, vy, vz), c);
      f_x[i] = f.x();
      f_y[i] = f.y();
      f_z[i] = f.z();
    }
  }
}

}  // namespace

namespace detail {

const bool kTetherAvx2 = hrov::cpuHasAvx2();  // picked once, when the library is loaded

void dragForceBatchBaseline(int n, const double* rx_x, const double* rx_y, const double* rx_z,
                            const double* vr_x, const double* vr_y, const double* vr_z,
                            const DragConstants& c, double* f_x, double* f_y, double* f_z) {
  dragBatchBody(n, rx_x, rx_y, rx_z, vr_x, vr_y, vr_z, c, f_x, f_y, f_z);
}

HROV_TARGET_AVX2 void dragForceBatchAvx2(int n, const double* rx_x, const double* rx_y,
                                         const double* rx_z, const double* vr_x, const double* vr_y,
                                         const double* vr_z, const DragConstants& c, double* f_x,
                                         double* f_y, double* f_z) {
  dragBatchBody(n, rx_x, rx_y, rx_z, vr_x, vr_y, vr_z, c, f_x, f_y, f_z);
}

}  // namespace detail

void dragForceBatch(int n, const double* rx_x, const double* rx_y, const double* rx_z,
                    const double* vr_x, const double* vr_y, const double* vr_z,
                    const DragConstants& c, double* f_x, double* f_y, double* f_z) {
  if (detail::kTetherAvx2)
    detail::dragForceBatchAvx2(n, rx_x, rx_y, rx_z, vr_x, vr_y, vr_z, c, f_x, f_y, f_z);
  else
    detail::dragForceBatchBaseline(n, rx_x, rx_y, rx_z, vr_x, vr_y, vr_z, c, f_x, f_y, f_z);
}

}  // namespace hrov_tether
