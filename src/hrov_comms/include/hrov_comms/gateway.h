// Vehicle and topside gateways of the acoustic virtual tether (thesis 7.2, 7.3.2, App. A),
// ROS-free. Each turns its inputs into burst frames (gateway schema: Tables A.2/A.3 +
// extensions) for its ModemLink end, and the frames it receives back into outputs, so that
// the operator side does not depend on which link carries them.
//
// A gateway is driven by its owner from one thread: the on*() setters store the latest input
// (as the ROS subscriptions did), tick(now) does one step and returns what to publish, in
// order, plus the log lines of the step. The ROS layer (src/ros/acoustic_gateways.cpp) only
// converts messages (src/ros/msg_conversion.h) and publishes.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hrov_comms/fragment.h"
#include "hrov_comms/frame_schedule.h"
#include "hrov_comms/gateway_types.h"
#include "hrov_comms/geo.h"
#include "hrov_comms/link_watch.h"
#include "hrov_comms/modem.h"
#include "hrov_comms/schema.h"
#include "hrov_comms/vq_codec.h"

namespace hrov_comms {

// What both gateways share: schema, key, VQ codebook, frame configuration, geodetic origin.
struct SharedOptions {
  std::string schema_file;  // "" = config/gateway_schema.yaml
  std::string key_file = "~/.hrov/link.key";
  bool create_key_if_missing = false;
  std::string codebook_file;  // "" = config/vq_codebook.bin
  int mac_bits = FrameConfig{}.mac_bits;
  GeoOrigin geo;
};

struct GatewayShared {
  std::shared_ptr<Schema> schema;
  Key key;
  FrameConfig frame;
  std::shared_ptr<vq::Codebook> codebook;  // null if the codebook file is missing
  std::shared_ptr<vq::FanMask> mask;
  GeoOrigin geo;
  // Loads the files; creates the key when allowed. Warnings (a key created, no codebook) go
  // to `logs`. Throws on a missing key (not allowed to create) or a bad schema.
  static GatewayShared load(const SharedOptions& o, std::vector<LogLine>* logs = nullptr);
};

// The joystick_valid extension of Table A.2 (6 bits: 1 surge, 2 sway, 4 heave, 8 yaw rate,
// 16 yaw, 32 depth) to the References flags, and back.
void setJoystickValid(int mask, RefsData& r);
int joystickValidMask(const RefsData& r);

// Whether the vehicle gateway re-publishes the operator's joystick references (untethered,
// the acoustic link carries them): in ROV-UNT and in CO-UNT (AUV-UNT with a DOF mask, issue 21).
bool joystickOverAcoustic(const ModeData& m);

// The mode request of an operator frame (operational_mode_flag + the dof_mask extension,
// issue 21). Empty when q is filled with a valid request, else why the frame's request is
// refused: a mask without a mode, a mode outside 1..4, a mask outside [0, 15] or not an
// integer, or a mask on a ROV mode (hrov_fsm::checkMask). q is left alone then.
std::string modeRequestFromFrame(bool has_mode, double mode, bool has_mask, double mask,
                                 ModeRequestData& q);

// The answer the vehicle gives to its pending alert from the 1-bit obstacle_emergency_response
// of Table A.2 and the gateway's surface bit (issue 19): surface when asked and offered,
// switch_to_rov when asked and offered, else the first offered of continue, dismiss,
// acknowledge, else the alert's first option ("" when it has none).
std::string alertAnswerOption(const AlertData& alert, bool to_rov, bool surface = false);

// The Table A.3 alarm of a pending (non-proximity) alert, with the gateway's surface_offered
// bit set when the alert offers "surface" (the fault alerts, issue 19).
void setEmergencyRequest(Message& m, const AlertData& alert);

// Log throttling on the step's time (what ROS_*_THROTTLE did on the simulation clock).
class LogThrottle {
 public:
  bool allow(const std::string& key, double period_s, double now);

 private:
  std::map<std::string, double> last_;
};

class GatewayBase {
 public:
  GatewayBase(std::shared_ptr<GatewayShared> shared, ModemLink& modem, Direction tx,
              const ScheduleOptions& schedule);
  virtual ~GatewayBase() = default;
  const ScheduleOptions& schedule() const { return schedule_.options(); }
  uint64_t framesSent() const { return frames_sent_; }
  uint64_t framesReceived() const { return frames_received_; }
  uint64_t framesRejected() const { return frames_rejected_; }
  uint64_t sendErrors() const { return send_errors_; }

