// BlueROV2 Heavy thruster geometry and thrust curve, shared by the simulator (hrov_sim) and
// the thrust allocation (hrov_control) so that the two cannot drift apart.
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace hrov {

struct Thruster {
  std::string name;
  Eigen::Vector3d position;   // m, in {B} (FRD), from the centre of mass
  Eigen::Vector3d direction;  // unit thrust direction in {B} for positive RPM
};

struct ThrusterCurve {
  // Thrust = k * rpm * |rpm| (k_forward for rpm > 0, k_reverse for rpm < 0).
  // Defaults: a T200 at 16 V, about 51 N forward and 40 N reverse at 3600 RPM.
  double k_forward = 3.97e-6;  // N / rpm^2
  double k_reverse = 3.09e-6;  // N / rpm^2
  double max_rpm = 3600.0;
  double time_constant_s = 0.1;  // first-order RPM dynamics

  double thrust(double rpm) const;
  double rpmFor(double thrust) const;  // inverse of thrust(), saturated to +-max_rpm
  double maxForward() const { return k_forward * max_rpm * max_rpm; }
  double maxReverse() const { return k_reverse * max_rpm * max_rpm; }
};

struct ThrusterLayout {
  std::vector<Thruster> thrusters;
  ThrusterCurve curve;

  // The Heavy configuration of thesis Fig. 2.2: 4 horizontal vectored thrusters at 45 degrees,
  // 4 vertical thrusters on the outside of the frame.
  static ThrusterLayout blueRovHeavy();

  // Thesis eqs. (2.21)-(2.22): tau = T f with T in R^{6 x k}.
  Eigen::MatrixXd configurationMatrix() const;

  // Throws std::invalid_argument naming the problem (non-unit direction, NaN, no thrusters...).
  void validate() const;
};

}  // namespace hrov
