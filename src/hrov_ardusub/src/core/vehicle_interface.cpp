#include "hrov_ardusub/vehicle_interface.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "hrov_ardusub/bounds.h"

namespace hrov_ardusub {
namespace {

constexpr int kRcPassThru = 1;  // SERVOn_FUNCTION: output n follows RC input channel n
constexpr int kRcIn0 = 50;      // SERVOn_FUNCTION: RCIN1..RCIN16 = 51..66
constexpr int kMotor1 = 33;     // SERVOn_FUNCTION: Motor1..Motor8 = 33..40
constexpr uint16_t kIgnore1to8 = UINT16_MAX;  // RC_CHANNELS_OVERRIDE: leave channel 1..8 alone

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void checkRange(const char* name, double v, double lo, double hi) {
  hrov_ardusub::checkRange("ardusub", name, v, lo, hi);
}

// ArduSub/mode.h, Mode::Number.
struct ModeName {
  uint32_t number;
  const char* name;
};
constexpr ModeName kArduSubModes[] = {{0, "STABILIZE"},     {1, "ACRO"},     {2, "ALT_HOLD"},
                                      {3, "AUTO"},          {4, "GUIDED"},   {7, "CIRCLE"},
                                      {9, "SURFACE"},       {16, "POSHOLD"}, {19, "MANUAL"},
                                      {20, "MOTOR_DETECT"}, {21, "SURFTRAK"}};
constexpr uint32_t kManual = 19, kStabilize = 0, kAltHold = 2;

std::string modeLabel(uint32_t m) { return arduSubModeName(m) + " (" + std::to_string(m) + ")"; }

std::string servoFunctionName(int k) { return "SERVO" + std::to_string(k) + "_FUNCTION"; }
std::string motorDirectionName(int n) { return "MOT_" + std::to_string(n) + "_DIRECTION"; }

}  // namespace

std::string arduSubModeName(uint32_t custom_mode) {
  for (const ModeName& m : kArduSubModes)
    if (m.number == custom_mode) return m.name;
  return "MODE " + std::to_string(custom_mode);
}

uint32_t arduSubModeNumber(const std::string& name) {
  std::string known;
  for (const ModeName& m : kArduSubModes) {
    if (name == m.name) return m.number;
    known += (known.empty() ? "" : ", ") + std::string(m.name);
  }
  throw std::invalid_argument("ardusub: flight_mode '" + name + "' is not an ArduSub mode (" +
                              known + ")");
}

void InterfaceConfig::validate() const {
  parseMavlinkUrl(url);
  checkRange("sysid", sysid, 1, 255);
  checkRange("compid", compid, 1, 255);
  checkRange("autopilot_sysid", autopilot_sysid, 1, 255);
  checkRange("autopilot_compid", autopilot_compid, 1, 255);
  if (sysid == autopilot_sysid)
    throw std::invalid_argument("ardusub: sysid and autopilot_sysid are both " +
                                std::to_string(sysid));
  checkRange("heartbeat_period_s", heartbeat_period_s, 0.1, 5.0);
  checkRange("heartbeat_timeout_s", heartbeat_timeout_s, 0.5, 10.0);
  checkRange("command_timeout_s", command_timeout_s, 0.05, 5.0);
  checkRange("override_period_s", override_period_s, 0.01, 1.0);
  checkRange("command_retry_s", command_retry_s, 0.05, 5.0);
  checkRange("command_tries", command_tries, 1, 20);
  checkRange("attitude_hz", attitude_hz, 1.0, 200.0);
  checkRange("pressure_hz", pressure_hz, 1.0, 100.0);
  checkRange("sys_status_hz", sys_status_hz, 0.1, 10.0);
  pwm.validate();
  validateMotorMap(motors);
  // Eight distinct numbers in 1..16 (SERVO outputs, RC channels).
  auto distinct = [](const char* name, const std::array<int, 8>& a) {
    bool seen[17] = {};
    for (size_t n = 0; n < a.size(); ++n) {
      const int k = a[n];
      if (k < 1 || k > 16)
        throw std::invalid_argument(std::string("ardusub: ") + name + "[" + std::to_string(n) +
                                    "] = " + std::to_string(k) + " is outside [1, 16]");
      if (seen[k])
        throw std::invalid_argument(std::string("ardusub: ") + name + ": " + std::to_string(k) +
                                    " is used twice");
      seen[k] = true;
    }
  };
  distinct("servo_outputs", servo_outputs);
  distinct("rc_channels", rc_channels);
  depth.validate();
  if (mode == Mode::Thruster && flight_mode != kManual)
    throw std::invalid_argument(
        "ardusub: flight_mode " + modeLabel(flight_mode) +
        " in thruster mode: only MANUAL (19), the stack's loops do all the control");
  if (mode == Mode::Wrench && flight_mode != kManual && flight_mode != kStabilize &&
      flight_mode != kAltHold)
    throw std::invalid_argument("ardusub: flight_mode " + modeLabel(flight_mode) +
                                " in wrench mode: expected MANUAL (19), STABILIZE (0) or ALT_HOLD "
                                "(2), the modes that take MANUAL_CONTROL as the pilot's sticks");
}

VehicleInterface::VehicleInterface(const InterfaceConfig& cfg, Clock clock)
    : cfg_(cfg), clock_(clock ? std::move(clock) : Clock(steadyNow)), depth_(cfg.depth) {
  cfg_.validate();
  last_pwm_.fill(cfg_.pwm.neutral_us);
  std::vector<ParamSpec> specs;
  for (int n = 1; n <= 8; ++n) {
    const int k = cfg_.servo_outputs[n - 1], ch = cfg_.rc_channels[n - 1];
    specs.push_back({servoFunctionName(k), float(ch == k ? kRcPassThru : kRcIn0 + ch)});
  }
  for (int n = 1; n <= 8; ++n) specs.push_back({motorDirectionName(n), std::nullopt});
  auto outputs = cfg_.servo_outputs;
  auto validator = [outputs](const std::string& name, float v) -> std::string {
    for (int n = 1; n <= 8; ++n) {
      if (name == servoFunctionName(outputs[n - 1]) && v != float(kMotor1 + n - 1))
        return name + " is " + std::to_string(int(v)) + ", expected " +
               std::to_string(kMotor1 + n - 1) + " (Motor" + std::to_string(n) +
               "): is this the vectored 6-DOF (Heavy) frame, and servo_outputs right?";
      if (name == motorDirectionName(n) && v != 1.0f && v != -1.0f)
        return name + " is " + std::to_string(v) + ", expected 1 or -1";
    }
    return "";
  };
  switch_ = std::make_unique<ParamSwitch>(specs, cfg_.state_file, validator, cfg_.command_retry_s,
                                          cfg_.command_tries);
}

VehicleInterface::~VehicleInterface() = default;

void VehicleInterface::start() {
  std::lock_guard<std::mutex> lk(mu_);
  link_ =
      std::make_unique<MavlinkLink>(openTransport(parseMavlinkUrl(cfg_.url)), uint8_t(cfg_.sysid),
                                    uint8_t(cfg_.compid), uint8_t(cfg_.autopilot_sysid));
  link_->setHandler([this](const mavlink_message_t& m) { handle(m); });
  link_->setForeignHandler([this](const mavlink_message_t& m) { handleForeign(m); });
  log("ardusub: link " + cfg_.url + " open; waiting for the autopilot's heartbeat");
}

void VehicleInterface::log(const std::string& s) {
  if (on_log) on_log(s);
}

void VehicleInterface::alert(InterfaceAlert::Kind k, const std::string& text, bool stops,
                             double value) {
  log("ALERT: " + text);
  if (on_alert) on_alert({k, text, stops, value});
}

void VehicleInterface::handle(const mavlink_message_t& m) {
  const double now = clock_();
  switch (m.msgid) {
    case MAVLINK_MSG_ID_HEARTBEAT: {
      if (m.compid != cfg_.autopilot_compid) break;
      mavlink_heartbeat_t hb;
      mavlink_msg_heartbeat_decode(&m, &hb);
      last_hb_rx_ = now;
      if (!hb_seen_) {
        hb_seen_ = true;
        log("ardusub: autopilot heartbeat (type " + std::to_string(hb.type) + ", mode " +
            std::to_string(hb.custom_mode) + "); reading the motor parameters");
        if (cfg_.mode == InterfaceConfig::Mode::Thruster) switch_->start(now);
      } else if (hb_lost_) {
        log("ardusub: autopilot heartbeat back; outputs stay neutral until the operator answers");
      }
      hb_lost_ = false;
      armed_ = (hb.base_mode & MAV_MODE_FLAG_SAFETY_ARMED) != 0;
      status_.stamp = now;
      status_.armed = armed_;
      status_.custom_mode = hb.custom_mode;
      status_.system_status = hb.system_status;
      trackFlightMode(hb.custom_mode, now);
      if (on_status) on_status(status_);
      break;
    }
    case MAVLINK_MSG_ID_PARAM_VALUE: {
      mavlink_param_value_t pv;
      mavlink_msg_param_value_decode(&m, &pv);
      const std::string name = paramName(pv.param_id);
      switch_->onParamValue(name, pv.param_value, now);
      for (int n = 1; n <= 8; ++n)
        if (name == motorDirectionName(n) && (pv.param_value == 1.0f || pv.param_value == -1.0f))
          directions_[n - 1] = pv.param_value > 0 ? 1 : -1;
      break;
    }
    case MAVLINK_MSG_ID_COMMAND_ACK: {
      mavlink_command_ack_t ack;
      mavlink_msg_command_ack_decode(&m, &ack);
      if (commands_.empty() || ack.command != commands_.front().command) break;
      const PendingCommand c = commands_.front();
      commands_.erase(commands_.begin());
      if (ack.result == MAV_RESULT_ACCEPTED) {
        log("ardusub: " + c.what + " accepted");
        // The heartbeat will say so too; the ACK is the earlier word.
        if (c.command == MAV_CMD_COMPONENT_ARM_DISARM) armed_ = status_.armed = c.params[0] > 0.5f;
      } else if (c.command == MAV_CMD_DO_SET_MODE && fm_state_ == FlightMode::Requested) {
        fm_state_ = FlightMode::Failed;
        fm_failure_ =
            "ArduSub refused " + c.what + " (MAV_RESULT " + std::to_string(ack.result) + ")";
        alert(InterfaceAlert::Kind::FlightModeFailed, "refusing to drive: " + fm_failure_, true,
              ack.result);
      } else
        alert(InterfaceAlert::Kind::CommandFailed,
              c.what + " refused by ArduSub (MAV_RESULT " + std::to_string(ack.result) + ")", false,
              ack.result);
      break;
    }
    case MAVLINK_MSG_ID_ATTITUDE: {
      mavlink_attitude_t a;
      mavlink_msg_attitude_decode(&m, &a);
      try {
        const AhrsSample s = attitudeToAhrs(a.roll, a.pitch, a.yaw, a.rollspeed, a.pitchspeed,
                                            a.yawspeed, boot_clock_.toLocal(a.time_boot_ms, now));
        if (on_ahrs) on_ahrs(s);
      } catch (const std::invalid_argument& e) {
        log(std::string("ardusub: ATTITUDE dropped: ") + e.what());
      }
      break;
    }
    case MAVLINK_MSG_ID_SCALED_PRESSURE2: {
      mavlink_scaled_pressure2_t p;
      mavlink_msg_scaled_pressure2_decode(&m, &p);
      const bool was = depth_.calibrated();
      double d = 0;
      const bool ok = depth_.update(p.press_abs, &d);
      if (!was && depth_.calibrated()) {
        std::ostringstream os;
        os << "ardusub: surface pressure " << depth_.surfaceHpa() << " hPa";
        log(os.str());
      }
      if (ok && on_depth) on_depth(boot_clock_.toLocal(p.time_boot_ms, now), d);
      break;
    }
    case MAVLINK_MSG_ID_SYS_STATUS: {
      mavlink_sys_status_t s;
      mavlink_msg_sys_status_decode(&m, &s);
      status_.battery_voltage = s.voltage_battery == UINT16_MAX ? NAN : s.voltage_battery * 1e-3;
      status_.battery_current = s.current_battery < 0 ? NAN : s.current_battery * 1e-2;
      status_.battery_remaining = s.battery_remaining;
      break;
    }
    default:
      break;
  }
}

// The flight mode the interface needs, from each autopilot heartbeat: asked for once when it
// differs, confirmed when the heartbeat shows it; a later change is not fought (a GCS or an
// ArduSub failsafe made it): neutral, a stop-and-ask alert, and the mode is asked for again
// only after the operator's answer (clearHold).
void VehicleInterface::trackFlightMode(uint32_t custom_mode, double now) {
  const uint32_t want = cfg_.flight_mode;
  switch (fm_state_) {
    case FlightMode::Unknown:
      if (custom_mode == want) {
        fm_state_ = FlightMode::Confirmed;
        log("ardusub: ArduSub is in " + modeLabel(want));
        break;
      }
      log("ardusub: ArduSub is in " + modeLabel(custom_mode) + "; asking for " + modeLabel(want));
      commands_.push_back({MAV_CMD_DO_SET_MODE,
                           {float(MAV_MODE_FLAG_CUSTOM_MODE_ENABLED), float(want), 0, 0, 0, 0, 0},
                           0,
                           -1e9,
                           "flight mode " + modeLabel(want)});
      fm_state_ = FlightMode::Requested;
      // The request's retries, then one heartbeat timeout for the heartbeat to show the mode.
      fm_deadline_ = now + cfg_.command_retry_s * cfg_.command_tries + cfg_.heartbeat_timeout_s;
      break;
    case FlightMode::Requested:
      if (custom_mode == want) {
        fm_state_ = FlightMode::Confirmed;
        log("ardusub: flight mode " + modeLabel(want) + " confirmed by the heartbeat");
      }
      break;
    case FlightMode::Confirmed:
      if (custom_mode != want) {
        fm_state_ = FlightMode::Lost;
        held_ = true;
        hold_reason_ = "stopped after the flight mode change: waiting for the operator";
        alert(InterfaceAlert::Kind::FlightModeChanged,
              "ArduSub switched to " + modeLabel(custom_mode) + " (the stack needs " +
                  modeLabel(want) + "): thrusters neutral; answer to ask for " +
                  arduSubModeName(want) + " again",
              true, custom_mode);
        sendOutputs(now, true);
      }
      break;
    case FlightMode::Lost:
    case FlightMode::Failed:
      break;
  }
}

void VehicleInterface::runFlightMode(double now) {
  if (fm_state_ != FlightMode::Requested || now < fm_deadline_) return;
  fm_state_ = FlightMode::Failed;
  fm_failure_ = "ArduSub stayed in " + modeLabel(status_.custom_mode) + " after asking for " +
                modeLabel(cfg_.flight_mode);
  alert(InterfaceAlert::Kind::FlightModeFailed, "refusing to drive: " + fm_failure_, true,
        status_.custom_mode);
}

std::string VehicleInterface::flightModeReasonLocked() const {
  const std::string want = modeLabel(cfg_.flight_mode);
  switch (fm_state_) {
    case FlightMode::Confirmed:
      return "";
    case FlightMode::Failed:
      return "flight mode: " + fm_failure_;
    case FlightMode::Lost:
      return "ArduSub mode " + modeLabel(status_.custom_mode) + ", not " + want +
             ": waiting for the operator";
    case FlightMode::Unknown:
    case FlightMode::Requested:
      break;
  }
  return "ArduSub mode " + modeLabel(status_.custom_mode) + ", waiting for " + want;
}

void VehicleInterface::handleForeign(const mavlink_message_t& m) {
  if (m.msgid != MAVLINK_MSG_ID_RC_CHANNELS_OVERRIDE && m.msgid != MAVLINK_MSG_ID_MANUAL_CONTROL)
    return;
  if (!foreign_gcs_reported_.insert(m.sysid).second) return;
  alert(InterfaceAlert::Kind::SecondGcs,
        "a second GCS (system " + std::to_string(m.sysid) + ") sends " +
            (m.msgid == MAVLINK_MSG_ID_MANUAL_CONTROL ? "MANUAL_CONTROL" : "RC_CHANNELS_OVERRIDE") +
            ": its joystick fights the stack's thrusters; close it or disable its joystick",
        true, m.sysid);
}

void VehicleInterface::sendParamRequests() {
  for (const ParamRequest& r : switch_->takeRequests()) {
    if (r.kind == ParamRequest::Kind::Read) {
      mavlink_param_request_read_t q{};
      q.target_system = uint8_t(cfg_.autopilot_sysid);
      q.target_component = uint8_t(cfg_.autopilot_compid);
      q.param_index = -1;
      setParamName(q.param_id, r.name);
      link_->send(&mavlink_msg_param_request_read_encode_status, q);
    } else {
      mavlink_param_set_t s{};
      s.target_system = uint8_t(cfg_.autopilot_sysid);
      s.target_component = uint8_t(cfg_.autopilot_compid);
      s.param_value = r.value;
      s.param_type = MAV_PARAM_TYPE_INT16;  // SERVOn_FUNCTION (ArduPilot applies its own type)
      setParamName(s.param_id, r.name);
      link_->send(&mavlink_msg_param_set_encode_status, s);
    }
  }
}

void VehicleInterface::sendHeartbeat() {
  mavlink_heartbeat_t hb{};
  hb.type = MAV_TYPE_ONBOARD_CONTROLLER;
  hb.autopilot = MAV_AUTOPILOT_INVALID;
  hb.system_status = MAV_STATE_ACTIVE;
  link_->send(&mavlink_msg_heartbeat_encode_status, hb);
}

void VehicleInterface::sendCommand(uint16_t command, const std::array<float, 7>& p) {
  mavlink_command_long_t c{};
  c.target_system = uint8_t(cfg_.autopilot_sysid);
  c.target_component = uint8_t(cfg_.autopilot_compid);
  c.command = command;
  c.param1 = p[0];
  c.param2 = p[1];
  c.param3 = p[2];
  c.param4 = p[3];
  c.param5 = p[4];
  c.param6 = p[5];
  c.param7 = p[6];
  link_->send(&mavlink_msg_command_long_encode_status, c);
}

void VehicleInterface::runCommands(double now) {
  if (commands_.empty()) return;
  PendingCommand& c = commands_.front();
  if (now - c.last_sent < cfg_.command_retry_s) return;
  if (c.tries >= cfg_.command_tries) {
    const std::string what = c.what;
    commands_.erase(commands_.begin());
    alert(InterfaceAlert::Kind::CommandFailed,
          what + ": no COMMAND_ACK after " + std::to_string(cfg_.command_tries) + " tries", false);
    return;
  }
  ++c.tries;
  c.last_sent = now;
  sendCommand(c.command, c.params);
}

std::string VehicleInterface::neutralReasonLocked(double now) const {
  if (!hb_seen_) return "no autopilot heartbeat yet";
  if (cfg_.mode == InterfaceConfig::Mode::Wrench) {
    if (hb_lost_) return "autopilot heartbeat lost";
    const std::string fm = flightModeReasonLocked();
    if (!fm.empty()) return fm;
    if (held_) return hold_reason_;
    if (!armed_) return "disarmed";
    if (now - rpm_stamp_ > cfg_.command_timeout_s) return "no fresh wrench command";
    return "";
  }
  if (switch_->state() == ParamSwitch::State::Failed)
    return "passthrough refused: " + switch_->failure();
  if (switch_->state() != ParamSwitch::State::Active)
    return std::string("passthrough switch ") + ParamSwitch::stateName(switch_->state());
  if (hb_lost_) return "autopilot heartbeat lost";
  const std::string fm = flightModeReasonLocked();
  if (!fm.empty()) return fm;
  if (held_) return hold_reason_;
  if (!armed_) return "disarmed";
  if (rpm_.empty() || now - rpm_stamp_ > cfg_.command_timeout_s) return "no fresh thruster command";
  return "";
}

void VehicleInterface::sendOverride(const std::array<uint16_t, 8>& pwm_by_motor, bool release) {
  uint16_t ch[18];
  for (int i = 0; i < 8; ++i) ch[i] = kIgnore1to8;
  for (int i = 8; i < 18; ++i) ch[i] = 0;  // 0 = ignore for channels 9..18
  for (int n = 0; n < 8; ++n) {
    const int k = cfg_.rc_channels[n] - 1;
    // Release: 0 gives channels 1..8 back to the RC receiver, UINT16_MAX - 1 channels 9..18.
    ch[k] = release ? (k < 8 ? 0 : UINT16_MAX - 1) : pwm_by_motor[n];
  }
  mavlink_rc_channels_override_t o{};
  o.target_system = uint8_t(cfg_.autopilot_sysid);
  o.target_component = uint8_t(cfg_.autopilot_compid);
  uint16_t* f[18] = {&o.chan1_raw,  &o.chan2_raw,  &o.chan3_raw,  &o.chan4_raw,  &o.chan5_raw,
                     &o.chan6_raw,  &o.chan7_raw,  &o.chan8_raw,  &o.chan9_raw,  &o.chan10_raw,
                     &o.chan11_raw, &o.chan12_raw, &o.chan13_raw, &o.chan14_raw, &o.chan15_raw,
                     &o.chan16_raw, &o.chan17_raw, &o.chan18_raw};
  for (int i = 0; i < 18; ++i) *f[i] = ch[i];
  link_->send(&mavlink_msg_rc_channels_override_encode_status, o);
}

void VehicleInterface::sendOutputs(double now, bool force) {
  if (cfg_.mode == InterfaceConfig::Mode::Wrench) {
    if (!hb_seen_) return;
    std::array<int, 4> mc{{0, 0, 500, 0}};
    if (neutralReasonLocked(now).empty()) {
      // MANUAL_CONTROL: x forward, y right, r yaw in -1000..1000; ArduSub's z is the throttle,
      // 0..1000 with 500 neutral and up positive: FRD heave (down) is subtracted.
      mc = {{int(std::lround(1000 * wrench_[0])), int(std::lround(1000 * wrench_[1])),
             int(std::lround(500 - 500 * wrench_[2])), int(std::lround(1000 * wrench_[3]))}};
    }
    if (!force && mc == last_manual_ && now - last_override_ < cfg_.override_period_s) return;
    mavlink_manual_control_t m{};
    m.target = uint8_t(cfg_.autopilot_sysid);
    m.x = int16_t(mc[0]);
    m.y = int16_t(mc[1]);
    m.z = int16_t(mc[2]);
    m.r = int16_t(mc[3]);
    link_->send(&mavlink_msg_manual_control_encode_status, m);
    last_manual_ = mc;
    last_override_ = now;
    return;
  }
  if (switch_->state() != ParamSwitch::State::Active) return;
  std::array<double, 8> pwm;
  if (neutralReasonLocked(now).empty()) {
    pwm = motorPwm(cfg_.pwm, cfg_.motors, directions_, rpm_);
  } else {
    pwm.fill(cfg_.pwm.neutral_us);
  }
  if (!force && pwm == last_pwm_ && now - last_override_ < cfg_.override_period_s) return;
  std::array<uint16_t, 8> out;
  for (int n = 0; n < 8; ++n) out[n] = uint16_t(std::lround(pwm[n]));
  sendOverride(out, false);
  last_pwm_ = pwm;
  last_override_ = now;
}

void VehicleInterface::spinOnce(int timeout_ms) {
  std::lock_guard<std::mutex> lk(mu_);
  if (!link_) throw std::logic_error("ardusub: spinOnce() before start()");
  link_->poll(timeout_ms);
  const double now = clock_();
  if (now - last_hb_sent_ >= cfg_.heartbeat_period_s) {
    sendHeartbeat();
    last_hb_sent_ = now;
  }
  if (hb_seen_ && !hb_lost_ && now - last_hb_rx_ > cfg_.heartbeat_timeout_s) {
    hb_lost_ = true;
    held_ = true;
    hold_reason_ = "stopped after a heartbeat loss: waiting for the operator";
    alert(InterfaceAlert::Kind::HeartbeatLost,
          "autopilot heartbeat missing for more than " +
              std::to_string(cfg_.heartbeat_timeout_s).substr(0, 4) +
              " s: thrusters neutral; answer to continue",
          true, now - last_hb_rx_);
    sendOutputs(now, true);
  }
  if (hb_seen_ && !intervals_requested_) {
    intervals_requested_ = true;
    auto interval = [&](uint32_t id, double hz, const char* name) {
      commands_.push_back({MAV_CMD_SET_MESSAGE_INTERVAL,
                           {float(id), float(1e6 / hz), 0, 0, 0, 0, 0},
                           0,
                           -1e9,
                           std::string("message interval ") + name});
    };
    interval(MAVLINK_MSG_ID_ATTITUDE, cfg_.attitude_hz, "ATTITUDE");
    interval(MAVLINK_MSG_ID_SCALED_PRESSURE2, cfg_.pressure_hz, "SCALED_PRESSURE2");
    interval(MAVLINK_MSG_ID_SYS_STATUS, cfg_.sys_status_hz, "SYS_STATUS");
  }
  switch_->tick(now);
  sendParamRequests();
  const ParamSwitch::State after = switch_->state();
  if (after != reported_switch_) {
    reported_switch_ = after;
    if (after == ParamSwitch::State::Active)
      log("ardusub: motors switched to RC passthrough, every change confirmed");
    if (after == ParamSwitch::State::Failed)
      alert(InterfaceAlert::Kind::SwitchFailed, "refusing to drive: " + switch_->failure(), true);
  }
  runFlightMode(now);
  runCommands(now);
  sendOutputs(now, false);
}

void VehicleInterface::setThrusterRpm(const std::vector<double>& rpm) {
  std::vector<double> copy = rpm;
  std::lock_guard<std::mutex> lk(mu_);
  if (cfg_.mode != InterfaceConfig::Mode::Thruster)
    throw std::logic_error("ardusub: setThrusterRpm() in wrench mode");
  motorPwm(cfg_.pwm, cfg_.motors, directions_, copy);  // throws on a bad command: nothing applied
  rpm_ = rpm;
  rpm_stamp_ = clock_();
}

void VehicleInterface::setWrench(const std::array<double, 4>& xyzr) {
  double peak = 0;
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(xyzr[i]))
      throw std::invalid_argument("wrench command: component " + std::to_string(i) +
                                  " is not finite");
    peak = std::max(peak, std::abs(xyzr[i]));
  }
  std::lock_guard<std::mutex> lk(mu_);
  if (cfg_.mode != InterfaceConfig::Mode::Wrench)
    throw std::logic_error("ardusub: setWrench() in thruster mode");
  const double s = peak > 1.0 ? 1.0 / peak : 1.0;
  for (int i = 0; i < 4; ++i) wrench_[i] = s * xyzr[i];
  rpm_stamp_ = clock_();
}