 protected:
  struct Sent {
    uint32_t sequence = 0;
    size_t packets_left = 0;
    bool failed = false;
    std::string reason;
    std::function<void(bool)> on_done;  // called once with delivered / failed
    LinkStatsData stats;
  };
  // Encodes, fragments and queues a frame; outputs SENT stats. Returns false (and counts) if
  // the modem refused it. on_done(delivered) is called once the modem has reported on it.
  bool sendFrame(const Message& msg, PacketKind kind, size_t budget_bytes, double now,
                 std::function<void(bool)> on_done = {});
  struct Received {
    uint32_t sequence;
    Message message;
  };
  // Polls the modem; returns the accepted messages (REJECTED/DELIVERED/FAILED stats output).
  std::vector<Received> pollModem(double now);
  Direction txDir() const { return tx_; }
  Direction rxDir() const {
    return tx_ == Direction::kOperatorToVehicle ? Direction::kVehicleToOperator
                                                : Direction::kOperatorToVehicle;
  }
  const DirectionSchema& txSchema() const { return shared_->schema->direction(tx_); }
  const DirectionSchema& rxSchema() const { return shared_->schema->direction(rxDir()); }
  void emitStats(LinkStatsData s, double now);
  void log(LogLine::Level level, const std::string& text) { out_.logs.push_back({level, text}); }
  // A log line at most once per period_s per key.
  void logThrottled(LogLine::Level level, const std::string& key, double period_s, double now,
                    const std::string& text);
  template <class T>
  void emit(T&& v) {
    out_.outputs.emplace_back(std::forward<T>(v));
  }
  StepOutput takeOutput();

  FrameSchedule schedule_;
  std::shared_ptr<GatewayShared> shared_;
  ModemLink& modem_;
  Direction tx_;
  LinkSender sender_;
  LinkReceiver receiver_;
  std::map<uint32_t, std::shared_ptr<Sent>> by_packet_;
  uint64_t frames_sent_ = 0, frames_received_ = 0, frames_rejected_ = 0, send_errors_ = 0;
  StepOutput out_;
  LogThrottle throttle_;
};

struct VehicleOptions {
  // Frame every 3 s (section 7.3.2) at phase 0. Budget 1800 B: the thesis gives the period and
  // the 8 kbit/s burst rate (sections 4.1, 7.3.2) but no byte count; 1800 B is 1.8 s of the
  // 3 s period on the air, the topside's 600 B frame another 0.6 s, which leaves 0.6 s for the
  // packet overheads, acknowledgements and propagation of the half-duplex channel. Table A.3's
  // fixed fields take about 25 B of it, the image gets the rest. (config/acoustic.yaml ships
  // the same value.)
  ScheduleOptions schedule{3.0, 0.0, 1800};
  double joystick_rate_hz = 10.0;   // re-publication of the last references (section 7.3.2)
  double joystick_timeout_s = 5.0;  // none for this long: stop re-publishing (section 7.3.2)
  bool instant_alerts = true;
  bool images = true;
  double ratio_field_scale = 10.0;  // debt_compression_ratio field = ratio / scale
  // No operator frame for this long while untethered: fault link_silent (issue 19). Five
  // topside frames (3 s period): the 10 s blackout of virtual_tether_blackout is an outage the
  // link rides through, not a fault.
  double link_silence_s = 15.0;
};

// In the vehicle manager: the vehicle's state -> vehicle-to-operator frames; operator-to-vehicle
// frames -> commands, references, requests and answers for the vehicle.
class VehicleGateway : public GatewayBase {
 public:
  VehicleGateway(std::shared_ptr<GatewayShared> shared, ModemLink& modem, const VehicleOptions& o);

  void onNav(const NavData& n) { nav_ = n; }
  void onMode(const ModeData& m) { mode_ = m; }
  void onTask(const TaskData& t) { task_ = t; }
  void onAlert(const AlertData& a) { alert_ = a; }
  void onConfirmation(const ModeConfirmationData& c) { confirmations_.push_back(c); }
  void onControlError(const std::string& e) { errors_.push_back(e); }
  // Closest obstacle distance (+inf when none) and when it arrived.
  void onObstacle(double time, double distance) { obstacle_ = std::make_pair(time, distance); }
  // Image request of the wired link (tethered), applied on the next tick.
  void onWiredImageRequest(const ImageRequestData& r) { wired_request_ = r; }
  void onSonarImage(const ImageData& im) { sonar_ = im; }
  void onCameraImage(const ImageData& im) { camera_ = im; }

  StepOutput tick(double now);

  // State, for tests.
  int imageKind() const { return image_kind_; }
  double cameraRatio() const { return ratio_; }
  const std::string& taskName() const { return task_name_; }
  std::optional<bool> taskFlag() const { return task_flag_; }
  bool linkSilent() const { return silence_.silent(); }

 private:
  bool untethered() const;
  void apply(const Message& m, double now);
  void applyImageRequest(const ImageRequestData& r);
  void sendState(double now);
  void sendInstantAlert(double now);
  bool addImage(Message& m, size_t room, double now);
  void checkLink(double now);

