// The TCP state machine of OculusClient against a small Oculus peer of our own on loopback:
// connect, fire request, pings (recorded ones, from test/data), bad / out-of-sequence /
// truncated messages, the peer dropping the connection, reconnection with a doubling,
// bounded delay, a silent peer (data timeout, periodic fire), discovery by status broadcast.
// Waits are on conditions with bounded timeouts.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <thread>

#include "forge.h"
#include "hrov_oculus/client.h"

using namespace hrov_oculus;
using namespace hrov_oculus_test;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kRecording = std::string(HROV_OCULUS_TEST_DATA) + "/three_pings_8bit.raw";

bool waitUntil(const std::function<bool()>& cond, double timeout_s) {
  const auto t0 = Clock::now();
  while (!cond()) {
    if (std::chrono::duration<double>(Clock::now() - t0).count() > timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // polling interval of the condition
  }
  return true;
}

int listenOn(int port) {  // 127.0.0.1:port (0 = any free); returns the fd
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || listen(fd, 4) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}
int portOf(int fd) {
  sockaddr_in a{};
  socklen_t l = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &l);
  return ntohs(a.sin_port);
}
int acceptWithin(int lfd, double s) {
  pollfd p{lfd, POLLIN, 0};
  if (poll(&p, 1, static_cast<int>(s * 1000)) <= 0) return -1;
  return accept(lfd, nullptr, nullptr);
}
bool readExact(int fd, uint8_t* out, size_t n, double s) {
  const auto t0 = Clock::now();
  size_t got = 0;
  while (got < n) {
    const double left = s - std::chrono::duration<double>(Clock::now() - t0).count();
    pollfd p{fd, POLLIN, 0};
    if (left <= 0 || poll(&p, 1, static_cast<int>(left * 1000) + 1) <= 0) return false;
    const ssize_t k = recv(fd, out + got, n - got, 0);
    if (k <= 0) return false;
    got += static_cast<size_t>(k);
  }
  return true;
}
// Reads one SimpleFire v2 request; returns its range (NaN on failure).
double readFire(int fd, double s = 3.0) {
  uint8_t m[kSimpleFire2Size];
  if (!readExact(fd, m, sizeof m, s)) return std::nan("");
  const MessageHeader h = readHeader(m);
  if (h.oculus_id != kOculusId || h.msg_id != kMsgSimpleFire || h.msg_version != 2 ||
      h.payload_size != 73)
    return std::nan("");
  double r;
  std::memcpy(&r, m + 21, 8);
  return r;
}
void sendAll(int fd, const std::vector<uint8_t>& m) {
  size_t off = 0;
  while (off < m.size()) {
    const ssize_t k = send(fd, m.data() + off, m.size() - off, MSG_NOSIGNAL);
    if (k <= 0) return;
    off += static_cast<size_t>(k);
  }
}

struct Recorder {
  std::mutex mu;
  std::vector<uint32_t> ids;
  std::vector<std::pair<ClientState, Clock::time_point>> states;
  size_t count(ClientState s) {
    std::lock_guard<std::mutex> l(mu);
    size_t n = 0;
    for (auto& e : states) n += e.first == s;
    return n;
  }
  size_t pings() {
    std::lock_guard<std::mutex> l(mu);
    return ids.size();
  }
};

ClientOptions fastOptions(int port) {
  ClientOptions o;
  o.host = "127.0.0.1";
  o.data_port = port;
  o.connect_timeout_s = 1.0;
  o.data_timeout_s = 2.0;
  o.fire_period_s = 0;
  o.backoff_initial_s = 0.05;
  o.backoff_max_s = 0.2;
  return o;
}

}  // namespace

