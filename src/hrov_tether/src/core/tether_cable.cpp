#include "hrov_tether/tether_cable.h"

#include "cpu_dispatch.h"
#include "hrov_common/angles.h"
#include "hrov_tether/hydrodynamics.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace hrov_tether {

namespace {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector12d = Eigen::Matrix<double, 12, 1>;

Eigen::Matrix3d rotZ(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

void checkFinite(const VehicleState& v, const char* who) {
  if (!v.position_ned.allFinite() || !v.velocity_ned.allFinite() || !std::isfinite(v.yaw_rad) ||
      !std::isfinite(v.yaw_rate_rad_s))
    throw std::invalid_argument(std::string(who) + ": vehicle state is not finite");
}

}  // namespace

TetherCable::TetherCable(const TetherParams& params) : p_(params) {
  p_.validate();
  ne_ = p_.elements;
  mass_constant_ = p_.added_mass_coefficient == 0.0;
  cd_floor_ = dragCoefficient(p_.reynolds_floor);  // (5.11) at the floor, constant
  buildMesh(p_.elementLengths());

  const int n = numCoordinates();
  e_ = Eigen::VectorXd::Zero(n);
  v_ = a_ = eh_ = vh_ = a1_ = q_ = zero_ = e_save_ = v_save_ = e_;
  drag_in_.assign(6 * 5 * ne_, 0.0);
  drag_out_.assign(3 * 5 * ne_, 0.0);
  diag_.assign(ne_ + 1, Matrix6d::Zero());
  off_.assign(ne_, Matrix6d::Zero());
  lsub_.assign(ne_ + 1, Matrix6d::Zero());
  linv_.assign(ne_ + 1, Matrix6d::Zero());
}

void TetherCable::buildMesh(const std::vector<double>& lengths, bool small_move) {
  len_ = lengths;
  s_node_.assign(ne_ + 1, 0.0);
  for (int i = 0; i < ne_; ++i) s_node_[i + 1] = s_node_[i] + len_[i];
  s_node_[ne_] = p_.length_m;
  // Section 7.1.2: 5 Gauss points for (5.4), (5.13), (5.16) and the axial part of (5.3),
  // 3 for the bending part of (5.3). Shape functions (5.2) at those points, precomputed.
  el_.resize(ne_);
  for (int i = 0; i < ne_; ++i) {
    ElementKernel& K = el_[i];
    K.l = len_[i];
    K.q5 = ElementQuadrature::make(5, K.l);
    K.q3 = ElementQuadrature::make(3, K.l);
    for (int k = 0; k < 5; ++k) {
      const QuadPoint& qp = K.q5.pts[k];
      K.S5.col(k) = qp.sv.s;
      K.SX5.col(k) = qp.sv.sx;
      K.WS5t.row(k) = qp.w * qp.sv.s.transpose();
      K.WSX5t.row(k) = qp.w * qp.sv.sx.transpose();
    }
    for (int k = 0; k < 3; ++k) {
      const QuadPoint& qp = K.q3.pts[k];
      K.SX3.col(k) = qp.sv.sx;
      K.SXX3.col(k) = qp.sv.sxx;
      K.WSX3t.row(k) = qp.w * qp.sv.sx.transpose();
      K.WSXX3t.row(k) = qp.w * qp.sv.sxx.transpose();
    }
    K.m0 = scalarMassMatrix(p_.massPerLength(), K.q5);  // (5.18)
    K.ma0 = scalarMassMatrix(p_.water_density_kg_m3 * p_.area_m2 * p_.added_mass_coefficient, K.q5);
  }
  mass_factored_ = false;
  // The explicit-step stability check (two generalized eigenproblems per configuration) is
  // skipped for the run-time node moves (small_move) while every element is within
  // kStableLengthChange of its length at the last full check and that check left a margin of
  // 2 (growth rates <= half the limit): the eigenvalues of (K, M) are continuous in the element
  // lengths (the axial ones scale like 1 / l^2, the bending ones like 1 / l^4), so 2 % changes them
  // by at most ~8 %, and the growth of the undamped modes (~ w^4) by ~40 %, within the margin.
  bool cached = small_move && verified_len_.size() == lengths.size() && max_growth_1_s_ <= 0.5 &&
                max_growth_free_1_s_ <= 0.5;
  for (size_t i = 0; cached && i < lengths.size(); ++i)
    cached = std::abs(lengths[i] / verified_len_[i] - 1.0) <= kStableLengthChange;
  if (!cached) {
    checkStepStability();
    verified_len_ = lengths;
  }

  // Eq. (5.4), precomputed once per mesh: Q^hs_i = int S^T f_g dx, f_g = [0 0 (rho_c - rho_w) g A].
  qhs_ = Eigen::VectorXd::Zero(numCoordinates());
  if (p_.enable_weight) {
    const Eigen::Vector3d fg(0.0, 0.0, p_.submergedWeightPerLength());
    for (int i = 0; i < ne_; ++i) {
      Eigen::Map<Matrix34d> Q(qhs_.data() + 6 * i);
      for (int k = 0; k < el_[i].q5.n; ++k)
        Q += el_[i].q5.pts[k].w * fg * el_[i].q5.pts[k].sv.s.transpose();
    }
  }
}

namespace {
// |R(z)| of the explicit midpoint RK2, R(z) = 1 + z + z^2/2, for the mode s of
// s^2 + c s + w^2 = 0 (c = damping rate), z = h s; returns the growth rate ln|R| / h (1/s).
double rk2GrowthRate(double w2, double c, double h) {
  const std::complex<double> disc = std::sqrt(std::complex<double>(0.25 * c * c - w2, 0.0));
  double worst = -std::numeric_limits<double>::infinity();
  for (const std::complex<double> s : {-0.5 * c + disc, -0.5 * c - disc}) {
    const std::complex<double> z = h * s;
    worst = std::max(worst, std::log(std::abs(1.0 + z + 0.5 * z * z)) / h);
  }
  return worst;
}
}  // namespace

void TetherCable::checkStepStability() {
  // Explicit-step stability (ours; section 7.1.2 fixes dt = 1 ms for 6 equal elements, and
  // shorter elements raise the highest frequencies). The linearised cable about a straight,
  // unstretched line separates into an axial problem, K_a = EA int s_x s_x^T dx with the
  // structural mass (5.18) and the Kelvin-Voigt damping beta K_a, and a transverse one,
  // K_b = EI int s_xx s_xx^T dx with the structural plus added mass (5.16) and no internal
  // damping; both on the scalar coordinates [r, r_x] of the nodes, assembled as (5.21), both ends
  // held (5.22). RK2 multiplies a mode by |1 + z + z^2/2| per step (z = dt s); every mode's
  // growth rate ln|R|/dt must stay below kMaxGrowth_1_s: the slow growth of the lowest modes is
  // what an explicit RK2 always has and the drag absorbs, e^1 per second is a blow-up within a
  // simulation (this is what made the 24-element relaxation diverge before the internal damping
  // was kept in it).
  constexpr double kMaxGrowth_1_s = 1.0;
  const double EA = p_.axialStiffness(), EI = p_.bendingStiffness(), h = p_.dt_s;
  const int nd = 2 * (ne_ + 1);
  Eigen::MatrixXd Ka = Eigen::MatrixXd::Zero(nd, nd), Kb = Ka, Ma = Ka, Mb = Ka;
  for (int i = 0; i < ne_; ++i) {
    const ElementKernel& K = el_[i];
    Matrix4d ka = Matrix4d::Zero(), kb = Matrix4d::Zero();
    for (int k = 0; k < 5; ++k) {
      const QuadPoint& qp = K.q5.pts[k];  // exact for these polynomial integrands
      ka += qp.w * EA * qp.sv.sx * qp.sv.sx.transpose();
      kb += qp.w * EI * qp.sv.sxx * qp.sv.sxx.transpose();
    }
    Ka.block<4, 4>(2 * i, 2 * i) += ka;
    Kb.block<4, 4>(2 * i, 2 * i) += kb;
    Ma.block<4, 4>(2 * i, 2 * i) += K.m0;
    Mb.block<4, 4>(2 * i, 2 * i) += mass_constant_ ? K.m0 : Matrix4d(K.m0 + K.ma0);
  }
  max_growth_1_s_ = -std::numeric_limits<double>::infinity();
  max_frequency_rad_s_ = 0.0;
  // Two configurations: connected (nodes 1 .. n_e - 1 free; refused above kMaxGrowth_1_s at dt)
  // and disconnected (the vehicle end node free too, the cable hanging from the ship). A short
  // free end element has much higher modes than a held one: a 2 m end element passes the
  // connected check at 1 ms, but its free end whirled at ~100 m/s after a disconnect. So the
  // disconnected cable is integrated with dt / k, k the smallest power of two (<= 16) at which
  // it is stable too (disconnectedSubsteps(); a disconnected cable costs nothing on the vehicle,
  // and the connected step, the one of section 7.1.2, stays dt).
  std::vector<std::pair<double, double>>
      free_modes;  // (w^2, damping rate) of the disconnected cable
  for (const bool free_end : {false, true}) {
    // Free scalar coordinates [r_j, r_x,j]: clamped ends hold both, pinned ends only r_j.
    std::vector<int> idx;
    for (int j = 0; j < nd; ++j) {
      const bool ship = j < 2, veh = j >= nd - 2, slope = j % 2 == 1;
      if (ship && (!slope || !pinned())) continue;
      if (veh && !free_end && (!slope || !pinned())) continue;
      idx.push_back(j);
    }
    const int nf = static_cast<int>(idx.size());
    if (nf <= 0) continue;
    auto sub = [&](const Eigen::MatrixXd& A) {
      Eigen::MatrixXd B(nf, nf);
      for (int a = 0; a < nf; ++a)
        for (int b = 0; b < nf; ++b) B(a, b) = A(idx[a], idx[b]);
      return B;
    };
    auto check = [&](const Eigen::MatrixXd& Kg, const Eigen::MatrixXd& Mg, double beta) {
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(sub(Kg), sub(Mg),
                                                                         Eigen::EigenvaluesOnly);
      for (int j = 0; j < nf; ++j) {
        const double w2 = std::max(es.eigenvalues()(j), 0.0);
        if (free_end) {
          free_modes.emplace_back(w2, beta * w2);
        } else {
          max_frequency_rad_s_ = std::max(max_frequency_rad_s_, std::sqrt(w2));
          max_growth_1_s_ = std::max(max_growth_1_s_, rk2GrowthRate(w2, beta * w2, h));
        }
      }
    };
    check(Ka, Ma, p_.axial_damping_s);
    check(Kb, Mb, 0.0);
  }
  auto free_growth = [&](double hk) {
    double g = -std::numeric_limits<double>::infinity();
    for (const auto& m : free_modes) g = std::max(g, rk2GrowthRate(m.first, m.second, hk));
    return g;
  };
  free_substeps_ = 1;
  max_growth_free_1_s_ = free_growth(h);
  max_growth_free_dt_1_s_ = max_growth_free_1_s_;
  while (max_growth_free_1_s_ > kMaxGrowth_1_s && free_substeps_ < kMaxFreeSubsteps) {
    free_substeps_ *= 2;
    max_growth_free_1_s_ = free_growth(h / free_substeps_);
  }
  auto refuse = [](const char* fmt, auto... args) {
    char buf[512];
    std::snprintf(buf, sizeof buf, fmt, args...);
    throw ParameterError(buf);
  };
  if (max_growth_1_s_ > kMaxGrowth_1_s)
    refuse(
        "TetherParams: dt_s = %.3g s is above the explicit RK2 stability limit of these elements "
        "(shortest %.3g m, highest frequency %.0f rad/s, modes would grow by e^%.1f per second): "
        "use a smaller dt_s, fewer elements or a smaller element_grading",
        h, *std::min_element(len_.begin(), len_.end()), max_frequency_rad_s_, max_growth_1_s_);
  if (max_growth_free_1_s_ > kMaxGrowth_1_s)
    refuse(
        "TetherParams: the disconnected cable (free end element %.3g m) is unstable under RK2 even "
        "at "
        "dt_s / %d (modes grow by e^%.1f per second): use longer end elements (a smaller "
        "element_grading) or a smaller dt_s",
        len_.back(), kMaxFreeSubsteps, max_growth_free_1_s_);
}

Eigen::Vector3d TetherCable::attachmentPoint(const VehicleState& v) const {
  return v.position_ned + rotZ(v.yaw_rad) * p_.attachment_body_m;
}

TetherCable::EndKinematics TetherCable::shipEnd() const {
  EndKinematics k;
  k.e << ship_, p_.ship_slope;  // (5.22) e_{0,l} = [x, y, z, 0, 1, 0]
  return k;
}

TetherCable::EndKinematics TetherCable::vehicleEnd(const VehicleState& v) const {
  // (5.22) e_{ne,r} = [x_UV, y_UV, z_UV, cos(psi), sin(psi), 0] at the attachment point.
  EndKinematics k;
  const Eigen::Vector3d rc = rotZ(v.yaw_rad) * p_.attachment_body_m;
  const double c = std::cos(v.yaw_rad), s = std::sin(v.yaw_rad), r = v.yaw_rate_rad_s;
  k.e << v.position_ned + rc, c, s, 0.0;
  k.v << v.velocity_ned + Eigen::Vector3d(0, 0, r).cross(rc), -s * r, c * r, 0.0;
  return k;
}

TetherCable::EndKinematics TetherCable::interpolateEnd(const EndKinematics& ka,
                                                       const EndKinematics& kb,
                                                       const VehicleState& A, const VehicleState& B,
                                                       double T, double tau) const {
  const double s = tau / T, s2 = s * s, s3 = s2 * s;
  // Cubic Hermite basis and its derivatives in s.
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s,
               d11 = 3 * s2 - 2 * s;
  const double c00 = 12 * s - 6, c10 = 6 * s - 4, c01 = -12 * s + 6, c11 = 6 * s - 2;
  const Eigen::Vector3d P0 = ka.e.head<3>(), P1 = kb.e.head<3>();
  const Eigen::Vector3d V0 = T * ka.v.head<3>(), V1 = T * kb.v.head<3>();
  EndKinematics k;
  k.e.head<3>() = h00 * P0 + h10 * V0 + h01 * P1 + h11 * V1;
  k.v.head<3>() = (d00 * P0 + d10 * V0 + d01 * P1 + d11 * V1) / T;
  k.a.head<3>() = (c00 * P0 + c10 * V0 + c01 * P1 + c11 * V1) / (T * T);
  const double y0 = A.yaw_rad, y1 = A.yaw_rad + hrov::wrapPi(B.yaw_rad - A.yaw_rad);
  const double r0 = T * A.yaw_rate_rad_s, r1 = T * B.yaw_rate_rad_s;
  const double psi = h00 * y0 + h10 * r0 + h01 * y1 + h11 * r1;
  const double dpsi = (d00 * y0 + d10 * r0 + d01 * y1 + d11 * r1) / T;
  const double ddpsi = (c00 * y0 + c10 * r0 + c01 * y1 + c11 * r1) / (T * T);
  const double c = std::cos(psi), sn = std::sin(psi);
  k.e.tail<3>() << c, sn, 0.0;
  k.v.tail<3>() << -sn * dpsi, c * dpsi, 0.0;
  k.a.tail<3>() << -c * dpsi * dpsi - sn * ddpsi, -sn * dpsi * dpsi + c * ddpsi, 0.0;
  return k;
}

void TetherCable::applyBoundary(Eigen::VectorXd* e, Eigen::VectorXd* v,
                                const EndKinematics& end) const {
  // Clamped, (5.22): position and slope of both end nodes prescribed. Pinned (default, ours,
  // EndCondition): only the positions; the end slopes are free coordinates.
  const int np = pinned() ? 3 : 6;
  const EndKinematics ship = shipEnd();
  e->segment(0, np) = ship.e.head(np);
  v->segment(0, np).setZero();
  if (connected_) {
    e->segment(6 * ne_, np) = end.e.head(np);
    v->segment(6 * ne_, np) = end.v.head(np);
  }
}

std::vector<int> TetherCable::freeCoordinates() const {
  std::vector<int> idx;
  for (int k = firstFree(); k <= lastFree(); ++k)
    for (int c = positionPrescribed(k) ? 3 : 0; c < 6; ++c) idx.push_back(6 * k + c);
  return idx;
}

void TetherCable::generalizedForces(const Eigen::VectorXd& e, const Eigen::VectorXd& edot,
                                    double inflow_scale, Eigen::VectorXd* Q) const {
  forces(e, edot, inflow_scale, false, Q);
}

// forces and computeAcceleration: one body each (forcesT, accelerationT), inlined into a baseline
// and an AVX2 build; the build is picked once at load (cpu_dispatch.h).
void TetherCable::forces(const Eigen::VectorXd& e, const Eigen::VectorXd& edot, double inflow_scale,
                         bool drag_at_rest, Eigen::VectorXd* Q) const {
  if (detail::kTetherAvx2)
    forcesAvx2(e, edot, inflow_scale, drag_at_rest, Q);
  else
    forcesBaseline(e, edot, inflow_scale, drag_at_rest, Q);
}

HROV_TETHER_FLATTEN void TetherCable::forcesBaseline(const Eigen::VectorXd& e,
                                                     const Eigen::VectorXd& edot,
                                                     double inflow_scale, bool drag_at_rest,
                                                     Eigen::VectorXd* Q) const {
  forcesT<false>(e, edot, inflow_scale, drag_at_rest, Q);
}

HROV_TARGET_AVX2 HROV_TETHER_FLATTEN void TetherCable::forcesAvx2(const Eigen::VectorXd& e,
                                                                  const Eigen::VectorXd& edot,
                                                                  double inflow_scale,
                                                                  bool drag_at_rest,
                                                                  Eigen::VectorXd* Q) const {
  forcesT<true>(e, edot, inflow_scale, drag_at_rest, Q);
}

template <bool kAvx2>
inline void TetherCable::forcesT(const Eigen::VectorXd& e, const Eigen::VectorXd& edot,
                                 double inflow_scale, bool drag_at_rest, Eigen::VectorXd* Q) const {
  // Q = Q^hs (5.4, constant, precomputed) + Q^d (5.13) - Q^e (5.3), element by element (5.21).
  // Per element: slopes and velocities at the Gauss points by one product with the precomputed
  // shape tables, the nonlinear point loads, then one product with the weighted tables.
  if (p_.enable_weight)
    *Q = qhs_;
  else
    Q->setZero();
  const double EA = p_.axialStiffness(), EI = p_.bendingStiffness(), beta = p_.axial_damping_s;
  const bool damp = beta > 0.0;
  const bool drag = p_.enable_drag;
  const Eigen::Vector3d U = inflow_scale * p_.inflow_m_s;
  DragConstants dc;
  dc.water_density = p_.water_density_kg_m3;
  dc.diameter = p_.diameter_m;
  dc.kinematic_viscosity = p_.kinematic_viscosity_m2_s;
  dc.reynolds_floor = p_.reynolds_floor;
  dc.cd_at_floor = cd_floor_;
  dc.law = p_.drag_law;  // kThesis (5.6)-(5.12) or MoorDyn's constants (TetherParams::drag_law)
  dc.cd_normal = p_.cd_normal;
  dc.cd_axial = p_.cd_axial;
  using M35 = Eigen::Matrix<double, 3, 5>;
  using M33 = Eigen::Matrix3d;
  for (int i = 0; i < ne_; ++i) {
    const ElementKernel& K = el_[i];
    const Eigen::Map<const Matrix34d> E(e.data() + 6 * i);
    const Eigen::Map<const Matrix34d> Ed(edot.data() + 6 * i);
    const M35 RX = E.lazyProduct(K.SX5);  // r_x at the 5 points
    M35 FX;                               // point loads on s_x^T (axial)
    // Axial term of (5.3): int EA eps11 (d eps11/de)^T dx with eps11 = (r_x.r_x - 1)/2,
    // d eps11/de = r_x^T S_x, so the contribution to the 3x4 layout is EA eps r_x s_x^T;
    // Kelvin-Voigt damping (ours) adds beta EA eps_dot, eps_dot = r_x . r_x_dot.
    // With eps = |r_x| - 1 (AxialStrain::kEngineering, default) the factor is (eps + beta
    // eps_dot) / |r_x| instead (axialForceFactor).
    const AxialStrain law = p_.axial_strain;
    if (damp) {
      const M35 RXD = Ed.lazyProduct(K.SX5);
      for (int k = 0; k < 5; ++k) {
        const double n =
            axialForceFactor(RX.col(k).squaredNorm(), RX.col(k).dot(RXD.col(k)), beta, law);
        FX.col(k) = (-EA * n) * RX.col(k);
      }
    } else {
      for (int k = 0; k < 5; ++k)
        FX.col(k) = (-EA * axialForceFactor(RX.col(k).squaredNorm(), 0.0, 0.0, law)) * RX.col(k);
    }
    Matrix34d Qi = FX.lazyProduct(K.WSX5t);
    if (drag) {  // (5.6): V_R = S e_dot - U at the 5 points, gathered for the batched drag law
      double* w = drag_in_.data() + 5 * i;
      const int N = 5 * ne_;
      if (drag_at_rest) {
        for (int k = 0; k < 5; ++k)
          for (int d = 0; d < 3; ++d) w[d * N + k] = RX(d, k), w[(3 + d) * N + k] = -U(d);
      } else {
        const M35 RD = Ed.lazyProduct(K.S5);
        for (int k = 0; k < 5; ++k)
          for (int d = 0; d < 3; ++d) w[d * N + k] = RX(d, k), w[(3 + d) * N + k] = RD(d, k) - U(d);
      }
    }
    // Bending term of (5.3): int EI k (dk/de)^T dx = int EI/2 d(k^2)/de dx. Working with k^2 avoids
    // the 0/0 of dk/de at k = 0. With a = r_x, b = r_xx, g = a x b, G = |g|^2, A2 = |a|^2,
    // k^2 = G / A2^3,  dG/da = 2 b x g,  dG/db = 2 g x a, so
    // d(k^2)/da = 2/A2^3 (b x g - 3 G a / A2),  d(k^2)/db = 2/A2^3 (g x a).
    const M33 A = E.lazyProduct(K.SX3), B = E.lazyProduct(K.SXX3);
    M33 FA, FB;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = A.col(k), b = B.col(k);
      const Eigen::Vector3d g = a.cross(b);
      const double A2 = a.squaredNorm();
      const double c = -EI / (A2 * A2 * A2);  // -EI/2 * 2/A2^3 (enters Q with a minus sign)
      FA.col(k) = c * (b.cross(g) - (3.0 * g.squaredNorm() / A2) * a);
      FB.col(k) = c * g.cross(a);
    }
    Qi.noalias() += FA.lazyProduct(K.WSX3t);
    Qi.noalias() += FB.lazyProduct(K.WSXX3t);
    Eigen::Map<Matrix34d>(Q->data() + 6 * i) += Qi;
  }
  if (drag) {
    // (5.7)-(5.12) at all 5 n_e points at once, then (5.13): Q^d_i = sum_p w_p S(x_p)^T f_D(x_p).
    const int N = 5 * ne_;
    const double* in = drag_in_.data();
    double* out = drag_out_.data();
    (kAvx2 ? detail::dragForceBatchAvx2 : detail::dragForceBatchBaseline)(
        N, in, in + N, in + 2 * N, in + 3 * N, in + 4 * N, in + 5 * N, dc, out, out + N,
        out + 2 * N);
    for (int i = 0; i < ne_; ++i) {
      M35 FS;
      for (int k = 0; k < 5; ++k)
        for (int d = 0; d < 3; ++d) FS(d, k) = out[d * N + 5 * i + k];
      Eigen::Map<Matrix34d>(Q->data() + 6 * i).noalias() += FS.lazyProduct(el_[i].WS5t);
    }
  }
}

