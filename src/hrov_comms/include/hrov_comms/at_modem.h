// The EvoLogics AT command subset spoken over TCP (the S2C modems' command interface), so that a
// gateway can drive a real modem or the emulator through the same ModemLink interface.
//
// Subset (command mode; every line ends with \r\n, \n is accepted; <data> is <len> raw bytes,
// binary safe because its length is given first):
//   client -> modem  AT*SEND,<len>,<addr>,<data>            burst data
//                    AT*SENDIM,<len>,<addr>,ack,<data>      instant message (<= 64 bytes)
//                    ATI0                                    identification (answers a text line)
//   modem -> client  OK | ERROR <text>                       answer to each command, in order
//                    DELIVERED,<addr> | FAILED,<addr>        burst notification, in send order
//                    DELIVEREDIM,<addr> | FAILEDIM,<addr>    instant message notification
//                    RECV,<len>,<remote>,<local>,<bitrate>,<rssi>,<integrity>,<ptime_us>,<velocity>,<data>
//                    RECVIM,<len>,<remote>,<local>,ack,<duration_us>,<rssi>,<integrity>,<velocity>,<data>
// A real modem reports more (extended notifications, +++ escapes in data mode); the client
// ignores lines it does not know. The modem has no send ids: notifications come in send order
// per kind, and the client matches them to its ids with one FIFO per kind.
#pragma once
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "hrov_comms/modem.h"

namespace hrov_comms {

// One parsed line of the AT protocol.
struct AtMessage {
  std::string keyword;              // "AT*SEND", "RECV", "OK", "ERROR", "DELIVERED", ...
  std::vector<std::string> fields;  // comma-separated fields after the keyword (not the data)
  std::vector<uint8_t> data;        // the raw data of SEND/SENDIM/RECV/RECVIM
  std::string text;                 // the whole line for plain lines (no data)
};

// Incremental parser of a byte stream. push() bytes, then next() until it returns nullopt.
// A malformed line (e.g. a length that is not a number) comes out with keyword "" and the
// text of the line; the stream resynchronises at the next line end.
class AtParser {
 public:
  void push(const char* data, size_t n) { buf_.append(data, n); }
  std::optional<AtMessage> next();
  size_t buffered() const { return buf_.size(); }

 private:
  std::string buf_;
};

std::string formatSend(PacketKind kind, int addr, const std::vector<uint8_t>& data);
std::string formatRecv(PacketKind kind, int remote, int local, const std::vector<uint8_t>& data,
                       double propagation_s, double bit_rate);

// Serves one ModemLink end (normally an EmulatedModem) on a TCP port bound to 127.0.0.1 only.
// service(now) is non-blocking: accepts a client (a new one replaces the old), executes its
// commands, advances the modem to now_s and writes what happened. Call it every tick.
class AtModemServer {
 public:
  // port 0 picks a free port (see port()). Throws std::runtime_error if it cannot listen.
  AtModemServer(ModemLink& modem, int port = 0, int local_addr = 1, int remote_addr = 2);
  ~AtModemServer();
  AtModemServer(const AtModemServer&) = delete;
  AtModemServer& operator=(const AtModemServer&) = delete;
  int port() const { return port_; }
  bool connected() const { return client_ >= 0; }
  void service(double now_s);
  uint64_t commands() const { return commands_; }
  uint64_t errors() const { return errors_; }
  uint64_t droppedEvents() const { return dropped_; }  // events while no client was connected

 private:
  void write(const std::string& s);
  void closeClient();
  ModemLink& modem_;
  int listen_ = -1, client_ = -1, port_ = 0, local_, remote_;
  AtParser parser_;
  uint64_t commands_ = 0, errors_ = 0, dropped_ = 0;
};

// ModemLink over TCP with the AT subset above.
class AtModemClient : public ModemLink {
 public:
  // Connects (blocking, up to timeout_s). Throws std::runtime_error naming host:port on failure.
  AtModemClient(const std::string& host, int port, double timeout_s = 5.0, int remote_addr = 2,
                size_t max_burst_bytes = 1024, size_t max_instant_bytes = 64);
  ~AtModemClient() override;
  AtModemClient(const AtModemClient&) = delete;
  AtModemClient& operator=(const AtModemClient&) = delete;
  uint32_t send(PacketKind kind, const std::vector<uint8_t>& data) override;
  std::vector<ModemEvent> poll(double now_s) override;
  size_t maxPacketBytes(PacketKind kind) const override {
    return kind == PacketKind::kBurst ? max_burst_ : max_instant_;
  }
  size_t pending() const override { return burst_.size() + instant_.size(); }
  bool connected() const { return fd_ >= 0; }
  uint64_t unknownLines() const { return unknown_; }

 private:
  struct Sent {
    uint32_t id;
    PacketKind kind;
  };
  int fd_ = -1;
  int remote_;
  size_t max_burst_, max_instant_;
  uint32_t next_id_ = 1;
  std::deque<Sent> awaiting_ok_;
  std::deque<uint32_t> burst_, instant_;
  AtParser parser_;
  uint64_t unknown_ = 0;
};

}  // namespace hrov_comms
