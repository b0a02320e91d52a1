#include "hrov_control/allocation.h"

#include <cmath>

namespace hrov_control {

ThrustAllocator::ThrustAllocator(const hrov::ThrusterLayout& layout) : layout_(layout) {
  layout_.validate();
  t_ = layout_.configurationMatrix();
  t_pinv_ = t_.completeOrthogonalDecomposition().pseudoInverse();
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
