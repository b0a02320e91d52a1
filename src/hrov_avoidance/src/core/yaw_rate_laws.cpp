#include "hrov_avoidance/yaw_rate_laws.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hrov_avoidance {

double sectionYawRateDegS(int section, const std::vector<double>& table) {
  if (section < 1 || section > static_cast<int>(table.size())) {
    std::ostringstream os;
    os << "sectionYawRateDegS: section " << section << " outside 1.." << table.size();
    throw std::invalid_argument(os.str());
  }
  return table[section - 1];  // Thesis eq. (6.15)
}

double unboundedYawRateDegS(double target_bearing_rad, double magnitude) {
  if (!std::isfinite(target_bearing_rad) || !std::isfinite(magnitude))
    throw std::invalid_argument("unboundedYawRateDegS: non-finite input");
  return target_bearing_rad <= 0.0 ? -magnitude : magnitude;  // Thesis eqs. (6.17), (6.20)
}

double potentialFieldDegS(double d, double gain, double saturation) {
  if (!std::isfinite(d) || d < 0.0) {
    std::ostringstream os;
    os << "potentialFieldDegS: distance must be finite and >= 0, got " << d;
    throw std::invalid_argument(os.str());
  }
  if (!std::isfinite(gain) || !std::isfinite(saturation) || saturation < 0.0)
    throw std::invalid_argument("potentialFieldDegS: gain/saturation must be finite, sat >= 0");
  if (d == 0.0) return saturation;
  return std::min(gain / d, saturation);  // Thesis eq. (6.18) with the +-20 deg/s saturation
}

double reactiveYawRateDegS(double bearing, double d, double gain, double saturation) {
  if (!std::isfinite(bearing)) throw std::invalid_argument("reactiveYawRateDegS: bad bearing");
  const double phi = potentialFieldDegS(d, gain, saturation);
  return bearing < 0.0 ? phi : -phi;  // Thesis eq. (6.19); left/right per (6.6)
}

double gradualYawRateDegS(double dt, double hold, double target_bearing, double rate) {
  if (!std::isfinite(dt) || !std::isfinite(hold) || !std::isfinite(target_bearing) ||
      !std::isfinite(rate))
    throw std::invalid_argument("gradualYawRateDegS: non-finite input");
  if (dt <= hold) return 0.0;  // Thesis eq. (6.21), first case
  if (target_bearing == 0.0) return 0.0;
  return target_bearing < 0.0 ? -rate : rate;  // (6.21), second case
}

}  // namespace hrov_avoidance
