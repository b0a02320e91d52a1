// The vehicle side on the real vehicle: the stack's thruster RPMs out to ArduSub as
// RC_CHANNELS_OVERRIDE on motors switched to RC passthrough, ArduSub's sensors in.
//
// Safety rules (issue 17):
//  - the outputs are neutral (1500 us) unless the passthrough switch is confirmed, the vehicle
//    reports itself armed, the autopilot's heartbeat is fresh, no stop is held and the last
//    thruster command is younger than command_timeout_s;
//  - no RC override is sent at all before every SERVOn_FUNCTION change is confirmed (before,
//    ArduSub's mixer still reads channels 1..8 as the pilot's sticks);
//  - a heartbeat missing for more than heartbeat_timeout_s gives neutral outputs, a
//    stop-and-ask alert, and holds the stop until clearHold() (the operator's answer);
//  - the ArduSub flight mode the interface needs (flight_mode: MANUAL in thruster mode) is set
//    with MAV_CMD_DO_SET_MODE and confirmed by the autopilot's heartbeat before anything is
//    driven or armed; a later change by someone else (a GCS, an ArduSub failsafe) gives neutral
//    outputs and a stop-and-ask alert, and the mode is asked for again only after the answer;
//  - arming only on request (requestArm), refused unless the switch is active and the mode
//    confirmed;
//  - shutdown(): neutral, disarm, restore the parameters, release the overrides.
// The callbacks are called from spinOnce() with the interface's lock held: they must not call
// back into the interface.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "hrov_ardusub/conversions.h"
#include "hrov_ardusub/mavlink_link.h"
#include "hrov_ardusub/param_switch.h"
#include "hrov_ardusub/thruster_pwm.h"

namespace hrov_ardusub {

struct InterfaceConfig {
  // Thruster: the stack's allocation drives the 8 thrusters through RC passthrough (default).
  // Wrench: MANUAL_CONTROL (normalised x, y, z, r) in ArduSub's MANUAL / STABILIZE / ALT_HOLD,
  // ArduSub allocates; no parameter is changed.
  enum class Mode { Thruster, Wrench };
  Mode mode = Mode::Thruster;
  std::string url = "udpin:0.0.0.0:14550";
  int sysid = 255;  // ArduSub takes RC overrides only from SYSID_MYGCS (default 255)
  int compid = MAV_COMP_ID_ONBOARD_COMPUTER;
  int autopilot_sysid = 1;
  int autopilot_compid = MAV_COMP_ID_AUTOPILOT1;
  double heartbeat_period_s = 1.0;
  double heartbeat_timeout_s = 2.0;
  double command_timeout_s = 0.5;
  double override_period_s = 0.1;  // overrides are re-sent at least this often
  double command_retry_s = 0.5;    // COMMAND_LONG and PARAM_* retries
  int command_tries = 5;
  double attitude_hz = 50.0;
  double pressure_hz = 10.0;
  double sys_status_hz = 2.0;
  PwmConfig pwm;
  MotorMap motors = heavyMotorMap();
  std::array<int, 8> servo_outputs = {{1, 2, 3, 4, 5, 6, 7, 8}};  // SERVOk driving ArduSub motor n
  // The RC channel (1..16) that drives motor n's output: the channel of the output itself gives
  // SERVOk_FUNCTION = 1 (RCPassThru), another one RCINc (50 + c). Channels 1..6 are ArduSub's
  // pilot axes, which MANUAL_CONTROL from any GCS also overrides: 9..16 keep them apart (see
  // README, to be checked in SITL).
  std::array<int, 8> rc_channels = {{1, 2, 3, 4, 5, 6, 7, 8}};
  // The ArduSub flight mode (custom_mode) the interface sets and confirms before it drives.
  // Thruster mode: MANUAL (19) only: the stack's own loops do all the control, and MANUAL has
  // no ArduSub controller, no mode-specific arming check (ALT_HOLD wants a healthy depth sensor,
  // GUIDED/AUTO a position estimate) and no mode failsafe of its own. Wrench mode: MANUAL (the
  // stack's depth and heading loops close through the wrench; default), STABILIZE (ArduSub
  // levels roll/pitch) or ALT_HOLD (ArduSub holds depth: the wrench's heave becomes a climb
  // demand, so the stack's depth loop should then be off).
  uint32_t flight_mode = 19;
  DepthConfig depth;
  std::string state_file;  // originals of a switch in progress (see ParamSwitch)
  // Throws std::invalid_argument naming the field, its value and the bound.
  void validate() const;
};

// ArduSub's flight mode names (ArduSub/mode.h Mode::Number); "MODE n" for an unknown number.
std::string arduSubModeName(uint32_t custom_mode);
// The number of an ArduSub mode name (MANUAL, STABILIZE, ...); throws std::invalid_argument
// naming the value and the known names.
uint32_t arduSubModeNumber(const std::string& name);

struct AutopilotStatus {
  double stamp = 0;
  bool armed = false;
  uint32_t custom_mode = 0;  // ArduSub flight mode number (0 STABILIZE, 2 ALT_HOLD, 19 MANUAL)
  uint8_t system_status = 0;
  double battery_voltage =
      std::numeric_limits<double>::quiet_NaN();  // V (NaN: unknown, no SYS_STATUS yet)
  double battery_current = std::numeric_limits<double>::quiet_NaN();  // A (NaN: unknown)
  int battery_remaining = -1;                                         // % (-1 unknown)
};

struct InterfaceAlert {
  enum class Kind {
    HeartbeatLost,
    SecondGcs,
    SwitchFailed,
    CommandFailed,
    FlightModeChanged,
    FlightModeFailed
  } kind;
  std::string text;
  bool stops_vehicle = false;
  double value = 0;
};

class VehicleInterface {
 public:
  using Clock = std::function<double()>;
  VehicleInterface(const InterfaceConfig& cfg, Clock clock = nullptr);
  ~VehicleInterface();

