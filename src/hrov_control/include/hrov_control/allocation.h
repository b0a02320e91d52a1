// Thrust allocation, thesis eqs. (2.21)-(2.22): tau = T f, solved with the Moore-Penrose
// pseudo-inverse f = T^+ tau. When a thruster would exceed its limit the whole force vector is
// scaled down by one factor, which keeps the direction of the requested wrench (a uniform
// scaling of f scales tau = T f by the same factor).
// A thruster flagged failed (issue 19) is taken out: its column of T is zeroed, so the
// pseudo-inverse spreads the wrench over the others and commands it 0 RPM. axisEnvelope()
// reports what the allocation can then still give along each DOF.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "hrov_common/thruster_layout.h"

namespace hrov_control {

struct Allocation {
  Eigen::VectorXd force;    // N per thruster
  std::vector<double> rpm;  // commanded RPM per thruster
  double scale = 1.0;       // 1 = unsaturated; < 1 = scaled down to the thruster limits
};

class ThrustAllocator {
 public:
  explicit ThrustAllocator(const hrov::ThrusterLayout& layout);
  // Non-finite wrench components give an all-zero command (the vehicle stops).
  Allocation allocate(const Eigen::Matrix<double, 6, 1>& tau) const;
  Eigen::Matrix<double, 6, 1> wrenchOf(const Eigen::VectorXd& force) const { return t_ * force; }
  const Eigen::MatrixXd& pinv() const { return t_pinv_; }
  // Re-allocates over the thrusters not flagged (one flag per thruster; throws on a wrong size).
  void setFailed(const std::vector<bool>& failed);
  const std::vector<bool>& failed() const { return failed_; }
  // The largest pure force / moment along each DOF, both signs, that this allocation gives
  // within the thruster limits: column 0 the positive, column 1 the negative limit (N, N m;
  // 0 where the DOF is lost). Rows: surge, sway, heave, roll, pitch, yaw.
  Eigen::Matrix<double, 6, 2> axisEnvelope() const;

 private:
  hrov::ThrusterLayout layout_;
  Eigen::MatrixXd t_, t_pinv_;
  std::vector<bool> failed_;
};

}  // namespace hrov_control
