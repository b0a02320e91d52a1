#include "node_options.h"

#include <cmath>
#include <exception>

namespace hrov_ardusub {

namespace {

// Eight integers in [1, 16] (SERVO outputs, RC channels); distinctness is the core's check.
void readEight(hrov::ParamLoader& p, const std::string& key, std::array<int, 8>& out) {
  const std::vector<double> def(out.begin(), out.end());
  const std::vector<double> v = p.numbers(key, def, 1.0, 16.0, 8, 8);
  if (v.size() != 8) return;  // already reported
  for (size_t i = 0; i < 8; ++i) {
    if (v[i] != std::floor(v[i])) {
      p.fail("~" + key + "[" + std::to_string(i) + "] = " + std::to_string(v[i]) +
             " is not an integer");
      return;
    }
  }
  for (size_t i = 0; i < 8; ++i) out[i] = static_cast<int>(v[i]);
}

}  // namespace

ArdusubNodeOptions readArdusubOptions(hrov::ParamLoader& p, const std::string& home) {
  ArdusubNodeOptions o;
  InterfaceConfig& c = o.interface;
  c.mode = p.choice("mode", "thruster", {"thruster", "wrench"}) == "wrench"
               ? InterfaceConfig::Mode::Wrench
               : InterfaceConfig::Mode::Thruster;
  c.url = p.text("mavlink_url", c.url);
  const std::string flight_mode = p.text("flight_mode", "MANUAL");
  try {
    c.flight_mode = arduSubModeNumber(flight_mode);
  } catch (const std::exception& e) {
    p.fail(e.what());
  }
  c.sysid = p.integer("sysid", c.sysid, 1, 255);
  c.compid = p.integer("compid", c.compid, 1, 255);
  c.autopilot_sysid = p.integer("autopilot_sysid", c.autopilot_sysid, 1, 255);
  c.autopilot_compid = p.integer("autopilot_compid", c.autopilot_compid, 1, 255);
  c.heartbeat_timeout_s = p.number("heartbeat_timeout_s", c.heartbeat_timeout_s, 0.5, 10.0, "s");
  c.command_timeout_s = p.number("command_timeout_s", c.command_timeout_s, 0.05, 5.0, "s");
  c.attitude_hz = p.number("attitude_hz", c.attitude_hz, 1.0, 200.0, "Hz");
  c.pressure_hz = p.number("pressure_hz", c.pressure_hz, 1.0, 100.0, "Hz");
  // The PWM limits relative to each other (deadband < limit <= range) are PwmConfig::validate's.
  c.pwm.limit_us = p.number("pwm/limit_us", c.pwm.limit_us, 1.0, 500.0, "us");
  c.pwm.deadband_us = p.number("pwm/deadband_us", c.pwm.deadband_us, 0.0, 250.0, "us");
  hrov::ThrusterCurve& curve = o.layout.curve;
  curve.k_forward =
      p.number("thrusters/k_forward_n_rpm2", curve.k_forward, 0.0, 1e-3, "N/rpm^2", true);
  curve.k_reverse =
      p.number("thrusters/k_reverse_n_rpm2", curve.k_reverse, 0.0, 1e-3, "N/rpm^2", true);
  curve.max_rpm = p.number("thrusters/max_rpm", curve.max_rpm, 100.0, 10000.0, "rpm");
  c.pwm.max_rpm = curve.max_rpm;
  c.depth.water_density_kg_m3 =
      p.number("depth/water_density_kg_m3", c.depth.water_density_kg_m3, 990.0, 1050.0, "kg/m^3");
  // 0 = calibrate at the surface; else [800, 1100] hPa (DepthConfig::validate).
  c.depth.surface_pressure_hpa =
      p.number("depth/surface_pressure_hpa", c.depth.surface_pressure_hpa, 0.0, 1100.0, "hPa");
  c.depth.calibration_samples =
      p.integer("depth/calibration_samples", c.depth.calibration_samples, 1, 1000);
  readEight(p, "servo_outputs", c.servo_outputs);
  readEight(p, "rc_channels", c.rc_channels);
  c.state_file = p.text("state_file", home + "/.hrov/ardusub_params.txt");
  if (c.state_file.empty())
    p.fail("~state_file is empty (the motors' original parameters are kept there)");
  o.frames = hrov::FrameIds::load(p);
  try {
    c.validate();
  } catch (const std::exception& e) {
    p.fail(e.what());
  }
  try {
    o.layout.validate();
  } catch (const std::exception& e) {
    p.fail(std::string("thrusters: ") + e.what());
  }
  return o;
}

DvlNodeOptions readDvlOptions(hrov::ParamLoader& p) {
  DvlNodeOptions o;
  o.host = p.text("host", o.host);
  if (o.host.empty()) p.fail("~host is empty (the DVL-A50's address)");
  o.port = p.integer("port", o.port, 1, 65535);
  o.dvl.mounting_yaw_deg =
      p.number("mounting_yaw_deg", o.dvl.mounting_yaw_deg, -180.0, 180.0, "deg");
  o.frames = hrov::FrameIds::load(p);
  return o;
}

}  // namespace hrov_ardusub