  // Opens the link and starts the passthrough switch.
  void start();
  // One cycle: reads the link (waiting at most timeout_ms), runs the state machines, sends the
  // heartbeat, the interval requests and the outputs.
  void spinOnce(int timeout_ms);
  // Neutral, disarm, restore, release; spins until done or timeout_s. True when the
  // parameters are restored (or were never changed) and the vehicle is disarmed.
  bool shutdown(double timeout_s);

  // The stack's RPMs in its thruster order (hrov_common ThrusterLayout). Throws
  // std::invalid_argument on a wrong count or a non-finite RPM (nothing applied).
  void setThrusterRpm(const std::vector<double>& rpm);
  // Wrench mode: surge, sway, heave (positive down, as FRD), yaw, each normalised to [-1, 1]
  // of ArduSub's full authority; a larger command is scaled down by one factor (direction
  // kept). Throws std::invalid_argument on a non-finite value (nothing applied).
  void setWrench(const std::array<double, 4>& xyzr);
  // The last MANUAL_CONTROL sent: x, y, z (0..1000, 500 neutral), r.
  std::array<int, 4> lastManualControl() const;
  // Sends MAV_CMD_COMPONENT_ARM_DISARM; false with a reason when refused locally.
  bool requestArm(bool arm, std::string* why = nullptr);
  void clearHold();  // the operator answered the stop-and-ask alert

  std::function<void(const AhrsSample&)> on_ahrs;
  std::function<void(double stamp, double depth_m)> on_depth;
  std::function<void(const AutopilotStatus&)> on_status;
  std::function<void(const InterfaceAlert&)> on_alert;
  std::function<void(const std::string&)> on_log;

  // Why the outputs are neutral now ("" when they follow the command).
  std::string neutralReason() const;
  ParamSwitch::State switchState() const;
  std::string switchFailure() const;
  bool heartbeatAlive() const;
  bool armed() const;
  bool held() const;
  // The wanted flight mode is the autopilot's (heartbeat) after our request or from the start.
  bool flightModeConfirmed() const;
  // "" or why the mode could not be set (refused, or not reached after the request).
  std::string flightModeFailure() const;
  double heartbeatAge() const;            // s since the last autopilot heartbeat (inf: none yet)
  std::array<double, 8> lastPwm() const;  // per ArduSub motor 1..8, as last sent
  LinkStats linkStats() const;
  std::array<int, 8> motorDirections() const;
  int localPort() const;  // of the link (tests)

 private:
  void handle(const mavlink_message_t& m);
  void handleForeign(const mavlink_message_t& m);
  void sendParamRequests();
  void sendHeartbeat();
  void sendCommand(uint16_t command, const std::array<float, 7>& p);
  void runCommands(double now);
  void sendOutputs(double now, bool force);
  void sendOverride(const std::array<uint16_t, 8>& pwm_by_output, bool release);
  std::string neutralReasonLocked(double now) const;
  void log(const std::string& s);
  void alert(InterfaceAlert::Kind k, const std::string& text, bool stops, double value = 0);
  void trackFlightMode(uint32_t custom_mode, double now);
  void runFlightMode(double now);
  std::string flightModeReasonLocked() const;

  struct PendingCommand {
    uint16_t command;
    std::array<float, 7> params;
    int tries = 0;
    double last_sent = -1e9;
    std::string what;
  };

  InterfaceConfig cfg_;
  Clock clock_;
  mutable std::mutex mu_;
  std::unique_ptr<MavlinkLink> link_;
  std::unique_ptr<ParamSwitch> switch_;
  DepthFromPressure depth_;
  BootClock boot_clock_;
  std::vector<PendingCommand> commands_;  // sent one at a time (COMMAND_ACK has no request id)
  double last_hb_sent_ = -1e9;
  double last_hb_rx_ = -1e9;
  bool hb_seen_ = false;
  bool hb_lost_ = false;
  bool held_ = false;
  std::string hold_reason_;
  bool armed_ = false;
  // The flight mode: Unknown until a heartbeat; Requested after DO_SET_MODE (until the deadline);
  // Confirmed; Lost after a change by someone else (asked again after the operator's answer);
  // Failed when refused or not reached.
  enum class FlightMode { Unknown, Requested, Confirmed, Lost, Failed };
  FlightMode fm_state_ = FlightMode::Unknown;
  double fm_deadline_ = 0;
  std::string fm_failure_;
  AutopilotStatus status_;
  std::vector<double> rpm_;
  std::array<double, 4> wrench_{};
  std::array<int, 4> last_manual_{{0, 0, 500, 0}};
  double rpm_stamp_ = -1e9;
  std::array<double, 8> last_pwm_{};
  double last_override_ = -1e9;
  std::array<int, 8> directions_{{1, 1, 1, 1, 1, 1, 1, 1}};
  std::set<int> foreign_gcs_reported_;
  bool intervals_requested_ = false;
  ParamSwitch::State reported_switch_ = ParamSwitch::State::Idle;
};

}  // namespace hrov_ardusub
