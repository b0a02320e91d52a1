#include "hrov_sonar/geometry.h"

#include <stdexcept>
#include <string>

#include "hrov_common/angles.h"
#include "hrov_common/frames.h"

namespace hrov_sonar {

void SonarImageGeometry::validate() const {
  if (width <= 0)
    throw std::invalid_argument("SonarImageGeometry: width must be > 0, got " +
                                std::to_string(width));
  if (height <= 0)
    throw std::invalid_argument("SonarImageGeometry: height must be > 0, got " +
                                std::to_string(height));
  if (!(max_range_m > 0.0) || !std::isfinite(max_range_m))
    throw std::invalid_argument("SonarImageGeometry: max_range_m must be finite and > 0, got " +
                                std::to_string(max_range_m));
  if (!(fov_rad > 0.0) || !(fov_rad < 2.0 * hrov::kPi))
    throw std::invalid_argument("SonarImageGeometry: fov_rad must be in (0, 2 pi), got " +
                                std::to_string(fov_rad));
}

Eigen::Isometry3d sonarPoseInWorld(const VehiclePose& vehicle, const SonarMount& mount) {
  Eigen::Isometry3d world_T_body = Eigen::Isometry3d::Identity();
  world_T_body.linear() = hrov::rotationNedFrd(vehicle.roll, vehicle.pitch, vehicle.yaw);
  world_T_body.translation() = Eigen::Vector3d(vehicle.x, vehicle.y, vehicle.z);
  Eigen::Isometry3d body_T_sonar = Eigen::Isometry3d::Identity();
  body_T_sonar.linear() = hrov::rotationNedFrd(mount.roll, mount.pitch, mount.yaw);
  body_T_sonar.translation() = mount.offset_frd;
  return world_T_body * body_T_sonar;
}

Eigen::Vector3d sonarPointToWorld(double range_m, double bearing_rad, const VehiclePose& vehicle,
                                  const SonarMount& mount) {
  // Eq. (6.2) projection on phi = 0, then eq. (6.4) with the mount offset added.
  return sonarPoseInWorld(vehicle, mount) * sonarPlanePoint(range_m, bearing_rad);
}

}  // namespace hrov_sonar
