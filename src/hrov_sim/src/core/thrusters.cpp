#include "hrov_sim/thrusters.h"

#include <cmath>
#include <stdexcept>

#include "hrov_common/angles.h"

namespace hrov_sim {

ThrusterBank::ThrusterBank(const hrov::ThrusterLayout& layout)
    : layout_(layout),
      t_(layout.configurationMatrix()),
      cmd_(layout.thrusters.size(), 0.0),
      rpm_(layout.thrusters.size(), 0.0),
      faults_(layout.thrusters.size()) {
  layout_.validate();
}

void ThrusterBank::command(const std::vector<double>& rpm) {
  if (rpm.size() != cmd_.size())
    throw std::invalid_argument("thruster command has " + std::to_string(rpm.size()) +
                                " entries, expected " + std::to_string(cmd_.size()));
  const double lim = layout_.curve.max_rpm;
  for (size_t i = 0; i < rpm.size(); ++i)
    cmd_[i] = std::isfinite(rpm[i]) ? hrov::clamp(rpm[i], -lim, lim) : 0.0;
}

void ThrusterBank::stop() { std::fill(cmd_.begin(), cmd_.end(), 0.0); }

void ThrusterBank::step(double dt) {
  const double tc = layout_.curve.time_constant_s;
  const double a = tc > 0 ? std::exp(-dt / tc) : 0.0;
  for (size_t i = 0; i < rpm_.size(); ++i) {
    const double target = faults_[i].stalled ? 0.0 : faults_[i].reversed ? -cmd_[i] : cmd_[i];
    rpm_[i] = target + (rpm_[i] - target) * a;
  }
}

void ThrusterBank::setFaults(const std::vector<ThrusterFaultState>& f) {
  if (f.size() != faults_.size())
    throw std::invalid_argument("thruster faults: " + std::to_string(f.size()) +
                                " entries, expected " + std::to_string(faults_.size()));
  faults_ = f;
}

Eigen::Matrix<double, 6, 1> ThrusterBank::wrench() const {
  Eigen::VectorXd f(static_cast<int>(rpm_.size()));
  for (size_t i = 0; i < rpm_.size(); ++i)
    f[static_cast<int>(i)] = faults_[i].thrust_gain * layout_.curve.thrust(rpm_[i]);
  return t_ * f;
}

}  // namespace hrov_sim
