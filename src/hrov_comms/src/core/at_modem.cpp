// AT command subset of the EvoLogics S2C modems over TCP: parser, server (in front of the
// emulator) and client (a ModemLink). Protocol in at_modem.h.
#include "hrov_comms/at_modem.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace hrov_comms {

namespace {
bool parseInt(const std::string& s, long& v) {
  if (s.empty() || s.size() > 9) return false;
  v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  return true;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  size_t a = 0;
  for (;;) {
    const size_t b = s.find(sep, a);
    out.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return out;
}

void setNonBlocking(int fd) {
  const int fl = fcntl(fd, F_GETFL, 0);
  fcntl(fd, F_SETFL, fl | O_NONBLOCK);
}

void setNoDelay(int fd) {
  int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
}

// Writes everything (blocking with poll on a non-blocking socket). Returns false on error.
bool writeAll(int fd, const std::string& s) {
  size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::send(fd, s.data() + off, s.size() - off, MSG_NOSIGNAL);
    if (n > 0) {
      off += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      pollfd p{fd, POLLOUT, 0};
      if (::poll(&p, 1, 2000) <= 0) return false;
      continue;
    }
    return false;
  }
  return true;
}

// Reads what is available, at most budget bytes, one chunk at a time, and takes the complete
// messages out of the parser after each chunk (so that its buffer stays bounded whatever the
// peer sends; what is not read stays in the socket, TCP flow control slows the peer down).
// Returns false when the peer closed or on error (out then holds what came before).
bool readMessages(int fd, AtParser& parser, std::vector<AtMessage>& out, size_t budget) {
  char buf[4096];
  for (size_t got = 0; got < budget;) {
    const ssize_t n = ::recv(fd, buf, std::min(sizeof(buf), budget - got), 0);
    if (n > 0) {
      got += static_cast<size_t>(n);
      parser.push(buf, static_cast<size_t>(n));
      while (std::optional<AtMessage> m = parser.next()) out.push_back(std::move(*m));
      continue;
    }
    if (n == 0) return false;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return true;
    if (errno == EINTR) continue;
    return false;
  }
  return true;
}

// Data fields before <data> after the keyword and the optional p<pid> (role_at_impl.erl
// at_send_extract for the host's commands, role_at.erl recv_extract_helper for the modem's).
int dataFields(const std::string& kw) {
  if (kw == "AT*SEND") return 2;                 // len, dst
  if (kw == "AT*SENDIM") return 3;               // len, dst, flag
  if (kw == "RECV" || kw == "RECVIM") return 8;  // len, src, dst, 5 more
  return -1;
}

std::string fixed2(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}
}  // namespace

AtParser::AtParser(size_t max_data, size_t max_line) : max_data_(max_data), max_line_(max_line) {
  if (max_data == 0 || max_line < 32)
    throw std::invalid_argument("AtParser: max_data must be > 0, max_line >= 32");
}

void AtParser::push(const char* data, size_t n) {
  if (skipping_) {
    const char* nl = static_cast<const char*>(std::memchr(data, '\n', n));
    if (!nl) return;  // still inside the rejected line
    skipping_ = false;
    n -= static_cast<size_t>(nl + 1 - data);
    data = nl + 1;
  }
  buf_.append(data, n);
  high_ = std::max(high_, buf_.size());
}

// Rejects what starts the buffer: up to the line end at or after `from` if it is there, else
// everything buffered and the rest of the line as it comes (skipping_).
std::optional<AtMessage> AtParser::reject(std::string why, size_t from) {
  AtMessage m;
  m.error = std::move(why);
  const size_t e = buf_.find('\n', std::min(from, buf_.size()));
  m.text = buf_.substr(0, std::min<size_t>(e == std::string::npos ? buf_.size() : e, 80));
  if (!m.text.empty() && m.text.back() == '\r') m.text.pop_back();
  if (e == std::string::npos) {
    buf_.clear();
    skipping_ = true;
  } else {
    buf_.erase(0, e + 1);
  }
  if (buf_.capacity() > 4 * (max_data_ + max_line_)) buf_.shrink_to_fit();
  return m;
}

