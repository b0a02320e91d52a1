// The 8 thrusters of the Heavy (thesis section 2.7, Fig. 2.2): commanded RPM -> first-order
// RPM dynamics -> saturation -> thrust curve -> generalised force via eq. (2.22).
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "hrov_common/thruster_layout.h"

namespace hrov_sim {

// What an injected fault does to one thruster (hrov_sim/faults.h).
struct ThrusterFaultState {
  double thrust_gain = 1.0;  // weakened: the fraction of the thrust it still gives
  bool stalled = false;      // stopped: the motor does not turn
  bool reversed = false;     // turns the wrong way
};

class ThrusterBank {
 public:
  explicit ThrusterBank(const hrov::ThrusterLayout& layout);
  size_t size() const { return rpm_.size(); }
  // Commanded RPMs (saturated to +-max_rpm). Throws std::invalid_argument on a wrong size.
  // Non-finite entries are taken as 0 (a corrupted command stops that thruster).
  void command(const std::vector<double>& rpm);
  void stop();           // all commands to zero (ESC failsafe on a stale command)
  void step(double dt);  // first-order RPM dynamics (exact discretisation)
  // Injected faults (hrov_sim/faults.h), one per thruster; held until changed.
  void setFaults(const std::vector<ThrusterFaultState>& f);
  // What each motor turns at (the ESC's RPM telemetry); a reversed motor turns at -command.
  const std::vector<double>& rpm() const { return rpm_; }
  const std::vector<double>& commanded() const { return cmd_; }
  Eigen::Matrix<double, 6, 1> wrench() const;  // eq. (2.22), in {B}

 private:
  hrov::ThrusterLayout layout_;
  Eigen::MatrixXd t_;
  std::vector<double> cmd_, rpm_;
  std::vector<ThrusterFaultState> faults_;
};

}  // namespace hrov_sim
