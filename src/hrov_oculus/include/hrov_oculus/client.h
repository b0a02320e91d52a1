// TCP client of an Oculus sonar (ROS-free, POSIX sockets, one thread): connects to port
// 52100 (or finds the device first from its UDP status broadcasts on 52102), sends the
// SimpleFire v2 request, splits the stream into messages and hands every good, in-sequence
// ping to a callback. Bad, truncated and out-of-sequence messages are counted and dropped.
// A lost connection (error, peer closed, or no ping for data_timeout_s) is retried after a
// delay that doubles from backoff_initial_s up to backoff_max_s, and returns to the initial
// delay once a connection has delivered a ping.
//
// States: kDiscovering -> kConnecting -> kStreaming -> (lost) kBackoff -> kDiscovering/kConnecting.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "hrov_oculus/protocol.h"

namespace hrov_oculus {

struct ClientOptions {
  std::string host;                  // IPv4 address; "" = discover from the status broadcasts
  int data_port = kDataPort;         // [1, 65535]
  int status_port = kStatusPort;     // [1, 65535], UDP, for discovery
  double discovery_timeout_s = 5.0;  // (0, 60]: one discovery attempt
  double connect_timeout_s = 2.0;    // (0, 60]
  double data_timeout_s = 3.0;       // (0, 60]: no complete ping for this long = connection lost
  double fire_period_s = 1.0;  // [0, 60]: resend the fire request this often; 0 = on connect only
  double backoff_initial_s = 0.5;  // [0.01, 60]
  double backoff_max_s = 8.0;      // [backoff_initial_s, 300]
  int sequence_resync_after =
      3;  // [1, 1000] out-of-sequence pings in a row before following a reset counter
  // Throws std::invalid_argument naming the field, its value and the bound.
  void validate() const;
};

enum class ClientState { kStopped, kDiscovering, kConnecting, kStreaming, kBackoff };
const char* toString(ClientState s);

struct ClientCounters {
  uint64_t pings = 0;           // delivered to the callback
  uint64_t messages = 0;        // complete messages framed
  uint64_t other_messages = 0;  // valid messages that are not pings (ignored)
  uint64_t bad_messages = 0;  // framed messages that failed to parse (bad header/version/geometry)
  uint64_t truncated = 0;     // of which truncated
  uint64_t out_of_sequence = 0;   // pings dropped for a ping id not newer than the last
  uint64_t missed_pings = 0;      // gaps in the ping ids
  uint64_t discarded_bytes = 0;   // stream bytes skipped while resynchronising
  uint64_t connects = 0;          // successful connections
  uint64_t connect_failures = 0;  // failed discovery / connection attempts
  uint64_t disconnects = 0;       // connections lost
  uint64_t fires_sent = 0;
  double backoff_s = 0;    // current retry delay
  std::string last_error;  // the last problem, with its cause
  std::string device;      // address connected to (or last tried)
};

class OculusClient {
 public:
  using PingCallback = std::function<void(const Ping&)>;
  using StateCallback = std::function<void(ClientState, const std::string& detail)>;

  // Validates options and fire config (throws std::invalid_argument); does not start.
  OculusClient(ClientOptions opts, FireConfig fire, PingCallback on_ping,
               StateCallback on_state = nullptr);
  ~OculusClient();
  OculusClient(const OculusClient&) = delete;
  OculusClient& operator=(const OculusClient&) = delete;

  void start();
  void stop();  // joins the thread; idempotent
  // Replaces the fire request (validated first: throws and keeps the old one); sent at once.
  void setFireConfig(const FireConfig& fire);
  ClientState state() const { return state_.load(); }
  ClientCounters counters() const;

 private:
  void run();
  bool discover(std::string& host);
  int connectTo(const std::string& host);
  void stream(int fd);
  bool waitFor(double seconds);  // false when stopping
  void setState(ClientState s, const std::string& detail);
  void fail(const std::string& what);

  ClientOptions opts_;
  PingCallback on_ping_;
  StateCallback on_state_;
  std::thread thread_;
  std::atomic<ClientState> state_{ClientState::kStopped};
  std::atomic<bool> stop_{false};
  int wake_[2] = {-1, -1};  // self-pipe: wakes poll() on stop / new fire config
  mutable std::mutex mu_;
  std::condition_variable cv_;
  FireConfig fire_;
  bool fire_changed_ = false;
  ClientCounters counters_;
};

}  // namespace hrov_oculus
