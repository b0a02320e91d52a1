#include "hrov_tether/force_observer.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>
#include <sstream>

namespace hrov_tether {

namespace {
void positiveVector(const Eigen::VectorXd& v, int n, const char* name, double hi) {
  std::ostringstream os;
  if (v.size() != n) {
    os << "ForceObserverParams: " << name << " has " << v.size()
       << " entries, expected dof = " << n;
    throw ObserverError(os.str());
  }
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v(i)) || !(v(i) > 0.0) || v(i) > hi) {
      os << "ForceObserverParams: " << name << "[" << i << "] = " << v(i) << " is outside (0, "
         << hi << "]";
      throw ObserverError(os.str());
    }
}
}  // namespace

void ForceObserverParams::validate() const {
  if (dof < 1 || dof > 6)
    throw ObserverError("ForceObserverParams: dof = " + std::to_string(dof) + " is outside [1, 6]");
  if (mass.rows() != dof || mass.cols() != dof || !mass.allFinite())
    throw ObserverError("ForceObserverParams: mass must be a finite " + std::to_string(dof) +
                        " x " + std::to_string(dof) + " matrix");
  if ((mass - mass.transpose()).cwiseAbs().maxCoeff() > 1e-9 * mass.cwiseAbs().maxCoeff() ||
      Eigen::LLT<Eigen::MatrixXd>(mass).info() != Eigen::Success ||
      mass.diagonal().maxCoeff() > 1e6)
    throw ObserverError(
        "ForceObserverParams: mass must be symmetric positive definite (entries <= 1e6 kg)");
  positiveVector(velocity_process_noise, dof, "velocity_process_noise", 1e3);
  positiveVector(disturbance_process_noise, dof, "disturbance_process_noise", 1e8);
  positiveVector(velocity_measurement_sigma, dof, "velocity_measurement_sigma", 10.0);
  positiveVector(initial_disturbance_sigma, dof, "initial_disturbance_sigma", 1e5);
}

ForceObserver::ForceObserver(const ForceObserverParams& p, Model n) : p_(p), n_(std::move(n)) {
  p_.validate();
  if (!n_) throw ObserverError("ForceObserver: no vehicle model n(nu) given");
  dof_ = p_.dof;
  Minv_ = p_.mass.inverse();
  nu_ = d_ = Eigen::VectorXd::Zero(dof_);
  P_ = Eigen::MatrixXd::Zero(2 * dof_, 2 * dof_);
}

void ForceObserver::check(const Eigen::VectorXd& v, const char* what) const {
  if (v.size() != dof_ || !v.allFinite())
    throw ObserverError(std::string("ForceObserver: ") + what + " must be " + std::to_string(dof_) +
                        " finite numbers");
}

void ForceObserver::reset(const Eigen::VectorXd& nu_measured) {
  check(nu_measured, "measured velocity");
  nu_ = nu_measured;
  d_.setZero();
  P_.setZero();
  P_.topLeftCorner(dof_, dof_) =
      p_.velocity_measurement_sigma.array().square().matrix().asDiagonal();
  P_.bottomRightCorner(dof_, dof_) =
      p_.initial_disturbance_sigma.array().square().matrix().asDiagonal();
  initialized_ = true;
}

void ForceObserver::update(double dt, const Eigen::VectorXd& tau,
                           const Eigen::VectorXd& nu_measured) {
  if (!initialized_) throw ObserverError("ForceObserver::update: call reset() first");
  if (!std::isfinite(dt) || !(dt > 0.0) || dt > 1.0)
    throw ObserverError("ForceObserver::update: dt = " + std::to_string(dt) +
                        " s is outside (0, 1] s");
  check(tau, "tau");
  check(nu_measured, "measured velocity");
  const int n = dof_;
  // Predict: nu += dt M^-1 (tau - n(nu) + d), d constant; F = d(prediction)/d(x).
  const Eigen::VectorXd nn = n_(nu_);
  if (nn.size() != n || !nn.allFinite())
    throw ObserverError("ForceObserver: the model n(nu) is not finite");
  Eigen::MatrixXd J(n, n);  // dn/dnu by central differences
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd a = nu_, b = nu_;
    const double h = 1e-6 * (1.0 + std::abs(nu_(j)));
    a(j) += h;
    b(j) -= h;
    J.col(j) = (n_(a) - n_(b)) / (2.0 * h);
  }
  Eigen::MatrixXd F = Eigen::MatrixXd::Identity(2 * n, 2 * n);
  F.topLeftCorner(n, n) -= dt * Minv_ * J;
  F.topRightCorner(n, n) = dt * Minv_;
  const Eigen::VectorXd nu_pred = nu_ + dt * Minv_ * (tau - nn + d_);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  Q.topLeftCorner(n, n) = (dt * p_.velocity_process_noise).asDiagonal();
  Q.bottomRightCorner(n, n) = (dt * p_.disturbance_process_noise).asDiagonal();
  const Eigen::MatrixXd Pp = F * P_ * F.transpose() + Q;
  // Correct with y = nu_measured, H = [I 0].
  const Eigen::MatrixXd S =
      Pp.topLeftCorner(n, n) +
      Eigen::MatrixXd(p_.velocity_measurement_sigma.array().square().matrix().asDiagonal());
  const Eigen::MatrixXd K = Pp.leftCols(n) * S.inverse();  // (2n x n)
  const Eigen::VectorXd innov = nu_measured - nu_pred;
  Eigen::VectorXd x(2 * n);
  x << nu_pred, d_;
  x += K * innov;
  Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(2 * n, 2 * n);
  IKH.leftCols(n) -= K;
  // Joseph form: stays symmetric positive semi-definite.
  Eigen::MatrixXd Pn =
      IKH * Pp * IKH.transpose() +
      K * p_.velocity_measurement_sigma.array().square().matrix().asDiagonal() * K.transpose();
  Pn = 0.5 * (Pn + Pn.transpose());
  if (!x.allFinite() || !Pn.allFinite())
    throw ObserverError("ForceObserver::update: the estimate became non-finite");
  nu_ = x.head(n);
  d_ = x.tail(n);
  P_ = Pn;
}

}  // namespace hrov_tether
