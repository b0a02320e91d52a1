// A MAVLink 2 connection over a Transport: frames and parses the byte stream with its own
// parser state, ignores and counts garbage bytes, bad CRCs and frames from other systems, and
// sends messages with this side's system/component id and its own sequence numbers.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "hrov_ardusub/mavlink.h"
#include "hrov_ardusub/transport.h"

namespace hrov_ardusub {

struct LinkStats {
  uint64_t bytes_in = 0;
  uint64_t frames_ok = 0;       // good CRC, from the peer system (handed to the handler)
  uint64_t frames_foreign = 0;  // good CRC, from another system id (handed to the foreign handler)
  uint64_t bad_crc = 0;         // framed but the CRC (or signature) did not check
  uint64_t garbage_bytes = 0;   // bytes outside any frame
  uint64_t frames_out = 0;
  uint64_t send_failures = 0;
};

class MavlinkLink {
 public:
  using Handler = std::function<void(const mavlink_message_t&)>;

  // sysid/compid: this side's ids. peer_sysid: the system whose frames are ours to handle
  // (0: any).
  MavlinkLink(std::unique_ptr<Transport> transport, uint8_t sysid, uint8_t compid,
              uint8_t peer_sysid);

  void setHandler(Handler h) { handler_ = std::move(h); }
  void setForeignHandler(Handler h) { foreign_ = std::move(h); }

  // Reads what is there (waiting at most timeout_ms for the first bytes) and dispatches every
  // complete frame. Returns the number of good frames from the peer.
  int poll(int timeout_ms);
  // Feeds bytes to the parser directly (tests; also used by poll()).
  int feed(const uint8_t* data, size_t n);

  // Encodes with this side's ids and sends: link.send(&mavlink_msg_heartbeat_encode_status, hb).
  template <typename T>
  bool send(uint16_t (*encode)(uint8_t, uint8_t, mavlink_status_t*, mavlink_message_t*, const T*),
            const T& m) {
    mavlink_message_t msg;
    encode(sysid_, compid_, &tx_, &msg, &m);
    return sendMessage(msg);
  }
  bool sendMessage(const mavlink_message_t& msg);
  bool sendRaw(const uint8_t* data, size_t n);  // tests: garbage, corrupted frames

  const LinkStats& stats() const { return stats_; }
  Transport& transport() { return *transport_; }
  uint8_t sysid() const { return sysid_; }
  uint8_t compid() const { return compid_; }

 private:
  std::unique_ptr<Transport> transport_;
  uint8_t sysid_, compid_, peer_sysid_;
  mavlink_status_t rx_status_{};
  mavlink_message_t rx_msg_{};
  mavlink_status_t tx_{};
  LinkStats stats_;
  Handler handler_, foreign_;
};

// PARAM_* names are char[16], not NUL-terminated when 16 long.
std::string paramName(const char (&id)[16]);
void setParamName(char (&id)[16], const std::string& name);

}  // namespace hrov_ardusub
