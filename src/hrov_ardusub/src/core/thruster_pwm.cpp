#include "hrov_ardusub/thruster_pwm.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hrov_ardusub/bounds.h"

namespace hrov_ardusub {

void PwmConfig::validate() const {
  auto check = [](const char* name, double v, double lo, double hi) {
    checkRange("pwm", name, v, lo, hi);
  };
  check("neutral_us", neutral_us, 1400.0, 1600.0);
  check("range_us", range_us, 100.0, 500.0);
  check("deadband_us", deadband_us, 0.0, 0.5 * range_us);
  check("limit_us", limit_us, deadband_us + 1.0, range_us);
  check("max_rpm", max_rpm, 100.0, 10000.0);
}

double rpmToPwm(const PwmConfig& c, double rpm) {
  if (rpm == 0.0) return c.neutral_us;
  const double frac = std::min(1.0, std::abs(rpm) / c.max_rpm);
  return c.neutral_us + std::copysign(c.deadband_us + frac * (c.range_us - c.deadband_us), rpm);
}

double rpmLimit(const PwmConfig& c) {
  return c.max_rpm * (c.limit_us - c.deadband_us) / (c.range_us - c.deadband_us);
}

double scaleToLimit(const PwmConfig& c, std::vector<double>* rpm) {
  double peak = 0.0;
  for (size_t i = 0; i < rpm->size(); ++i) {
    const double r = (*rpm)[i];
    if (!std::isfinite(r))
      throw std::invalid_argument("thruster " + std::to_string(i + 1) + ": RPM is not finite");
    peak = std::max(peak, std::abs(r));
  }
  const double lim = rpmLimit(c);
  if (peak <= lim) return 1.0;
  const double s = lim / peak;
  for (double& r : *rpm) r *= s;
  return s;
}

MotorMap heavyMotorMap() {
  return {{{1, -1}, {2, -1}, {3, 1}, {4, 1}, {5, 1}, {6, 1}, {7, 1}, {8, 1}}};
}

void validateMotorMap(const MotorMap& m) {
  bool seen[9] = {};
  for (size_t i = 0; i < m.size(); ++i) {
    const auto& e = m[i];
    const std::string who = "motor map: thruster " + std::to_string(i + 1);
    if (e.motor < 1 || e.motor > 8)
      throw std::invalid_argument(who + ": motor " + std::to_string(e.motor) +
                                  " is outside [1, 8]");
    if (e.sign != 1 && e.sign != -1)
      throw std::invalid_argument(who + ": sign " + std::to_string(e.sign) + " is not +1 or -1");
    if (seen[e.motor])
      throw std::invalid_argument(who + ": motor " + std::to_string(e.motor) + " is used twice");
    seen[e.motor] = true;
  }
}

std::array<std::array<double, 6>, 8> ardusubHeavyFactors() {
  //        roll  pitch  yaw  throttle forward lateral
  return {{{0, 0, 1, 0, -1, 1},
           {0, 0, -1, 0, -1, -1},
           {0, 0, -1, 0, 1, 1},
           {0, 0, 1, 0, 1, -1},
           {1, -1, 0, -1, 0, 0},
           {-1, -1, 0, -1, 0, 0},
           {1, 1, 0, -1, 0, 0},
           {-1, 1, 0, -1, 0, 0}}};
}

std::array<double, 8> motorPwm(const PwmConfig& c, const MotorMap& map,
                               const std::array<int, 8>& directions, std::vector<double> rpm,
                               double* scale) {
  if (rpm.size() != map.size())
    throw std::invalid_argument("thruster command has " + std::to_string(rpm.size()) +
                                " RPMs, expected " + std::to_string(map.size()));
  const double s = scaleToLimit(c, &rpm);
  if (scale) *scale = s;
  std::array<double, 8> out;
  out.fill(c.neutral_us);
  for (size_t i = 0; i < map.size(); ++i) {
    const int n = map[i].motor - 1;
    out[n] = rpmToPwm(c, map[i].sign * directions[n] * rpm[i]);
  }
  return out;
}

}  // namespace hrov_ardusub
