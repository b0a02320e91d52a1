// Underwater pinhole camera simulator (the bow camera of the HROV, section 7.1.5). ROS-free.
// Image formation per pixel (colour channel lambda, range r along the ray):
//   I = J exp(-c r) + B_inf (1 - exp(-c r))           (direct signal + back-scatter / veiling
//   light) J = albedo * (E_ambient + sum over lamps E_lamp)  (diffuse surface) E_ambient = E_0
//   exp(-K_d depth) (0.35 + 0.65 max(0, up . n))      (downwelling light) E_lamp = P cos(angle off
//   the lamp axis)^k exp(-c d) max(0, n . l) / d^2 B_inf = b E_0 exp(-K_d camera_depth) + lamp
//   back-scatter
// then auto exposure, gamma 2.2 and seeded sensor noise.
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "hrov_sim/sonar_sim.h"  // VehiclePose
#include "hrov_sim/world.h"

namespace hrov_sim {

struct CameraConfig {
  int width = 768, height = 492;
  double hfov_deg = 80.0;  // horizontal field of view (square pixels)
  Eigen::Vector3d mount_frd = Eigen::Vector3d(0.23, 0.0, 0.0);  // bow
  double tilt_deg = 10.0;                                       // downward
  double max_range_m = 60.0;
  Eigen::Vector3d attenuation_per_m =
      Eigen::Vector3d(0.40, 0.11, 0.09);  // c (R, G, B), coastal water
  Eigen::Vector3d diffuse_attenuation_per_m = Eigen::Vector3d(0.30, 0.07, 0.055);  // K_d (R, G, B)
  Eigen::Vector3d surface_irradiance = Eigen::Vector3d(1.0, 1.0, 1.0);             // E_0
  Eigen::Vector3d backscatter_coeff =
      Eigen::Vector3d(0.08, 0.30, 0.36);  // b (veiling light colour)
  double lamp_power = 6.0;                // each of the two lamps
  double lamp_cos_exponent = 3.0;         // cos^k falloff off the lamp axis
  double lamp_separation_m = 0.30;        // lamps at +-separation/2 starboard of the camera
  double lamp_backscatter = 0.002;        // per unit lamp power
  bool auto_exposure = true;
  double exposure_target = 0.30;   // mean linear luminance after exposure
  double exposure = 1.0;           // fixed gain when auto_exposure is false
  double noise_sigma = 0.01;       // sensor noise, fraction of full scale
  std::uint64_t texture_seed = 7;  // seabed texture (a world feature)
  // Threads rendering one frame (rows of tiles interleaved); the image is the same for any
  // count. 2: the two cores of the target machine (the other lockstep processes wait for
  // the simulator while it renders). [1, 16].
  int threads = 2;

  void validate() const;  // throws std::invalid_argument naming the field
};

class CameraSimulator {
 public:
  explicit CameraSimulator(const CameraConfig& cfg = CameraConfig());  // validates
  // BGR 8-bit image (height x width). Deterministic for a given seed. Reuses a work buffer:
  // one instance per thread.
  cv::Mat render(const World& world, const VehiclePose& pose, double t, std::uint64_t seed) const;
  const CameraConfig& config() const { return cfg_; }

 private:
  CameraConfig cfg_;
  mutable std::vector<float> radiance_;   // linear BGR of the frame being rendered
  std::vector<float> attenuation_table_;  // exp(-c r), 4 floats (R, G, B, 0) per node
};

// The renderer as it was before the speed-up of issue 18 (camera_sim_reference.cpp), kept as
// the reference for camera_bench and the tests. Validates cfg; same output contract as render.
cv::Mat renderCameraReference(const CameraConfig& cfg, const World& world, const VehiclePose& pose,
                              double t, std::uint64_t seed);

// CameraSimulator::render after the fourth speed-up of issue 18 and before the fifth
// (camera_sim_previous.cpp), kept for camera_bench's side-by-side timing. Same contract; its
// image is CameraSimulator::render's, bit for bit (within a grey level of the reference's).
cv::Mat renderCameraPrevious(const CameraConfig& cfg, const World& world, const VehiclePose& pose,
                             double t, std::uint64_t seed);

// The instruction set of CameraSimulator::render's wider kernels (issue 18, fifth step): AVX2
// where the CPU has it (checked at run time; compiled without FMA), else SSE2, the baseline of
// x86-64. Both give the same image bit for bit. cameraForceSse2(true) selects SSE2 on any CPU
// (the tests compare both paths); it applies to renders started afterwards.
bool cameraUsesAvx2();
void cameraForceSse2(bool force);

}  // namespace hrov_sim