std::optional<AtMessage> AtParser::next() {
  size_t s = 0;
  while (s < buf_.size() && (buf_[s] == '\r' || buf_[s] == '\n')) ++s;
  buf_.erase(0, s);
  if (buf_.empty()) return std::nullopt;
  const std::string too_long =
      "line longer than " + std::to_string(max_line_) + " bytes without a line end";
  const size_t k = buf_.find_first_of(",\r\n");
  if (k == std::string::npos) {
    if (buf_.size() > max_line_) return reject(too_long, 0);
    return std::nullopt;
  }
  const std::string kw = buf_.substr(0, k);
  const int nfields = dataFields(kw);
  if (nfields > 0 && buf_[k] == ',') {
    AtMessage m;
    m.keyword = kw;
    size_t pos = k + 1;
    for (int i = 0; i < nfields; ++i) {
      const size_t c = buf_.find_first_of(",\n", pos);
      if (c == std::string::npos) {
        if (buf_.size() > max_line_) return reject(too_long, 0);
        return std::nullopt;
      }
      if (buf_[c] == '\n') return reject("WRONG FORMAT", 0);
      std::string f = buf_.substr(pos, c - pos);
      pos = c + 1;
      if (i == 0 && m.pid < 0 && !f.empty() && f[0] == 'p') {  // [p<pid>,] (evins)
        if (!parseInt(f.substr(1), m.pid)) return reject("WRONG FORMAT", 0);
        --i;
        continue;
      }
      m.fields.push_back(std::move(f));
    }
    long len = 0;
    if (!parseInt(m.fields[0], len) || len == 0) return reject("WRONG FORMAT", 0);
    if (static_cast<size_t>(len) > max_data_)
      return reject("WRONG FORMAT (" + kw + " length " + m.fields[0] + " exceeds the maximum of " +
                        std::to_string(max_data_) + " bytes)",
                    pos);
    const size_t end = pos + static_cast<size_t>(len);
    if (buf_.size() < end + 1)
      return std::nullopt;  // bounded: len <= max_data_, header <= max_line_
    size_t consumed;
    if (buf_[end] == '\n') {
      consumed = end + 1;
    } else if (buf_[end] == '\r') {
      if (buf_.size() < end + 2) return std::nullopt;
      if (buf_[end + 1] != '\n') return reject("WRONG FORMAT", end);
      consumed = end + 2;
    } else {
      return reject("WRONG FORMAT", end);
    }
    m.data.assign(buf_.begin() + static_cast<long>(pos), buf_.begin() + static_cast<long>(end));
    buf_.erase(0, consumed);
    return m;
  }
  const size_t e = buf_.find('\n');
  if (e == std::string::npos) {
    if (buf_.size() > max_line_) return reject(too_long, 0);
    return std::nullopt;
  }
  if (e > max_line_) return reject(too_long, 0);
  AtMessage m;
  m.text = buf_.substr(0, e);
  if (!m.text.empty() && m.text.back() == '\r') m.text.pop_back();
  buf_.erase(0, e + 1);
  const size_t ke = m.text.find_first_of(", ");
  m.keyword = m.text.substr(0, ke);
  if (ke != std::string::npos && m.text[ke] == ',') m.fields = split(m.text.substr(ke + 1), ',');
  if (nfields > 0) {  // a data command without its fields
    m.keyword.clear();
    m.error = "WRONG FORMAT";
  }
  return m;
}

std::string formatSend(PacketKind kind, int addr, const std::vector<uint8_t>& data) {
  std::string s = kind == PacketKind::kBurst ? "AT*SEND," : "AT*SENDIM,";
  s += std::to_string(data.size()) + "," + std::to_string(addr) + ",";
  if (kind == PacketKind::kInstant) s += "ack,";
  s.append(data.begin(), data.end());
  s += "\r\n";
  return s;
}

