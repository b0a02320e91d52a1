// ArduSub's messages -> the stack's sensor conventions (those of hrov_sim on
// /hrov/sensors/ahrs and /hrov/sensors/depth: frame base_link_frd, Euler angles of {B} w.r.t.
// the NED frame {I} (thesis eq. 2.2) in rad, body rates p, q, r in rad/s, depth in m positive
// down).
#pragma once
#include <cstdint>
#include <string>

namespace hrov_ardusub {

// Maps the autopilot's time since boot onto the local clock: offset = the smallest
// (receive time - boot time) seen, i.e. the sample with the least transport delay. A boot time
// that goes backwards (the autopilot rebooted) restarts the estimate.
class BootClock {
 public:
  double toLocal(uint32_t time_boot_ms, double received_s);
  bool valid() const { return have_; }

 private:
  bool have_ = false;
  double offset_ = 0.0;
  uint32_t last_boot_ms_ = 0;
};

struct AhrsSample {
  double stamp = 0;                     // s, local clock
  double roll = 0, pitch = 0, yaw = 0;  // rad, yaw wrapped to (-pi, pi]
  double p = 0, q = 0, r = 0;           // rad/s
};

// ATTITUDE (ArduPilot: NED earth frame, FRD body, rad, rad/s) is already in the stack's
// convention: a copy with yaw wrapped. Throws std::invalid_argument on a non-finite field.
AhrsSample attitudeToAhrs(float roll, float pitch, float yaw, float rollspeed, float pitchspeed,
                          float yawspeed, double stamp);

struct DepthConfig {
  double water_density_kg_m3 = 1025.0;  // sea water; fresh water 997
  double gravity_m_s2 = 9.80665;
  double surface_pressure_hpa = 0.0;  // 0: calibrate from the first samples
  int calibration_samples = 20;       // samples averaged for the surface pressure
  // Throws std::invalid_argument naming the field, its value and the bound.
  void validate() const;
};

// SCALED_PRESSURE2 (the Bar30 on a BlueROV2: absolute pressure in hPa) -> depth.
// depth = (p - p_surface) * 100 / (rho g). While calibrating, returns false.
class DepthFromPressure {
 public:
  explicit DepthFromPressure(const DepthConfig& c);
  // Returns true and sets depth_m when a depth is available; false while calibrating or when
  // the reading is outside the Bar30's range [kMinHpa, kMaxHpa] or not finite (counted).
  bool update(double press_abs_hpa, double* depth_m);
  bool calibrated() const { return surface_hpa_ > 0; }
  double surfaceHpa() const { return surface_hpa_; }
  uint64_t rejected() const { return rejected_; }
  static constexpr double kMinHpa = 300.0;    // below any surface pressure on Earth
  static constexpr double kMaxHpa = 30000.0;  // Bar30: 30 bar

 private:
  DepthConfig cfg_;
  double surface_hpa_ = 0.0;
  double sum_ = 0.0;
  int n_ = 0;
  uint64_t rejected_ = 0;
};

}  // namespace hrov_ardusub