std::array<int, 4> VehicleInterface::lastManualControl() const {
  std::lock_guard<std::mutex> lk(mu_);
  return last_manual_;
}

bool VehicleInterface::requestArm(bool arm, std::string* why) {
  std::lock_guard<std::mutex> lk(mu_);
  if (arm && cfg_.mode == InterfaceConfig::Mode::Wrench && (hb_lost_ || !hb_seen_)) {
    if (why) *why = "refusing to arm: no autopilot heartbeat";
    return false;
  }
  if (arm && hb_seen_ && !hb_lost_ && fm_state_ != FlightMode::Confirmed) {
    const std::string r = flightModeReasonLocked();
    if (why) *why = "refusing to arm: " + r;
    log("ardusub: refusing to arm: " + r);
    return false;
  }
  if (arm && cfg_.mode == InterfaceConfig::Mode::Thruster) {
    const std::string r = switch_->state() != ParamSwitch::State::Active
                              ? std::string("passthrough switch ") +
                                    ParamSwitch::stateName(switch_->state()) +
                                    (switch_->failure().empty() ? "" : ": " + switch_->failure())
                              : (hb_lost_ || !hb_seen_ ? "no autopilot heartbeat" : "");
    if (!r.empty()) {
      if (why) *why = "refusing to arm: " + r;
      log("ardusub: refusing to arm: " + r);
      return false;
    }
  }
  commands_.push_back({MAV_CMD_COMPONENT_ARM_DISARM,
                       {arm ? 1.0f : 0.0f, 0, 0, 0, 0, 0, 0},
                       0,
                       -1e9,
                       arm ? "arm" : "disarm"});
  return true;
}

