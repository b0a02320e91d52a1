// See gateway_params.h.
#include "gateway_params.h"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include "hrov_common/limits.h"

namespace hrov_comms {

namespace {
constexpr int kMaxFrameBytes = 1 << 20;  // a frame budget, bytes (the fragmenter's limit is lower)

ScheduleOptions readSchedule(hrov::ParamLoader& p, const std::string& pre,
                             const ScheduleOptions& def) {
  ScheduleOptions s;
  s.period_s =
      p.number(pre + "period_s", def.period_s, 0.0, hrov::limits::kMaxDurationS, "s", true);
  s.phase_s = p.number(pre + "phase_s", def.phase_s, -hrov::limits::kMaxDurationS,
                       hrov::limits::kMaxDurationS, "s");
  s.budget_bytes = static_cast<size_t>(
      p.integer(pre + "budget_bytes", static_cast<int>(def.budget_bytes), 64, kMaxFrameBytes));
  return s;
}

double numberOf(const XmlRpc::XmlRpcValue& v, bool& ok) {
  ok = true;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
    return static_cast<int>(const_cast<XmlRpc::XmlRpcValue&>(v));
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
    return static_cast<double>(const_cast<XmlRpc::XmlRpcValue&>(v));
  ok = false;
  return 0;
}
}  // namespace

ModemConfig readModemConfig(hrov::ParamLoader& p, const std::string& pre) {
  ModemConfig c;
  c.burst_bit_rate = p.number(pre + "burst_bit_rate", c.burst_bit_rate, 0.0, 1e6, "bit/s", true);
  c.instant_bit_rate =
      p.number(pre + "instant_bit_rate", c.instant_bit_rate, 0.0, 1e6, "bit/s", true);
  c.burst_overhead_s = p.number(pre + "burst_overhead_s", c.burst_overhead_s, 0.0, 60.0, "s");
  c.instant_overhead_s = p.number(pre + "instant_overhead_s", c.instant_overhead_s, 0.0, 60.0, "s");
  c.ack_s = p.number(pre + "ack_s", c.ack_s, 0.0, 60.0, "s");
  c.sound_speed_m_s = p.number(pre + "sound_speed_m_s", c.sound_speed_m_s, 1000.0, 2000.0, "m/s");
  c.max_range_m = p.number(pre + "max_range_m", c.max_range_m, 0.0, 1e5, "m", true);
  c.max_burst_bytes = static_cast<size_t>(
      p.integer(pre + "max_burst_bytes", static_cast<int>(c.max_burst_bytes), 16, 65535));
  c.max_instant_bytes = static_cast<size_t>(
      p.integer(pre + "max_instant_bytes", static_cast<int>(c.max_instant_bytes), 16, 64));
  c.burst_retries = p.integer(pre + "burst_retries", c.burst_retries, 0, 100);
  c.retry_backoff_s = p.number(pre + "retry_backoff_s", c.retry_backoff_s, 0.0, 60.0, "s");
  c.packet_loss = p.number(pre + "packet_loss", c.packet_loss, 0.0, 1.0);
  c.bit_error_rate = p.number(pre + "bit_error_rate", c.bit_error_rate, 0.0, 1.0);
  c.seed = static_cast<uint64_t>(p.integer(pre + "seed", static_cast<int>(c.seed), 0, 2147483647));
  const XmlRpc::XmlRpcValue bo = p.subtree(pre + "blackouts_s");
  if (bo.valid()) {
    if (bo.getType() != XmlRpc::XmlRpcValue::TypeArray) {
      p.fail("~" + pre + "blackouts_s must be a list of [start, end] (simulation seconds)");
    } else {
      auto& list = const_cast<XmlRpc::XmlRpcValue&>(bo);
      for (int i = 0; i < list.size(); ++i) {
        const std::string at = "~" + pre + "blackouts_s[" + std::to_string(i) + "]";
        bool ok0 = false, ok1 = false;
        double a = 0, b = 0;
        if (list[i].getType() == XmlRpc::XmlRpcValue::TypeArray && list[i].size() == 2) {
          a = numberOf(list[i][0], ok0);
          b = numberOf(list[i][1], ok1);
        }
        if (!ok0 || !ok1)
          p.fail(at + " must be [start, end] (numbers, s)");
        else if (!(a >= 0 && b > a && b <= hrov::limits::kMaxDurationS))
          p.fail(at + " = [" + std::to_string(a) + ", " + std::to_string(b) +
                 "]: need 0 <= start < end <= " + std::to_string(hrov::limits::kMaxDurationS) +
                 " s");
        else
          c.blackouts.emplace_back(a, b);
      }
    }
  }
  try {
    c.validate();
  } catch (const std::exception& e) {
    p.fail("~" + pre + ": " + e.what());
  }
  return c;
}

SharedOptions readSharedOptions(hrov::ParamLoader& p) {
  SharedOptions o;
  o.schema_file = p.text("schema_file", o.schema_file);
  o.key_file = p.text("key_file", o.key_file);
  if (o.key_file.empty()) p.fail("~key_file is empty (the shared link key file is required)");
  o.create_key_if_missing = p.flag("create_key_if_missing", o.create_key_if_missing);
  o.codebook_file = p.text("codebook_file", o.codebook_file);
  o.mac_bits = p.integer("mac_bits", o.mac_bits, 8, 256);
  if (o.mac_bits % 8)
    p.fail("~mac_bits = " + std::to_string(o.mac_bits) + " is not a multiple of 8");
  o.geo.northing_m = p.number("geo/northing_m", o.geo.northing_m, 0.0, 1e7, "m");
  o.geo.easting_m = p.number("geo/easting_m", o.geo.easting_m, 0.0, 1e7, "m");
  o.geo.latitude_deg = p.number("geo/latitude_deg", o.geo.latitude_deg, -89.0, 89.0, "deg");
  o.geo.longitude_deg = p.number("geo/longitude_deg", o.geo.longitude_deg, -180.0, 180.0, "deg");
  return o;
}

VehicleRosOptions readVehicleOptions(hrov::ParamLoader& p, const std::string& pre) {
  VehicleRosOptions o;
  VehicleOptions& c = o.core;
  c.schedule = readSchedule(p, pre, c.schedule);
  c.joystick_rate_hz =
      p.number(pre + "joystick_rate_hz", c.joystick_rate_hz, 0.0, 1000.0, "Hz", true);
  c.joystick_timeout_s =
      p.number(pre + "joystick_timeout_s", c.joystick_timeout_s, 0.0, 3600.0, "s", true);
  c.link_silence_s = p.number(pre + "link_silence_s", c.link_silence_s, 0.0, 3600.0, "s", true);
  c.instant_alerts = p.flag(pre + "instant_alerts", c.instant_alerts);
  c.images = p.flag(pre + "images", c.images);
  c.ratio_field_scale =
      p.number(pre + "ratio_field_scale", c.ratio_field_scale, 0.0, 1000.0, "", true);
  o.obstacle_distance_topic = p.text(pre + "obstacle_distance_topic", o.obstacle_distance_topic);
  o.obstacle_distance_type =
      p.choice(pre + "obstacle_distance_type", o.obstacle_distance_type,
               {"std_msgs/Float64", "std_msgs/Float32", "hrov_msgs/AvoidanceStatus"});
  o.image_request_topic = p.text(pre + "image_request_topic", o.image_request_topic);
  o.sonar_topic = p.text(pre + "sonar_topic", o.sonar_topic);
  o.camera_topic = p.text(pre + "camera_topic", o.camera_topic);
  return o;
}

TopsideRosOptions readTopsideOptions(hrov::ParamLoader& p, const std::string& pre) {
  TopsideRosOptions o;
  TopsideOptions& c = o.core;
  c.schedule = readSchedule(p, pre, c.schedule);
  c.mission_budget_bytes = static_cast<size_t>(p.integer(
      pre + "mission_budget_bytes", static_cast<int>(c.mission_budget_bytes), 64, kMaxFrameBytes));
  c.joystick_active_s = p.number(pre + "joystick_active_s", c.joystick_active_s, 0.0, 3600.0, "s");
  c.publish_when_tethered = p.flag(pre + "publish_when_tethered", c.publish_when_tethered);
  const std::string image = p.choice(pre + "image", "none", {"none", "sonar", "camera"});
  c.image_kind = image == "sonar" ? 0 : image == "camera" ? 1 : -1;
  c.compression_ratio =
      p.number(pre + "compression_ratio", c.compression_ratio, 0.0, 1e5, "", true);
  c.ratio_field_scale =
      p.number(pre + "ratio_field_scale", c.ratio_field_scale, 0.0, 1000.0, "", true);
  c.roi_shift = p.integer(pre + "roi_shift", c.roi_shift, 0, 100);
  const std::vector<double> roi = p.numbers(pre + "roi", {}, 0.0, 768.0, 0, 4, "px");
  if (!roi.empty() && roi.size() != 4)
    p.fail("~" + pre + "roi has " + std::to_string(roi.size()) +
           " values: [x0, y0, x1, y1] or [] (no ROI)");
  else if (roi.size() == 4) {
    for (double v : roi) c.roi.push_back(static_cast<int>(v));
    if (!(roi[2] > roi[0] && roi[3] > roi[1])) p.fail("~" + pre + "roi: need x0 < x1 and y0 < y1");
  }
  o.sonar_image_topic = p.text(pre + "sonar_image_topic", o.sonar_image_topic);
  o.camera_image_topic = p.text(pre + "camera_image_topic", o.camera_image_topic);
  return o;
}

GatewayFileOptions readGatewayFile(hrov::ParamLoader& p) {
  GatewayFileOptions o;
  o.modem = readModemConfig(p);
  o.shared = readSharedOptions(p);
  o.vehicle = readVehicleOptions(p);
  o.topside = readTopsideOptions(p);
  o.at_server_port = p.integer("at_server_port", o.at_server_port, -1, 65535);
  o.frames = hrov::FrameIds::load(p);
  return o;
}

TcpGatewayOptions readTcpGatewayOptions(hrov::ParamLoader& p, const std::string& side) {
  TcpGatewayOptions o;
  o.modem_host = p.text("modem_host", o.modem_host);
  if (!p.has("modem_port"))
    p.fail(
        "~modem_port (1..65535) is required: the TCP port of this end's modem (modem_emulator "
        "prints it)");
  o.modem_port = p.integer("modem_port", 1, 1, 65535);
  o.tick_rate_hz = p.number("tick_rate_hz", o.tick_rate_hz, 0.0, 1000.0, "Hz", true);
  o.post_position = p.flag("post_position", o.post_position);
  o.position_rate_hz = p.number("position_rate_hz", o.position_rate_hz, 0.0, 1000.0, "Hz", true);
  if (side == "vehicle") {
    o.position_topic = p.text("position_topic", o.position_topic);
  } else {
    o.ship_topic = p.text("ship_topic", o.ship_topic);
    o.ship_ned = p.numbers("ship_ned", {}, -hrov::limits::kAreaHalfWidthM,
                           hrov::limits::kAreaHalfWidthM, 0, 3, "m");
    if (!o.ship_ned.empty() && o.ship_ned.size() != 3)
      p.fail("~ship_ned must be [north, east, down] in metres");
  }
  return o;
}

namespace {
bool isString(const XmlRpc::XmlRpcValue& v) {
  return v.getType() == XmlRpc::XmlRpcValue::TypeString;
}
std::string str(const XmlRpc::XmlRpcValue& v) {
  return static_cast<std::string>(const_cast<XmlRpc::XmlRpcValue&>(v));
}
}  // namespace

WiredLinkOptions readWiredLinkOptions(hrov::ParamLoader& p, const std::vector<std::string>& types) {
  constexpr double kMaxThrottleS = 3600.0;
  WiredLinkOptions o;
  o.always_connected = p.flag("always_connected", false);
  o.tick_topic = p.text("tick_topic", "");
  const std::vector<std::string> latched_v = p.texts("latched", {});
  const std::set<std::string> latched(latched_v.begin(), latched_v.end());
  // throttle_s: [[topic, period_s], ...]; each period finite and in (0, kMaxThrottleS]. A list,
  // not a map: a map key starting with '/' would be loaded by rosparam as a global parameter.
  std::map<std::string, double> throttle;
  const XmlRpc::XmlRpcValue th = p.subtree("throttle_s");
  if (th.valid()) {
    if (th.getType() != XmlRpc::XmlRpcValue::TypeArray) {
      p.fail(
          "throttle_s must be a list of [topic, period_s] (a map with '/topic' keys is loaded as "
          "global parameters)");
    } else {
      auto& v = const_cast<XmlRpc::XmlRpcValue&>(th);
      for (int i = 0; i < v.size(); ++i) {
        XmlRpc::XmlRpcValue& e = v[i];
        const std::string at = "throttle_s[" + std::to_string(i) + "]";
        bool num = false;
        const double period = e.getType() == XmlRpc::XmlRpcValue::TypeArray && e.size() == 2
                                  ? numberOf(e[1], num)
                                  : 0.0;
        if (e.getType() != XmlRpc::XmlRpcValue::TypeArray || e.size() != 2 || !isString(e[0]) ||
            !num) {
          p.fail(at + " must be [topic, period_s]");
          continue;
        }
        const std::string topic = str(e[0]);
        if (!(period > 0.0 && period <= kMaxThrottleS))
          p.fail(at + ": period_s = " + std::to_string(period) + " for '" + topic +
                 "' is outside (0, " + std::to_string(kMaxThrottleS) + "] s");
        else if (!throttle.emplace(topic, period).second)
          p.fail(at + ": topic '" + topic + "' is throttled twice");
      }
    }
  }
  std::set<std::string> destinations;
  for (const char* key : {"downlink", "uplink"}) {
    const XmlRpc::XmlRpcValue lv = p.subtree(key);
    if (!lv.valid()) continue;
    if (lv.getType() != XmlRpc::XmlRpcValue::TypeArray) {
      p.fail(std::string(key) + " must be a list");
      continue;
    }
    auto& list = const_cast<XmlRpc::XmlRpcValue&>(lv);
    for (int i = 0; i < list.size(); ++i) {
      XmlRpc::XmlRpcValue& e = list[i];
      const std::string at = std::string(key) + "[" + std::to_string(i) + "]";
      if (e.getType() != XmlRpc::XmlRpcValue::TypeArray || e.size() != 3 || !isString(e[0]) ||
          !isString(e[1]) || !isString(e[2])) {
        p.fail(at + " must be [from, to, type] (strings)");
        continue;
      }
      WiredLinkOptions::Pair pr;
      pr.from = str(e[0]);
      pr.to = str(e[1]);
      pr.type = str(e[2]);
      if (std::find(types.begin(), types.end(), pr.type) == types.end()) {
        p.fail(at + ": type '" + pr.type + "' is not relayable");
        continue;
      }
      pr.downlink = std::string(key) == "downlink";
      pr.latched = latched.count(pr.to) > 0;
      const auto t = throttle.find(pr.to);
      pr.throttle_s = t == throttle.end() ? 0.0 : t->second;
      destinations.insert(pr.to);
      o.pairs.push_back(pr);
    }
  }
  for (const auto& t : throttle)
    if (!destinations.count(t.first))
      p.fail("throttle_s: topic '" + t.first + "' is not a relayed destination topic");
  return o;
}

}  // namespace hrov_comms