void TetherCable::assembleMass(const Eigen::VectorXd& e) {
  // Element matrix M_i + M_a,i of (5.18) and (5.16): with D_n = I - t t^T (t = r_x/|r_x|),
  // rho_w A C_a int S^T D_n S dx = ma0 (x) I3 - sum_q w_q rho_w A C_a (s (x) t)(s (x) t)^T.
  // The added-mass term is moved to the left of (5.17) (it multiplies the unknown accelerations),
  // so the configuration-dependent total mass is re-factorised every mass_refresh_steps; with
  // C_a = 0 the mass is constant and factorised once.
  for (auto& d : diag_) d.setZero();
  const double ca = p_.water_density_kg_m3 * p_.area_m2 * p_.added_mass_coefficient;
  Matrix12d Me;
  for (int i = 0; i < ne_; ++i) {
    const ElementKernel& K = el_[i];
    const Matrix4d mc = mass_constant_ ? K.m0 : Matrix4d(K.m0 + K.ma0);
    Me.setZero();
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) Me.block<3, 3>(3 * a, 3 * b).diagonal().setConstant(mc(a, b));
    if (!mass_constant_) {
      const Eigen::Map<const Matrix34d> E(e.data() + 6 * i);
      for (int k = 0; k < 5; ++k) {
        const Eigen::Vector3d rx = E * K.SX5.col(k);
        const Eigen::Vector3d t = rx / rx.norm();  // (5.5)
        Vector12d u;
        for (int a = 0; a < 4; ++a) u.segment<3>(3 * a) = K.S5(a, k) * t;
        Me.noalias() -= (K.q5.pts[k].w * ca) * u * u.transpose();
      }
    }
    diag_[i] += Me.topLeftCorner<6, 6>();  // assembly (5.21)
    diag_[i + 1] += Me.bottomRightCorner<6, 6>();
    off_[i] = Me.topRightCorner<6, 6>();
  }
  // Block-tridiagonal (banded) Cholesky of the free-coordinate submatrix (nodes
  // firstFree..lastFree): S_k = M(k,k) - L(k,k-1) L(k,k-1)^T = L(k,k) L(k,k)^T,
  // L(k+1,k) = M(k+1,k) L(k,k)^-T. The inverses of the 6x6 triangular diagonal factors are kept,
  // so each solve of (5.20) is only 6x6 matrix-vector products (no divisions).
  // A pinned end node (position prescribed, slope free) is kept in the block structure with its
  // prescribed rows and columns replaced by the identity (and its couplings zeroed): the system
  // stays symmetric positive definite, those rows give a_p = b_p, the prescribed acceleration,
  // and its couplings to the free coordinates are moved to the right side (computeAcceleration).
  const int f0 = firstFree(), f1 = lastFree();
  Matrix6d S, O;
  for (int k = f0; k <= f1; ++k) {
    S = diag_[k];
    if (positionPrescribed(k)) {
      S.topRows<3>().setZero();
      S.leftCols<3>().setZero();
      S.topLeftCorner<3, 3>().setIdentity();
    }
    if (k > f0) S.noalias() -= lsub_[k - 1].lazyProduct(lsub_[k - 1].transpose());
    Eigen::LLT<Matrix6d> llt(S);
    if (llt.info() != Eigen::Success || !S.allFinite())
      throw NonFiniteStateError("TetherCable: mass matrix not positive definite at node " +
                                std::to_string(k) + " (degenerate or non-finite cable shape)");
    linv_[k] = llt.matrixL().solve(Matrix6d::Identity());
    if (k < f1) {  // L(k+1,k) = M(k,k+1)^T L^-T
      O = off_[k];
      if (positionPrescribed(k)) O.topRows<3>().setZero();
      if (positionPrescribed(k + 1)) O.leftCols<3>().setZero();
      lsub_[k] = (linv_[k].lazyProduct(O)).transpose();
    }
  }
  mass_factored_ = true;
}

