// TCP / UDP client of an Oculus sonar (see client.h).
#include "hrov_oculus/client.h"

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
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace hrov_oculus {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void bound(const char* field, double v, double lo, double hi, bool open_lo = false) {
  if (!(open_lo ? v > lo : v >= lo) || !(v <= hi)) {
    std::ostringstream s;
    s << field << " = " << v << " outside " << (open_lo ? "(" : "[") << lo << ", " << hi << "]";
    throw std::invalid_argument(s.str());
  }
}

std::string errnoText(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

int msOf(double s) { return static_cast<int>(std::max(0.0, std::min(s, 3600.0)) * 1000.0 + 0.5); }

}  // namespace

void ClientOptions::validate() const {
  if (!host.empty()) {
    in_addr a;
    if (inet_pton(AF_INET, host.c_str(), &a) != 1)
      throw std::invalid_argument("host = '" + host + "' is not an IPv4 address (\"\" = discover)");
  }
  bound("data_port", data_port, 1, 65535);
  bound("status_port", status_port, 1, 65535);
  bound("discovery_timeout_s", discovery_timeout_s, 0, 60, true);
  bound("connect_timeout_s", connect_timeout_s, 0, 60, true);
  bound("data_timeout_s", data_timeout_s, 0, 60, true);
  bound("fire_period_s", fire_period_s, 0, 60);
  bound("backoff_initial_s", backoff_initial_s, 0.01, 60);
  bound("backoff_max_s", backoff_max_s, backoff_initial_s, 300);
  bound("sequence_resync_after", sequence_resync_after, 1, 1000);
}

const char* toString(ClientState s) {
  switch (s) {
    case ClientState::kStopped:
      return "stopped";
    case ClientState::kDiscovering:
      return "discovering";
    case ClientState::kConnecting:
      return "connecting";
    case ClientState::kStreaming:
      return "streaming";
    case ClientState::kBackoff:
      return "backoff";
  }
  return "?";
}

OculusClient::OculusClient(ClientOptions opts, FireConfig fire, PingCallback on_ping,
                           StateCallback on_state)
    : opts_(std::move(opts)),
      on_ping_(std::move(on_ping)),
      on_state_(std::move(on_state)),
      fire_(fire) {
  opts_.validate();
  fire_.validate();
  if (!on_ping_) throw std::invalid_argument("OculusClient: no ping callback");
  if (pipe(wake_) != 0) throw std::runtime_error(errnoText("pipe"));
  for (int fd : wake_) fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
}

OculusClient::~OculusClient() {
  stop();
  for (int fd : wake_)
    if (fd >= 0) close(fd);
}

void OculusClient::start() {
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread(&OculusClient::run, this);
}

void OculusClient::stop() {
  {
    std::lock_guard<std::mutex> l(mu_);  // under the lock: waitFor() cannot miss the wake-up
    stop_ = true;
  }
  cv_.notify_all();
  const char b = 's';
  if (write(wake_[1], &b, 1) < 0) { /* pipe full: a wake-up is already pending */
  }
  if (thread_.joinable()) thread_.join();
  state_ = ClientState::kStopped;
}

void OculusClient::setFireConfig(const FireConfig& fire) {
  fire.validate();
  {
    std::lock_guard<std::mutex> l(mu_);
    fire_ = fire;
    fire_changed_ = true;
  }
  const char b = 'f';
  if (write(wake_[1], &b, 1) < 0) { /* a wake-up is already pending */
  }
}

ClientCounters OculusClient::counters() const {
  std::lock_guard<std::mutex> l(mu_);
  return counters_;
}

void OculusClient::setState(ClientState s, const std::string& detail) {
  state_ = s;
  if (on_state_) on_state_(s, detail);
}

void OculusClient::fail(const std::string& what) {
  std::lock_guard<std::mutex> l(mu_);
  counters_.last_error = what;
}

bool OculusClient::waitFor(double seconds) {
  std::unique_lock<std::mutex> l(mu_);
  return !cv_.wait_for(l, std::chrono::duration<double>(seconds), [this] { return stop_.load(); });
}

void OculusClient::run() {
  double delay = opts_.backoff_initial_s;
  while (!stop_) {
    std::string host = opts_.host;
    bool delivered = false;
    if (host.empty()) {
      setState(ClientState::kDiscovering,
               "listening for status broadcasts on UDP " + std::to_string(opts_.status_port));
      if (!discover(host)) host.clear();
    }
    if (!host.empty() && !stop_) {
      {
        std::lock_guard<std::mutex> l(mu_);
        counters_.device = host;
      }
      setState(ClientState::kConnecting, host + ":" + std::to_string(opts_.data_port));
      const int fd = connectTo(host);
      if (fd >= 0) {
        {
          std::lock_guard<std::mutex> l(mu_);
          ++counters_.connects;
        }
        setState(ClientState::kStreaming, host + ":" + std::to_string(opts_.data_port));
        const uint64_t before = counters().pings;
        stream(fd);
        close(fd);
        delivered = counters().pings > before;
        if (!stop_) {
          std::lock_guard<std::mutex> l(mu_);
          ++counters_.disconnects;
        }
      } else {
        std::lock_guard<std::mutex> l(mu_);
        ++counters_.connect_failures;
      }
    } else if (!stop_) {
      std::lock_guard<std::mutex> l(mu_);
      ++counters_.connect_failures;
    }
    if (stop_) break;
    if (delivered) delay = opts_.backoff_initial_s;
    std::string err;
    {
      std::lock_guard<std::mutex> l(mu_);
      counters_.backoff_s = delay;
      err = counters_.last_error;
    }
    std::ostringstream s;
    s << "retry in " << delay << " s (" << err << ")";
    setState(ClientState::kBackoff, s.str());
    if (!waitFor(delay)) break;
    delay = std::min(2.0 * delay, opts_.backoff_max_s);
  }
  state_ = ClientState::kStopped;
}

bool OculusClient::discover(std::string& host) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) {
    fail(errnoText("discovery socket"));
    return false;
  }
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  setsockopt(fd, SOL_SOCKET, SO_REUSEPORT, &one, sizeof one);
  setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(opts_.status_port));
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    fail(errnoText(("bind UDP " + std::to_string(opts_.status_port)).c_str()));
    close(fd);
    return false;
  }
  const auto t0 = Clock::now();
  std::vector<uint8_t> buf(2048);
  bool found = false;
  while (!stop_ && !found) {
    const double left = opts_.discovery_timeout_s - since(t0);
    if (left <= 0) {
      fail("no Oculus status broadcast within " + std::to_string(opts_.discovery_timeout_s) +
           " s on UDP " + std::to_string(opts_.status_port));
      break;
    }
    pollfd p[2] = {{fd, POLLIN, 0}, {wake_[0], POLLIN, 0}};
    if (poll(p, 2, msOf(left)) <= 0) continue;
    if (p[1].revents) {
      char c[64];
      while (read(wake_[0], c, sizeof c) > 0) {
      }
      continue;
    }
    sockaddr_in from{};
    socklen_t fl = sizeof from;
    const ssize_t n =
        recvfrom(fd, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &fl);
    if (n <= 0) continue;
    DeviceStatus st;
    const ParseResult r = parseStatus(buf.data(), static_cast<size_t>(n), st);
    if (!r.ok()) {
      std::lock_guard<std::mutex> l(mu_);
      ++counters_.bad_messages;
      counters_.last_error = std::string("status broadcast: ") + r.message;
      continue;
    }
    char ip[INET_ADDRSTRLEN];
    inet_ntop(AF_INET, &from.sin_addr, ip, sizeof ip);
    host = ip;
    found = true;
  }
  close(fd);
  return found;
}

