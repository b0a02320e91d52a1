// Thrust allocation, thesis eqs. (2.21)-(2.22): tau = T f, solved with the Moore-Penrose
// pseudo-inverse f = T^+ tau. When a thruster would exceed its limit the whole force vector is
// scaled down by one factor, which keeps the direction of the requested wrench (a uniform
// scaling of f scales tau = T f by the same factor).
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "hrov_common/thruster_layout.h"

namespace hrov_control {

struct Allocation {
  Eigen::VectorXd force;      // N per thruster
  std::vector<double> rpm;    // commanded RPM per thruster
  double scale = 1.0;         // 1 = unsaturated; < 1 = scaled down to the thruster limits
};

class ThrustAllocator {
 public:
  explicit ThrustAllocator(const hrov::ThrusterLayout& layout);
  // Non-finite wrench components give an all-zero command (the vehicle stops).
  Allocation allocate(const Eigen::Matrix<double, 6, 1>& tau) const;
  Eigen::Matrix<double, 6, 1> wrenchOf(const Eigen::VectorXd& force) const { return t_ * force; }
  const Eigen::MatrixXd& pinv() const { return t_pinv_; }

 private:
  hrov::ThrusterLayout layout_;
  Eigen::MatrixXd t_, t_pinv_;
};

}  // namespace hrov_control
