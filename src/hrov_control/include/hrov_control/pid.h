// PID/PI controller with output limits and anti-windup (thesis section 2.8: the inner loops
// are PID or PI controllers).
#pragma once

namespace hrov_control {

struct PidGains {
  double kp = 0.0, ki = 0.0, kd = 0.0;
  double out_min = -1e9, out_max = 1e9;
  void validate(const char* name) const;  // throws std::invalid_argument
};

class Pid {
 public:
  Pid() = default;
  explicit Pid(const PidGains& g) : g_(g) {}
  // error = reference - measurement. error_rate (d error / dt) is passed in so the caller can
  // use a measured rate (derivative on measurement, no kick on reference steps).
  // feedforward is added before saturation. Anti-windup: conditional integration — the
  // integrator does not move when the output is saturated and the error would push it further.
  double update(double error, double error_rate, double dt, double feedforward = 0.0);
  void reset() { integral_ = 0.0; }
  double integral() const { return integral_; }
  const PidGains& gains() const { return g_; }
  bool saturated() const { return saturated_; }

 private:
  PidGains g_;
  double integral_ = 0.0;
  bool saturated_ = false;
};

}  // namespace hrov_control