// The modem's RECV/RECVIM (role_at_impl.erl from_term: "~b" integers, velocity "~.2.0f").
// The emulator reports rssi -50 dB, integrity 200 and velocity 0.00 m/s.
std::string formatRecv(PacketKind kind, int remote, int local, const std::vector<uint8_t>& data,
                       double propagation_s, double bit_rate, bool ack) {
  const long us = std::lround(propagation_s * 1e6);
  const std::string head =
      std::to_string(data.size()) + "," + std::to_string(remote) + "," + std::to_string(local);
  std::string s;
  if (kind == PacketKind::kBurst)
    s = "RECV," + head + "," + std::to_string(std::lround(bit_rate)) + ",-50,200," +
        std::to_string(us) + "," + fixed2(0.0) + ",";
  else
    s = "RECVIM," + head + (ack ? ",ack," : ",noack,") +
        std::to_string(std::lround(8e6 * data.size() / bit_rate)) + ",-50,200," + fixed2(0.0) + ",";
  s.append(data.begin(), data.end());
  s += "\r\n";
  return s;
}

// ---------------------------------------------------------------- server

AtModemServer::AtModemServer(ModemLink& modem, int port, int local_addr, int remote_addr)
    : modem_(modem), local_(local_addr), remote_(remote_addr), parser_(makeParser()) {
  if (port < 0 || port > 65535) throw std::invalid_argument("AtModemServer: port must be 0..65535");
  listen_ = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listen_ < 0)
    throw std::runtime_error(std::string("AtModemServer: socket: ") + std::strerror(errno));
  int one = 1;
  setsockopt(listen_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // loopback only
  if (::bind(listen_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) < 0 || ::listen(listen_, 2) < 0) {
    const std::string err = std::strerror(errno);
    ::close(listen_);
    throw std::runtime_error("AtModemServer: cannot listen on 127.0.0.1:" + std::to_string(port) +
                             ": " + err);
  }
  socklen_t len = sizeof(a);
  getsockname(listen_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  setNonBlocking(listen_);
}

AtModemServer::~AtModemServer() {
  closeClient();
  if (listen_ >= 0) ::close(listen_);
}

// Data commands are bounded by the modem's largest packet (AT*SEND's maximum burst).
AtParser AtModemServer::makeParser() const {
  return AtParser(std::max(modem_.maxPacketBytes(PacketKind::kBurst),
                           modem_.maxPacketBytes(PacketKind::kInstant)));
}

void AtModemServer::closeClient() {
  if (client_ >= 0) ::close(client_);
  client_ = -1;
  parser_ = makeParser();
}

void AtModemServer::write(const std::string& s) {
  if (client_ >= 0 && !writeAll(client_, s)) closeClient();
}

void AtModemServer::execute(const AtMessage& m) {
  ++commands_;
  auto error = [&](const std::string& why) {
    ++errors_;
    write("ERROR " + why + "\r\n");
  };
  if (!m.error.empty()) return error(m.error);
  if (m.keyword == "AT*SEND" || m.keyword == "AT*SENDIM") {
    const bool instant = m.keyword == "AT*SENDIM";
    long dst = 0;
    if (!parseInt(m.fields[1], dst))
      return error("WRONG FORMAT (destination address '" + m.fields[1] + "')");
    bool ack = true;
    if (instant) {
      if (m.fields[2] == "noack")
        ack = false;
      else if (m.fields[2] != "ack")
        return error("WRONG FORMAT (instant message flag '" + m.fields[2] + "': ack or noack)");
    }
    try {
      const uint32_t id = !instant ? modem_.send(PacketKind::kBurst, m.data)
                          : ack    ? modem_.send(PacketKind::kInstant, m.data)
                                   : modem_.sendUnacknowledged(m.data);
      if (!instant) burst_pc_[id] = ++packet_counter_;
      write("OK\r\n");
    } catch (const std::exception& e) {
      error(e.what());
    }
  } else if (m.keyword == "ATI0") {
    write("hrov_comms S2C R 18/34 emulator\r\n");
  } else if (m.keyword == "AT?PC") {
    write(std::to_string(packet_counter_) + "\r\n");
  } else if (m.keyword == "AT@HRPOS") {
    double v[3];
    bool ok = position_handler_ && m.fields.size() == 3;
    for (size_t i = 0; ok && i < 3; ++i) {
      char* end = nullptr;
      v[i] = std::strtod(m.fields[i].c_str(), &end);
      ok = end != m.fields[i].c_str() && *end == '\0' && std::isfinite(v[i]);
    }
    if (!position_handler_) return error("NOT SUPPORTED");
    if (!ok) return error("WRONG FORMAT");
    position_handler_(Vec3{v[0], v[1], v[2]});
    write("OK\r\n");
  } else {
    error("WRONG FORMAT");
  }
}

void AtModemServer::service(double now_s) {
  if (client_ >= 0) {
    std::vector<AtMessage> msgs;
    const bool open = readMessages(client_, parser_, msgs, kReadBudget);
    // A peer that closed after its commands: they are still executed (the answers are lost).
    for (const AtMessage& m : msgs) {
      if (client_ < 0) break;
      execute(m);
    }
    if (!open) closeClient();
  }
  // Accepted after reading, so a client that has just gone leaves the port to the next one.
  for (;;) {
    const int c = ::accept(listen_, nullptr, nullptr);
    if (c < 0) break;
    if (client_ < 0) {
      client_ = c;
      setNonBlocking(client_);
      setNoDelay(client_);
      continue;
    }
    ++refused_;
    const std::string why = "ERROR BUSY modem port 127.0.0.1:" + std::to_string(port_) +
                            " already has a client (one host per modem)\r\n";
    (void)::send(c, why.data(), why.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    ::close(c);
  }
  for (const ModemEvent& ev : modem_.poll(now_s)) {
    uint32_t pc = 0;
    if (ev.type != ModemEvent::kReceived && ev.kind == PacketKind::kBurst) {
      const auto it = burst_pc_.find(ev.id);
      if (it != burst_pc_.end()) {
        pc = it->second;
        burst_pc_.erase(it);
      }
    }
    if (client_ < 0) {
      ++dropped_;
      continue;
    }
    const bool burst = ev.kind == PacketKind::kBurst;
    const std::string dst = std::to_string(remote_);
    switch (ev.type) {
      case ModemEvent::kReceived:
        write(formatRecv(ev.kind, remote_, local_, ev.data, ev.propagation_s,
                         burst ? 8000.0 : 1000.0, ev.ack));
        break;
      case ModemEvent::kDelivered:  // role_at.erl delivered_extract: DELIVERED,<cnt>,<dst> |
                                    // DELIVEREDIM,<dst>
        write(burst ? "DELIVERED," + std::to_string(pc) + "," + dst + "\r\n"
                    : "DELIVEREDIM," + dst + "\r\n");
        break;
      case ModemEvent::kFailed:  // failed_extract: FAILED,<cnt>,<dst> | FAILEDIM,<dst>
        write(burst ? "FAILED," + std::to_string(pc) + "," + dst + "\r\n"
                    : "FAILEDIM," + dst + "\r\n");
        break;
    }
  }
}

// ---------------------------------------------------------------- client

AtModemClient::AtModemClient(const std::string& host, int port, double timeout_s, int remote_addr,
                             size_t max_burst_bytes, size_t max_instant_bytes)
    : remote_(remote_addr),
      max_burst_(max_burst_bytes),
      max_instant_(max_instant_bytes),
      parser_(std::max<size_t>(1, std::max(max_burst_bytes, max_instant_bytes))) {
  const std::string where = host + ":" + std::to_string(port);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  if (port <= 0 || port > 65535 || ::inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1)
    throw std::runtime_error("AtModemClient: bad address " + where +
                             " (IPv4 address and port 1..65535)");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::string err = "timeout";
  while (std::chrono::steady_clock::now() < deadline) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0)
      throw std::runtime_error(std::string("AtModemClient: socket: ") + std::strerror(errno));
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0) break;
    err = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    ::usleep(50000);  // the modem (server) may not be up yet: retry until the timeout
  }
  if (fd_ < 0) throw std::runtime_error("AtModemClient: cannot connect to " + where + ": " + err);
  setNonBlocking(fd_);
  setNoDelay(fd_);
}