void TetherCable::computeAcceleration(const Eigen::VectorXd& e, const Eigen::VectorXd& v,
                                      const EndKinematics& end, double extra_damping,
                                      Eigen::VectorXd* a) {
  if (detail::kTetherAvx2)
    computeAccelerationAvx2(e, v, end, extra_damping, a);
  else
    computeAccelerationBaseline(e, v, end, extra_damping, a);
}

HROV_TETHER_FLATTEN void TetherCable::computeAccelerationBaseline(const Eigen::VectorXd& e,
                                                                  const Eigen::VectorXd& v,
                                                                  const EndKinematics& end,
                                                                  double extra_damping,
                                                                  Eigen::VectorXd* a) {
  accelerationT<false>(e, v, end, extra_damping, a);
}

HROV_TARGET_AVX2 HROV_TETHER_FLATTEN void TetherCable::computeAccelerationAvx2(
    const Eigen::VectorXd& e, const Eigen::VectorXd& v, const EndKinematics& end,
    double extra_damping, Eigen::VectorXd* a) {
  accelerationT<true>(e, v, end, extra_damping, a);
}

template <bool kAvx2>
inline void TetherCable::accelerationT(const Eigen::VectorXd& e, const Eigen::VectorXd& v,
                                       const EndKinematics& end, double extra_damping,
                                       Eigen::VectorXd* a) {
  if (!mass_factored_ || (!mass_constant_ && evals_since_mass_ >= 2 * p_.mass_refresh_steps)) {
    assembleMass(e);
    evals_since_mass_ = 0;
  }
  ++evals_since_mass_;
  // During the static relaxation the loads are those of the statics (drag of the inflow on a
  // cable at rest): the drag on the cable's own motion is left out; the internal Kelvin-Voigt
  // damping stays (it vanishes at rest, so the equilibrium is the same, and it is what keeps the
  // explicit RK2 stable on the high axial modes of short elements).
  if constexpr (kAvx2)
    forcesAvx2(e, v, 1.0, relax_static_, &q_);
  else
    forcesBaseline(e, v, 1.0, relax_static_, &q_);
  const int f0 = firstFree(), f1 = lastFree();
  if (extra_damping > 0.0) {  // mass-proportional damping, static relaxation only
    for (int k = f0; k <= f1; ++k) {
      Vector6d mv = diag_[k] * v.segment<6>(6 * k);
      if (k > 0) mv.noalias() += off_[k - 1].transpose() * v.segment<6>(6 * (k - 1));
      if (k < ne_) mv.noalias() += off_[k] * v.segment<6>(6 * (k + 1));
      q_.segment<6>(6 * k) -= extra_damping * mv;
    }
  }
  // (5.20) on the free coordinates: M_ff a_f = Q_f - M_fp a_p (ship end at rest). q_ itself is
  // kept (updateEndForces reads it at the end nodes); the right side is formed block by block.
  a->segment<6>(0).setZero();
  const bool clamped_vehicle = connected_ && !pinned();
  const bool pinned_vehicle = connected_ && pinned();
  if (clamped_vehicle) a->segment<6>(6 * ne_) = end.a;
  Vector6d y;
  for (int k = f0; k <= f1; ++k) {  // forward substitution: y_k = L_kk^-1 (b_k - L(k,k-1) y_{k-1})
    y = q_.segment<6>(6 * k);
    if (clamped_vehicle && k == ne_ - 1) y.noalias() -= off_[ne_ - 1] * end.a;
    if (pinned_vehicle && k == ne_ - 1)
      y.noalias() -= off_[ne_ - 1].leftCols<3>() * end.a.head<3>();
    if (pinned_vehicle && k == ne_) {  // prescribed rows: a_p; slope rows: - M_(slope, p) a_p
      y.tail<3>().noalias() -= diag_[ne_].bottomLeftCorner<3, 3>() * end.a.head<3>();
      y.head<3>() = end.a.head<3>();
    }
    if (k == 0) y.head<3>().setZero();  // pinned ship end: at rest
    if (k > f0) y.noalias() -= lsub_[k - 1] * a->segment<6>(6 * (k - 1));
    a->segment<6>(6 * k).noalias() = linv_[k] * y;
  }
  for (int k = f1; k >= f0; --k) {  // back substitution: x_k = L_kk^-T (y_k - L(k+1,k)^T x_{k+1})
    y = a->segment<6>(6 * k);
    if (k < f1) y.noalias() -= lsub_[k].transpose() * a->segment<6>(6 * (k + 1));
    a->segment<6>(6 * k).noalias() = linv_[k].transpose() * y;
  }
}

