#include "hrov_tether/tether_cable.h"

#include "hrov_tether/hydrodynamics.h"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hrov_tether {

namespace {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector12d = Eigen::Matrix<double, 12, 1>;

double wrapPi(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0) a += 2.0 * M_PI;
  return a - M_PI;
}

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
  l_ = p_.elementLength();
  // Section 7.1.2: 5 Gauss points for (5.4), (5.13), (5.16) and the axial part of (5.3),
  // 3 for the bending part of (5.3).
  q5_ = ElementQuadrature::make(5, l_);
  q3_ = ElementQuadrature::make(3, l_);
  m0_ = scalarMassMatrix(p_.massPerLength(), q5_);  // (5.18)
  ma0_ = scalarMassMatrix(p_.water_density_kg_m3 * p_.area_m2 * p_.added_mass_coefficient, q5_);
  mass_constant_ = p_.added_mass_coefficient == 0.0;

  const int n = numCoordinates();
  e_ = Eigen::VectorXd::Zero(n);
  v_ = a_ = eh_ = vh_ = a1_ = q_ = e_;
  diag_.assign(ne_ + 1, Matrix6d::Zero());
  off_.assign(ne_, Matrix6d::Zero());
  lsub_.assign(ne_, Matrix6d::Zero());
  ldiag_.resize(ne_ + 1);

  // Eq. (5.4), precomputed once: Q^hs_i = int S^T f_g dx, f_g = [0 0 (rho_c - rho_w) g A].
  qhs_ = Eigen::VectorXd::Zero(n);
  if (p_.enable_weight) {
    const Eigen::Vector3d fg(0.0, 0.0, p_.submergedWeightPerLength());
    for (int i = 0; i < ne_; ++i) {
      Eigen::Map<Matrix34d> Q(qhs_.data() + 6 * i);
      for (int k = 0; k < q5_.n; ++k) Q += q5_.pts[k].w * fg * q5_.pts[k].sv.s.transpose();
    }
  }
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

