// NED/ENU and FRD/FLU conversions (REP-103/105 with the marine frames map_ned and
// base_link_frd). Algorithms work in NED/FRD as the thesis does (section 2.1); the ROS graph
// carries ENU/FLU except under the *_ned / *_frd frame ids. This is the one place where the
// conversions live.
#pragma once
#include <Eigen/Geometry>

namespace hrov {

// Position/vector NED -> ENU (and back: the map is its own inverse).
inline Eigen::Vector3d nedToEnu(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }
inline Eigen::Vector3d enuToNed(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }
// Body vectors FRD -> FLU (and back).
inline Eigen::Vector3d frdToFlu(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }
inline Eigen::Vector3d fluToFrd(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }

// Rotation of {B} w.r.t. {I} from ZYX Euler angles, thesis eq. (2.2)-(2.4).
inline Eigen::Matrix3d rotationNedFrd(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Orientation of base_link (FLU) in map (ENU) for a body with NED/FRD Euler angles.
// q_enu_flu = q_enu_ned * q_ned_frd * q_frd_flu.
inline Eigen::Quaterniond orientationEnuFlu(double roll, double pitch, double yaw) {
  const Eigen::Matrix3d r_enu_ned = (Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();
  const Eigen::Matrix3d r_frd_flu = (Eigen::Matrix3d() << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();
  return Eigen::Quaterniond(r_enu_ned * rotationNedFrd(roll, pitch, yaw) * r_frd_flu).normalized();
}

// The fixed rotations as quaternions (for the static transforms map -> map_ned and
// base_link -> base_link_frd, REP-105 / mavros). Both rotations are their own inverses.
inline Eigen::Quaterniond quatEnuNed() {
  return Eigen::Quaterniond((Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished());
}
inline Eigen::Quaterniond quatFrdFlu() {
  return Eigen::Quaterniond((Eigen::Matrix3d() << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished());
}
inline Eigen::Quaterniond quatFluFrd() { return quatFrdFlu(); }

}  // namespace hrov
