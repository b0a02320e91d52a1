#include "hrov_ardusub/conversions.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hrov_ardusub/bounds.h"
#include "hrov_common/angles.h"

namespace hrov_ardusub {

double BootClock::toLocal(uint32_t time_boot_ms, double received_s) {
  const double boot_s = time_boot_ms * 1e-3;
  const double off = received_s - boot_s;
  if (!have_ || time_boot_ms < last_boot_ms_ || off < offset_) offset_ = off;
  have_ = true;
  last_boot_ms_ = time_boot_ms;
  return boot_s + offset_;
}

AhrsSample attitudeToAhrs(float roll, float pitch, float yaw, float rollspeed, float pitchspeed,
                          float yawspeed, double stamp) {
  const float v[6] = {roll, pitch, yaw, rollspeed, pitchspeed, yawspeed};
  static const char* kNames[6] = {"roll", "pitch", "yaw", "rollspeed", "pitchspeed", "yawspeed"};
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(std::string("ATTITUDE.") + kNames[i] + " is not finite");
  AhrsSample s;
  s.stamp = stamp;
  s.roll = roll;
  s.pitch = pitch;
  s.yaw = hrov::wrapPi(yaw);
  s.p = rollspeed;
  s.q = pitchspeed;
  s.r = yawspeed;
  return s;
}

void DepthConfig::validate() const {
  auto check = [](const char* name, double v, double lo, double hi) {
    checkRange("depth", name, v, lo, hi);
  };
  check("water_density_kg_m3", water_density_kg_m3, 990.0, 1050.0);
  check("gravity_m_s2", gravity_m_s2, 9.76, 9.84);
  if (surface_pressure_hpa != 0.0)
    check("surface_pressure_hpa", surface_pressure_hpa, 800.0, 1100.0);
  check("calibration_samples", calibration_samples, 1, 1000);
}

DepthFromPressure::DepthFromPressure(const DepthConfig& c) : cfg_(c) {
  cfg_.validate();
  surface_hpa_ = cfg_.surface_pressure_hpa;
}

bool DepthFromPressure::update(double p, double* depth_m) {
  if (!std::isfinite(p) || p < kMinHpa || p > kMaxHpa) {
    ++rejected_;
    return false;
  }
  if (!calibrated()) {
    sum_ += p;
    if (++n_ < cfg_.calibration_samples) return false;
    surface_hpa_ = sum_ / n_;
  }
  // Hydrostatic pressure p = p_surface + rho g d (hPa -> Pa: x 100).
  *depth_m = (p - surface_hpa_) * 100.0 / (cfg_.water_density_kg_m3 * cfg_.gravity_m_s2);
  return true;
}

}  // namespace hrov_ardusub