AtModemClient::~AtModemClient() {
  if (fd_ >= 0) ::close(fd_);
}

uint32_t AtModemClient::send(PacketKind kind, const std::vector<uint8_t>& data) {
  if (data.empty()) throw std::invalid_argument("AtModemClient::send: empty packet");
  if (data.size() > maxPacketBytes(kind))
    throw std::invalid_argument(std::string("AtModemClient::send: ") + packetKindName(kind) +
                                " packet of " + std::to_string(data.size()) + " bytes exceeds " +
                                std::to_string(maxPacketBytes(kind)));
  if (fd_ < 0) throw std::runtime_error("AtModemClient::send: not connected");
  if (!writeAll(fd_, formatSend(kind, remote_, data))) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("AtModemClient::send: connection lost");
  }
  const uint32_t id = next_id_++;
  if (next_id_ == 0) next_id_ = 1;
  awaiting_ok_.push_back({id, kind});
  return id;
}

std::vector<ModemEvent> AtModemClient::poll(double now_s) {
  std::vector<ModemEvent> out;
  std::vector<AtMessage> msgs;
  if (fd_ >= 0 && !readMessages(fd_, parser_, msgs, AtModemServer::kReadBudget)) {
    ::close(fd_);
    fd_ = -1;
  }
  auto notify = [&](std::deque<uint32_t>& q, PacketKind kind, bool ok, const std::string& why) {
    if (q.empty()) {
      ++unknown_;
      return;
    }
    ModemEvent ev;
    ev.type = ok ? ModemEvent::kDelivered : ModemEvent::kFailed;
    ev.kind = kind;
    ev.id = q.front();
    ev.time_s = now_s;
    ev.reason = why;
    q.pop_front();
    out.push_back(std::move(ev));
  };
  for (AtMessage& msg : msgs) {
    AtMessage* const m = &msg;
    const std::string& k = m->keyword;
    if (k == "ERROR" && (m->text == "ERROR EFAULT" || m->text == "ERROR OVERLOAD")) {
      ++unknown_;  // asynchronous modem errors (role_at.erl answer_split), not an answer
      continue;
    }
    if (k == "OK" || k == "ERROR" || k == "BUSY") {  // BUSY <reason>: not accepted, like ERROR
      if (awaiting_ok_.empty()) {
        ++unknown_;
        continue;
      }
      const Sent s = awaiting_ok_.front();
      awaiting_ok_.pop_front();
      if (s.control) {
        if (k != "OK") ++position_errors_;
      } else if (k == "OK") {
        (s.kind == PacketKind::kBurst ? burst_ : instant_).push_back(s.id);
      } else {
        ModemEvent ev;
        ev.type = ModemEvent::kFailed;
        ev.kind = s.kind;
        ev.id = s.id;
        ev.time_s = now_s;
        ev.reason = m->text;
        out.push_back(std::move(ev));
      }
    } else if (k == "DELIVERED") {
      notify(burst_, PacketKind::kBurst, true, "");
    } else if (k == "FAILED") {
      notify(burst_, PacketKind::kBurst, false, "failed");
    } else if (k == "DELIVEREDIM") {
      notify(instant_, PacketKind::kInstant, true, "");
    } else if (k == "FAILEDIM") {
      notify(instant_, PacketKind::kInstant, false, "failed");
    } else if (k == "RECV" || k == "RECVIM") {
      ModemEvent ev;
      ev.type = ModemEvent::kReceived;
      ev.kind = k == "RECV" ? PacketKind::kBurst : PacketKind::kInstant;
      ev.data = std::move(m->data);
      ev.time_s = now_s;
      long us = 0;
      if (k == "RECV" && m->fields.size() >= 7 && parseInt(m->fields[6], us))
        ev.propagation_s = us * 1e-6;
      out.push_back(std::move(ev));
    } else {
      ++unknown_;  // identification, extended notifications, malformed lines
    }
  }
  return out;
}

