// The EvoLogics AT command subset spoken over TCP (the S2C modems' command interface), so that a
// gateway can drive a real modem or the emulator through the same ModemLink interface.
//
// The forms are those of EvoLogics' own AT implementation, evins (github EvoLogics/evins):
// src/role_at_impl.erl parses what a host sends and formats what the modem answers,
// src/role_at.erl parses what a modem sends (the host side). test/at_conformance_test.cpp
// encodes that grammar and checks both directions against it.
//
// Subset (command mode; <data> is <len> raw bytes, binary safe because its length comes first):
//   host -> modem   AT*SEND,[p<pid>,]<len>,<dst>,<data>            burst data (<len> <= max burst)
//                   AT*SENDIM,[p<pid>,]<len>,<dst>,<flag>,<data>   instant message (<= 64 bytes),
//                                                                  <flag> ack | noack
//                   AT?PC                                          packet counter of the last burst
//                   ATI0                                           identification (a text line)
//                   AT@HRPOS,<north>,<east>,<depth>                emulator extension (not S2C):
//                   the
//                                                                  position of this end (local NED,
//                                                                  m) for the propagation delay;
//                                                                  OK, or ERROR on a real modem
//                   Lines end with \n or \r\n (evins' host default is \n). p<pid> (the protocol id
//                   of extended networking) is accepted and ignored.
//   modem -> host   OK | ERROR <reason> | <value>                 answer to each command, in order
//                   DELIVERED,<cnt>,<dst> | FAILED,<cnt>,<dst>      burst notification, in send
//                   order;
//                                                                  <cnt> the burst's packet counter
//                                                                  (what AT?PC answered after its
//                                                                  OK)
//                   DELIVEREDIM,<dst> | FAILEDIM,<dst>              instant message with flag ack
//                   only;
//                                                                  a noack message gets no
//                                                                  notification
//                   RECV,<len>,<src>,<dst>,<bitrate>,<rssi>,<integrity>,<ptime_us>,<velocity>,<data>
//                   RECVIM,<len>,<src>,<dst>,<flag>,<duration_us>,<rssi>,<integrity>,<velocity>,<data>
//                   Every line ends with \r\n. <velocity> is a decimal number with two digits
//                   (0.00; Erlang's binary_to_float refuses "0"), every other number an integer.
// A real modem reports more (extended notifications, +++ escapes in data mode); the client
// ignores lines it does not know. The client matches notifications to its send ids with one
// FIFO per kind (the modem notifies in send order).
//
// Bounds: a data command longer than the maximum packet, or a line longer than the parser's
// line bound without a line end, is answered ERROR and dropped up to its line end; the parser
// never holds more than max_data + max_line bytes (plus one read chunk), whatever comes in.
// One client per modem port: a second connection is answered "ERROR BUSY ..." and closed,
// the first keeps the port (a real modem's serial line has one host).
#pragma once
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hrov_comms/modem.h"

namespace hrov_comms {

// One parsed line of the AT protocol.
struct AtMessage {
  std::string keyword;  // "AT*SEND", "RECV", "OK", "ERROR", "DELIVERED", ...; "" if rejected
  std::vector<std::string>
      fields;                 // comma-separated fields after the keyword (not p<pid>, not the data)
  std::vector<uint8_t> data;  // the raw data of SEND/SENDIM/RECV/RECVIM
  std::string text;           // the whole line for plain lines (no data)
  long pid = -1;              // the p<pid> field of a data command, -1 without
  std::string error;          // why the parser rejected it (keyword ""), e.g. "WRONG FORMAT"
};

// Incremental parser of a byte stream. push() at most a read chunk, then next() until it
// returns nullopt (so the buffer stays bounded). A rejected line (a length that is not a
// number or exceeds max_data, a line longer than max_line without its end) comes out with
// keyword "" and the reason in error; the stream resynchronises at the next line end.
class AtParser {
 public:
  static constexpr size_t kDefaultMaxLine = 1024;
  explicit AtParser(size_t max_data = 1024, size_t max_line = kDefaultMaxLine);
  void push(const char* data, size_t n);
  std::optional<AtMessage> next();
  size_t buffered() const { return buf_.size(); }
  size_t highWater() const { return high_; }  // the most bytes ever buffered
  size_t maxData() const { return max_data_; }

