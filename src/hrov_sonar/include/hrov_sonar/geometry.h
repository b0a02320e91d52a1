// Geometry of the forward-looking sonar raw image and of the sonar mount.
//
// Raw image convention (thesis section 6.1, Fig. 6.3): one column per beam, column 0 is the
// beam at azimuth -30 deg, the beam aligned with the vehicle x axis is column width/2, row d
// is range d * R / h (row 0 = range 0, eq. (6.5)).
//
// Frames: NED world ({I}) and FRD body ({B}) as in the thesis. Azimuth theta > 0 is to
// starboard (eq. (6.1): y = r cos(phi) sin(theta)).
#ifndef HROV_SONAR_GEOMETRY_H
#define HROV_SONAR_GEOMETRY_H

#include <cmath>

#include <Eigen/Geometry>

namespace hrov_sonar {

/// Geometry of one raw sonar image: beams (columns), samples (rows), range and field of view.
struct SonarImageGeometry {
  int width = 512;            ///< number of beams (columns)
  int height = 0;             ///< number of range samples (rows), h in eq. (6.5)
  double max_range_m = 60.0;  ///< R in eq. (6.5)
  double fov_rad = 60.0 * 3.14159265358979323846 / 180.0;  ///< horizontal field of view

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;

  /// Range of a (possibly fractional) row, eq. (6.5): d_m = d R / h.
  double rowToRange(double row) const { return row * max_range_m / height; }
  /// Azimuth of a (possibly fractional) column: column 0 -> -fov/2, column width/2 -> 0
  /// (section 6.1). The last column is -fov/2 + (width-1) fov/width (29.88 deg for 512
  /// beams): the thesis says "30 deg", which cannot hold together with "centre at width/2".
  double colToBearing(double col) const { return (col - 0.5 * width) * fov_rad / width; }
  /// Inverse of colToBearing (fractional column).
  double bearingToCol(double bearing_rad) const {
    return bearing_rad * width / fov_rad + 0.5 * width;
  }
  /// Inverse of rowToRange (fractional row).
  double rangeToRow(double range_m) const { return range_m * height / max_range_m; }
  /// Left/right class of a centroid column, eq. (6.6): left if col < width/2.
  bool isLeft(double col) const { return col < 0.5 * width; }
};

/// Vehicle pose in NED {I}: position and Z-Y-X Euler angles (roll phi, pitch theta, yaw psi).
struct VehiclePose {
  double x = 0.0, y = 0.0, z = 0.0;           ///< north, east, down [m]
  double roll = 0.0, pitch = 0.0, yaw = 0.0;  ///< [rad]
};

/// Sonar mount on the vehicle, FRD body frame {B}. The sonar frame has x along the centre
/// beam, y to starboard, z down (the sonar plane phi = 0 is its x-y plane).
struct SonarMount {
  Eigen::Vector3d offset_frd = Eigen::Vector3d::Zero();  ///< sonar origin in {B} [m]
  double roll = 0.0, pitch = 0.0, yaw = 0.0;             ///< mount rotation {B} <- {S}, Z-Y-X [rad]
};

/// World-from-sonar transform for a vehicle pose and mount.
Eigen::Isometry3d sonarPoseInWorld(const VehiclePose& vehicle, const SonarMount& mount);

/// A point of the sonar image projected on the plane phi = 0, eq. (6.2): (r cos t, r sin t, 0)
/// in the sonar frame.
inline Eigen::Vector3d sonarPlanePoint(double range_m, double bearing_rad) {
  return Eigen::Vector3d(range_m * std::cos(bearing_rad), range_m * std::sin(bearing_rad), 0.0);
}

/// Global (NED) position of a sonar-plane point, eq. (6.4) extended with the mount:
/// p_I = R(eta_2) (offset + R_mount p_S) + p_vehicle. The thesis writes [x_c y_c 0]^T as
/// the translation because it only uses the horizontal position; we add the vehicle depth
/// z_c so that the OctoMap gets the obstacles at the right depth.
Eigen::Vector3d sonarPointToWorld(double range_m, double bearing_rad, const VehiclePose& vehicle,
                                  const SonarMount& mount);

}  // namespace hrov_sonar

#endif  // HROV_SONAR_GEOMETRY_H