TEST(OculusClient, StreamsDropsBadPacketsReconnectsWithBoundedBackoff) {
  const auto rec = splitMessages(readFile(kRecording));
  int lfd = listenOn(0);
  ASSERT_GE(lfd, 0);
  const int port = portOf(lfd);
  Recorder r;
  FireConfig fire;
  fire.master_mode = 2;
  fire.range_m = 2.0;
  OculusClient client(
      fastOptions(port), fire,
      [&](const Ping& p) {
        std::lock_guard<std::mutex> l(r.mu);
        r.ids.push_back(p.ping_id);
      },
      [&](ClientState s, const std::string&) {
        std::lock_guard<std::mutex> l(r.mu);
        r.states.push_back({s, Clock::now()});
      });
  client.start();

  // Connection 1: fire request, then 3 recorded pings with a duplicate, garbage, a
  // corrupted ping and a half message before the peer drops the connection.
  int c = acceptWithin(lfd, 5);
  ASSERT_GE(c, 0);
  EXPECT_DOUBLE_EQ(readFire(c), 2.0);
  std::vector<uint8_t> corrupt = rec[2];
  std::memcpy(&corrupt[122 + 2 * 5], &corrupt[122 + 2 * 4], 2);  // bearing 5 == bearing 4
  const uint8_t garbage[10] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  sendAll(c, rec[0]);
  sendAll(c, rec[1]);
  sendAll(c, rec[1]);  // duplicate: out of sequence
  sendAll(c, std::vector<uint8_t>(garbage, garbage + 10));
  sendAll(c, corrupt);  // malformed
  sendAll(c, rec[2]);
  ForgeSpec s;
  s.ping_id = 415400;
  const std::vector<uint8_t> extra = forgePing(s);
  sendAll(c, std::vector<uint8_t>(extra.begin(), extra.begin() + 500));  // cut off by the drop
  ASSERT_TRUE(waitUntil([&] { return r.pings() == 3; }, 5));
  close(c);

  // Connection 2 (after the initial delay: the first connection delivered pings): the
  // sequence restarts (id 1 < 415325 is accepted), and a new fire config is sent at once.
  c = acceptWithin(lfd, 5);
  ASSERT_GE(c, 0);
  EXPECT_DOUBLE_EQ(readFire(c), 2.0);
  s.ping_id = 1;
  sendAll(c, forgePing(s));
  ASSERT_TRUE(waitUntil([&] { return r.pings() == 4; }, 5));
  FireConfig f2 = fire;
  f2.range_m = 5.0;
  client.setFireConfig(f2);
  EXPECT_DOUBLE_EQ(readFire(c), 5.0);
  FireConfig bad = fire;
  bad.range_m = 11.0;  // beyond the M1200d's 10 m in high-frequency mode
  EXPECT_THROW(client.setFireConfig(bad), std::invalid_argument);
  {
    const ClientCounters k = client.counters();
    EXPECT_EQ(k.pings, 4u);
    EXPECT_EQ(k.out_of_sequence, 1u);
    EXPECT_EQ(k.bad_messages, 2u);  // the corrupted ping and the cut-off one
    EXPECT_EQ(k.truncated, 1u);
    EXPECT_EQ(k.discarded_bytes, 10u + 500u);
    EXPECT_EQ(k.connects, 2u);
    EXPECT_EQ(k.disconnects, 1u);
    EXPECT_EQ(k.missed_pings, 0u);
  }
  // The peer goes away: connection 2 is closed and nobody listens any more.
  close(c);
  close(lfd);
  const size_t before = r.count(ClientState::kConnecting);
  ASSERT_TRUE(waitUntil([&] { return r.count(ClientState::kConnecting) >= before + 6; }, 10));
  {
    std::lock_guard<std::mutex> l(r.mu);
    std::vector<double> gaps;
    size_t connecting = 0;
    Clock::time_point last{};
    for (auto& e : r.states) {
      if (e.first != ClientState::kConnecting) continue;
      ++connecting;
      if (last != Clock::time_point{})
        gaps.push_back(std::chrono::duration<double>(e.second - last).count());
      last = e.second;
    }
    // Attempts after the drop: delay 0.05 (pings were delivered; this gap also holds the
    // streaming time), then 0.1, 0.2, 0.2 (the bound).
    const double expect[] = {0.05, 0.1, 0.2, 0.2, 0.2};
    ASSERT_GE(gaps.size(), 7u);
    const size_t first = gaps.size() - (connecting - before);
    for (int i = 0; i < 5; ++i) EXPECT_GE(gaps[first + i], 0.9 * expect[i]) << "gap " << i;
  }
  EXPECT_DOUBLE_EQ(client.counters().backoff_s, 0.2);
  EXPECT_GE(client.counters().connect_failures, 5u);
  EXPECT_NE(client.counters().last_error.find("Connection refused"), std::string::npos)
      << client.counters().last_error;

  // The peer comes back on the same port: the client reconnects and streams again.
  lfd = listenOn(port);
  ASSERT_GE(lfd, 0);
  c = acceptWithin(lfd, 5);
  ASSERT_GE(c, 0);
  EXPECT_DOUBLE_EQ(readFire(c), 5.0);  // the last accepted fire config
  sendAll(c, rec[0]);
  ASSERT_TRUE(waitUntil([&] { return r.pings() == 5; }, 5));
  client.stop();
  EXPECT_EQ(client.state(), ClientState::kStopped);
  close(c);
  close(lfd);
  std::lock_guard<std::mutex> l(r.mu);
  EXPECT_EQ(r.ids, (std::vector<uint32_t>{415323, 415324, 415325, 1, 415323}));
}