int OculusClient::connectTo(const std::string& host) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) {
    fail(errnoText("socket"));
    return -1;
  }
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(opts_.data_port));
  inet_pton(AF_INET, host.c_str(), &a.sin_addr);
  const std::string where = host + ":" + std::to_string(opts_.data_port);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 && errno != EINPROGRESS) {
    fail(errnoText(("connect " + where).c_str()));
    close(fd);
    return -1;
  }
  pollfd p[2] = {{fd, POLLOUT, 0}, {wake_[0], POLLIN, 0}};
  const int n = poll(p, 2, msOf(opts_.connect_timeout_s));
  int err = 0;
  socklen_t el = sizeof err;
  if (n <= 0 || !(p[0].revents & (POLLOUT | POLLERR | POLLHUP)) ||
      getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &el) != 0 || err != 0) {
    fail("connect " + where + ": " +
         (err      ? std::strerror(err)
          : n == 0 ? "timed out"
                   : "interrupted"));
    close(fd);
    return -1;
  }
  return fd;
}

namespace {
bool sendAll(int fd, const std::vector<uint8_t>& m, std::string& err) {
  size_t off = 0;
  const auto t0 = Clock::now();
  while (off < m.size()) {
    const ssize_t n = send(fd, m.data() + off, m.size() - off, MSG_NOSIGNAL);
    if (n > 0) {
      off += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK) && since(t0) < 1.0) {
      pollfd p{fd, POLLOUT, 0};
      poll(&p, 1, 100);
      continue;
    }
    err = errnoText("send fire request");
    return false;
  }
  return true;
}
}  // namespace

