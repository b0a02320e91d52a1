#include "hrov_control/pid.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hrov_control {

void PidGains::validate(const char* name) const {
  if (!std::isfinite(kp) || !std::isfinite(ki) || !std::isfinite(kd) || kp < 0 || ki < 0 || kd < 0)
    throw std::invalid_argument(std::string("gains of '") + name +
                                "': kp, ki, kd must be finite and >= 0");
  if (!(out_min < out_max))
    throw std::invalid_argument(std::string("gains of '") + name + "': out_min must be < out_max");
}

double Pid::update(double e, double de, double dt, double ff) {
  if (!std::isfinite(e) || !std::isfinite(de) || !(dt > 0)) {
    saturated_ = false;
    return 0.0;  // never drive on garbage
  }
  const double unsat_wo_i = g_.kp * e + g_.kd * de + ff;
  const double candidate = integral_ + g_.ki * e * dt;
  double out = unsat_wo_i + candidate;
  const bool hi = out > g_.out_max, lo = out < g_.out_min;
  // Integrate only if that does not drive the output deeper into saturation.
  if (!((hi && e > 0) || (lo && e < 0))) integral_ = candidate;
  out = unsat_wo_i + integral_;
  saturated_ = out > g_.out_max || out < g_.out_min;
  if (out > g_.out_max) out = g_.out_max;
  if (out < g_.out_min) out = g_.out_min;
  return out;
}

}  // namespace hrov_control