  VehicleOptions o_;
  LinkSilence silence_;  // operator frames heard (link_watch.h)
  // inputs
  std::optional<NavData> nav_;
  std::optional<ModeData> mode_;
  std::optional<TaskData> task_;
  std::optional<AlertData> alert_;
  std::optional<ImageData> sonar_, camera_;
  std::optional<std::pair<double, double>> obstacle_;  // (time, distance)
  std::optional<ImageRequestData> wired_request_;
  std::vector<ModeConfirmationData> confirmations_;
  std::vector<std::string> errors_;
  // state
  std::optional<RefsData> joy_;
  double joy_rx_ = -1e9, joy_pub_ = -1e9;
  bool joy_stopped_logged_ = true;
  uint32_t request_seq_ = 1000000;  // ids of mode requests made for the acoustic link
  uint32_t pending_request_ = 0;
  std::optional<bool> confirmation_;  // to send in the next frame
  int task_flag_frames_ = 0;          // frames still to carry task_flag
  std::optional<bool> task_flag_;
  std::string task_name_;  // task received over the link (or adopted from the cable)
  uint32_t alert_sent_instant_ = 0;
  int image_kind_ = -1;  // requested: -1 none, 0 sonar, 1 camera
  double ratio_ = 0;     // camera compression ratio (1:ratio)
  bool roi_on_ = false;
  int roi_shift_ = 0, roi_[4] = {0, 0, 0, 0};
  uint32_t wp_count_ = 0;
  std::optional<bool> avoidance_applied_;  // last obstacle_avoidance_flag output from a frame
};

struct TopsideOptions {
  ScheduleOptions schedule{3.0, 1.5, 1000};  // half a period after the vehicle
  size_t mission_budget_bytes = 8000;
  double joystick_active_s = 1.0;
  bool publish_when_tethered = false;
  int image_kind = -1;  // request before the first ImageRequest: -1 none, 0 sonar, 1 camera
  double compression_ratio = 500;
  double ratio_field_scale = 10.0;
  int roi_shift = 4;
  std::vector<int> roi;  // [x0, y0, x1, y1] or empty
};

// On the operator side: the console's commands -> operator-to-vehicle frames; vehicle-to-
// operator frames -> the /topside topics of the wired link.
class TopsideGateway : public GatewayBase {
 public:
  TopsideGateway(std::shared_ptr<GatewayShared> shared, ModemLink& modem, const TopsideOptions& o);

  void onWaypoint(const WaypointData& w);
  void onMission(const MissionData& m);
  void onModeRequest(const ModeRequestData& r) { mode_req_ = r; }
  void onAlertAnswer(const AlertAnswer& a) { answer_ = a; }
  void onJoystick(const RefsData& r, double time) {
    joy_ = r;
    joy_rx_ = time;
  }
  void onTaskCommand(const std::string& command) {
    if (command == "abort") abort_ = true;
  }
  // False (with a log line) for an unknown source.
  bool onImageRequest(const ImageRequestData& r);
  void onAvoidanceEnable(bool on) { avoidance_ = on; }
  void setShip(const Vec3& ship_ned) { ship_ = ship_ned; }
  // Whether a decoded image of that kind (0 sonar, 1 camera) is wanted (someone subscribes);
  // the compressed LinkImage is output in every case.
  void setDecodeWanted(std::function<bool(int)> wanted) { decode_wanted_ = std::move(wanted); }

  StepOutput tick(double now);

  uint32_t pendingAlertId() const { return alert_id_; }
  bool taskAssociated() const { return task_associated_; }

 private:
  void apply(const Message& m, uint32_t sequence, double now);
  void outputImage(const Message& m, uint32_t sequence, double now);
  void sendCommands(double now);

  TopsideOptions o_;
  std::function<bool(int)> decode_wanted_;
  // pending one-shot commands (sent until the modem reports them delivered)
  std::optional<WaypointData> waypoint_;
  std::optional<MissionData> mission_;
  std::optional<ModeRequestData> mode_req_;
  std::optional<AlertAnswer> answer_;
  bool abort_ = false;
  std::optional<RefsData> joy_;
  double joy_rx_ = -1e9;
  std::optional<Vec3> ship_;
  int image_kind_ = -1;
  double ratio_ = 500;
  bool roi_on_ = false;
  int roi_shift_ = 4, roi_[4] = {0, 0, 0, 0};
  std::optional<bool> avoidance_;
  bool in_flight_ = false;  // a command frame is on the air: wait for its notification
  std::string task_name_;
  uint8_t task_type_ = 0;
  bool task_associated_ = false;
  uint32_t last_request_id_ = 0;
  uint8_t last_request_mode_ = 0;
  // Alerts this gateway raises from the frames' flags (Table A.3 carries no alert id) are
  // numbered from 2^20 up: the vehicle's own ids (hrov_fsm, relayed by the cable while
  // tethered) count from 1, and an operator that already saw the cable's alert 1 must not take
  // the link's first alert for it (the answer goes back without the id anyway).
  static constexpr uint32_t kFirstLinkAlertId = 1u << 20;
  uint32_t alert_id_ = 0, next_alert_id_ = kFirstLinkAlertId;
  int alert_type_ = -1;
  bool alert_surface_ = false;  // the pending link alert offers "surface" (issue 19)
  uint8_t vehicle_mode_ = 0;
};

}  // namespace hrov_comms