TetherCable::EndKinematics TetherCable::interpolateEnd(const VehicleState& A, const VehicleState& B,
                                                       double T, double tau) const {
  const EndKinematics ka = vehicleEnd(A), kb = vehicleEnd(B);
  const double s = tau / T, s2 = s * s, s3 = s2 * s;
  // Cubic Hermite basis and its derivatives in s.
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  const double c00 = 12 * s - 6, c10 = 6 * s - 4, c01 = -12 * s + 6, c11 = 6 * s - 2;
  const Eigen::Vector3d P0 = ka.e.head<3>(), P1 = kb.e.head<3>();
  const Eigen::Vector3d V0 = T * ka.v.head<3>(), V1 = T * kb.v.head<3>();
  EndKinematics k;
  k.e.head<3>() = h00 * P0 + h10 * V0 + h01 * P1 + h11 * V1;
  k.v.head<3>() = (d00 * P0 + d10 * V0 + d01 * P1 + d11 * V1) / T;
  k.a.head<3>() = (c00 * P0 + c10 * V0 + c01 * P1 + c11 * V1) / (T * T);
  const double y0 = A.yaw_rad, y1 = A.yaw_rad + wrapPi(B.yaw_rad - A.yaw_rad);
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

void TetherCable::applyBoundary(Eigen::VectorXd* e, Eigen::VectorXd* v, const EndKinematics& end) const {
  const EndKinematics ship = shipEnd();
  e->segment<6>(0) = ship.e;
  v->segment<6>(0).setZero();
  if (connected_) {
    e->segment<6>(6 * ne_) = end.e;
    v->segment<6>(6 * ne_) = end.v;
  }
}

void TetherCable::generalizedForces(const Eigen::VectorXd& e, const Eigen::VectorXd& edot,
                                    double inflow_scale, Eigen::VectorXd* Q) const {
  Q->setZero();
  const double EA = p_.axialStiffness(), EI = p_.bendingStiffness();
  const Eigen::Vector3d U = inflow_scale * p_.inflow_m_s;
  DragConstants dc;
  dc.water_density = p_.water_density_kg_m3;
  dc.diameter = p_.diameter_m;
  dc.kinematic_viscosity = p_.kinematic_viscosity_m2_s;
  dc.reynolds_floor = p_.reynolds_floor;
  for (int i = 0; i < ne_; ++i) {
    const Eigen::Map<const Matrix34d> E(e.data() + 6 * i);
    const Eigen::Map<const Matrix34d> Ed(edot.data() + 6 * i);
    const Matrix34d Edm = Ed;
    Matrix34d Qe = Matrix34d::Zero();
    addElasticForce(E, &Edm, EA, EI, p_.axial_damping_s, q5_, q3_, &Qe);  // (5.3)
    Matrix34d Qi = -Qe;
    if (p_.enable_drag) {
      for (int k = 0; k < q5_.n; ++k) {  // (5.13), 5 Gauss points
        const QuadPoint& qp = q5_.pts[k];
        const Eigen::Vector3d rx = E * qp.sv.sx;
        const Eigen::Vector3d vr = Edm * qp.sv.s - U;  // (5.6) V_R = S e_dot - U
        Qi.noalias() += (qp.w * dragForcePerLength(rx, vr, dc)) * qp.sv.s.transpose();
      }
    }
    Eigen::Map<Matrix34d>(Q->data() + 6 * i) += Qi;
  }
  if (p_.enable_weight) *Q += qhs_;  // (5.4)
}

void TetherCable::assembleMass(const Eigen::VectorXd& e) {
  // Element matrix M_i + M_a,i of (5.18) and (5.16): with D_n = I - t t^T (t = r_x/|r_x|),
  // rho_w A C_a int S^T D_n S dx = ma0 (x) I3 - sum_q w_q rho_w A C_a (s (x) t)(s (x) t)^T.
  // The added-mass term is moved to the left of (5.17) (it multiplies the unknown accelerations),
  // so the configuration-dependent total mass must be re-factorised at every force evaluation;
  // with C_a = 0 the mass is constant and factorised once.
  for (auto& d : diag_) d.setZero();
  const Matrix4d mc = mass_constant_ ? m0_ : Matrix4d(m0_ + ma0_);
  const double ca = p_.water_density_kg_m3 * p_.area_m2 * p_.added_mass_coefficient;
  Matrix12d Me;
  for (int i = 0; i < ne_; ++i) {
    Me.setZero();
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) Me.block<3, 3>(3 * a, 3 * b).diagonal().setConstant(mc(a, b));
    if (!mass_constant_) {
      const Eigen::Map<const Matrix34d> E(e.data() + 6 * i);
      for (int k = 0; k < q5_.n; ++k) {
        const QuadPoint& qp = q5_.pts[k];
        const Eigen::Vector3d rx = E * qp.sv.sx;
        const Eigen::Vector3d t = rx / rx.norm();  // (5.5)
        Vector12d u;
        for (int a = 0; a < 4; ++a) u.segment<3>(3 * a) = qp.sv.s(a) * t;
        Me.noalias() -= (qp.w * ca) * u * u.transpose();
      }
    }
    diag_[i] += Me.topLeftCorner<6, 6>();  // assembly (5.21)
    diag_[i + 1] += Me.bottomRightCorner<6, 6>();
    off_[i] = Me.topRightCorner<6, 6>();
  }
  // Block-tridiagonal Cholesky of the free-coordinate submatrix (nodes firstFree..lastFree).
  const int f0 = firstFree(), f1 = lastFree();
  Matrix6d S;
  for (int k = f0; k <= f1; ++k) {
    S = diag_[k];
    if (k > f0) S.noalias() -= lsub_[k - 1] * lsub_[k - 1].transpose();
    ldiag_[k].compute(S);
    if (ldiag_[k].info() != Eigen::Success)
      throw std::runtime_error("TetherCable: mass matrix not positive definite (degenerate cable)");
    if (k < f1) {
      Matrix6d X = off_[k];
      ldiag_[k].matrixL().solveInPlace(X);  // X = L_k^{-1} M(k,k+1)
      lsub_[k] = X.transpose();             // L(k+1,k)
    }
  }
  mass_factored_ = true;
}

