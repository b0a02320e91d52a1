// Tether supervisor (thesis chapter 5, section 5.5, section 7.1.2), ROS-free: the cable, its
// connection policy and the tension-emergency policy of the tether nodelet, with plain structs in
// and out (the nodelet converts messages and publishes; issue 16).
//
// Per control tick t (tick()): the cable is stepped from the previous tick to t with the vehicle
// state as its end condition (5.22), the queued inputs stamped before t are applied, then the
// outputs of the tick are computed: the cable wrench in {B} (5.23)-(5.25), exactly zero when
// disconnected, and the emergency (section 5.5.1) on the body-x force.
//
// The rules (each has a gtest in test/tether_supervisor_test.cpp):
//  - Connection follows the operational mode: tethered modes (AUV-T, ROV-T) connect the cable,
//    untethered ones disconnect it (on the first mode, then on every tethered/untethered change).
//    A mode stamped s takes effect at the first tick t > s (at the very first tick every queued
//    sample applies), so a run repeats whatever the arrival time of the message within the tick.
//  - A bench request (requestConnected) is applied at the next tick, after the modes.
//  - Emergency input: "measured" = the cable's body-x force of this tick; "estimated" = the newest
//    force estimate stamped before t (none yet: nothing is tested). The detector runs only while
//    connected in a tethered mode. On firing, TickResult::alert asks the mode machine for an alert.
//  - The alert is bound to the id of the mode machine's echo (onAlertEcho) of a tether-force
//    alert that arrives while the detector alerts; without an echo within node.alert_timeout_s
//    it counts as dismissed (the detector's re-arm rule applies).
//  - The answer is read back from the mode machine's state: the first mode sample with no pending
//    alert after the echo; an untethered mode = disconnect, a change from an autonomous to a
//    non-autonomous mode = switch to ROV, otherwise dismiss.
//  - Disconnecting while alerting answers the alert with disconnect; connecting re-solves the
//    statics and re-arms the detector.
//  - A new ship position (setShip, more than 1 cm away) or a first vehicle state more than 1 mm
//    from the initial one re-solves the statics at the next tick.
//  - Fail safe: a non-finite cable state stops the cable model (not stepped any more) and
//    disconnects it (zero force) until a reconnection or a re-solve succeeds; any other error of
//    a tick disconnects. A non-finite vehicle state is ignored (TickResult::ignored).
#pragma once

#include "hrov_tether/emergency_detector.h"
#include "hrov_tether/tether_cable.h"
#include "hrov_tether/tether_config.h"

#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hrov_tether {

/// Operational modes, numbered as hrov_msgs/OperationalMode (the nodelet passes the number).
enum class OperationalMode : uint8_t {
  kUnknown = 0,
  kAuvUntethered = 1,
  kRovUntethered = 2,
  kAuvTethered = 3,
  kRovTethered = 4
};
bool tetheredMode(OperationalMode m);
bool autonomousMode(OperationalMode m);

/// One sample of the mode machine's state (/hrov/mode).
struct ModeInput {
  double stamp = 0.0;
  OperationalMode mode = OperationalMode::kUnknown;
  bool stopped = false;
  uint32_t pending_alert = 0;  // id of the alert the mode machine waits an answer for, 0 = none
};

/// The vehicle at a tick: position NED, body velocity (FRD) and the rotation {B} -> {I}.
struct VehicleSample {
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();  // u, v, w
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  double yaw_rate_rad_s = 0.0;  // r
};

struct LogLine {
  enum Level { kInfo, kWarn, kError } level;
  std::string text;
};

/// An alert to request from the mode machine (TYPE_TETHER_FORCE, stops the vehicle).
struct AlertRequest {
  double fx_body_N = 0.0;
  std::string text;
};

struct TickResult {
  bool ignored = false;  // non-finite vehicle state: nothing done (acknowledge the tick only)
  bool connected = false;
  Vector6d wrench_body = Vector6d::Zero();  // (5.23)-(5.24), {B} FRD; zero when disconnected
  Eigen::Vector3d force_ned = Eigen::Vector3d::Zero();  // zero when disconnected
  double tension_N = 0.0;                               // |force|
  double ship_tension_N = 0.0;
  double span_m = 0.0;          // ship end -> attachment point, 0 if disconnected
  double lowest_depth_m = 0.0;  // of the last published shape
  std::string detector_state;
  std::optional<AlertRequest> alert;
  bool shape_due = false;
  std::vector<Eigen::Vector3d> shape;     // NED, when shape_due
  std::vector<bool> connected_published;  // values to publish on the connected topic, in order
  std::vector<LogLine> log;
};