void AtModemClient::postPosition(const Vec3& p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    throw std::invalid_argument("AtModemClient::postPosition: non-finite position");
  if (fd_ < 0) throw std::runtime_error("AtModemClient::postPosition: not connected");
  char line[128];
  std::snprintf(line, sizeof line, "AT@HRPOS,%.3f,%.3f,%.3f\r\n", p.x, p.y, p.z);
  if (!writeAll(fd_, line)) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("AtModemClient::postPosition: connection lost");
  }
  awaiting_ok_.push_back({0, PacketKind::kBurst, true});
}

// ---------------------------------------------------------------- reconnecting client

ReconnectingAtModem::ReconnectingAtModem(std::string host, int port, int remote_addr,
                                         size_t max_burst_bytes, size_t max_instant_bytes)
    : host_(std::move(host)),
      port_(port),
      remote_(remote_addr),
      max_burst_(max_burst_bytes),
      max_instant_(max_instant_bytes) {
  sockaddr_in a{};
  if (port <= 0 || port > 65535 || ::inet_pton(AF_INET, host_.c_str(), &a.sin_addr) != 1)
    throw std::invalid_argument("ReconnectingAtModem: bad address " + where() +
                                " (IPv4 address and port 1..65535)");
}

bool ReconnectingAtModem::ensureConnected() {
  if (connected()) return true;
  client_.reset();
  for (const auto& p : ids_) {  // notifications of the old connection will not come: failed
    ModemEvent ev;
    ev.type = ModemEvent::kFailed;
    ev.kind = p.kind;
    ev.id = p.ours;
    ev.reason = "modem connection lost";
    lost_.push_back(std::move(ev));
  }
  ids_.clear();
  try {
    client_ =
        std::make_unique<AtModemClient>(host_, port_, 0.02, remote_, max_burst_, max_instant_);
    ++connects_;
    error_.clear();
  } catch (const std::exception& e) {
    error_ = e.what();
  }
  return connected();
}