void TetherCable::updateEndForces(const EndKinematics& end) {
  computeAcceleration(e_, v_, end, 0.0, &a_);
  // Reaction at the prescribed position coordinates: (M a)_p = Q_p + R_p, and the cable pushes
  // the body with -R_p = Q_p - (M a)_p. Node n_e only receives contributions from the last element.
  Vector6d ms = diag_[0] * a_.segment<6>(0) + off_[0] * a_.segment<6>(6);
  f_ship_ = (q_.segment<6>(0) - ms).head<3>();
  if (connected_) {
    Vector6d mv = off_[ne_ - 1].transpose() * a_.segment<6>(6 * (ne_ - 1)) +
                  diag_[ne_] * a_.segment<6>(6 * ne_);
    f_vehicle_ = (q_.segment<6>(6 * ne_) - mv).head<3>();
  } else {
    f_vehicle_.setZero();
  }
}

void TetherCable::rk2Step(double h, const EndKinematics& mid, const EndKinematics& end,
                          double extra_damping) {
  // Explicit midpoint RK2 (Algorithm 1, y = [e, e_dot], f = [e_dot, e_ddot]).
  // Algorithm 1 as printed ends with y_{k+1} = y_k + f(y_{k+1/2}) dt/2, which is only a half
  // step (time would advance by dt while the state advances by dt/2). The midpoint method is
  // y_{k+1} = y_k + dt f(t_k + dt/2, y_{k+1/2}); that is what is implemented.
  computeAcceleration(e_, v_, end_now_, extra_damping, &a1_);
  eh_ = e_ + (0.5 * h) * v_;
  vh_ = v_ + (0.5 * h) * a1_;
  applyBoundary(&eh_, &vh_, mid);  // prescribed coordinates imposed exactly at t + dt/2
  computeAcceleration(eh_, vh_, mid, extra_damping, &a_);
  e_.noalias() += h * vh_;
  v_.noalias() += h * a_;
  applyBoundary(&e_, &v_, end);  // and at t + dt (5.22)
  end_now_ = end;
}

