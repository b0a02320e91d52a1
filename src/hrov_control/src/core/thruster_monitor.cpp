#include "hrov_control/thruster_monitor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hrov_control {

void ThrusterMonitorParams::validate() const {
  if (!(time_constant_s >= 0 && abs_bound_rpm > 0 && rel_bound >= 0 && hold_s >= 0))
    throw std::invalid_argument(
        "thruster monitor: time constant, bounds and hold must be >= 0 (abs bound > 0)");
}

ThrusterMonitor::ThrusterMonitor(size_t n, const ThrusterMonitorParams& p)
    : p_(p),
      cmd_(n, 0.0),
      expected_(n, 0.0),
      residual_(n, 0.0),
      bad_since_(n, -1.0),
      failed_(n, false) {
  p_.validate();
}

void ThrusterMonitor::command(const std::vector<double>& rpm) {
  if (rpm.size() != cmd_.size())
    throw std::invalid_argument("thruster monitor: " + std::to_string(rpm.size()) +
                                " commands for " + std::to_string(cmd_.size()) + " thrusters");
  for (size_t i = 0; i < rpm.size(); ++i) cmd_[i] = std::isfinite(rpm[i]) ? rpm[i] : 0.0;
}

double ThrusterMonitor::bound(size_t i) const {
  return std::max(p_.abs_bound_rpm, p_.rel_bound * std::abs(expected_[i]));
}

std::vector<size_t> ThrusterMonitor::feedback(double t, const std::vector<double>& rpm) {
  std::vector<size_t> out;
  if (rpm.size() != cmd_.size()) return out;  // a malformed report says nothing
  const double dt = last_t_ < 0 ? 0.0 : t - last_t_;
  if (dt < 0) return out;
  last_t_ = t;
  const double a = p_.time_constant_s > 0 ? std::exp(-dt / p_.time_constant_s) : 0.0;
  for (size_t i = 0; i < rpm.size(); ++i) {
    expected_[i] = cmd_[i] + (expected_[i] - cmd_[i]) * a;
    if (!std::isfinite(rpm[i])) continue;
    residual_[i] = rpm[i] - expected_[i];
    if (failed_[i]) continue;
    if (std::abs(residual_[i]) > bound(i)) {
      if (bad_since_[i] < 0) bad_since_[i] = t;
      if (t - bad_since_[i] >= p_.hold_s - 1e-9) {
        failed_[i] = true;
        out.push_back(i);
      }
    } else {
      bad_since_[i] = -1.0;
    }
  }
  return out;
}

}  // namespace hrov_control
