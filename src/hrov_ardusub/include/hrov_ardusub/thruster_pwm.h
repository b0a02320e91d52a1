// The stack's per-thruster RPM -> the ESC pulse width of each ArduSub motor output.
//
// T200 + Basic ESC (Blue Robotics' data): 1100..1900 us, 1500 us stopped, a deadband of
// +-25 us around it, RPM roughly linear in the pulse width outside the deadband, the full
// +-400 us giving the curve's max_rpm (hrov_common ThrusterCurve, 3600 RPM at 16 V). A thruster
// commanded 0 RPM gets exactly neutral; any other command starts at the deadband's edge.
//
// Motor mapping (stack thruster layout hrov::ThrusterLayout::blueRovHeavy() <-> ArduSub's
// SUB_FRAME_VECTORED_6DOF, i.e. the BlueROV2 Heavy; ArduSub's factor table is in
// AP_Motors6DOF.cpp, its (roll, pitch, yaw, throttle, forward, lateral) factors are listed
// in ardusubHeavyFactors() and checked against the stack's T matrix in the tests):
//   stack t1 front starboard    = ArduSub Motor1, opposite sense (sign -1)
//   stack t2 front port         = Motor2, sign -1
//   stack t3 rear starboard     = Motor3, sign +1
//   stack t4 rear port          = Motor4, sign +1
//   stack t5..t8 verticals      = Motor5..8, sign +1 (positive pushes the vehicle down)
// "sign" relates the stack's positive RPM to the direction in which ArduSub's mixer would push
// for a positive motor output. ArduSub multiplies its output by MOT_n_DIRECTION (+-1, set at
// the vehicle's set-up for the propeller handedness and the ESC wiring); passthrough bypasses
// the mixer and MOT_n_DIRECTION, so the interface applies it itself, read from the vehicle:
//   pwm_n = neutral + sign_i * MOT_n_DIRECTION * (T200(rpm_i) - neutral).
#pragma once
#include <array>
#include <string>
#include <vector>

namespace hrov_ardusub {

struct PwmConfig {
  double neutral_us = 1500.0;
  double deadband_us = 25.0;  // half-width of the ESC's deadband
  double range_us = 400.0;    // neutral +- range_us is the ESC's full scale (max_rpm)
  double limit_us = 400.0;    // the outputs stay within neutral +- limit_us (<= range_us)
  double max_rpm = 3600.0;    // the thruster curve's max_rpm (hrov_common ThrusterCurve)
  // Throws std::invalid_argument naming the field, its value and the bound.
  void validate() const;
};

// The pulse width for one thruster's RPM, without the limit (clamped to the full scale).
double rpmToPwm(const PwmConfig& c, double rpm);
// The largest |rpm| that stays within limit_us.
double rpmLimit(const PwmConfig& c);

// Scales all RPMs by one factor so that none exceeds rpmLimit(): thrust ~ rpm |rpm| scales by
// the factor squared for every thruster, so the wrench keeps its direction. Returns the factor
// (1 when nothing saturates). Throws std::invalid_argument on a non-finite RPM.
double scaleToLimit(const PwmConfig& c, std::vector<double>* rpm);

struct MotorMapEntry {
  int motor = 0;  // ArduSub motor number 1..8
  int sign = 1;   // +1 / -1, see above
};
using MotorMap = std::array<MotorMapEntry, 8>;  // indexed by the stack's thruster 0..7
MotorMap heavyMotorMap();
// Throws std::invalid_argument unless every motor 1..8 appears once with sign +-1.
void validateMotorMap(const MotorMap& m);

// ArduSub's SUB_FRAME_VECTORED_6DOF factors for motors 1..8: roll, pitch, yaw, throttle
// (positive = up), forward, lateral (AP_Motors6DOF::setup_motors).
std::array<std::array<double, 6>, 8> ardusubHeavyFactors();

// Per ArduSub motor 1..8 (index 0..7): the pulse widths for the stack's RPMs (stack order),
// after the saturation scaling; directions[n] is MOT_{n+1}_DIRECTION (+-1).
std::array<double, 8> motorPwm(const PwmConfig& c, const MotorMap& map,
                               const std::array<int, 8>& directions, std::vector<double> rpm,
                               double* scale = nullptr);

}  // namespace hrov_ardusub