struct InitResult {
  StaticSolveReport report;
  double wall_s = 0.0;
  Eigen::Vector3d force_ned = Eigen::Vector3d::Zero();
  double span_m = 0.0, lowest_z_m = 0.0;
  std::string summary;  // one log line: ship end, vehicle, span, method, cost, force, lowest point
};

/// The vehicle's initial pose as given to the simulator (NED m, yaw in degrees, wrapped to
/// [-pi, pi]), zero velocity: the end condition of the static equilibrium before the first tick.
VehicleState initialVehicleState(double north_m, double east_m, double depth_m, double yaw_deg);

class TetherSupervisor {
 public:
  /// Validates and builds the cable and the detector (throws on a bad configuration). `ship` is
  /// the ship end (NED), `initial` the vehicle's pose given to the simulator.
  TetherSupervisor(const TetherConfig& cfg, const Eigen::Vector3d& ship,
                   const VehicleState& initial);
  ~TetherSupervisor();

  /// The static equilibrium before the first tick (throws when it fails).
  InitResult initialize();
  /// initialize()'s geometric checks alone (the cable's reach from the ship to the initial
  /// pose), without the solve: throws what initialize() would for a bad geometry.
  void checkStart() const;

  // Inputs, queued in arrival order and applied at the tick that follows their stamp.
  void onMode(const ModeInput& m);
  void onAlertEcho(double stamp, uint32_t alert_id);
  /// A force-estimate sample (estimated source). Returns false (ignored) if fx is not finite.
  bool onEstimate(double stamp, double fx_body_N);
  /// The ship end moved (x, y NED; the depth is node.ship_depth_m): true when it differs by more
  /// than 1 cm, then the statics are re-solved at the next tick.
  bool setShip(double north_m, double east_m);
  /// Bench connect/disconnect, applied at the next tick.
  void requestConnected(bool on);

  TickResult tick(double t, const VehicleSample& v);

  bool connected() const;
  bool estimated() const { return estimated_; }
  const Eigen::Vector3d& ship() const { return ship_; }
  const TetherConfig& config() const { return cfg_; }
  DetectorState detectorState() const { return detector_->state(); }
  uint32_t alertId() const { return alert_id_; }

 private:
  struct Queued {
    double stamp;
    ModeInput mode;
    uint32_t echo_id;  // != 0: the echo of a tether alert with this id, not a mode sample
  };
  void enqueue(Queued q);
  StaticSolveOptions solveOptions() const;
  void step(double t, const VehicleState& v, TickResult& out);
  void setConnected(bool on, const VehicleState& v, const char* why, TickResult& out);
  void applyModes(double t, bool first, TickResult& out);
  std::optional<double> emergencyInput(double t, double fx_measured);
  void outputs(double t, const Eigen::Matrix3d& R, TickResult& out);

  TetherConfig cfg_;
  std::unique_ptr<TetherCable> cable_;
  std::unique_ptr<TensionEmergencyDetector> detector_;
  Eigen::Vector3d ship_ = Eigen::Vector3d::Zero();
  VehicleState init_vehicle_, vehicle_;
  bool estimated_ = false;
  bool reinit_ = false, have_mode_ = false;
  bool failed_ =
      false;  // numerical failure of the cable (NonFiniteStateError): not stepped, zero force
  ModeInput mode_;
  std::deque<Queued> queue_;
  std::optional<bool> bench_request_;
  std::deque<std::pair<double, double>> estimates_;  // (stamp, Fx), arrival order
  std::optional<double> estimate_fx_;
  uint32_t alert_id_ = 0;
  double alert_time_ = 0.0;
  double last_t_ = -1.0, next_shape_t_ = 0.0, last_lowest_ = 0.0;
  double step_wall_ = 0.0, stepped_sim_ = 0.0, last_report_ = 0.0;
};

}  // namespace hrov_tether
