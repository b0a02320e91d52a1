#include "hrov_ardusub/mavlink_link.h"

#include <cstring>
#include <string>

namespace hrov_ardusub {

MavlinkLink::MavlinkLink(std::unique_ptr<Transport> transport, uint8_t sysid, uint8_t compid,
                         uint8_t peer_sysid)
    : transport_(std::move(transport)), sysid_(sysid), compid_(compid), peer_sysid_(peer_sysid) {}

int MavlinkLink::feed(const uint8_t* data, size_t n) {
  int good = 0;
  stats_.bytes_in += n;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t state = rx_status_.parse_state;
    const bool idle = state == MAVLINK_PARSE_STATE_UNINIT || state == MAVLINK_PARSE_STATE_IDLE;
    if (idle && data[i] != MAVLINK_STX && data[i] != MAVLINK_STX_MAVLINK1) {
      ++stats_.garbage_bytes;
      continue;
    }
    mavlink_message_t msg;
    mavlink_status_t st;
    const uint8_t r = mavlink_frame_char_buffer(&rx_msg_, &rx_status_, data[i], &msg, &st);
    if (r == MAVLINK_FRAMING_INCOMPLETE) continue;
    if (r != MAVLINK_FRAMING_OK) {
      ++stats_.bad_crc;
      continue;
    }
    if (peer_sysid_ != 0 && msg.sysid != peer_sysid_) {
      ++stats_.frames_foreign;
      if (foreign_) foreign_(msg);
      continue;
    }
    ++stats_.frames_ok;
    ++good;
    if (handler_) handler_(msg);
  }
  return good;
}

int MavlinkLink::poll(int timeout_ms) {
  uint8_t buf[2048];
  int good = 0;
  int wait = timeout_ms;
  for (;;) {
    const size_t n = transport_->read(buf, sizeof(buf), wait);
    if (n == 0) break;
    good += feed(buf, n);
    wait = 0;
  }
  return good;
}

bool MavlinkLink::sendMessage(const mavlink_message_t& msg) {
  uint8_t buf[MAVLINK_MAX_PACKET_LEN];
  const uint16_t n = mavlink_msg_to_send_buffer(buf, &msg);
  return sendRaw(buf, n);
}

bool MavlinkLink::sendRaw(const uint8_t* data, size_t n) {
  const bool ok = transport_->write(data, n);
  if (ok)
    ++stats_.frames_out;
  else
    ++stats_.send_failures;
  return ok;
}

std::string paramName(const char (&id)[16]) { return std::string(id, strnlen(id, 16)); }

void setParamName(char (&id)[16], const std::string& name) {
  std::memset(id, 0, 16);
  std::memcpy(id, name.data(), std::min<size_t>(16, name.size()));
}

}  // namespace hrov_ardusub
