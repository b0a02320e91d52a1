// A MAVLink peer playing ArduSub's side on loopback, on the same generated library as the
// interface: heartbeat (type SUBMARINE), PARAM_REQUEST_READ / PARAM_SET -> PARAM_VALUE,
// COMMAND_LONG (arm/disarm, message interval, set mode) -> COMMAND_ACK, and a record of every
// RC_CHANNELS_OVERRIDE with the parameters in force when it came. Like ArduPilot it takes
// overrides only from SYSID_MYGCS.
#pragma once
#include <array>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "hrov_ardusub/mavlink_link.h"

namespace hrov_ardusub {

class FakeArduSub {
 public:
  explicit FakeArduSub(const std::string& url);
  void spinOnce(int timeout_ms);

  struct Override {
    double t;
    uint8_t sysid;
    std::array<uint16_t, 18> ch;
    bool passthrough;  // every SERVO1..8_FUNCTION was RCPassThru or RCINc when it came
    bool armed;
  };

  std::map<std::string, float> params;
  std::set<std::string> refuse_set;  // PARAM_SET answered with the old value
  bool heartbeat_enabled = true;
  bool armed = false;
  bool ack_commands = true;
  uint32_t custom_mode = 19;        // MANUAL
  bool refuse_mode_change = false;  // MAV_CMD_DO_SET_MODE answered MAV_RESULT_FAILED
  int mode_requests = 0;
  std::vector<Override> overrides;
  struct Manual {
    uint8_t sysid;
    int x, y, z, r;
    bool armed;
  };
  std::vector<Manual> manual;
  std::map<uint32_t, float> intervals_us;
  int param_sets = 0;
  int param_reads = 0;
  double last_heartbeat = -1e9;

  void sendAttitude(uint32_t boot_ms, float roll, float pitch, float yaw, float p, float q,
                    float r);
  void sendPressure2(uint32_t boot_ms, float press_abs_hpa);
  MavlinkLink& link() { return *link_; }
  int localPort() { return link_->transport().localPort(); }
  static double now();

 private:
  void handle(const mavlink_message_t& m);
  void paramValue(const std::string& name);
  std::unique_ptr<MavlinkLink> link_;
};

}  // namespace hrov_ardusub