void TetherCable::step(const VehicleState& vehicle, double duration_s) {
  if (!initialized_) throw std::logic_error("TetherCable::step: call initialize() first");
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    throw std::invalid_argument("TetherCable::step: duration_s must be > 0, got " +
                                std::to_string(duration_s));
  checkFinite(vehicle, "TetherCable::step");
  // Disconnected: dt / disconnectedSubsteps() (the free end element's higher modes).
  const double dt = connected_ ? p_.dt_s : p_.dt_s / free_substeps_;
  const int n = std::max(1, static_cast<int>(std::ceil(duration_s / dt - 1e-9)));
  const double h = duration_s / n;
  e_save_ = e_;
  v_save_ = v_;
  const EndKinematics end_save = end_now_;
  const double t_save = t_;
  EndKinematics mid, end;
  const EndKinematics ka = vehicleEnd(vehicle_), kb = vehicleEnd(vehicle);
  try {
    for (int i = 0; i < n; ++i) {
      if (connected_) {
        mid = interpolateEnd(ka, kb, vehicle_, vehicle, duration_s, (i + 0.5) * h);
        end = interpolateEnd(ka, kb, vehicle_, vehicle, duration_s, (i + 1.0) * h);
      }
      rk2Step(h, mid, end, 0.0);
      t_ += h;
    }
    // A blow-up of the explicit integration shows as non-finite coordinates within a few steps;
    // never let it propagate (the drag law would refuse the NaN Reynolds number with a less
    // clear message, or the force on the vehicle would silently become NaN).
    if (!isFinite()) throw NonFiniteStateError("");
    vehicle_ = vehicle;
    updateEndForces(end_now_);
    if (!f_vehicle_.allFinite() || !f_ship_.allFinite()) throw NonFiniteStateError("");
    if (p_.adaptive_mesh && p_.adaptive_check_period_s > 0.0 && connected_ &&
        t_ >= next_check_t_ - 1e-9) {
      next_check_t_ = t_ + p_.adaptive_check_period_s;
      adaptAtRunTime();
    }
  } catch (const std::exception& ex) {
    const double t_fail = t_;
    e_ = e_save_;
    v_ = v_save_;
    end_now_ = end_save;
    t_ = t_save;
    mass_factored_ = false;
    updateEndForces(end_now_);
    char buf[400];
    std::snprintf(
        buf, sizeof buf,
        "TetherCable::step: the cable state became non-finite between t = %.4f s and %.4f s "
        "(numerical blow-up of the explicit RK2, dt %.3g s, shortest element %.3g m%s%s); "
        "the state before this step was kept",
        t_save, t_fail, p_.dt_s, *std::min_element(len_.begin(), len_.end()),
        ex.what()[0] ? ": " : "", ex.what());
    throw NonFiniteStateError(buf);
  }
}

void TetherCable::disconnect() {
  connected_ = false;
  mass_factored_ = false;  // the free set changed
  f_vehicle_.setZero();
}

void TetherCable::checkReach(const Eigen::Vector3d& ship, const VehicleState& vehicle,
                             const char* who) const {
  const double d = (attachmentPoint(vehicle) - ship).norm();
  if (!(d <= p_.reach())) {
    char buf[400];
    std::snprintf(
        buf, sizeof buf,
        "%s: the vehicle's attachment point is %.6g m from the ship end, beyond the reach of the "
        "cable (length_m %.6g m stretched by breaking_strain %.3g: %.6g m)",
        who, d, p_.length_m, p_.breaking_strain, p_.reach());
    throw GeometryError(buf);
  }
}

StaticSolveReport TetherCable::connect(const VehicleState& vehicle, const StaticSolveOptions& opt) {
  checkFinite(vehicle, "TetherCable::connect");
  checkReach(ship_, vehicle, "TetherCable::connect");
  connected_ = true;
  mass_factored_ = false;
  vehicle_ = vehicle;
  end_now_ = vehicleEnd(vehicle);
  end_now_.v.setZero();
  return solveStatic(opt);
}

void TetherCable::checkStart(const Eigen::Vector3d& ship_ned, const VehicleState& vehicle) const {
  if (!ship_ned.allFinite())
    throw GeometryError("TetherCable::initialize: ship position not finite");
  checkFinite(vehicle, "TetherCable::initialize");
  checkReach(ship_ned, vehicle, "TetherCable::initialize");
}

StaticSolveReport TetherCable::initialize(const Eigen::Vector3d& ship_ned,
                                          const VehicleState& vehicle,
                                          const StaticSolveOptions& opt) {
  checkStart(ship_ned, vehicle);
  ship_ = ship_ned;
  t_ = 0.0;
  initialized_ = true;
  return connect(vehicle, opt);
}

Vector6d TetherCable::vehicleWrenchBody() const {
  return vehicleWrenchBody(rotZ(vehicle_.yaw_rad));
}

Vector6d TetherCable::vehicleWrenchBody(const Eigen::Matrix3d& R_ib) const {
  Vector6d w;
  const Eigen::Vector3d f = R_ib.transpose() * f_vehicle_;  // (5.23) F_c = R^-1 T_c
  w << f, p_.attachment_body_m.cross(f);                    // (5.24) M_c = r_c x F_c
  return w;
}

void TetherCable::setState(const Eigen::VectorXd& e, const Eigen::VectorXd& edot) {
  if (e.size() != numCoordinates() || edot.size() != numCoordinates())
    throw std::invalid_argument("TetherCable::setState: expected " +
                                std::to_string(numCoordinates()) + " coordinates");
  if (!e.allFinite() || !edot.allFinite())
    throw std::invalid_argument("TetherCable::setState: not finite");
  e_ = e;
  v_ = edot;
  mass_factored_ = false;  // configuration jumped: re-assemble the added mass
  applyBoundary(&e_, &v_, end_now_);
  updateEndForces(end_now_);
}

int TetherCable::elementAt(double s) const {
  const auto it = std::upper_bound(s_node_.begin(), s_node_.end(), s);
  return std::clamp(static_cast<int>(it - s_node_.begin()) - 1, 0, ne_ - 1);
}

Eigen::Vector3d TetherCable::positionAt(double s) const {
  s = std::clamp(s, 0.0, p_.length_m);
  const int i = elementAt(s);
  const double xi = std::clamp((s - s_node_[i]) / len_[i], 0.0, 1.0);
  const Eigen::Map<const Matrix34d> E(e_.data() + 6 * i);
  return E * shapeFunctions(xi, len_[i]).s;  // (5.1)
}

std::vector<Eigen::Vector3d> TetherCable::shape(int per_element) const {
  per_element = std::max(1, per_element);
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(ne_ * per_element + 1);
  for (int i = 0; i < ne_; ++i) {
    const Eigen::Map<const Matrix34d> E(e_.data() + 6 * i);
    for (int k = 0; k < per_element; ++k)
      pts.push_back(E * shapeFunctions(double(k) / per_element, len_[i]).s);
  }
  pts.push_back(e_.segment<3>(6 * ne_));
  return pts;
}

double TetherCable::lowestZ() const {
  double z = -std::numeric_limits<double>::infinity();
  for (const auto& p : shape(50)) z = std::max(z, p.z());
  return z;
}

CableEnergy TetherCable::energy() const {
  CableEnergy en;
  const double EA = p_.axialStiffness(), EI = p_.bendingStiffness();
  const double ca = p_.water_density_kg_m3 * p_.area_m2 * p_.added_mass_coefficient;
  for (int i = 0; i < ne_; ++i) {
    const Eigen::Map<const Matrix34d> E(e_.data() + 6 * i);
    const Eigen::Map<const Matrix34d> Ed(v_.data() + 6 * i);
    en.elastic_J += elasticEnergy(E, EA, EI, el_[i].q5, el_[i].q3, p_.axial_strain);
    // 1/2 int (rho_c A |r_dot|^2 + rho_w A C_a |D_n r_dot|^2) dx
    for (int k = 0; k < el_[i].q5.n; ++k) {
      const QuadPoint& qp = el_[i].q5.pts[k];
      const Eigen::Vector3d rd = Ed * qp.sv.s;
      const Eigen::Vector3d rx = E * qp.sv.sx;
      const Eigen::Vector3d rdn = rd - (rx.dot(rd) / rx.squaredNorm()) * rx;
      en.kinetic_J += 0.5 * qp.w * (p_.massPerLength() * rd.squaredNorm() + ca * rdn.squaredNorm());
    }
  }
  en.potential_J = -qhs_.dot(e_);
  return en;
}

bool TetherCable::isFinite() const { return e_.allFinite() && v_.allFinite(); }

// ---------------------------------------------------------------- adaptive mesh ---------------
// (ours, issue 15; TetherParams::adaptive_mesh). ANCF nodes carry r and r_x, so the cable's
// cubic Hermite field (5.1)-(5.2) can be evaluated at any arc length: a new mesh takes its nodal
// coordinates (and their rates) from the old field at its node arc lengths.

void TetherCable::fieldAt(double s, Eigen::Vector3d* r, Eigen::Vector3d* rx, Eigen::Vector3d* rd,
                          Eigen::Vector3d* rxd) const {
  s = std::clamp(s, 0.0, p_.length_m);
  const int i = elementAt(s);
  const double xi = std::clamp((s - s_node_[i]) / len_[i], 0.0, 1.0);
  const ShapeValues sv = shapeFunctions(xi, len_[i]);
  const Eigen::Map<const Matrix34d> E(e_.data() + 6 * i), Ed(v_.data() + 6 * i);
  *r = E * sv.s;
  *rx = E * sv.sx;
  *rd = Ed * sv.s;
  *rxd = Ed * sv.sx;
}