 private:
  std::optional<AtMessage> reject(std::string why, size_t from);
  std::string buf_;
  size_t max_data_, max_line_, high_ = 0;
  bool skipping_ = false;  // dropping the rest of a rejected line, up to its '\n'
};

std::string formatSend(PacketKind kind, int addr, const std::vector<uint8_t>& data);
// ack: the instant message's flag (RECVIM ack|noack); ignored for a burst.
std::string formatRecv(PacketKind kind, int remote, int local, const std::vector<uint8_t>& data,
                       double propagation_s, double bit_rate, bool ack = true);

// Serves one ModemLink end (normally an EmulatedModem) on a TCP port bound to 127.0.0.1 only.
// service(now) is non-blocking: accepts a client (one at a time: another is refused with an
// ERROR line), executes its commands (reading at most kReadBudget bytes per call; TCP holds
// the rest), advances the modem to now_s and writes what happened. Call it every tick.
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
  // Called for AT@HRPOS (emulator extension); without a handler the command answers ERROR.
  void setPositionHandler(std::function<void(const Vec3&)> h) { position_handler_ = std::move(h); }
  uint64_t commands() const { return commands_; }
  uint64_t errors() const { return errors_; }
  uint64_t droppedEvents() const { return dropped_; }   // events while no client was connected
  uint64_t refusedClients() const { return refused_; }  // connections refused while one was served
  size_t bufferedBytes() const { return parser_.buffered(); }
  size_t bufferHighWater() const { return parser_.highWater(); }
  static constexpr size_t kReadBudget = 1 << 16;  // bytes read from the client per service()

 private:
  void write(const std::string& s);
  void closeClient();
  void execute(const AtMessage& m);
  AtParser makeParser() const;
  ModemLink& modem_;
  std::function<void(const Vec3&)> position_handler_;
  int listen_ = -1, client_ = -1, port_ = 0, local_, remote_;
  AtParser parser_;
  uint64_t commands_ = 0, errors_ = 0, dropped_ = 0, refused_ = 0;
  uint32_t packet_counter_ = 0;            // bursts accepted (AT?PC, DELIVERED,<cnt>,...)
  std::map<uint32_t, uint32_t> burst_pc_;  // modem send id -> packet counter, until notified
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
  // Emulator extension AT@HRPOS: tells the emulator where this end is (its answer is consumed
  // without an event; an ERROR from a real modem is counted in positionErrors()). Throws
  // std::runtime_error when not connected, std::invalid_argument for non-finite values.
  void postPosition(const Vec3& ned);
  uint64_t positionErrors() const { return position_errors_; }

 private:
  struct Sent {
    uint32_t id;
    PacketKind kind;
    bool control = false;  // AT@HRPOS: no send id, no notification
  };
  int fd_ = -1;
  int remote_;
  size_t max_burst_, max_instant_;
  uint32_t next_id_ = 1;
  std::deque<Sent> awaiting_ok_;
  std::deque<uint32_t> burst_, instant_;
  AtParser parser_;
  uint64_t unknown_ = 0, position_errors_ = 0;
};

// A ModemLink that (re)connects an AtModemClient on demand: poll() tries to connect when there
// is no connection (one quick attempt, so a gateway can start before its modem and survives a
// modem restart); send() throws std::runtime_error while not connected (the gateway counts the
// frame as refused). Packets in flight when a connection drops are reported FAILED.
class ReconnectingAtModem : public ModemLink {
 public:
  ReconnectingAtModem(std::string host, int port, int remote_addr = 2,
                      size_t max_burst_bytes = 1024, size_t max_instant_bytes = 64);
  uint32_t send(PacketKind kind, const std::vector<uint8_t>& data) override;
  std::vector<ModemEvent> poll(double now_s) override;
  size_t maxPacketBytes(PacketKind kind) const override {
    return kind == PacketKind::kBurst ? max_burst_ : max_instant_;
  }
  size_t pending() const override { return client_ ? client_->pending() : 0; }
  bool connected() const { return client_ && client_->connected(); }
  // Tries to connect now if not connected; returns connected(). lastError() says why not.
  bool ensureConnected();
  const std::string& lastError() const { return error_; }
  uint64_t connects() const { return connects_; }
  // Posts the position if connected (AT@HRPOS); returns false if not.
  bool postPosition(const Vec3& ned);
  std::string where() const { return host_ + ":" + std::to_string(port_); }

 private:
  std::string host_;
  int port_, remote_;
  size_t max_burst_, max_instant_;
  std::unique_ptr<AtModemClient> client_;
  std::string error_;
  uint64_t connects_ = 0;
  uint32_t next_id_ = 1;  // ids stay unique across reconnections
  struct Pending {
    uint32_t client, ours;
    PacketKind kind;
  };
  std::deque<Pending> ids_;       // in send order
  std::vector<ModemEvent> lost_;  // failed by a lost connection, reported on poll
};

}  // namespace hrov_comms
