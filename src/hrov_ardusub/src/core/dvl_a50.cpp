#include "hrov_ardusub/dvl_a50.h"

#include <json/json.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "hrov_ardusub/bounds.h"
#include "hrov_common/angles.h"

namespace hrov_ardusub {
namespace {

void checkRange(const char* name, double v, double lo, double hi) {
  hrov_ardusub::checkRange("dvl", name, v, lo, hi);
}

std::string writeLine(const Json::Value& v) {
  Json::StreamWriterBuilder b;
  b["indentation"] = "";
  return Json::writeString(b, v) + "\n";
}

double number(const Json::Value& o, const char* key) {
  const Json::Value& v = o[key];
  if (!v.isNumeric())
    throw std::runtime_error(std::string("'") + key + "' is missing or not a number");
  return v.asDouble();
}

}  // namespace

void DvlConfig::validate() const {
  checkRange("mounting_yaw_deg", mounting_yaw_deg, -180.0, 180.0);
}

DvlParser::DvlParser(const DvlConfig& cfg) : cfg_(cfg) { cfg_.validate(); }

void DvlParser::feed(const char* data, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    const char c = data[i];
    if (c == '\n') {
      if (overlong_) {
        overlong_ = false;
      } else if (!partial_.empty()) {
        parseLine(partial_);
      }
      partial_.clear();
      continue;
    }
    if (overlong_) continue;
    if (c == '\r') continue;
    partial_.push_back(c);
    if (partial_.size() > kMaxLine) {
      ++stats_.truncated;
      partial_.clear();
      overlong_ = true;  // skip to the next newline
    }
  }
}

void DvlParser::reset() {
  if (!partial_.empty()) ++stats_.truncated;
  partial_.clear();
  overlong_ = false;
}

bool DvlParser::parseLine(const std::string& line) {
  Json::Value root;
  std::string errs;
  Json::CharReaderBuilder b;
  b["collectComments"] = false;
  std::unique_ptr<Json::CharReader> reader(b.newCharReader());
  auto malformed = [&](const std::string& why) {
    ++stats_.malformed;
    if (on_malformed) on_malformed(line, why);
    return false;
  };
  if (!reader->parse(line.data(), line.data() + line.size(), &root, &errs))
    return malformed("not JSON: " + errs);
  if (!root.isObject()) return malformed("not a JSON object");
  const std::string type = root["type"].isString() ? root["type"].asString() : "";
  try {
    if (type == "velocity") {
      DvlVelocity v;
      const double vx = number(root, "vx"), vy = number(root, "vy"), vz = number(root, "vz");
      v.fom = number(root, "fom");
      const double alt = number(root, "altitude");
      if (!root["velocity_valid"].isBool())
        throw std::runtime_error("'velocity_valid' is missing or not a boolean");
      v.status = root["status"].isInt() ? root["status"].asInt() : 0;
      v.time_of_validity_us =
          root["time_of_validity"].isNumeric() ? root["time_of_validity"].asInt64() : 0;
      v.time_of_transmission_us =
          root["time_of_transmission"].isNumeric() ? root["time_of_transmission"].asInt64() : 0;
      const Json::Value& cov = root["covariance"];
      if (!cov.isArray() || cov.size() != 3)
        throw std::runtime_error("'covariance' is not a 3x3 array");
      std::array<double, 9> c{};
      for (Json::ArrayIndex r = 0; r < 3; ++r) {
        if (!cov[r].isArray() || cov[r].size() != 3)
          throw std::runtime_error("'covariance' is not a 3x3 array");
        for (Json::ArrayIndex k = 0; k < 3; ++k) {
          if (!cov[r][k].isNumeric()) throw std::runtime_error("'covariance' has a non-number");
          c[r * 3 + k] = cov[r][k].asDouble();
        }
      }
      // Mounting yaw: v_B = Rz(psi) v_DVL, C_B = Rz C_DVL Rz^T.
      const double psi = cfg_.mounting_yaw_deg * hrov::kDegToRad, cs = std::cos(psi),
                   sn = std::sin(psi);
      const double rz[9] = {cs, -sn, 0, sn, cs, 0, 0, 0, 1};
      v.vx = cs * vx - sn * vy;
      v.vy = sn * vx + cs * vy;
      v.vz = vz;
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) {
          double s = 0;
          for (int a = 0; a < 3; ++a)
            for (int d = 0; d < 3; ++d) s += rz[r * 3 + a] * c[a * 3 + d] * rz[k * 3 + d];
          v.covariance[r * 3 + k] = s;
        }
      bool finite =
          std::isfinite(v.vx) && std::isfinite(v.vy) && std::isfinite(v.vz) && std::isfinite(v.fom);
      for (double x : v.covariance) finite = finite && std::isfinite(x);
      v.valid = root["velocity_valid"].asBool() && v.status == 0 && finite;
      // The DVL reports a negative altitude without bottom lock.
      v.altitude = std::isfinite(alt) && alt > 0 ? alt : NAN;
      if (!v.valid) {
        v.vx = v.vy = v.vz = NAN;  // never a zero velocity
        ++stats_.velocity_invalid;
      }
      ++stats_.velocity;
      if (on_velocity) on_velocity(v);
      return true;
    }
    if (type == "position_local") {
      DvlDeadReckoning d;
      d.ts = number(root, "ts");
      d.x = number(root, "x");
      d.y = number(root, "y");
      d.z = number(root, "z");
      d.std = number(root, "std");
      d.roll = number(root, "roll");
      d.pitch = number(root, "pitch");
      d.yaw = number(root, "yaw");
      d.status = root["status"].isInt() ? root["status"].asInt() : 0;
      ++stats_.dead_reckoning;
      if (on_dead_reckoning) on_dead_reckoning(d);
      return true;
    }
    if (type == "response") {
      DvlResponse r;
      if (!root["response_to"].isString()) throw std::runtime_error("'response_to' is missing");
      r.response_to = root["response_to"].asString();
      r.success = root["success"].isBool() && root["success"].asBool();
      r.error_message = root["error_message"].isString() ? root["error_message"].asString() : "";
      ++stats_.responses;
      if (on_response) on_response(r);
      return true;
    }
  } catch (const std::exception& e) {
    return malformed(type + " report: " + e.what());
  }
  ++stats_.other;
  return true;
}