bool TetherCable::remesh(const std::vector<double>& s_new) { return remeshTo(s_new, false); }

bool TetherCable::remeshTo(const std::vector<double>& s_new, bool small_move) {
  const double L = p_.length_m;
  if (static_cast<int>(s_new.size()) != ne_ + 1 || std::abs(s_new.front()) > 1e-9 * L ||
      std::abs(s_new.back() - L) > 1e-9 * L)
    throw std::invalid_argument("TetherCable::remesh: expected " + std::to_string(ne_ + 1) +
                                " node arc lengths from 0 to length_m");
  std::vector<double> lengths(ne_);
  for (int i = 0; i < ne_; ++i) {
    const double a = i == 0 ? 0.0 : s_new[i], b = i + 1 == ne_ ? L : s_new[i + 1];
    lengths[i] = b - a;
    if (!(lengths[i] > 0.0) || !std::isfinite(lengths[i]))
      throw std::invalid_argument("TetherCable::remesh: node arc lengths must increase strictly");
  }
  Eigen::VectorXd e(numCoordinates()), v(numCoordinates());
  Eigen::Vector3d r, rx, rd, rxd;
  double s = 0.0;
  for (int j = 0; j <= ne_; ++j) {
    fieldAt(s, &r, &rx, &rd, &rxd);
    e.segment<6>(6 * j) << r, rx;
    v.segment<6>(6 * j) << rd, rxd;
    if (j < ne_) s += lengths[j];
  }
  const std::vector<double> old = len_;
  try {
    buildMesh(lengths, small_move);  // refuses a mesh the explicit step cannot integrate
  } catch (const ParameterError&) {
    buildMesh(old);
    return false;
  }
  e_ = e;
  v_ = v;
  mass_factored_ = false;
  applyBoundary(&e_, &v_, end_now_);
  if (initialized_) updateEndForces(end_now_);
  return true;
}

void TetherCable::indicatorDensity(const TetherCable& src, std::vector<double>* ds,
                                   std::vector<double>* rho) const {
  // rho(s) = (1 - share) / L + share * tau(s) / int tau ds on kIndicatorPoints sub-intervals per
  // element of `src` (midpoint rule), tau = |r_x x r_xx| / |r_x|^2 the turning of the tangent per
  // unit (unstretched) length; capped at (int rho) / (n_e h_min), h_min = adaptive_min_element_m
  // (the cap lowers the total, so it is repeated to its fixed point): an element carrying 1 / n_e
  // of the capped total is never shorter than h_min.
  const double L = p_.length_m, hmin = p_.adaptive_min_element_m;
  ds->clear();
  std::vector<double> tau;
  double total_turn = 0.0;
  for (int i = 0; i < src.ne_; ++i) {
    const Eigen::Map<const Matrix34d> E(src.e_.data() + 6 * i);
    const double l = src.len_[i];
    for (int k = 0; k < kIndicatorPoints; ++k) {
      const ShapeValues sv = shapeFunctions((k + 0.5) / kIndicatorPoints, l);
      const Eigen::Vector3d rx = E * sv.sx, rxx = E * sv.sxx;
      const double t = rx.cross(rxx).norm() / std::max(rx.squaredNorm(), 1e-12);
      ds->push_back(l / kIndicatorPoints);
      tau.push_back(t);
      total_turn += t * l / kIndicatorPoints;
    }
  }
  const double share = total_turn > 1e-9 ? p_.adaptive_turn_share : 0.0;
  const int m = static_cast<int>(ds->size());
  rho->assign(m, 0.0);
  for (int k = 0; k < m; ++k)
    (*rho)[k] = (1.0 - share) / L + (share > 0.0 ? share * tau[k] / total_turn : 0.0);
  for (int it = 0; it < 100; ++it) {
    double total = 0.0;
    for (int k = 0; k < m; ++k) total += (*rho)[k] * (*ds)[k];
    const double cap = total / (ne_ * hmin);
    bool capped = false;
    for (double& r : *rho)
      if (r > cap * (1.0 + 1e-12)) r = cap, capped = true;
    if (!capped) break;
  }
}

std::vector<double> TetherCable::adaptiveNodes(const TetherCable& ref) const {
  // Equidistribution: node j at the arc length where the running integral of the indicator
  // density of the reference shape (indicatorDensity) reaches j / n_e of its total.
  std::vector<double> ds, rho;
  indicatorDensity(ref, &ds, &rho);
  const int m = static_cast<int>(ds.size());
  double total = 0.0;
  for (int k = 0; k < m; ++k) total += rho[k] * ds[k];
  const double L = p_.length_m;
  std::vector<double> nodes(ne_ + 1, 0.0);
  nodes[ne_] = L;
  double acc = 0.0, s = 0.0;
  int k = 0;
  for (int j = 1; j < ne_; ++j) {
    const double target = total * j / ne_;
    while (k < m && acc + rho[k] * ds[k] < target) acc += rho[k] * ds[k], s += ds[k], ++k;
    nodes[j] = k < m ? s + (target - acc) / rho[k] : L;
  }
  return nodes;
}

double TetherCable::meshImbalance() const {
  // Largest share of the indicator (of the current shape) carried by one element, over the mean
  // share 1 / n_e: 1 = equidistributed.
  std::vector<double> ds, rho;
  indicatorDensity(*this, &ds, &rho);
  double total = 0.0, worst = 0.0;
  for (int i = 0; i < ne_; ++i) {
    double part = 0.0;
    for (int k = 0; k < kIndicatorPoints; ++k)
      part += rho[i * kIndicatorPoints + k] * ds[i * kIndicatorPoints + k];
    total += part;
    worst = std::max(worst, part);
  }
  return total > 0.0 ? worst * ne_ / total : 1.0;
}

void TetherCable::adaptAtRunTime() {
  // Run time (TetherParams::adaptive_check_period_s): the mesh is moved only once it has become
  // poor for the current shape, i.e. its imbalance exceeds adaptive_remesh_ratio times the one
  // it had when placed (hysteresis: the mesh placed from the reference shape is not exactly
  // equidistributed for the n_e-element shape, so a steady cable never triggers it). It then
  // moves towards the equidistributing nodes of the current shape by at most
  // adaptive_max_node_move_m per node and check (a re-sampled state is not an equilibrium of the
  // new elements: its strain artefact grows with the square of the node moves, so many small
  // moves release far less than one large one), until they are reached; then the new imbalance
  // is the reference of the hysteresis. A function of the state only (deterministic).
  if (!adapting_) {
    if (meshImbalance() <= p_.adaptive_remesh_ratio * imbalance_baseline_) return;
    adapting_ = true;
  }
  const std::vector<double> target = adaptiveNodes(*this);
  std::vector<double> nodes = s_node_;
  bool reached = true;
  for (int j = 1; j < ne_; ++j) {
    const double d = target[j] - s_node_[j], m = p_.adaptive_max_node_move_m;
    if (std::abs(d) > m) reached = false;
    nodes[j] = s_node_[j] + std::clamp(d, -m, m);
  }
  // Keep the order and the shortest element (clamped moves of neighbours can cross).
  for (int j = 1; j < ne_; ++j)
    nodes[j] = std::max(nodes[j], nodes[j - 1] + 0.5 * p_.adaptive_min_element_m);
  for (int j = ne_ - 1; j >= 1; --j)
    nodes[j] = std::min(nodes[j], nodes[j + 1] - 0.5 * p_.adaptive_min_element_m);
  const bool debug = std::getenv("HROV_TETHER_DEBUG") != nullptr;
  const double el0 = debug ? energy().elastic_J : 0.0, f0 = f_vehicle_.norm();
  if (remeshTo(nodes, true)) {
    ++remesh_count_;
    if (debug)
      std::fprintf(stderr, "remesh t=%.2f elastic %.4f -> %.4f J |F| %.3f -> %.3f N%s\n", t_, el0,
                   energy().elastic_J, f0, f_vehicle_.norm(), reached ? " (reached)" : "");
  } else {
    reached = true;  // the explicit step refuses it: stop here
  }
  if (reached) {
    adapting_ = false;
    imbalance_baseline_ = std::max(1.0, meshImbalance());
  }
}

