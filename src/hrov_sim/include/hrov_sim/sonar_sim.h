// Forward-looking multibeam imaging sonar simulator (BlueView P900-like, thesis section 6.1).
// ROS-free: world + vehicle pose + time + seed -> raw image (one column per beam) and the
// operator's colour fan. See worlds/README.md for the intensity model.
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <vector>

#include "hrov_sim/world.h"

namespace hrov_sim {

// Vehicle pose in NED: position and ZYX Euler angles (rad) of {B} (FRD) in {I}, eq. (2.2).
struct VehiclePose {
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
};

struct SonarConfig {
  int beams = 512;                // image width (section 6.1)
  int rows = 512;                 // image height h; row d <-> range d R / h (eq. 6.5)
  double fov_azimuth_deg = 60.0;  // column 0 = -fov/2 (port), column beams/2 = 0
  double fov_elevation_deg = 15.0;
  double beam_width_elevation_deg = 10.0;  // -3 dB width of the vertical beam pattern
  double max_range_m = 60.0;               // R
  double min_range_m = 0.5;                // blanking: rows below this range stay empty
  double frequency_hz = 900e3;
  double sound_speed_m_s = 1500.0;
  int rays_per_beam = 11;  // rays across elevation (the thesis plugin used 11)
  // Mount on the vehicle, FRD body frame: front underside of the BlueROV2 Heavy.
  Eigen::Vector3d mount_frd = Eigen::Vector3d(0.22, 0.0, 0.12);
  double mount_tilt_deg = 7.0;  // downward tilt of the sonar axis
  double mount_yaw_deg = 0.0;
  double ping_rate_hz = 5.0;  // must be <= c / (2 R) (two-way travel time)
  // Intensity model.
  double absorption_db_per_m = 0.25;  // seawater near 900 kHz (one way)
  double tvg_spreading_db_per_decade =
      30.0;                         // time-varied gain compensating spreading (of 40 log r)
  bool tvg_absorption = true;       // TVG also compensates absorption
  double incidence_exponent = 1.0;  // backscatter ~ reflectivity * cos(incidence)^p
  double scatterer_gain = 0.6;      // point scatterers on the seabed (specks)
  double scatterer_radius_m = 0.07;
  double reference_level = 0.05;       // linear level mapped to grey 255
  double dynamic_range_db = 60.0;      // levels below reference - this map to 0
  double noise_db = -64.0;             // additive noise mean, relative to reference
  int speckle_looks = 2;               // speckle ~ Gamma(looks) multiplicative (0: off)
  double crosstalk_sigma_beams = 1.2;  // Gaussian blur across beams (0: off)
  std::uint64_t seabed_seed = 1;       // placement of the seabed scatterers (a world feature)
  int display_width = 600, display_height = 504;  // operator fan (thesis_tables section_6_1)

  void validate() const;  // throws std::invalid_argument naming the field
};

struct BeamTruth {
  double bearing_rad = 0.0;  // beam azimuth in the sonar frame (+ starboard)
  double obstacle_range_m =
      std::numeric_limits<double>::infinity();  // first obstacle hit of the beam
  int obstacle = -1;                            // index into World::obstaclesAt(t), -1 none
  Eigen::Vector3d obstacle_point_ned =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double first_range_m = std::numeric_limits<double>::infinity();  // any surface incl. seabed
};

struct SonarFrame {
  cv::Mat raw;                              // CV_8UC1, rows x beams
  std::vector<BeamTruth> truth;             // one per beam
  std::vector<std::string> obstacle_names;  // names of World::obstaclesAt(t)
  double time_s = 0.0;
  VehiclePose pose;
  Eigen::Vector3d sonar_position_ned = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sonar_rotation =
      Eigen::Matrix3d::Identity();  // sonar frame (x fwd, y stbd, z down) -> NED
};

class SonarSimulator {
 public:
  explicit SonarSimulator(const SonarConfig& cfg = SonarConfig());  // validates

  SonarFrame render(const World& world, const VehiclePose& pose, double t,
                    std::uint64_t seed) const;
  // 600 x 504 BGR fan (apex bottom centre, black outside the fan), Fig. 6.2.
  cv::Mat displayImage(const cv::Mat& raw) const;
  cv::Mat displayMask() const;  // CV_8UC1, 255 inside the fan
  /// The fan's polar lookup as float maps (source column and row of each display pixel,
  /// (-1, -1) outside the fan): the definition that displayImage() implements (with remap on
  /// precomputed fixed-point maps, the palette inside, black outside).
  void displayMaps(cv::Mat* map_x, cv::Mat* map_y) const;

  double beamAzimuth(int beam) const;  // rad, (beam - beams/2) * fov / beams
  double rowRange(double row) const;   // m, eq. (6.5): d R / h
  double minPingPeriod() const;        // 2 R / c
  double pingPeriod() const;           // 1 / ping_rate_hz
  const SonarConfig& config() const { return cfg_; }

 private:
  SonarConfig cfg_;
  // Fan lookup for cv::remap, in OpenCV's fixed-point form (CV_16SC2 integer source pixel +
  // CV_16UC1 bilinear table index, as cv::convertMaps makes it: what remap itself would derive
  // from float maps on every call). Pixels outside the fan point at (0, 0) and are blanked by
  // mask_ (pointing outside the source would send each through remap's per-pixel border path).
  cv::Mat map_xy_, map_frac_, mask_;
  std::vector<float> kernel_;
};

// The last stage of SonarSimulator::render (noise, dB, 8 bits) as it was before issue 18's
// sonar step (true) or as it is (false, the default): the same image bit for bit, for
// sonar_bench's side-by-side timing and the gtest that compares them; it applies to renders
// started afterwards, process-wide.
void sonarUsePreviousFinish(bool previous);

}  // namespace hrov_sim
