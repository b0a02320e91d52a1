#include "hrov_control/allocation.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hrov_control {

ThrustAllocator::ThrustAllocator(const hrov::ThrusterLayout& layout) : layout_(layout) {
  layout_.validate();
  t_ = layout_.configurationMatrix();
  failed_.assign(layout_.thrusters.size(), false);
  t_pinv_ = t_.completeOrthogonalDecomposition().pseudoInverse();
}

void ThrustAllocator::setFailed(const std::vector<bool>& failed) {
  if (failed.size() != failed_.size())
    throw std::invalid_argument("allocation: " + std::to_string(failed.size()) +
                                " failure flags for " + std::to_string(failed_.size()) +
                                " thrusters");
  failed_ = failed;
  Eigen::MatrixXd t = t_;
  for (size_t i = 0; i < failed.size(); ++i)
    if (failed[i]) t.col(static_cast<int>(i)).setZero();
  // A zero column gives a zero row of the pseudo-inverse: the failed thruster gets nothing.
  t_pinv_ = t.completeOrthogonalDecomposition().pseudoInverse();
}

Eigen::Matrix<double, 6, 2> ThrustAllocator::axisEnvelope() const {
  Eigen::Matrix<double, 6, 2> env = Eigen::Matrix<double, 6, 2>::Zero();
  Eigen::MatrixXd t = t_;
  for (size_t i = 0; i < failed_.size(); ++i)
    if (failed_[i]) t.col(static_cast<int>(i)).setZero();
  for (int k = 0; k < 6; ++k) {
    const Eigen::VectorXd f = t_pinv_.col(k);  // forces for a unit wrench along DOF k
    Eigen::Matrix<double, 6, 1> e = Eigen::Matrix<double, 6, 1>::Zero();
    e[k] = 1.0;
    if ((t * f - e).norm() > 1e-6) continue;  // the DOF cannot be produced alone any more
    for (int side = 0; side < 2; ++side) {
      const double sgn = side == 0 ? 1.0 : -1.0;
      double a = std::numeric_limits<double>::infinity();
      for (int i = 0; i < f.size(); ++i) {
        const double fi = sgn * f[i];
        if (std::abs(fi) < 1e-12) continue;
        a = std::min(
            a, (fi > 0 ? layout_.curve.maxForward() : layout_.curve.maxReverse()) / std::abs(fi));
      }
      env(k, side) = std::isfinite(a) ? sgn * a : 0.0;
    }
  }
  return env;
}

Allocation ThrustAllocator::allocate(const Eigen::Matrix<double, 6, 1>& tau) const {
  Allocation a;
  const int n = static_cast<int>(layout_.thrusters.size());
  a.force = Eigen::VectorXd::Zero(n);
  a.rpm.assign(n, 0.0);
  if (!tau.allFinite()) {
    a.scale = 0.0;
    return a;
  }
  a.force = t_pinv_ * tau;
  double scale = 1.0;
  for (int i = 0; i < n; ++i) {
    const double f = a.force[i];
    const double lim = f >= 0 ? layout_.curve.maxForward() : layout_.curve.maxReverse();
    if (std::abs(f) > lim) scale = std::min(scale, lim / std::abs(f));
  }
  a.force *= scale;
  a.scale = scale;
  for (int i = 0; i < n; ++i) a.rpm[i] = layout_.curve.rpmFor(a.force[i]);
  return a;
}

}  // namespace hrov_control