bool TetherCable::solveAdaptive(const StaticSolveOptions& opt, StaticSolveReport* rep) {
  auto note = [&](const std::string& what) {
    rep->notes += std::string(rep->notes.empty() ? "" : "; ") + "adaptive mesh: " + what;
  };
  // 1. The reference: the same cable on adaptive_reference_elements equal elements.
  TetherParams fp = p_;
  fp.adaptive_mesh = false;
  fp.elements = p_.adaptive_reference_elements;
  fp.element_grading = 1.0;
  fp.sag_refinement = 1.0;
  fp.adaptive_min_element_m = std::min(p_.adaptive_min_element_m, fp.length_m / fp.elements);
  std::unique_ptr<TetherCable> ref;
  try {
    ref = std::make_unique<TetherCable>(fp);
    ref->initialize(ship_, vehicle_, opt);
  } catch (const std::exception& ex) {
    note(std::string("reference solve failed: ") + ex.what());
    return false;
  }
  rep->reference_force_N = ref->vehicleForceNed().norm();
  // 2. Nodes by equidistribution of the reference's turning, its shape sampled onto them.
  const std::vector<double> nodes = adaptiveNodes(*ref);
  std::vector<double> lengths(ne_);
  for (int i = 0; i < ne_; ++i) lengths[i] = nodes[i + 1] - nodes[i];
  try {
    buildMesh(lengths);
  } catch (const ParameterError& ex) {
    note(std::string("mesh refused: ") + ex.what());
    return false;
  }
  Eigen::Vector3d r, rx, rd, rxd;
  for (int j = 0; j <= ne_; ++j) {
    ref->fieldAt(s_node_[j], &r, &rx, &rd, &rxd);
    e_.segment<6>(6 * j) << r, rx;
  }
  v_.setZero();
  applyBoundary(&e_, &v_, end_now_);
  // 3. The equilibrium of this mesh from there: Newton, pseudo-transient continuation, relaxation.
  const Eigen::VectorXd start = e_;
  if (newton(1.0, opt, rep, false)) return rep->mesh_adapted = true;
  e_ = start;
  if (newton(1.0, opt, rep, true)) return rep->mesh_adapted = true;
  e_ = start;
  if (solveRelaxed(opt, rep)) return rep->mesh_adapted = true;
  note("no equilibrium on the adapted mesh (residual " + std::to_string(rep->residual_N) + " N)");
  return false;
}

// ---------------------------------------------------------------- static equilibrium ----------

void TetherCable::initialGuess() {
  const Eigen::Vector3d P0 = ship_, P1 = end_now_.e.head<3>();
  const Eigen::Vector3d d = P1 - P0;
  const double L = p_.length_m;
  Eigen::Vector2d dh(d.x(), d.y());
  double h = dh.norm();
  const double vz = d.z();
  Eigen::Vector3d uh;
  if (h > 1e-9)
    uh << dh / h, 0.0;
  else
    uh << p_.ship_slope.x(), p_.ship_slope.y(), 0.0;
  if (uh.norm() < 1e-9) uh = Eigen::Vector3d::UnitX();
  uh.normalize();
  v_.setZero();
  if (d.norm() >= 0.999 * L || h < 1e-3 * L) {
    if (d.norm() >= 0.999 * L || p_.submergedWeightPerLength() <= 0.0) {
      // Taut (or weightless): straight line, uniformly stretched.
      for (int j = 0; j <= ne_; ++j) {
        e_.segment<3>(6 * j) = P0 + d * (s_node_[j] / L);
        e_.segment<3>(6 * j + 3) = d / L;
      }
    } else {
      // Ends nearly on one vertical: hang the slack as a narrow "V" below the deeper end.
      const double bottom = std::max(P0.z(), P1.z()) + 0.5 * (L - std::abs(vz));
      const Eigen::Vector3d B =
          0.5 * (P0 + P1) + Eigen::Vector3d(0, 0, bottom - 0.5 * (P0.z() + P1.z())) + 0.05 * L * uh;
      const double l1 = (B - P0).norm(), l2 = (P1 - B).norm();
      for (int j = 0; j <= ne_; ++j) {
        const double s = s_node_[j] * (l1 + l2) / L;
        const Eigen::Vector3d p = s <= l1 ? Eigen::Vector3d(P0 + (B - P0) * (s / l1))
                                          : Eigen::Vector3d(B + (P1 - B) * ((s - l1) / l2));
        e_.segment<3>(6 * j) = p;
        e_.segment<3>(6 * j + 3) =
            s <= l1 ? Eigen::Vector3d((B - P0) / l1) : Eigen::Vector3d((P1 - B) / l2);
      }
    }
  } else {
    // Inextensible catenary in the vertical plane through both ends (z down):
    // z(X) = C - a cosh((X - Xm)/a); length condition sqrt(L^2 - vz^2) = 2 a sinh(h / 2a).
    const double target = std::sqrt(L * L - vz * vz) / h;  // = sinh(u)/u with u = h/(2a), > 1
    double lo = 1e-9, hi = 1.0;
    while (std::sinh(hi) / hi < target) hi *= 2.0;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (std::sinh(mid) / mid < target ? lo : hi) = mid;
    }
    const double a = h / (2.0 * 0.5 * (lo + hi));
    const double Xm = 0.5 * h + a * std::asinh(vz / (2.0 * a * std::sinh(h / (2.0 * a))));
    const double s0 = std::sinh(-Xm / a);
    for (int j = 0; j <= ne_; ++j) {
      const double s = s_node_[j];
      const double q = std::asinh(s / a + s0);  // (X - Xm)/a at arc length s
      const double X = Xm + a * q;
      const double z = a * std::cosh(-Xm / a) - a * std::cosh(q);
      e_.segment<3>(6 * j) = P0 + X * uh + Eigen::Vector3d(0, 0, z);
      e_.segment<3>(6 * j + 3) = uh / std::cosh(q) + Eigen::Vector3d(0, 0, -std::tanh(q));
    }
  }
  applyBoundary(&e_, &v_, end_now_);
}

void TetherCable::staticResidual(const Eigen::VectorXd& e, double inflow_scale,
                                 Eigen::VectorXd* r) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(e.size());
  generalizedForces(e, zero, inflow_scale, &q_);
  const std::vector<int> idx = freeCoordinates();
  r->resize(static_cast<int>(idx.size()));
  for (size_t j = 0; j < idx.size(); ++j) (*r)(j) = q_(idx[j]);
}

bool TetherCable::newton(double scale, const StaticSolveOptions& opt, StaticSolveReport* rep,
                         bool ptc) {
  // ptc == false: Newton's method with a backtracking line search on |r|, r = Q_f(e) the static
  // residual, J = dr/de_f by central differences.
  // ptc == true: pseudo-transient continuation: solve (M / tau^2 - J) dx = r, one implicit step of
  // a fictitious motion of pseudo-time tau, with tau grown by switched evolution relaxation
  // (tau *= sqrt(|r_old| / |r_new|)). For large tau it is Newton's method; for small tau it
  // follows the physical relaxation, so it does not jump to far-away equilibria the way a plain
  // Newton iteration can on a slack, drag-loaded cable.
  const std::vector<int> idx = freeCoordinates();
  const int nf = static_cast<int>(idx.size());
  if (nf == 0) return true;
  // Structural mass of the free coordinates (dense; (5.18) assembled as (5.21)).
  Eigen::MatrixXd Mg = Eigen::MatrixXd::Zero(numCoordinates(), numCoordinates());
  for (int i = 0; i < ne_; ++i)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int d = 0; d < 3; ++d) Mg(6 * i + 3 * a + d, 6 * i + 3 * b + d) += el_[i].m0(a, b);
  Eigen::MatrixXd M(nf, nf);
  for (int a = 0; a < nf; ++a)
    for (int b = 0; b < nf; ++b) M(a, b) = Mg(idx[a], idx[b]);
  Eigen::VectorXd r, rp, rm, trial_r;
  Eigen::MatrixXd J(nf, nf);
  staticResidual(e_, scale, &r);
  double tau = 1.0;
  int stalled = 0;
  bool need_jacobian = true;
  for (int it = 0; it < opt.max_newton_iterations; ++it) {
    rep->residual_N = r.lpNorm<Eigen::Infinity>();
    if (std::getenv("HROV_TETHER_DEBUG"))
      std::fprintf(stderr, "static(scale %.3f) iteration %d: residual %.3e tau %.3g\n", scale, it,
                   rep->residual_N, tau);
    if (rep->residual_N < opt.tolerance_N) return true;
    ++rep->newton_iterations;
    Eigen::VectorXd x = e_;
    if (need_jacobian) {
      for (int j = 0; j < nf; ++j) {  // central finite-difference Jacobian
        const int g = idx[j];
        const double hj = 1e-6 * (1.0 + std::abs(e_(g)));
        x(g) = e_(g) + hj;
        staticResidual(x, scale, &rp);
        x(g) = e_(g) - hj;
        staticResidual(x, scale, &rm);
        x(g) = e_(g);
        J.col(j) = (rp - rm) / (2.0 * hj);
      }
      need_jacobian = false;
    }
    if (!ptc) {
      const Eigen::VectorXd dx = Eigen::PartialPivLU<Eigen::MatrixXd>(J).solve(-r);
      if (!dx.allFinite()) return false;
      const double r0 = r.norm();
      bool accepted = false;
      for (double alpha = 1.0; alpha > 1e-4; alpha *= 0.5) {
        x = e_;
        for (int j = 0; j < nf; ++j) x(idx[j]) += alpha * dx(j);
        staticResidual(x, scale, &trial_r);
        if (trial_r.allFinite() && trial_r.norm() < (1.0 - 1e-4 * alpha) * r0) {
          e_ = x;
          r = trial_r;
          accepted = true;
          break;
        }
      }
      if (!accepted) return false;
      // Stagnating (tiny accepted steps, typical far from a slack-cable equilibrium): give up and
      // let the caller switch to pseudo-transient continuation.
      stalled = (r.norm() > 0.9 * r0) ? stalled + 1 : 0;
      if (stalled >= 5) return false;
      need_jacobian = true;
      continue;
    }
    const Eigen::MatrixXd A = M / (tau * tau) - J;
    const Eigen::VectorXd dx = Eigen::PartialPivLU<Eigen::MatrixXd>(A).solve(r);
    bool ok = dx.allFinite();
    if (ok) {
      for (int j = 0; j < nf; ++j) x(idx[j]) += dx(j);
      staticResidual(x, scale, &trial_r);
      ok = trial_r.allFinite() && trial_r.norm() < 3.0 * r.norm();
    }
    if (ok) {
      tau = std::min(tau * std::clamp(std::sqrt(r.norm() / trial_r.norm()), 0.5, 2.0), 1e8);
      e_ = x;
      r = trial_r;
      need_jacobian = true;
    } else {
      tau *= 0.25;
      if (tau < 1e-8) break;
    }
  }
  rep->residual_N = r.lpNorm<Eigen::Infinity>();
  return rep->residual_N < opt.tolerance_N;
}