void TetherCable::computeAcceleration(const Eigen::VectorXd& e, const Eigen::VectorXd& v,
                                      const EndKinematics& end, double extra_damping,
                                      Eigen::VectorXd* a) {
  if (!mass_factored_ || (!mass_constant_ && evals_since_mass_ >= 2 * p_.mass_refresh_steps)) {
    assembleMass(e);
    evals_since_mass_ = 0;
  }
  ++evals_since_mass_;
  // During the static relaxation the forces are those of the statics (drag of the inflow on a
  // cable at rest, no internal damping): only the artificial damping moves the cable.
  if (relax_static_) generalizedForces(e, zero_, 1.0, &q_);
  else generalizedForces(e, v, 1.0, &q_);
  const int f0 = firstFree(), f1 = lastFree();
  if (extra_damping > 0.0) {  // mass-proportional damping, static relaxation only
    for (int k = f0; k <= f1; ++k) {
      Vector6d mv = diag_[k] * v.segment<6>(6 * k);
      if (k > 0) mv.noalias() += off_[k - 1].transpose() * v.segment<6>(6 * (k - 1));
      if (k < ne_) mv.noalias() += off_[k] * v.segment<6>(6 * (k + 1));
      q_.segment<6>(6 * k) -= extra_damping * mv;
    }
  }
  // (5.20) on the free coordinates: M_ff a_f = Q_f - M_fp a_p (ship end at rest).
  a->segment<6>(0).setZero();
  for (int k = f0; k <= f1; ++k) a->segment<6>(6 * k) = q_.segment<6>(6 * k);
  if (connected_) {
    a->segment<6>(6 * ne_) = end.a;
    if (f1 >= f0) a->segment<6>(6 * f1).noalias() -= off_[ne_ - 1] * end.a;
  }
  for (int k = f0; k <= f1; ++k) {  // forward substitution
    auto b = a->segment<6>(6 * k);
    if (k > f0) b.noalias() -= lsub_[k - 1] * a->segment<6>(6 * (k - 1));
    ldiag_[k].matrixL().solveInPlace(b);
  }
  for (int k = f1; k >= f0; --k) {  // back substitution
    auto b = a->segment<6>(6 * k);
    if (k < f1) b.noalias() -= lsub_[k].transpose() * a->segment<6>(6 * (k + 1));
    ldiag_[k].matrixU().solveInPlace(b);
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
    throw std::invalid_argument("TetherCable::step: duration_s must be > 0, got " + std::to_string(duration_s));
  checkFinite(vehicle, "TetherCable::step");
  const int n = std::max(1, static_cast<int>(std::ceil(duration_s / p_.dt_s - 1e-9)));
  const double h = duration_s / n;
  EndKinematics mid, end;
  for (int i = 0; i < n; ++i) {
    if (connected_) {
      mid = interpolateEnd(vehicle_, vehicle, duration_s, (i + 0.5) * h);
      end = interpolateEnd(vehicle_, vehicle, duration_s, (i + 1.0) * h);
    }
    rk2Step(h, mid, end, 0.0);
    t_ += h;
  }
  vehicle_ = vehicle;
  updateEndForces(end_now_);
}

void TetherCable::disconnect() {
  connected_ = false;
  mass_factored_ = false;  // the free set changed
  f_vehicle_.setZero();
}

StaticSolveReport TetherCable::connect(const VehicleState& vehicle, const StaticSolveOptions& opt) {
  checkFinite(vehicle, "TetherCable::connect");
  connected_ = true;
  mass_factored_ = false;
  vehicle_ = vehicle;
  end_now_ = vehicleEnd(vehicle);
  end_now_.v.setZero();
  return solveStatic(opt);
}

StaticSolveReport TetherCable::initialize(const Eigen::Vector3d& ship_ned, const VehicleState& vehicle,
                                          const StaticSolveOptions& opt) {
  if (!ship_ned.allFinite()) throw std::invalid_argument("TetherCable::initialize: ship position not finite");
  ship_ = ship_ned;
  t_ = 0.0;
  initialized_ = true;
  return connect(vehicle, opt);
}

Vector6d TetherCable::vehicleWrenchBody() const { return vehicleWrenchBody(rotZ(vehicle_.yaw_rad)); }

Vector6d TetherCable::vehicleWrenchBody(const Eigen::Matrix3d& R_ib) const {
  Vector6d w;
  const Eigen::Vector3d f = R_ib.transpose() * f_vehicle_;  // (5.23) F_c = R^-1 T_c
  w << f, p_.attachment_body_m.cross(f);                     // (5.24) M_c = r_c x F_c
  return w;
}

void TetherCable::setState(const Eigen::VectorXd& e, const Eigen::VectorXd& edot) {
  if (e.size() != numCoordinates() || edot.size() != numCoordinates())
    throw std::invalid_argument("TetherCable::setState: expected " + std::to_string(numCoordinates()) +
                                " coordinates");
  if (!e.allFinite() || !edot.allFinite()) throw std::invalid_argument("TetherCable::setState: not finite");
  e_ = e;
  v_ = edot;
  mass_factored_ = false;  // configuration jumped: re-assemble the added mass
  applyBoundary(&e_, &v_, end_now_);
  updateEndForces(end_now_);
}

Eigen::Vector3d TetherCable::positionAt(double s) const {
  s = std::clamp(s, 0.0, p_.length_m);
  const int i = std::min(ne_ - 1, static_cast<int>(s / l_));
  const double xi = std::clamp((s - i * l_) / l_, 0.0, 1.0);
  const Eigen::Map<const Matrix34d> E(e_.data() + 6 * i);
  return E * shapeFunctions(xi, l_).s;  // (5.1)
}

std::vector<Eigen::Vector3d> TetherCable::shape(int per_element) const {
  per_element = std::max(1, per_element);
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(ne_ * per_element + 1);
  for (int i = 0; i < ne_ * per_element; ++i) pts.push_back(positionAt(p_.length_m * i / (ne_ * per_element)));
  pts.push_back(positionAt(p_.length_m));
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
    en.elastic_J += elasticEnergy(E, EA, EI, q5_, q3_);
    // 1/2 int (rho_c A |r_dot|^2 + rho_w A C_a |D_n r_dot|^2) dx
    for (int k = 0; k < q5_.n; ++k) {
      const QuadPoint& qp = q5_.pts[k];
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

// ---------------------------------------------------------------- static equilibrium ----------

void TetherCable::initialGuess() {
  const Eigen::Vector3d P0 = ship_, P1 = end_now_.e.head<3>();
  const Eigen::Vector3d d = P1 - P0;
  const double L = p_.length_m;
  Eigen::Vector2d dh(d.x(), d.y());
  double h = dh.norm();
  const double vz = d.z();
  Eigen::Vector3d uh;
  if (h > 1e-9) uh << dh / h, 0.0;
  else uh << p_.ship_slope.x(), p_.ship_slope.y(), 0.0;
  if (uh.norm() < 1e-9) uh = Eigen::Vector3d::UnitX();
  uh.normalize();
  v_.setZero();
  if (d.norm() >= 0.999 * L || h < 1e-3 * L) {
    if (d.norm() >= 0.999 * L || p_.submergedWeightPerLength() <= 0.0) {
      // Taut (or weightless): straight line, uniformly stretched.
      for (int j = 0; j <= ne_; ++j) {
        e_.segment<3>(6 * j) = P0 + d * (double(j) / ne_);
        e_.segment<3>(6 * j + 3) = d / L;
      }
    } else {
      // Ends nearly on one vertical: hang the slack as a narrow "V" below the deeper end.
      const double bottom = std::max(P0.z(), P1.z()) + 0.5 * (L - std::abs(vz));
      const Eigen::Vector3d B = 0.5 * (P0 + P1) + Eigen::Vector3d(0, 0, bottom - 0.5 * (P0.z() + P1.z())) + 0.05 * L * uh;
      const double l1 = (B - P0).norm(), l2 = (P1 - B).norm();
      for (int j = 0; j <= ne_; ++j) {
        const double s = L * j / ne_ * (l1 + l2) / L;
        const Eigen::Vector3d p = s <= l1 ? Eigen::Vector3d(P0 + (B - P0) * (s / l1))
                                          : Eigen::Vector3d(B + (P1 - B) * ((s - l1) / l2));
        e_.segment<3>(6 * j) = p;
        e_.segment<3>(6 * j + 3) = s <= l1 ? Eigen::Vector3d((B - P0) / l1) : Eigen::Vector3d((P1 - B) / l2);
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
      const double s = L * j / ne_;
      const double q = std::asinh(s / a + s0);  // (X - Xm)/a at arc length s
      const double X = Xm + a * q;
      const double z = a * std::cosh(-Xm / a) - a * std::cosh(q);
      e_.segment<3>(6 * j) = P0 + X * uh + Eigen::Vector3d(0, 0, z);
      e_.segment<3>(6 * j + 3) = uh / std::cosh(q) + Eigen::Vector3d(0, 0, -std::tanh(q));
    }
  }
  applyBoundary(&e_, &v_, end_now_);
}

void TetherCable::staticResidual(const Eigen::VectorXd& e, double inflow_scale, Eigen::VectorXd* r) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(e.size());
  generalizedForces(e, zero, inflow_scale, &q_);
  const int f0 = firstFree(), nf = 6 * (lastFree() - f0 + 1);
  *r = q_.segment(6 * f0, nf);
}

bool TetherCable::newton(double scale, const StaticSolveOptions& opt, StaticSolveReport* rep, bool ptc) {
  // ptc == false: Newton's method with a backtracking line search on |r|, r = Q_f(e) the static
  // residual, J = dr/de_f by central differences.
  // ptc == true: pseudo-transient continuation: solve (M / tau^2 - J) dx = r, one implicit step of
  // a fictitious motion of pseudo-time tau, with tau grown by switched evolution relaxation
  // (tau *= sqrt(|r_old| / |r_new|)). For large tau it is Newton's method; for small tau it
  // follows the physical relaxation, so it does not jump to far-away equilibria the way a plain
  // Newton iteration can on a slack, drag-loaded cable.
  const int f0 = firstFree(), nf = 6 * (lastFree() - f0 + 1);
  if (nf == 0) return true;
  // Structural mass of the free coordinates (dense; (5.18) assembled as (5.21)).
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nf, nf);
  for (int i = 0; i < ne_; ++i)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        const int ra = 6 * i + 3 * a - 6 * f0, cb = 6 * i + 3 * b - 6 * f0;
        if (ra < 0 || cb < 0 || ra >= nf || cb >= nf) continue;
        for (int d = 0; d < 3; ++d) M(ra + d, cb + d) += m0_(a, b);
      }
  Eigen::VectorXd r, rp, rm, trial_r;
  Eigen::MatrixXd J(nf, nf);
  staticResidual(e_, scale, &r);
  double tau = 1.0;
  int stalled = 0;
  bool need_jacobian = true;
  for (int it = 0; it < opt.max_newton_iterations; ++it) {
    rep->residual_N = r.lpNorm<Eigen::Infinity>();
    if (std::getenv("HROV_TETHER_DEBUG"))
      std::fprintf(stderr, "static(scale %.3f) iteration %d: residual %.3e tau %.3g\n", scale, it, rep->residual_N, tau);
    if (rep->residual_N < opt.tolerance_N) return true;
    ++rep->newton_iterations;
    Eigen::VectorXd x = e_;
    if (need_jacobian) {
      for (int j = 0; j < nf; ++j) {  // central finite-difference Jacobian
        const int idx = 6 * f0 + j;
        const double hj = 1e-6 * (1.0 + std::abs(e_(idx)));
        x(idx) = e_(idx) + hj;
        staticResidual(x, scale, &rp);
        x(idx) = e_(idx) - hj;
        staticResidual(x, scale, &rm);
        x(idx) = e_(idx);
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
        x.segment(6 * f0, nf) += alpha * dx;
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
      x.segment(6 * f0, nf) += dx;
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
  // coordinates zero); returns the simulated time it took.
  EndKinematics end = end_now_;
  end.v.setZero();
  end.a.setZero();
  const int chunk = std::max(1, static_cast<int>(std::round(0.1 / p_.dt_s)));
  double t = 0.0;
  while (t < max_time_s) {
    for (int i = 0; i < chunk; ++i) rk2Step(p_.dt_s, end, end, damping);
    t += chunk * p_.dt_s;
    if (!isFinite()) break;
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
  rep->relaxation_time_s = relax(opt.relax_damping_1_s, opt.rest_velocity_m_s, opt.max_relaxation_time_s);
  relax_static_ = false;
  mass_factored_ = false;
  if (!isFinite()) return false;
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
  initialGuess();
  const bool has_current = p_.enable_drag && p_.inflow_m_s.norm() > 0.0;
  if (opt.relax_current && solveRelaxed(opt, &rep)) {
    rep.converged = true;
    mass_factored_ = false;
    v_.setZero();
    end_now_.v.setZero();
    end_now_.a.setZero();
    applyBoundary(&e_, &v_, end_now_);
    updateEndForces(end_now_);
    return rep;
  }
  if (opt.relax_current) {  // fall back to the continuation below
    rep = StaticSolveReport();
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
    rep.relaxation_time_s = relax(p_.relaxation_damping_1_s, 1e-4, opt.max_relaxation_time_s);
    ok = isFinite() && (newton(1.0, opt, &rep, false) || newton(1.0, opt, &rep, true));
  }
  if (!ok) throw std::runtime_error("TetherCable: no static equilibrium found (residual " +
                                    std::to_string(rep.residual_N) + " N)");
  rep.converged = true;
  mass_factored_ = false;
  v_.setZero();
  end_now_.v.setZero();
  end_now_.a.setZero();
  applyBoundary(&e_, &v_, end_now_);
  updateEndForces(end_now_);
  return rep;
}

}  // namespace hrov_tether