void VehicleInterface::clearHold() {
  std::lock_guard<std::mutex> lk(mu_);
  if (hb_lost_) return;  // still lost: the hold stays
  held_ = false;
  if (fm_state_ == FlightMode::Lost || fm_state_ == FlightMode::Failed) {
    // Asked for again at the next heartbeat; the outputs stay neutral until it is confirmed.
    fm_state_ = FlightMode::Unknown;
    fm_failure_.clear();
    log("ardusub: operator answered; asking for " + modeLabel(cfg_.flight_mode) + " again");
    return;
  }
  log("ardusub: operator answered; outputs follow the command again");
}

bool VehicleInterface::shutdown(double timeout_s) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (!link_) return true;
    rpm_.clear();
    sendOutputs(clock_(), true);
    commands_.clear();
    if (armed_)
      commands_.push_back({MAV_CMD_COMPONENT_ARM_DISARM, {0, 0, 0, 0, 0, 0, 0}, 0, -1e9, "disarm"});
    switch_->restore(clock_());
  }
  const double until = clock_() + timeout_s;
  auto done = [&] {
    std::lock_guard<std::mutex> lk(mu_);
    const auto s = switch_->state();
    const bool restored = s == ParamSwitch::State::Restored || s == ParamSwitch::State::Idle ||
                          (s == ParamSwitch::State::Failed && !switch_->failure().empty() &&
                           switch_->failure().rfind("restoring", 0) == 0);
    return restored && commands_.empty();
  };
  while (!done() && clock_() < until) spinOnce(10);
  std::lock_guard<std::mutex> lk(mu_);
  const bool ok = (switch_->state() == ParamSwitch::State::Restored ||
                   switch_->state() == ParamSwitch::State::Idle) &&
                  !armed_;
  if (switch_->state() == ParamSwitch::State::Restored) {
    std::array<uint16_t, 8> none{};
    sendOverride(none, true);
  }
  log(ok ? (switch_->state() == ParamSwitch::State::Idle
                ? "ardusub: shut down: disarmed (no parameter was changed)"
                : "ardusub: shut down: disarmed, parameters restored")
         : "ardusub: shut down INCOMPLETE: " +
               std::string(ParamSwitch::stateName(switch_->state())) +
               (switch_->failure().empty() ? "" : " (" + switch_->failure() + ")") +
               (armed_ ? ", still armed" : "") +
               (cfg_.state_file.empty()
                    ? ""
                    : "; the originals stay in " + cfg_.state_file + " for the next start"));
  return ok;
}

