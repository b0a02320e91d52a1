// Gateways of the acoustic virtual tether (ROS-free); see gateway.h and README.md "Gateways".
#include "hrov_comms/gateway.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "hrov_common/angles.h"
#include "hrov_comms/crypto.h"
#include "hrov_comms/debt_codec.h"
#include "hrov_comms/image_fitter.h"
#include "hrov_fsm/mode_machine.h"

namespace hrov_comms {

namespace {
// Table A.2/A.3 carry angles and rates in degrees. Radians -> degrees is x * kRadToDeg;
// degrees -> radians is x / kRadToDeg (not x * kDegToRad: the division by the same constant
// keeps the decoded values bit-identical to those of the link's first implementation).
using hrov::clamp;
using hrov::kRadToDeg;

std::string expandHome(const std::string& p) {
  if (!p.empty() && p[0] == '~') {
    const char* h = std::getenv("HOME");
    return std::string(h ? h : "") + p.substr(1);
  }
  return p;
}

const char* modeName(int m) {
  switch (m) {
    case mode::kAuvUnt:
      return "AUV-UNT";
    case mode::kRovUnt:
      return "ROV-UNT";
    case mode::kAuvT:
      return "AUV-T";
    case mode::kRovT:
      return "ROV-T";
  }
  return "?";
}

bool finite(double v) { return std::isfinite(v); }
}  // namespace

GatewayShared GatewayShared::load(const SharedOptions& o, std::vector<LogLine>* logs) {
  GatewayShared g;
  std::string schema_file = o.schema_file;
  if (schema_file.empty()) {
    const std::string def = defaultSchemaPath();
    schema_file = def.substr(0, def.rfind('/') + 1) + "gateway_schema.yaml";
  }
  g.schema = std::make_shared<Schema>(Schema::loadFile(schema_file));
  const std::string key_file = expandHome(o.key_file);
  struct stat st;
  if (::stat(key_file.c_str(), &st) != 0) {
    if (!o.create_key_if_missing)
      throw std::runtime_error("key file " + key_file +
                               " not found: create it with `rosrun hrov_comms hrov_codec keygen " +
                               key_file + "` and copy it to both ends");
    const std::string dir = key_file.substr(0, key_file.rfind('/'));
    if (!dir.empty()) ::mkdir(dir.c_str(), 0700);
    saveKeyFile(key_file, generateKey(), false);
    if (logs)
      logs->push_back({LogLine::kWarn, "acoustic: created a new link key " + key_file +
                                           " (simulation: both ends read it)"});
  }
  g.key = loadKeyFile(key_file);
  g.frame.mac_bits = o.mac_bits;
  const std::string codebook_file =
      o.codebook_file.empty() ? vq::defaultCodebookPath() : o.codebook_file;
  try {
    g.codebook = std::make_shared<vq::Codebook>(vq::Codebook::load(codebook_file));
    g.mask = std::make_shared<vq::FanMask>();
    g.frame.codebook_id = g.codebook->id();
  } catch (const std::exception& e) {
    if (logs)
      logs->push_back({LogLine::kWarn, std::string("acoustic: no VQ codebook (") + e.what() +
                                           "): sonar images are not sent"});
  }
  g.geo = o.geo;
  g.frame.validate();
  return g;
}

void setJoystickValid(int mask, RefsData& r) {
  r.surge_valid = (mask & 1) != 0;
  r.sway_valid = (mask & 2) != 0;
  r.heave_valid = (mask & 4) != 0;
  r.yaw_rate_valid = (mask & 8) != 0;
  r.yaw_valid = (mask & 16) != 0;
  r.depth_valid = (mask & 32) != 0;
}

int joystickValidMask(const RefsData& r) {
  return (r.surge_valid ? 1 : 0) | (r.sway_valid ? 2 : 0) | (r.heave_valid ? 4 : 0) |
         (r.yaw_rate_valid ? 8 : 0) | (r.yaw_valid ? 16 : 0) | (r.depth_valid ? 32 : 0);
}

bool joystickOverAcoustic(const ModeData& m) {
  return m.mode == mode::kRovUnt || (m.mode == mode::kAuvUnt && m.dof_mask != 0);
}

std::string modeRequestFromFrame(bool has_mode, double md, bool has_mask, double mask,
                                 ModeRequestData& q) {
  if (!has_mode)
    return has_mask ? "dof_mask without operational_mode_flag: no mode request to apply it to"
                    : "no mode request";
  const double m_int = std::round(md), k_int = has_mask ? std::round(mask) : 0.0;
  if (!std::isfinite(md) || m_int != md || m_int < 1 || m_int > 4)
    return "operational_mode_flag = " + std::to_string(md) + " outside 1..4";
  if (has_mask && (!std::isfinite(mask) || k_int != mask))
    return "dof_mask = " + std::to_string(mask) + " is not an integer in [0, 15]";
  const auto mv = hrov_fsm::modeFromValue(static_cast<int>(m_int));
  const std::string bad = hrov_fsm::checkMask(*mv, static_cast<int>(k_int));
  if (!bad.empty()) return bad;
  q.mode = static_cast<uint8_t>(m_int);
  q.dof_mask = static_cast<uint8_t>(k_int);
  return "";
}

namespace {
bool offers(const AlertData& alert, const char* option) {
  return std::find(alert.options.begin(), alert.options.end(), option) != alert.options.end();
}
}  // namespace

std::string alertAnswerOption(const AlertData& alert, bool to_rov, bool surface) {
  if (surface && offers(alert, "surface")) return "surface";
  if (to_rov && offers(alert, "switch_to_rov")) return "switch_to_rov";
  for (const char* o : {"continue", "dismiss", "acknowledge"})
    if (offers(alert, o)) return o;
  return alert.options.empty() ? std::string() : alert.options.front();
}

void setEmergencyRequest(Message& m, const AlertData& alert) {
  m.set("emergency_request", "value", 1);
  m.set("emergency_request", "surface_offered", offers(alert, "surface") ? 1 : 0);
}

bool LogThrottle::allow(const std::string& key, double period_s, double now) {
  auto it = last_.find(key);
  if (it != last_.end() && now - it->second < period_s && now >= it->second) return false;
  last_[key] = now;
  return true;
}

// ------------------------------------------------------------------------------ base

GatewayBase::GatewayBase(std::shared_ptr<GatewayShared> shared, ModemLink& modem, Direction tx,
                         const ScheduleOptions& schedule)
    : schedule_(schedule),
      shared_(std::move(shared)),
      modem_(modem),
      tx_(tx),
      sender_(*shared_->schema, tx, shared_->key, shared_->frame),
      receiver_(*shared_->schema,
                tx == Direction::kOperatorToVehicle ? Direction::kVehicleToOperator
                                                    : Direction::kOperatorToVehicle,
                shared_->key, shared_->frame) {
  if (!(schedule.period_s > 0)) throw std::invalid_argument("period_s must be > 0");
  if (!std::isfinite(schedule.phase_s)) throw std::invalid_argument("phase_s must be finite");
}

StepOutput GatewayBase::takeOutput() {
  StepOutput o = std::move(out_);
  out_ = StepOutput();
  return o;
}

void GatewayBase::logThrottled(LogLine::Level level, const std::string& key, double period_s,
                               double now, const std::string& text) {
  if (throttle_.allow(key, period_s, now)) log(level, text);
}

void GatewayBase::emitStats(LinkStatsData s, double now) {
  s.stamp = std::max(0.0, now);
  emit(std::move(s));
}

bool GatewayBase::sendFrame(const Message& msg, PacketKind kind, size_t budget_bytes, double now,
                            std::function<void(bool)> on_done) {
  EncodedFrame info;
  std::vector<std::vector<uint8_t>> packets;
  try {
    packets = sender_.send(msg, modem_.maxPacketBytes(kind), &info);
  } catch (const std::exception& e) {
    ++send_errors_;
    logThrottled(
        LogLine::kError, "encode", 5.0, now,
        std::string("acoustic: cannot encode a ") + directionName(tx_) + " frame: " + e.what());
    if (on_done) on_done(false);
    return false;
  }
  auto sent = std::make_shared<Sent>();
  sent->sequence = info.sequence;
  sent->on_done = std::move(on_done);
  LinkStatsData& s = sent->stats;
  s.direction = static_cast<uint8_t>(tx_);
  s.instant = kind == PacketKind::kInstant;
  s.sequence = info.sequence;
  s.frame_bytes = static_cast<uint32_t>(info.bytes.size());
  s.body_bits = static_cast<uint32_t>(info.body_bits);
  s.budget_bytes = static_cast<uint32_t>(budget_bytes);
  s.packets = static_cast<uint32_t>(packets.size());
  const auto& ds = txSchema();
  for (size_t g = 0; g < ds.groups.size(); ++g)
    if (g < info.group_bits.size() && msg.has(g)) {
      s.groups.push_back(ds.groups[g].name);
      s.group_bits.push_back(static_cast<uint32_t>(info.group_bits[g]));
    }
  // airtime at the nominal rates (S2C: 8 kbit/s burst, 1 kbit/s instant), overheads excluded
  s.airtime_s = 8.0 * info.bytes.size() / (kind == PacketKind::kBurst ? 8000.0 : 1000.0);
  try {
    for (const auto& p : packets) {
      by_packet_[modem_.send(kind, p)] = sent;
      ++sent->packets_left;
    }
  } catch (const std::exception& e) {
    ++send_errors_;
    logThrottled(LogLine::kWarn, "refused", 5.0, now,
                 std::string("acoustic: modem refused a frame: ") + e.what());
    sent->failed = true;
    sent->reason = e.what();
    if (sent->packets_left == 0) {
      s.event = link_event::kFailed;
      s.reason = e.what();
      emitStats(s, now);
      if (sent->on_done) sent->on_done(false);
      return false;
    }
  }
  ++frames_sent_;
  s.event = link_event::kSent;
  emitStats(s, now);
  return true;
}

std::vector<GatewayBase::Received> GatewayBase::pollModem(double now) {
  std::vector<Received> out;
  std::vector<ModemEvent> evs;
  try {
    evs = modem_.poll(now);
  } catch (const std::exception& e) {
    logThrottled(LogLine::kError, "poll", 5.0, now,
                 std::string("acoustic: modem poll: ") + e.what());
  }
  for (ModemEvent& ev : evs) {
    if (ev.type == ModemEvent::kReceived) {
      std::optional<DecodeResult> r = receiver_.receive(ev.data, now);
      if (!r) continue;  // fragment stored
      LinkStatsData s;
      s.direction = static_cast<uint8_t>(rxDir());
      s.instant = ev.kind == PacketKind::kInstant;
      s.sequence = r->sequence;
      s.frame_bytes = static_cast<uint32_t>(r->frame_bytes);
      if (r->ok()) {
        ++frames_received_;
        s.event = link_event::kReceived;
        s.body_bits = static_cast<uint32_t>(r->body_bits);
        const auto& ds = rxSchema();
        for (size_t g = 0; g < ds.groups.size(); ++g)
          if (r->message->has(g)) {
            s.groups.push_back(ds.groups[g].name);
            s.group_bits.push_back(
                static_cast<uint32_t>(g < r->group_bits.size() ? r->group_bits[g] : 0));
          }
        out.push_back(Received{r->sequence, std::move(*r->message)});
      } else {
        ++frames_rejected_;
        s.event = link_event::kRejected;
        s.reason = std::string(reasonName(r->reason)) + ": " + r->detail;
      }
      emitStats(s, now);
      continue;
    }
    auto it = by_packet_.find(ev.id);
    if (it == by_packet_.end()) continue;
    std::shared_ptr<Sent> sent = it->second;
    by_packet_.erase(it);
    if (ev.type == ModemEvent::kFailed) {
      sent->failed = true;
      sent->reason = ev.reason;
    }
    if (sent->packets_left > 0) --sent->packets_left;
    if (sent->packets_left == 0) {
      LinkStatsData s = sent->stats;
      s.event = sent->failed ? link_event::kFailed : link_event::kDelivered;
      s.reason = sent->reason;
      emitStats(s, now);
      if (sent->on_done) sent->on_done(!sent->failed);
    }
  }
  receiver_.expire(now);
  return out;
}

// ------------------------------------------------------------------------------ vehicle

VehicleGateway::VehicleGateway(std::shared_ptr<GatewayShared> shared, ModemLink& modem,
                               const VehicleOptions& o)
    : GatewayBase(std::move(shared), modem, Direction::kVehicleToOperator, o.schedule),
      o_(o),
      silence_(o.link_silence_s) {
  if (!(o_.joystick_rate_hz > 0) || !(o_.joystick_timeout_s > 0))
    throw std::invalid_argument("vehicle/joystick_rate_hz and joystick_timeout_s must be > 0");
  if (!(o_.ratio_field_scale > 0))
    throw std::invalid_argument("vehicle/ratio_field_scale must be > 0");
}

bool VehicleGateway::untethered() const {
  return mode_ && (mode_->mode == mode::kAuvUnt || mode_->mode == mode::kRovUnt);
}

void VehicleGateway::applyImageRequest(const ImageRequestData& r) {
  image_kind_ = r.source == image_source::kCamera ? 1 : 0;
  ratio_ =
      std::isfinite(r.compression_ratio) && r.compression_ratio > 0 ? r.compression_ratio : 0.0;
  roi_on_ = r.roi_enabled && r.x1 > r.x0 && r.y1 > r.y0;
  roi_[0] = r.x0;
  roi_[1] = r.y0;
  roi_[2] = r.x1;
  roi_[3] = r.y1;
  roi_shift_ = std::min<int>(r.roi_shift, 100);
}

StepOutput VehicleGateway::tick(double now) {
  if (wired_request_) {
    applyImageRequest(*wired_request_);
    wired_request_.reset();
  }
  for (const Received& r : pollModem(now)) {
    silence_.heard(now);
    apply(r.message, now);
  }
  checkLink(now);
  // confirmations of the mode requests that came over this link
  for (const auto& c : confirmations_)
    if (pending_request_ != 0 && c.request_id == pending_request_) {
      confirmation_ = c.accepted;
      pending_request_ = 0;
    }
  confirmations_.clear();
  // Task-flag state machine (Table A.3 task_flag: "the vehicle has received the mission file
  // or waypoint target"). A task the vehicle runs from the wired link (tethered) is the
  // operator's task as well: adopt its name and confirm it, so that after a disconnect its
  // state keeps reaching the operator over this link (thesis 7.3.5). The flag goes out in two
  // frames: 1 once the task runs, 0 once the controller reports it rejected.
  if (!untethered() && task_ && task_->state == task::kStateRunning && !task_->name.empty() &&
      task_->name != task_name_) {
    task_name_ = task_->name;
    task_flag_.reset();
  }
  if (!task_name_.empty()) {
    if (task_ && task_->name == task_name_ && task_->state == task::kStateRunning && !task_flag_) {
      task_flag_ = true;
      task_flag_frames_ = 2;
    }
    for (const auto& e : errors_)
      if (e.find(task_name_) != std::string::npos || e.find("rejected") != std::string::npos) {
        task_flag_ = false;
        task_flag_frames_ = 2;
      }
  }
  errors_.clear();
  // Joystick references: re-published at 10 Hz while fresh (section 7.3.2); with none received
  // for joystick_timeout_s the gateway stops publishing, the references selection sees the
  // joystick go stale (source_timeout_s) and selects STOP.
  if (joy_ && mode_ && joystickOverAcoustic(*mode_)) {
    if (now - joy_rx_ <= o_.joystick_timeout_s) {
      if (now - joy_pub_ >= 1.0 / o_.joystick_rate_hz - 1e-6) {
        RefsData r = *joy_;
        r.stamp = now;
        emit(r);
        joy_pub_ = now;
        joy_stopped_logged_ = false;
      }
    } else if (!joy_stopped_logged_) {
      char buf[128];
      std::snprintf(
          buf, sizeof buf,
          "acoustic: no joystick references for %.1f s: stopped re-publishing (vehicle stops)",
          now - joy_rx_);
      log(LogLine::kWarn, buf);
      joy_stopped_logged_ = true;
    }
  }
  // instant message for a new stopping alert (lower latency than the next burst frame)
  if (o_.instant_alerts && alert_ && alert_->id != alert_sent_instant_ && untethered() &&
      mode_->pending_alert == alert_->id)
    sendInstantAlert(now);
  if (schedule_.due(now) && nav_) sendState(now);
  return takeOutput();
}

// Link silence (issue 19): no operator frame for link_silence_s while untethered is a fault
// found on the vehicle side, from the frames that arrived only (FaultDetection link_silent);
// the control nodelet raises the alert proposing the way out through the modes. In ROV-UNT
// the joystick's own timeout (joystick_timeout_s) has stopped the vehicle by then.
void VehicleGateway::checkLink(double now) {
  const LinkSilence::Change c = silence_.check(now, untethered());
  if (c == LinkSilence::Change::kNone) return;
  FaultDetectionData d;
  d.stamp = std::max(0.0, now);
  d.kind = "link_silent";
  d.target = "acoustic";
  d.active = c == LinkSilence::Change::kSilent;
  d.value = std::min(silence_.silentFor(now), 1e9);
  d.bound = silence_.bound();
  d.confidence = d.active ? 1.0 - d.bound / std::max(d.value, d.bound) : 0.0;
  char buf[160];
  if (d.active) {
    std::snprintf(buf, sizeof buf, "no operator frame for %.1f s (bound %.1f s)", d.value, d.bound);
    d.response = "joystick references stopped; autonomous tasks go on";
  } else {
    std::snprintf(
        buf, sizeof buf, "%s",
        untethered() ? "operator frames heard again" : "tethered: the wired link is used");
  }
  d.detail = buf;
  char line[200];
  std::snprintf(line, sizeof line, "acoustic: t=%.2f link %s: %s", now,
                d.active ? "silent" : "back", buf);
  log(LogLine::kWarn, line);
  emit(d);
}

void VehicleGateway::apply(const Message& m, double now) {
  const auto& ds = rxSchema();
  auto has = [&](const char* g) { return ds.findGroup(g) >= 0 && m.has(g); };
  // The ship position is used whatever the link state.
  if (has("support_ship_position")) {
    ShipPosition p;
    p.stamp = now;
    p.north = shared_->geo.northFromLatitude(m.get("support_ship_position", "latitude"));
    p.east = shared_->geo.eastFromLongitude(m.get("support_ship_position", "longitude"));
    emit(p);
  }
  // Everything else only while untethered -- tethered, the wired link carries the same
  // operator inputs (image request on hrov/comms/image_request, avoidance flag, commands).
  if (!untethered()) return;
  // Settings first (image request, ROI, avoidance); they do not move the vehicle.
  if (has("sonar_or_camera_flag"))
    image_kind_ = static_cast<int>(m.get("sonar_or_camera_flag", "value"));
  if (has("debt_compression_ratio")) {
    // Table A.2 gives 0..100 in steps of 1; read as ratio / ratio_field_scale (default tens:
    // 1:10 .. 1:1000, 0 = no camera image).
    ratio_ = o_.ratio_field_scale * m.get("debt_compression_ratio", "value");
  }
  if (has("roi_flag")) roi_on_ = m.get("roi_flag", "value") > 0.5;
  if (has("roi_shift")) roi_shift_ = static_cast<int>(m.get("roi_shift", "value"));
  if (has("roi_coordinates")) {
    const char* f[4] = {"x0", "y0", "x1", "y1"};
    for (int i = 0; i < 4; ++i) roi_[i] = static_cast<int>(m.get("roi_coordinates", f[i]));
  }
  if (has("obstacle_avoidance_flag")) {
    // every operator frame carries the flag: output it when it changes (latched topic)
    const bool on = m.get("obstacle_avoidance_flag", "value") > 0.5;
    if (!avoidance_applied_ || *avoidance_applied_ != on) {
      emit(AvoidanceEnable{on});
      avoidance_applied_ = on;
    }
  }
  if (has("joystick_commands")) {
    // Table A.2 ROV commands: surge, sway, heave (m/s), yaw rate (deg/s), yaw (deg), depth (m).
    const int mask =
        has("joystick_valid") ? static_cast<int>(m.get("joystick_valid", "value")) : 0x0F;
    RefsData r;
    r.source = kSourceJoystick;
    r.source_stamp = now;
    r.surge = m.get("joystick_commands", "surge_ref");
    r.sway = m.get("joystick_commands", "sway_ref");
    r.heave = m.get("joystick_commands", "heave_ref");
    r.yaw_rate = m.get("joystick_commands", "yaw_rate_ref") / kRadToDeg;
    r.yaw = m.get("joystick_commands", "yaw_ref") / kRadToDeg;
    r.depth = m.get("joystick_commands", "depth_ref");
    setJoystickValid(mask, r);
    joy_ = r;
    joy_rx_ = now;
    joy_pub_ = -1e9;  // publish the new references on this tick
  }
  if (has("operational_mode_flag") || has("dof_mask")) {
    ModeRequestData q;
    const bool hm = has("operational_mode_flag"), hk = has("dof_mask");
    const std::string bad =
        modeRequestFromFrame(hm, hm ? m.get("operational_mode_flag", "value") : 0, hk,
                             hk ? m.get("dof_mask", "value") : 0, q);
    if (bad.empty()) {
      q.stamp = now;
      q.request_id = ++request_seq_;
      pending_request_ = q.request_id;
      emit(q);
    } else {  // refused at the edge and said so (the operator sees the refusal come back)
      log(LogLine::kWarn, "acoustic: mode request of frame refused: " + bad);
      ModeConfirmationData c;
      c.stamp = now;
      c.accepted = false;
      c.mode = mode_ ? mode_->mode : 0;
      c.reason = "acoustic link: " + bad;
      emit(c);
    }
  }
  // Alert-answer policy. The 1-bit obstacle_emergency_response (Table A.2) answers the
  // obstacle emergency and the proximity alert only. A tether-force alert (raised tethered,
  // answered over the cable) is never answered from this field: its "0" would read as
  // "dismiss" instead of "disconnect". Nor is an alert that is no longer pending (a frame
  // composed before the cable's answer).
  if (has("obstacle_emergency_response") && alert_ && alert_->type != alert_type::kTetherForce &&
      mode_ && mode_->pending_alert == alert_->id) {
    AlertAnswer a;
    a.stamp = now;
    a.alert_id = alert_->id;
    a.option = alertAnswerOption(*alert_, m.get("obstacle_emergency_response", "value") > 0.5,
                                 m.get("obstacle_emergency_response", "surface") > 0.5);
    emit(a);
  }
  if (has("task_command")) emit(TaskCommand{"abort"});
  if (has("waypoint_target")) {
    WaypointData w;
    w.stamp = now;
    w.name = "acoustic_wp_" + std::to_string(++wp_count_);
    w.north = shared_->geo.north(m.get("waypoint_target", "northing"));
    w.east = shared_->geo.east(m.get("waypoint_target", "easting"));
    w.depth = std::numeric_limits<double>::quiet_NaN();
    w.speed = 0.5;
    w.radius = 1.0;
    if (has("waypoint_params")) {
      if (m.get("waypoint_params", "depth_valid") > 0.5)
        w.depth = m.get("waypoint_params", "depth");
      w.speed = m.get("waypoint_params", "speed");
      w.radius = m.get("waypoint_params", "radius");
    }
    task_name_ = w.name;
    task_flag_.reset();
    emit(w);
  }
  if (has("mission_file")) {
    MissionData ms;
    ms.stamp = now;
    ms.text = m.text("mission_file");
    ms.name = "acoustic_mission";
    // the topside puts the mission's name on a first comment line "#name: NAME"
    if (ms.text.rfind("#name: ", 0) == 0) {
      const size_t e = ms.text.find('\n');
      ms.name = ms.text.substr(7, e == std::string::npos ? std::string::npos : e - 7);
    }
    task_name_ = ms.name;
    task_flag_.reset();
    emit(ms);
  }
}

bool VehicleGateway::addImage(Message& m, size_t left_bytes, double now) {
  if (!o_.images || image_kind_ < 0) return false;
  if (left_bytes < 16) return false;
  try {
    if (image_kind_ == 0) {
      if (!sonar_ || !shared_->codebook) return false;
      vq::VqCodec codec(*shared_->codebook, *shared_->mask);
      FittedImage f;
      if (!fitSonar(codec, imageToMat(*sonar_, true), left_bytes, f)) {
        logThrottled(LogLine::kWarn, "sonar_fit", 30.0, now,
                     "acoustic: sonar image does not fit in " + std::to_string(left_bytes) +
                         " bytes even without its dim tiles");
        return false;
      }
      if (f.black_level > 0)
        log(LogLine::kDebug, "acoustic: sonar image sent with black level " +
                                 std::to_string(f.black_level) + " (" +
                                 std::to_string(f.bytes.size()) + " bytes)");
      m.setPayload("image", std::move(f.bytes), f.bits);
      m.set("image", "kind", 0);
      return true;
    }
    if (!camera_) return false;
    CameraRequest req;
    req.ratio = ratio_;
    req.roi_on = roi_on_;
    std::copy(roi_, roi_ + 4, req.roi);
    req.roi_shift = roi_shift_;
    if (req.ratio <= 0) return false;
    FittedImage f;
    if (!fitCamera(imageToMat(*camera_, false), req, left_bytes, f)) return false;
    m.setPayload("image", std::move(f.bytes));
    m.set("image", "kind", 1);
    return true;
  } catch (const std::exception& e) {
    logThrottled(LogLine::kWarn, "image", 10.0, now,
                 std::string("acoustic: image not sent: ") + e.what());
    return false;
  }
}

void VehicleGateway::sendState(double now) {
  Message m(txSchema());
  const NavData& n = *nav_;
  const GeoOrigin& g = shared_->geo;
  // Table A.3 HROV state; angles and rates in degrees as in the table.
  m.set("hrov_state", "northing", g.northing(n.north));
  m.set("hrov_state", "easting", g.easting(n.east));
  m.set("hrov_state", "surge", finite(n.u) ? n.u : 0.0);
  m.set("hrov_state", "sway", finite(n.v) ? n.v : 0.0);
  m.set("hrov_state", "heave", finite(n.w) ? n.w : 0.0);
  m.set("hrov_state", "yaw_rate", finite(n.r) ? n.r * kRadToDeg : 0.0);
  m.set("hrov_state", "roll", finite(n.roll) ? n.roll * kRadToDeg : 0.0);
  m.set("hrov_state", "pitch", finite(n.pitch) ? n.pitch * kRadToDeg : 0.0);
  m.set("hrov_state", "yaw", finite(n.yaw) ? n.yaw * kRadToDeg : 0.0);
  m.set("hrov_state", "depth", finite(n.depth) ? clamp(n.depth, 0, 50) : 0.0);
  m.set("hrov_state", "altitude", finite(n.altitude) ? clamp(n.altitude, 0, 50) : 50.0);
  if (mode_) {
    m.set("vehicle_mode", "mode", mode_->mode);
    m.set("vehicle_mode", "stopped", mode_->stopped ? 1 : 0);
    m.set("vehicle_mode", "dof_mask", mode_->dof_mask & 15);
    if (alert_ && mode_->pending_alert == alert_->id && alert_->id != 0) {
      if (alert_->type == alert_type::kProximity)
        m.setValue("obstacle_proximity_alert", 1);
      else
        setEmergencyRequest(m, *alert_);
    }
  }
  if (obstacle_ && now - obstacle_->first < 2 * schedule_.options().period_s &&
      finite(obstacle_->second))
    m.setValue("obstacle_distance", clamp(obstacle_->second, 0, 60));
  if (confirmation_) {
    m.setValue("mode_transition_confirmation", *confirmation_ ? 1 : 0);
    confirmation_.reset();
  }
  if (task_flag_ && task_flag_frames_ > 0) {
    m.setValue("task_flag", *task_flag_ ? 1 : 0);
    --task_flag_frames_;
  }
  if (task_) {
    m.set("task_state", "state", std::min<int>(task_->state, 7));
    m.set("task_state", "section", std::min<uint32_t>(task_->section, 1023));
    m.set("task_state", "sections", std::min<uint32_t>(task_->sections, 1023));
  }
  // The image takes what is left of the frame budget.
  const size_t budget = schedule_.options().budget_bytes;
  const size_t room = imageRoom(m, *shared_->schema, tx_, shared_->key, shared_->frame, budget);
  if (room > 0) addImage(m, room, now);
  sendFrame(m, PacketKind::kBurst, budget, now);
}

void VehicleGateway::sendInstantAlert(double now) {
  Message m(txSchema());
  if (alert_->type == alert_type::kProximity)
    m.setValue("obstacle_proximity_alert", 1);
  else
    setEmergencyRequest(m, *alert_);
  if (mode_) {
    m.set("vehicle_mode", "mode", mode_->mode);
    m.set("vehicle_mode", "stopped", mode_->stopped ? 1 : 0);
    m.set("vehicle_mode", "dof_mask", mode_->dof_mask & 15);
  }
  if (obstacle_ && finite(obstacle_->second))
    m.setValue("obstacle_distance", clamp(obstacle_->second, 0, 60));
  alert_sent_instant_ = alert_->id;
  sendFrame(m, PacketKind::kInstant, modem_.maxPacketBytes(PacketKind::kInstant), now);
}

// ------------------------------------------------------------------------------ topside

TopsideGateway::TopsideGateway(std::shared_ptr<GatewayShared> shared, ModemLink& modem,
                               const TopsideOptions& o)
    : GatewayBase(std::move(shared), modem, Direction::kOperatorToVehicle, o.schedule), o_(o) {
  if (o_.image_kind < -1 || o_.image_kind > 1)
    throw std::invalid_argument("topside/image must be none, sonar or camera");
  if (!(o_.ratio_field_scale > 0))
    throw std::invalid_argument("topside/ratio_field_scale must be > 0");
  image_kind_ = o_.image_kind;
  ratio_ = o_.compression_ratio;
  roi_shift_ = o_.roi_shift;
  if (o_.roi.size() == 4) {
    roi_on_ = true;
    for (int i = 0; i < 4; ++i) roi_[i] = o_.roi[static_cast<size_t>(i)];
  }
}

void TopsideGateway::onWaypoint(const WaypointData& w) {
  waypoint_ = w;
  mission_.reset();
  task_name_ = w.name.empty() ? "waypoint" : w.name;
  task_type_ = task::kTypeWaypoint;
  task_associated_ = false;
}

void TopsideGateway::onMission(const MissionData& m) {
  mission_ = m;
  waypoint_.reset();
  task_name_ = m.name.empty() ? "mission" : m.name;
  task_type_ = task::kTypePath;
  task_associated_ = false;
}

bool TopsideGateway::onImageRequest(const ImageRequestData& r) {
  if (r.source != image_source::kSonar && r.source != image_source::kCamera) {
    log(LogLine::kWarn,
        "acoustic: image request with unknown source " + std::to_string(r.source) + " ignored");
    return false;
  }
  image_kind_ = r.source == image_source::kCamera ? 1 : 0;
  if (finite(r.compression_ratio) && r.compression_ratio > 0) ratio_ = r.compression_ratio;
  roi_on_ = r.roi_enabled && r.x1 > r.x0 && r.y1 > r.y0;
  roi_[0] = r.x0;
  roi_[1] = r.y0;
  roi_[2] = r.x1;
  roi_[3] = r.y1;
  roi_shift_ = r.roi_shift;
  return true;
}

StepOutput TopsideGateway::tick(double now) {
  for (const Received& r : pollModem(now)) apply(r.message, r.sequence, now);
  if (schedule_.due(now)) sendCommands(now);
  return takeOutput();
}

void TopsideGateway::sendCommands(double now) {
  Message m(txSchema());
  const GeoOrigin& g = shared_->geo;
  if (ship_) {
    m.set("support_ship_position", "latitude", g.latitude(ship_->x));
    m.set("support_ship_position", "longitude", g.longitude(ship_->y));
  }
  // Table A.2 ROV commands (the console's joystick references while they are fresh), angles in
  // degrees; an invalid reference goes as 0 with its joystick_valid bit clear.
  if (joy_ && now - joy_rx_ <= o_.joystick_active_s) {
    const auto& r = *joy_;
    auto val = [](bool v, double x, double def) { return v && finite(x) ? x : def; };
    m.set("joystick_commands", "surge_ref", val(r.surge_valid, r.surge, 0));
    m.set("joystick_commands", "sway_ref", val(r.sway_valid, r.sway, 0));
    m.set("joystick_commands", "heave_ref", val(r.heave_valid, r.heave, 0));
    m.set("joystick_commands", "yaw_rate_ref", val(r.yaw_rate_valid, r.yaw_rate, 0) * kRadToDeg);
    m.set("joystick_commands", "yaw_ref", val(r.yaw_valid, r.yaw, 0) * kRadToDeg);
    m.set("joystick_commands", "depth_ref", clamp(val(r.depth_valid, r.depth, 0), 0, 50));
    m.setValue("joystick_valid", joystickValidMask(r));
  }
  if (image_kind_ >= 0) {
    m.setValue("sonar_or_camera_flag", image_kind_);
    if (image_kind_ == 1) {
      m.setValue("debt_compression_ratio",
                 clamp(std::round(ratio_ / o_.ratio_field_scale), 0, 100));
      m.setValue("roi_flag", roi_on_ ? 1 : 0);
      if (roi_on_) {
        m.setValue("roi_shift", clamp(roi_shift_, 0, 100));
        m.set("roi_coordinates", "x0", clamp(roi_[0], 0, 768));
        m.set("roi_coordinates", "y0", clamp(roi_[1], 0, 492));
        m.set("roi_coordinates", "x1", clamp(roi_[2], 0, 768));
        m.set("roi_coordinates", "y1", clamp(roi_[3], 0, 492));
      }
    }
  }
  if (avoidance_) m.setValue("obstacle_avoidance_flag", *avoidance_ ? 1 : 0);
  // One-shot commands: carried until the modem reports the frame delivered; one command frame
  // on the air at a time so that a failure can be retried without sending a command twice.
  size_t budget = schedule_.options().budget_bytes;
  bool carries = false;
  std::optional<WaypointData> wp;
  std::optional<MissionData> ms;
  std::optional<ModeRequestData> mr;
  std::optional<AlertAnswer> ar;
  bool ab = false;
  if (!in_flight_) {
    if (waypoint_ && finite(waypoint_->north) && finite(waypoint_->east)) {
      wp = waypoint_;
      m.set("waypoint_target", "northing", g.northing(wp->north));
      m.set("waypoint_target", "easting", g.easting(wp->east));
      const bool dv = finite(wp->depth);
      m.set("waypoint_params", "depth", dv ? clamp(wp->depth, 0, 50) : 0.0);
      m.set("waypoint_params", "depth_valid", dv ? 1 : 0);
      m.set("waypoint_params", "speed", clamp(finite(wp->speed) ? wp->speed : 0.5, 0, 2));
      m.set("waypoint_params", "radius", clamp(finite(wp->radius) ? wp->radius : 1.0, 0, 10));
      carries = true;
    }
    if (mission_) {
      ms = mission_;
      const std::string text =
          "#name: " + (ms->name.empty() ? std::string("mission") : ms->name) + "\n" + ms->text;
      try {
        m.setText("mission_file", text);
        budget = std::max(budget, o_.mission_budget_bytes);
        carries = true;
      } catch (const std::exception& e) {
        emit(ControlError{"mission '" + ms->name +
                          "' not sent over the acoustic link: " + e.what()});
        mission_.reset();
        ms.reset();
      }
    }
    if (mode_req_) {
      const ModeRequestData req = *mode_req_;
      ModeRequestData checked;
      const std::string bad =
          modeRequestFromFrame(true, req.mode, req.dof_mask != 0, req.dof_mask, checked);
      if (bad.empty()) {
        m.setValue("operational_mode_flag", req.mode);
        if (req.dof_mask) m.setValue("dof_mask", req.dof_mask);
        mr = req;
        carries = true;
      } else {  // refused before it is sent: nothing goes on the air
        ModeConfirmationData c;
        c.stamp = now;
        c.request_id = mode_req_->request_id;
        c.accepted = false;
        c.mode = vehicle_mode_;
        c.reason = "not sent over the acoustic link: " + bad;
        emit(c);
        mode_req_.reset();
      }
    }
    if (answer_ && answer_->option == "surface" && !alert_surface_) {
      // Only a fault alert offers "surface" (issue 19): sent as 0 it would read "continue".
      log(LogLine::kWarn, "acoustic link: answer 'surface' refused: the pending alert " +
                              std::to_string(answer_->alert_id) + " does not offer it");
      answer_.reset();
    }
    if (answer_) {
      ar = answer_;
      m.set("obstacle_emergency_response", "value", ar->option == "switch_to_rov" ? 1 : 0);
      m.set("obstacle_emergency_response", "surface", ar->option == "surface" ? 1 : 0);
      carries = true;
    }
    if (abort_) {
      ab = true;
      m.setValue("task_command", 1);
      carries = true;
    }
  }
  if (m.presentCount() == 0) return;
  std::function<void(bool)> done;
  if (carries) {
    in_flight_ = true;
    if (mr) {
      last_request_id_ = mr->request_id;
      last_request_mode_ = mr->mode;
    }
    // clear what this frame carries now (a newer command arriving meanwhile is kept); put it
    // back if the frame fails
    if (wp) waypoint_.reset();
    if (ms) mission_.reset();
    if (mr) mode_req_.reset();
    if (ar) answer_.reset();
    if (ab) abort_ = false;
    done = [this, wp, ms, mr, ar, ab](bool ok) {
      in_flight_ = false;
      if (ok) return;
      if (wp && !waypoint_ && !mission_) waypoint_ = wp;
      if (ms && !mission_ && !waypoint_) mission_ = ms;
      if (mr && !mode_req_) mode_req_ = mr;
      if (ar && !answer_) answer_ = ar;
      if (ab) abort_ = true;
    };
  }
  sendFrame(m, PacketKind::kBurst, budget, now, done);
}

void TopsideGateway::apply(const Message& m, uint32_t sequence, double now) {
  const auto& ds = rxSchema();
  auto has = [&](const char* g) { return ds.findGroup(g) >= 0 && m.has(g); };
  if (has("vehicle_mode")) vehicle_mode_ = static_cast<uint8_t>(m.get("vehicle_mode", "mode"));
  // Images first: the wired link does not carry them, so they are output in every mode.
  if (has("image")) outputImage(m, sequence, now);
  // Dedupe with the wired link: while the vehicle reports a tethered mode the cable carries the
  // /topside topics, so this gateway only counts the frame (unless publish_when_tethered).
  const bool tethered = vehicle_mode_ == mode::kAuvT || vehicle_mode_ == mode::kRovT;
  // The task association is bookkeeping, not a /topside topic: kept in every mode, so that a
  // task sent over the cable reports over this link after a disconnect.
  if (tethered && has("task_flag") && m.get("task_flag", "value") > 0.5) task_associated_ = true;
  if (tethered && !o_.publish_when_tethered) return;
  const GeoOrigin& g = shared_->geo;
  if (has("hrov_state")) {
    // Table A.3 HROV state, angles in degrees on the link.
    NavData n;
    n.stamp = now;
    n.north = g.north(m.get("hrov_state", "northing"));
    n.east = g.east(m.get("hrov_state", "easting"));
    n.depth = m.get("hrov_state", "depth");
    n.altitude = m.get("hrov_state", "altitude");
    n.roll = m.get("hrov_state", "roll") / kRadToDeg;
    n.pitch = m.get("hrov_state", "pitch") / kRadToDeg;
    n.yaw = m.get("hrov_state", "yaw") / kRadToDeg;
    n.u = m.get("hrov_state", "surge");
    n.v = m.get("hrov_state", "sway");
    n.w = m.get("hrov_state", "heave");
    n.r = m.get("hrov_state", "yaw_rate") / kRadToDeg;
    emit(n);
    // The console's obstacle row (Table A.3 obstacle_distance, 0..60 m): the vehicle sends the
    // field while its detector reports a recent, finite distance; a state frame without it
    // means none, output as +inf as hrov/sonar/closest_distance does. The tether tension
    // has no field in Table A.3: this link serves the untethered modes, without a cable.
    emit(ObstacleDistance{has("obstacle_distance") ? m.get("obstacle_distance", "value")
                                                   : std::numeric_limits<double>::infinity()});
  }
  const bool emergency = has("emergency_request"), proximity = has("obstacle_proximity_alert");
  if (emergency || proximity) {
    const int type = emergency ? alert_type::kObstacleEmergency : alert_type::kProximity;
    const bool surface = emergency && m.get("emergency_request", "surface_offered") > 0.5;
    if (alert_id_ == 0 || alert_type_ != type || alert_surface_ != surface) {
      AlertData a;
      a.stamp = now;
      a.id = alert_id_ = next_alert_id_++;
      alert_type_ = type;
      alert_surface_ = surface;
      a.type = static_cast<uint8_t>(type);
      a.stops_vehicle = emergency;
      if (surface) {
        a.text =
            "fault alert: the vehicle proposes switching to ROV-UNT, continuing or "
            "surfacing (acoustic link)";
        a.options = {"switch_to_rov", "continue", "surface"};
      } else if (emergency) {
        a.text = "obstacle emergency: the vehicle asks to switch to ROV-UNT (acoustic link)";
        a.options = {"switch_to_rov", "continue"};
      } else {
        a.text = "obstacle proximity (acoustic link)";
        a.options = {"acknowledge"};
      }
      if (has("obstacle_distance")) a.value = m.get("obstacle_distance", "value");
      emit(a);
    }
  } else if (has("hrov_state")) {
    alert_id_ = 0;  // a full frame without an alert: none is pending any more
    alert_type_ = -1;
    alert_surface_ = false;
  }
  if (has("vehicle_mode")) {
    ModeData o;
    o.stamp = now;
    o.mode = vehicle_mode_;
    o.dof_mask = static_cast<uint8_t>(m.get("vehicle_mode", "dof_mask"));
    const auto mv = hrov_fsm::modeFromValue(vehicle_mode_);
    o.name = mv ? hrov_fsm::modeLabel(*mv, o.dof_mask) : std::string(modeName(vehicle_mode_));
    o.stopped = m.get("vehicle_mode", "stopped") > 0.5;
    o.pending_alert = alert_id_;
    emit(o);
  }
  if (has("mode_transition_confirmation")) {
    ModeConfirmationData c;
    c.stamp = now;
    c.request_id = last_request_id_;
    c.accepted = m.get("mode_transition_confirmation", "value") > 0.5;
    c.mode = c.accepted ? last_request_mode_ : vehicle_mode_;
    if (!c.accepted) c.reason = "refused by the vehicle (acoustic link)";
    emit(c);
  }
  if (has("task_flag")) {
    if (m.get("task_flag", "value") > 0.5) {
      task_associated_ = true;
    } else {
      emit(ControlError{"task '" + task_name_ + "' rejected by the vehicle (acoustic link)"});
      task_associated_ = false;
    }
  }
  // The task state is the operator's task only from the frame confirming its reception on.
  if (has("task_state") && task_associated_) {
    TaskData t;
    t.stamp = now;
    t.type = task_type_;
    t.state = static_cast<uint8_t>(m.get("task_state", "state"));
    t.name = task_name_;
    t.section = static_cast<uint32_t>(m.get("task_state", "section"));
    t.sections = static_cast<uint32_t>(m.get("task_state", "sections"));
    t.distance_to_target = t.cross_track_error = t.along_track_error =
        std::numeric_limits<double>::quiet_NaN();
    t.target_north = t.target_east = t.target_depth = std::numeric_limits<double>::quiet_NaN();
    emit(t);
  }
}

void TopsideGateway::outputImage(const Message& m, uint32_t sequence, double now) {
  const auto& ds = rxSchema();
  const GroupValue& gv = m.group(static_cast<size_t>(ds.findGroup("image")));
  LinkImageData li;
  li.stamp = now;
  li.kind = static_cast<uint8_t>(m.get("image", "kind"));
  li.bits = static_cast<uint32_t>(gv.data_bits);
  li.data = gv.data;
  li.sequence = sequence;
  li.ratio = li.kind == 1 ? static_cast<uint16_t>(std::min(65535.0, ratio_)) : 0;
  li.roi = li.kind == 1 && roi_on_;
  const uint8_t kind = li.kind;
  emit(std::move(li));
  if (!decode_wanted_ || !decode_wanted_(kind)) return;
  try {
    cv::Mat img;
    if (kind == 0 && shared_->codebook) {
      vq::VqCodec codec(*shared_->codebook, *shared_->mask);
      img = codec.decode(gv.data, gv.data_bits).image;
    } else if (kind == 1) {
      img = debt::decode(gv.data);
    }
    if (img.empty()) return;
    DecodedImage out;
    out.stamp = now;
    out.kind = kind;
    out.height = static_cast<uint32_t>(img.rows);
    out.width = static_cast<uint32_t>(img.cols);
    out.encoding = img.channels() == 3 ? "bgr8" : "mono8";
    out.step = static_cast<uint32_t>(img.cols * img.channels());
    out.data.assign(img.data, img.data + img.total() * img.elemSize());
    emit(std::move(out));
  } catch (const std::exception& e) {
    logThrottled(LogLine::kWarn, "decode", 10.0, now,
                 std::string("acoustic: received image does not decode: ") + e.what());
  }
}

}  // namespace hrov_comms