void TetherCable::setInflow(const Eigen::Vector3d& u) {
  if (!u.allFinite()) throw std::invalid_argument("TetherCable::setInflow: inflow not finite");
  p_.inflow_m_s = u;
}

double TetherCable::relax(double damping, double rest_velocity, double max_time_s) {
  // Damped dynamic relaxation with the ends held (velocities and accelerations of the prescribed
  // coordinates zero); returns the simulated time it took. Throws NonFiniteStateError if the
  // integration blows up (checked every 0.1 s of pseudo-time; the state is then not usable).
  EndKinematics end = end_now_;
  end.v.setZero();
  end.a.setZero();
  const int chunk = std::max(1, static_cast<int>(std::round(0.1 / p_.dt_s)));
  double t = 0.0;
  while (t < max_time_s) {
    try {
      for (int i = 0; i < chunk; ++i) rk2Step(p_.dt_s, end, end, damping);
    } catch (const std::exception& ex) {
      throw NonFiniteStateError(std::string("relaxation diverged near t = ") + std::to_string(t) +
                                " s: " + ex.what());
    }
    t += chunk * p_.dt_s;
    // 1e3 m/s of a coordinate rate is far beyond anything physical here: a blow-up in progress.
    if (!isFinite() || v_.lpNorm<Eigen::Infinity>() > 1e3)
      throw NonFiniteStateError("relaxation diverged at t = " + std::to_string(t) +
                                " s (max |e_dot| " + std::to_string(v_.lpNorm<Eigen::Infinity>()) +
                                ")");
    if (v_.lpNorm<Eigen::Infinity>() < rest_velocity) break;
  }
  return t;
}

bool TetherCable::solveRelaxed(const StaticSolveOptions& opt, StaticSolveReport* rep) {
  // Pseudo-dynamic relaxation (ours): the cable moves under the static forces (weight, elastic
  // force, drag of the inflow U on the cable at rest) with mass-proportional damping only, from
  // the catenary guess, until it is at rest; then Newton polishes. The physical dynamics would
  // take hundreds of seconds to drift the slack cable sideways (the drag on the moving cable
  // opposes the drift); the static forces with near-critical damping of the lowest swinging
  // mode (~0.2 rad/s) get there in tens of simulated seconds.
  v_.setZero();
  zero_ = Eigen::VectorXd::Zero(e_.size());
  mass_factored_ = false;
  relax_static_ = true;
  rep->used_relaxation = true;
  try {
    rep->relaxation_time_s =
        relax(opt.relax_damping_1_s, opt.rest_velocity_m_s, opt.max_relaxation_time_s);
  } catch (const NonFiniteStateError& ex) {
    relax_static_ = false;
    mass_factored_ = false;
    rep->notes += std::string(rep->notes.empty() ? "" : "; ") + "relax start-up: " + ex.what();
    return false;  // the caller falls back to the continuation solve
  }
  relax_static_ = false;
  mass_factored_ = false;
  const Eigen::VectorXd relaxed = e_;
  if (newton(1.0, opt, rep, false)) return true;
  e_ = relaxed;
  if (newton(1.0, opt, rep, true)) return true;
  e_ = relaxed;
  Eigen::VectorXd r;
  staticResidual(e_, 1.0, &r);
  rep->residual_N = r.lpNorm<Eigen::Infinity>();
  return rep->residual_N < opt.accept_residual_N;
}

StaticSolveReport TetherCable::solveStatic(const StaticSolveOptions& opt) {
  StaticSolveReport rep;
  const bool has_current = p_.enable_drag && p_.inflow_m_s.norm() > 0.0;
  // The cable at rest in the solved shape: zero velocities, boundary imposed, end forces updated.
  auto atRest = [&]() {
    rep.converged = true;
    mass_factored_ = false;
    v_.setZero();
    end_now_.v.setZero();
    end_now_.a.setZero();
    applyBoundary(&e_, &v_, end_now_);
    updateEndForces(end_now_);
    imbalance_baseline_ = p_.adaptive_mesh ? std::max(1.0, meshImbalance()) : 1.0;
    adapting_ = false;
    next_check_t_ = t_ + p_.adaptive_check_period_s;
    return rep;
  };
  if (p_.adaptive_mesh) {
    if (solveAdaptive(opt, &rep)) return atRest();
    const std::string notes = rep.notes + "; the graded mesh is used";
    rep = StaticSolveReport();
    rep.notes = notes;
    buildMesh(p_.elementLengths());
  }
  initialGuess();
  if (opt.relax_current && solveRelaxed(opt, &rep)) return atRest();
  if (opt.relax_current) {  // fall back to the continuation below
    const std::string notes = rep.notes;
    rep = StaticSolveReport();
    rep.notes = notes;
    initialGuess();
  }
  // Continuation in the current: U scaled by 0, ds, 2 ds, ..., 1 (ds = 1/current_ramp_stages at
  // first). Adaptive (ours): a stage whose Newton (then pseudo-transient) iteration fails is
  // retried with half the increment; after a success the increment doubles again. A slack,
  // drag-loaded cable moves tens of metres sideways between U = 0 and U = 0.2 m/s, too far for
  // fixed stages.
  auto solveAt = [&](double scale) {
    const Eigen::VectorXd start = e_;
    if (newton(scale, opt, &rep, false)) return true;
    e_ = start;
    if (newton(scale, opt, &rep, true)) return true;
    e_ = start;
    return false;
  };
  bool ok = solveAt(has_current ? 0.0 : 1.0);
  if (ok && has_current) {
    double scale = 0.0, ds = 1.0 / std::max(1, opt.current_ramp_stages);
    const double min_ds = 1.0 / 4096.0;
    while (scale < 1.0) {
      const double next = std::min(1.0, scale + ds);
      if (solveAt(next)) {
        scale = next;
        ds = std::min(2.0 * ds, 1.0);
      } else {
        ds *= 0.5;
        if (ds < min_ds) {
          ok = false;
          break;
        }
      }
    }
  }
  if (!ok) {
    // Fallback: damped dynamic relaxation from the guess, then Newton again.
    rep.used_relaxation = true;
    initialGuess();
    v_.setZero();
    mass_factored_ = false;
    try {
      rep.relaxation_time_s = relax(p_.relaxation_damping_1_s, 1e-4, opt.max_relaxation_time_s);
      ok = newton(1.0, opt, &rep, false) || newton(1.0, opt, &rep, true);
    } catch (const NonFiniteStateError& ex) {
      rep.notes += std::string(rep.notes.empty() ? "" : "; ") + "fallback relaxation: " + ex.what();
      ok = false;
    }
  }
  if (!ok)
    throw std::runtime_error("TetherCable: no static equilibrium found (residual " +
                             std::to_string(rep.residual_N) + " N)" +
                             (rep.notes.empty() ? std::string() : "; " + rep.notes));
  return atRest();
}

}  // namespace hrov_tether