std::string VehicleInterface::neutralReason() const {
  std::lock_guard<std::mutex> lk(mu_);
  return neutralReasonLocked(clock_());
}
ParamSwitch::State VehicleInterface::switchState() const {
  std::lock_guard<std::mutex> lk(mu_);
  return switch_->state();
}
std::string VehicleInterface::switchFailure() const {
  std::lock_guard<std::mutex> lk(mu_);
  return switch_->failure();
}
bool VehicleInterface::heartbeatAlive() const {
  std::lock_guard<std::mutex> lk(mu_);
  return hb_seen_ && !hb_lost_;
}
bool VehicleInterface::armed() const {
  std::lock_guard<std::mutex> lk(mu_);
  return armed_;
}
bool VehicleInterface::held() const {
  std::lock_guard<std::mutex> lk(mu_);
  return held_;
}
bool VehicleInterface::flightModeConfirmed() const {
  std::lock_guard<std::mutex> lk(mu_);
  return fm_state_ == FlightMode::Confirmed;
}
std::string VehicleInterface::flightModeFailure() const {
  std::lock_guard<std::mutex> lk(mu_);
  return fm_failure_;
}
double VehicleInterface::heartbeatAge() const {
  std::lock_guard<std::mutex> lk(mu_);
  return hb_seen_ ? clock_() - last_hb_rx_ : std::numeric_limits<double>::infinity();
}
std::array<double, 8> VehicleInterface::lastPwm() const {
  std::lock_guard<std::mutex> lk(mu_);
  return last_pwm_;
}
LinkStats VehicleInterface::linkStats() const {
  std::lock_guard<std::mutex> lk(mu_);
  return link_ ? link_->stats() : LinkStats{};
}
std::array<int, 8> VehicleInterface::motorDirections() const {
  std::lock_guard<std::mutex> lk(mu_);
  return directions_;
}
int VehicleInterface::localPort() const {
  std::lock_guard<std::mutex> lk(mu_);
  return link_ ? link_->transport().localPort() : 0;
}

}  // namespace hrov_ardusub