void OculusClient::stream(int fd) {
  Framer framer;
  PingSequence seq(opts_.sequence_resync_after);
  std::vector<uint8_t> buf(1 << 16), msg;
  auto last_ping = Clock::now();
  auto last_fire = Clock::now();
  bool send_fire = true;
  uint64_t missed_base = 0, discarded_base = 0;
  // A message cut off by the end of the connection is counted as truncated.
  struct CountCutOff {
    OculusClient* c;
    const Framer& f;
    ~CountCutOff() {
      if (f.buffered() == 0) return;
      std::lock_guard<std::mutex> l(c->mu_);
      ++c->counters_.bad_messages;
      ++c->counters_.truncated;
      c->counters_.discarded_bytes += f.buffered();
    }
  } cut_off{this, framer};
  while (!stop_) {
    if (send_fire) {
      std::vector<uint8_t> m;
      {
        std::lock_guard<std::mutex> l(mu_);
        m = encodeSimpleFire2(fire_);
        fire_changed_ = false;
      }
      std::string err;
      if (!sendAll(fd, m, err)) {
        fail(err);
        return;
      }
      std::lock_guard<std::mutex> l(mu_);
      ++counters_.fires_sent;
      last_fire = Clock::now();
      send_fire = false;
    }
    double wait = opts_.data_timeout_s - since(last_ping);
    if (wait <= 0) {
      fail("no ping for " + std::to_string(opts_.data_timeout_s) + " s");
      return;
    }
    if (opts_.fire_period_s > 0)
      wait = std::min(wait, std::max(0.0, opts_.fire_period_s - since(last_fire)));
    pollfd p[2] = {{fd, POLLIN, 0}, {wake_[0], POLLIN, 0}};
    const int n = poll(p, 2, msOf(wait));
    if (n < 0 && errno != EINTR) {
      fail(errnoText("poll"));
      return;
    }
    if (opts_.fire_period_s > 0 && since(last_fire) >= opts_.fire_period_s) send_fire = true;
    if (n <= 0) continue;
    if (p[1].revents) {
      char c[64];
      while (read(wake_[0], c, sizeof c) > 0) {
      }
      std::lock_guard<std::mutex> l(mu_);
      if (fire_changed_) send_fire = true;
    }
    if (!(p[0].revents & (POLLIN | POLLERR | POLLHUP))) continue;
    const ssize_t got = recv(fd, buf.data(), buf.size(), 0);
    if (got == 0) {
      fail("peer closed the connection");
      return;
    }
    if (got < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
      fail(errnoText("recv"));
      return;
    }
    framer.push(buf.data(), static_cast<size_t>(got));
    while (framer.next(msg)) {
      Ping ping;
      const ParseResult r = parsePing(msg.data(), msg.size(), ping);
      bool deliver = false;
      {
        std::lock_guard<std::mutex> l(mu_);
        ++counters_.messages;
        if (r.status == ParseStatus::kNotAPing)
          ++counters_.other_messages;
        else if (!r.ok()) {
          ++counters_.bad_messages;
          if (r.status == ParseStatus::kTruncated) ++counters_.truncated;
          counters_.last_error =
              std::string("ping dropped: ") + toString(r.status) + ": " + r.message;
        } else if (!seq.accept(ping.ping_id)) {
          ++counters_.out_of_sequence;
          counters_.last_error =
              "ping " + std::to_string(ping.ping_id) + " out of sequence: dropped";
        } else {
          deliver = true;
          ++counters_.pings;
        }
        counters_.missed_pings += seq.missed() - missed_base;
        missed_base = seq.missed();
        counters_.discarded_bytes += framer.discardedBytes() - discarded_base;
        discarded_base = framer.discardedBytes();
      }
      if (deliver) {
        last_ping = Clock::now();
        on_ping_(ping);
      }
    }
  }
}

}  // namespace hrov_oculus
