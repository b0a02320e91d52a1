// Water Linked DVL-A50 driver core (ROS-free): its TCP JSON protocol (port 16171, one JSON
// object per line, "format": "json_v3.x").
//   velocity reports:       {"type": "velocity", "vx", "vy", "vz" (m/s, DVL frame), "fom",
//                            "covariance" (3x3), "altitude" (m), "velocity_valid", "status",
//                            "time_of_validity" (us), "transducers": [...]}
//   dead-reckoning reports: {"type": "position_local", "ts" (s), "x", "y", "z" (m), "std",
//                            "roll", "pitch", "yaw" (deg), "status"}
//   command responses:      {"type": "response", "response_to", "success", "error_message"}
//   commands:               reset_dead_reckoning, calibrate_gyro, set_config, get_config.
// The DVL frame is forward-right-down when mounted with the arrow forward; a mounting yaw
// (mounting_yaw_deg, the same angle as the DVL's mounting_rotation_offset) rotates it into
// base_link_frd. A report without velocity_valid, with a non-zero status or with any
// non-finite value is marked invalid with NaN velocities: never passed on as zero velocity.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "hrov_ardusub/transport.h"

namespace hrov_ardusub {

struct DvlVelocity {
  double vx = NAN, vy = NAN, vz = NAN;  // m/s in base_link_frd (after the mounting yaw)
  double fom = NAN;                     // figure of merit, m/s
  std::array<double, 9> covariance{};   // row-major, (m/s)^2, in base_link_frd
  double altitude = NAN;                // m; NaN without bottom lock
  bool valid = false;
  int status = 0;
  int64_t time_of_validity_us = 0;      // DVL clock (unix us) when the velocity was valid
  int64_t time_of_transmission_us = 0;  // DVL clock (unix us) when the report was sent
};

struct DvlDeadReckoning {
  double ts = 0, x = 0, y = 0, z = 0, std = 0, roll = 0, pitch = 0, yaw = 0;
  int status = 0;
};

struct DvlResponse {
  std::string response_to;
  bool success = false;
  std::string error_message;
};

struct DvlStats {
  uint64_t velocity = 0, velocity_invalid = 0, dead_reckoning = 0, responses = 0;
  uint64_t malformed = 0;    // not JSON, or a report missing fields (counted, dropped)
  uint64_t truncated = 0;    // a line cut by a disconnect or longer than kMaxLine
  uint64_t other = 0;        // well-formed objects of other types
  uint64_t connections = 0;  // TCP connections made (the first one included)
};

struct DvlConfig {
  double mounting_yaw_deg = 0.0;  // [-180, 180]
  // Throws std::invalid_argument naming the field, its value and the bound.
  void validate() const;
};

// Line framing and parsing; feed() the byte stream, reset() on a disconnect.
class DvlParser {
 public:
  explicit DvlParser(const DvlConfig& cfg = DvlConfig());
  void feed(const char* data, size_t n);
  void reset();  // a partial line is dropped (and counted as truncated)
  // Parses one line; returns false (and counts it) when malformed. Public for tests.
  bool parseLine(const std::string& line);
  const DvlStats& stats() const { return stats_; }
  DvlStats& mutableStats() { return stats_; }
  static constexpr size_t kMaxLine = 8192;

  std::function<void(const DvlVelocity&)> on_velocity;
  std::function<void(const DvlDeadReckoning&)> on_dead_reckoning;
  std::function<void(const DvlResponse&)> on_response;
  std::function<void(const std::string& line, const std::string& why)> on_malformed;

 private:
  DvlConfig cfg_;
  std::string partial_;
  bool overlong_ = false;
  DvlStats stats_;
};

// Commands, one JSON line each.
std::string dvlResetDeadReckoning();
std::string dvlCalibrateGyro();
std::string dvlGetConfig();
struct DvlSetConfig {
  double speed_of_sound = 1475.0;         // m/s, [1400, 1600]
  double mounting_rotation_offset = 0.0;  // deg, [-180, 180]
  bool acoustic_enabled = true;
  bool dark_mode_enabled = false;
  std::string range_mode = "auto";  // "auto" or the DVL's range-mode syntax (digits, =, <)
};
// Throws std::invalid_argument naming the field, its value and the bound.
std::string dvlSetConfig(const DvlSetConfig& c);

// The TCP client: reconnects with backoff (the transport's 1, 2, 4 .. 8 s) and resets the
// parser when the connection drops.
class DvlClient {
 public:
  DvlClient(const std::string& host, int port, const DvlConfig& cfg = DvlConfig());
  void poll(int timeout_ms);
  bool send(const std::string& line);
  bool connected() const { return transport_->connected(); }
  DvlParser& parser() { return parser_; }

 private:
  std::unique_ptr<Transport> transport_;
  DvlParser parser_;
  bool was_connected_ = false;
};

}  // namespace hrov_ardusub
