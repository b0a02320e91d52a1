#include "hrov_common/thruster_layout.h"

#include <cmath>
#include <stdexcept>

namespace hrov {

double ThrusterCurve::thrust(double rpm) const {
  const double k = rpm >= 0.0 ? k_forward : k_reverse;
  return k * rpm * std::abs(rpm);
}

double ThrusterCurve::rpmFor(double f) const {
  const double k = f >= 0.0 ? k_forward : k_reverse;
  double rpm = std::copysign(std::sqrt(std::abs(f) / k), f);
  if (rpm > max_rpm) rpm = max_rpm;
  if (rpm < -max_rpm) rpm = -max_rpm;
  return rpm;
}

ThrusterLayout ThrusterLayout::blueRovHeavy() {
  ThrusterLayout l;
  const double c = std::sqrt(0.5);
  // Horizontal thrusters (z = 0.085 m below the centre of mass is neglected in the planar
  // model; kept here for the roll/pitch rows of T).
  l.thrusters.push_back({"t1_front_starboard", {0.156, 0.111, 0.085}, {c, -c, 0.0}});
  l.thrusters.push_back({"t2_front_port", {0.156, -0.111, 0.085}, {c, c, 0.0}});
  l.thrusters.push_back({"t3_rear_starboard", {-0.156, 0.111, 0.085}, {c, c, 0.0}});
  l.thrusters.push_back({"t4_rear_port", {-0.156, -0.111, 0.085}, {c, -c, 0.0}});
  // Vertical thrusters, positive RPM pushes down (+z of FRD).
  l.thrusters.push_back({"t5_vert_front_starboard", {0.120, 0.218, 0.0}, {0.0, 0.0, 1.0}});
  l.thrusters.push_back({"t6_vert_front_port", {0.120, -0.218, 0.0}, {0.0, 0.0, 1.0}});
  l.thrusters.push_back({"t7_vert_rear_starboard", {-0.120, 0.218, 0.0}, {0.0, 0.0, 1.0}});
  l.thrusters.push_back({"t8_vert_rear_port", {-0.120, -0.218, 0.0}, {0.0, 0.0, 1.0}});
  return l;
}

Eigen::MatrixXd ThrusterLayout::configurationMatrix() const {
  Eigen::MatrixXd t(6, static_cast<int>(thrusters.size()));
  for (size_t i = 0; i < thrusters.size(); ++i) {
    const Eigen::Vector3d& f = thrusters[i].direction;
    const Eigen::Vector3d& l = thrusters[i].position;
    t.col(static_cast<int>(i)) << f, l.cross(f);  // eq. (2.21): [f; l x f]
  }
  return t;
}

void ThrusterLayout::validate() const {
  if (thrusters.empty()) throw std::invalid_argument("thruster layout: no thrusters");
  for (const Thruster& t : thrusters) {
    if (!t.position.allFinite() || !t.direction.allFinite())
      throw std::invalid_argument("thruster '" + t.name + "': non-finite position or direction");
    if (std::abs(t.direction.norm() - 1.0) > 1e-6)
      throw std::invalid_argument("thruster '" + t.name + "': direction is not a unit vector");
  }
  if (!(curve.k_forward > 0 && curve.k_reverse > 0 && curve.max_rpm > 0 &&
        curve.time_constant_s >= 0))
    throw std::invalid_argument(
        "thruster curve: k_forward, k_reverse, max_rpm must be > 0, time_constant_s >= 0");
}

}  // namespace hrov