uint32_t ReconnectingAtModem::send(PacketKind kind, const std::vector<uint8_t>& data) {
  if (!connected())
    throw std::runtime_error("modem " + where() + " not connected" +
                             (error_.empty() ? "" : ": " + error_));
  const uint32_t cid = client_->send(kind, data);
  const uint32_t id = next_id_++;
  if (next_id_ == 0) next_id_ = 1;
  ids_.push_back({cid, id, kind});
  return id;
}

std::vector<ModemEvent> ReconnectingAtModem::poll(double now_s) {
  std::vector<ModemEvent> evs;
  if (ensureConnected()) evs = client_->poll(now_s);
  for (ModemEvent& ev : evs) {
    if (ev.type == ModemEvent::kReceived) continue;
    const auto it =
        std::find_if(ids_.begin(), ids_.end(), [&](const Pending& p) { return p.client == ev.id; });
    if (it == ids_.end()) continue;
    ev.id = it->ours;
    ids_.erase(it);
  }
  if (client_ && !client_->connected())
    ensureConnected();  // dropped while reading: fail its packets
  for (ModemEvent& ev : lost_) {
    ev.time_s = now_s;
    evs.push_back(std::move(ev));
  }
  lost_.clear();
  return evs;
}

bool ReconnectingAtModem::postPosition(const Vec3& ned) {
  if (!connected()) return false;
  try {
    client_->postPosition(ned);
  } catch (const std::runtime_error&) {
    return false;
  }
  return true;
}

}  // namespace hrov_comms