std::string dvlResetDeadReckoning() {
  Json::Value v;
  v["command"] = "reset_dead_reckoning";
  return writeLine(v);
}

std::string dvlCalibrateGyro() {
  Json::Value v;
  v["command"] = "calibrate_gyro";
  return writeLine(v);
}

std::string dvlGetConfig() {
  Json::Value v;
  v["command"] = "get_config";
  return writeLine(v);
}

std::string dvlSetConfig(const DvlSetConfig& c) {
  checkRange("speed_of_sound", c.speed_of_sound, 1400.0, 1600.0);
  checkRange("mounting_rotation_offset", c.mounting_rotation_offset, -180.0, 180.0);
  if (c.range_mode.empty() || c.range_mode.size() > 16 ||
      (c.range_mode != "auto" &&
       c.range_mode.find_first_not_of("0123456789=<") != std::string::npos))
    throw std::invalid_argument("dvl: range_mode '" + c.range_mode +
                                "' is not 'auto' or a range such as '=2' or '1<=3'");
  Json::Value v;
  v["command"] = "set_config";
  Json::Value p;
  p["speed_of_sound"] = c.speed_of_sound;
  p["mounting_rotation_offset"] = c.mounting_rotation_offset;
  p["acoustic_enabled"] = c.acoustic_enabled;
  p["dark_mode_enabled"] = c.dark_mode_enabled;
  p["range_mode"] = c.range_mode;
  v["parameters"] = p;
  return writeLine(v);
}

DvlClient::DvlClient(const std::string& host, int port, const DvlConfig& cfg)
    : transport_(openTransport(parseMavlinkUrl("tcp:" + host + ":" + std::to_string(port)))),
      parser_(cfg) {}

void DvlClient::poll(int timeout_ms) {
  char buf[4096];
  int wait = timeout_ms;
  for (;;) {
    const size_t n = transport_->read(reinterpret_cast<uint8_t*>(buf), sizeof(buf), wait);
    const bool now_connected = transport_->connected();
    if (was_connected_ && !now_connected) parser_.reset();  // the line in progress is lost
    if (!was_connected_ && now_connected) ++parser_.mutableStats().connections;
    was_connected_ = now_connected;
    if (n == 0) break;
    parser_.feed(buf, n);
    wait = 0;
  }
}

bool DvlClient::send(const std::string& line) {
  return transport_->write(reinterpret_cast<const uint8_t*>(line.data()), line.size());
}

}  // namespace hrov_ardusub