TEST(OculusClient, SilentPeerTimesOutAndFireIsRepeated) {
  int lfd = listenOn(0);
  ASSERT_GE(lfd, 0);
  ClientOptions o = fastOptions(portOf(lfd));
  o.data_timeout_s = 0.5;
  o.fire_period_s = 0.1;
  std::atomic<int> pings{0};
  OculusClient client(o, FireConfig(), [&](const Ping&) { ++pings; });
  client.start();
  const int c = acceptWithin(lfd, 5);
  ASSERT_GE(c, 0);
  int fires = 0;
  while (!std::isnan(readFire(c, 2.0))) ++fires;  // until the client gives up on the silent peer
  EXPECT_GE(fires, 3);                            // ~0.5 s / 0.1 s
  ASSERT_TRUE(waitUntil([&] { return client.counters().disconnects >= 1; }, 5));
  EXPECT_NE(client.counters().last_error.find("no ping for"), std::string::npos)
      << client.counters().last_error;
  EXPECT_EQ(pings.load(), 0);
  client.stop();
  close(c);
  close(lfd);
}

TEST(OculusClient, DiscoversTheSonarFromItsStatusBroadcast) {
  int lfd = listenOn(0);
  ASSERT_GE(lfd, 0);
  // A free UDP port for the "broadcasts".
  const int probe = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(probe, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t al = sizeof a;
  getsockname(probe, reinterpret_cast<sockaddr*>(&a), &al);
  const int udp_port = ntohs(a.sin_port);
  close(probe);

  ClientOptions o = fastOptions(portOf(lfd));
  o.host = "";
  o.status_port = udp_port;
  o.discovery_timeout_s = 5;
  std::atomic<int> pings{0};
  OculusClient client(o, FireConfig(), [&](const Ping&) { ++pings; });
  client.start();
  std::atomic<bool> done{false};
  std::thread broadcaster([&] {
    const int u = socket(AF_INET, SOCK_DGRAM, 0);
    const std::vector<uint8_t> st = forgeStatus(7892, 1042);
    const uint8_t junk[20] = {0};
    while (!done) {
      sendto(u, junk, sizeof junk, 0, reinterpret_cast<sockaddr*>(&a),
             sizeof a);  // refused, counted
      sendto(u, st.data(), st.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // broadcast period
    }
    close(u);
  });
  const int c = acceptWithin(lfd, 5);
  done = true;
  broadcaster.join();
  ASSERT_GE(c, 0);
  EXPECT_FALSE(std::isnan(readFire(c)));
  sendAll(c, forgePing(ForgeSpec()));
  EXPECT_TRUE(waitUntil([&] { return pings.load() == 1; }, 5));
  EXPECT_EQ(client.counters().device, "127.0.0.1");
  EXPECT_GE(client.counters().bad_messages, 1u);  // the junk datagram
  client.stop();
  close(c);
  close(lfd);
}

TEST(OculusClient, OptionsOutOfBoundsAreRefused) {
  auto msg = [](const std::function<void(ClientOptions&)>& edit) {
    ClientOptions o;
    edit(o);
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(msg([](ClientOptions& o) { o.backoff_max_s = 400; }),
            "backoff_max_s = 400 outside [0.5, 300]");
  EXPECT_EQ(msg([](ClientOptions& o) { o.backoff_initial_s = 0; }),
            "backoff_initial_s = 0 outside [0.01, 60]");
  EXPECT_EQ(msg([](ClientOptions& o) { o.data_port = 70000; }),
            "data_port = 70000 outside [1, 65535]");
  EXPECT_EQ(msg([](ClientOptions& o) { o.host = "sonar.local"; }),
            "host = 'sonar.local' is not an IPv4 address (\"\" = discover)");
  EXPECT_EQ(msg([](ClientOptions&) {}), "accepted");
}

TEST(OculusClient, StopIsPromptDuringALongBackoff) {
  const int lfd = listenOn(0);
  const int port = portOf(lfd);
  close(lfd);  // nobody listens: refused at once, then a 30 s delay
  ClientOptions o = fastOptions(port);
  o.backoff_initial_s = 30;
  o.backoff_max_s = 60;
  OculusClient client(o, FireConfig(), [](const Ping&) {});
  client.start();
  ASSERT_TRUE(waitUntil([&] { return client.state() == ClientState::kBackoff; }, 5));
  EXPECT_DOUBLE_EQ(client.counters().backoff_s, 30.0);
  const auto t0 = Clock::now();
  client.stop();
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0);
  EXPECT_EQ(client.state(), ClientState::kStopped);
}
