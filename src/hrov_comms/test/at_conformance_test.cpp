// Conformance of the AT link with EvoLogics' own AT implementation, evins
// (github.com/EvoLogics/evins; read for understanding, its grammar encoded here, no Erlang):
//   * src/role_at.erl      the host side: parses what a modem sends (answer_split,
//                          recv_extract_helper, delivered_extract, failed_extract) and formats
//                          the host's commands (from_term_helper);
//   * src/role_at_impl.erl the modem side: parses a host's commands (split, at_send_extract) and
//                          formats the modem's answers and notifications (from_term).
// Field types as those parsers read them: an integer is what Erlang's binary_to_integer takes
// ([+-]?digits), a float what binary_to_float takes (digits '.' digits, optional exponent:
// "0" is refused, which is what issue 14 found in our RECV/RECVIM velocity).
// Both directions: what our emulator (AtModemServer) writes must be read by role_at.erl, what
// our client writes must be read by role_at_impl.erl; what role_at_impl.erl writes must be read
// by our client, what role_at.erl sends (p<pid> forms, \n line ends) must be served by our
// emulator.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "hrov_comms/at_modem.h"
#include "hrov_comms/modem.h"

using namespace hrov_comms;

namespace {
const std::string kInt = "[+-]?[0-9]+";                               // binary_to_integer
const std::string kFloat = "[+-]?[0-9]+\\.[0-9]+([eE][+-]?[0-9]+)?";  // binary_to_float

// Modem -> host lines without data (role_at.erl answer_split and the *_extract functions).
struct Form {
  const char* name;
  std::regex re;
};
const std::vector<Form>& modemLineForms() {
  static const std::vector<Form> forms = {
      {"OK (sync, singleline)", std::regex("OK")},
      {"<value> (sync, singleline, e.g. AT?PC)", std::regex("[0-9]+")},
      {"ERROR|BUSY <reason>", std::regex("(ERROR|BUSY) .*")},
      {"DELIVERED,<cnt>,<dst>", std::regex("DELIVERED," + kInt + "," + kInt)},
      {"DELIVEREDIM,<dst>", std::regex("DELIVEREDIM," + kInt)},
      {"FAILED,<cnt>,<dst>", std::regex("FAILED," + kInt + "," + kInt)},
      {"FAILEDIM,<dst>", std::regex("FAILEDIM," + kInt)},
  };
  return forms;
}
// RECV,[p<pid>,]len,src,dst,bitrate,rssi,int,ptime,vel,data\r\n and
// RECVIM,[p<pid>,]len,src,dst,flag,dur,rssi,int,vel,data\r\n (recv_extract_helper; the flag
// is binary_to_flag's ack | noack | force).
const std::regex kRecvHead("^RECV,(p[0-9]+,)?([0-9]+)," + kInt + "," + kInt + "," + kInt + "," +
                           kInt + "," + kInt + "," + kInt + "," + kFloat + ",");
const std::regex kRecvImHead("^RECVIM,(p[0-9]+,)?([0-9]+)," + kInt + "," + kInt +
                             ",(ack|noack|force)," + kInt + "," + kInt + "," + kInt + "," + kFloat +
                             ",");

struct ModemOutput {
  std::string kind;  // the form's name, "RECV", "RECVIM"
  std::string line;  // the line without its data
  std::string data;
  std::string flag;  // RECVIM
};

// Splits what a modem wrote as role_at.erl would, failing on anything it would not read.
std::vector<ModemOutput> readAsEvins(std::string s) {
  std::vector<ModemOutput> out;
  while (!s.empty()) {
    std::smatch m;
    const std::string head = s.substr(0, 200);
    const bool recv = std::regex_search(head, m, kRecvHead);
    const bool recvim = !recv && std::regex_search(head, m, kRecvImHead);
    if (recv || recvim) {
      const size_t len = std::stoul(m[2].str());
      const size_t at = static_cast<size_t>(m.length(0));
      EXPECT_GE(s.size(), at + len + 2) << "truncated " << head;
      if (s.size() < at + len + 2) break;
      EXPECT_EQ(s.substr(at + len, 2), "\r\n") << "RECV data not followed by \\r\\n: " << head;
      out.push_back(
          {recv ? "RECV" : "RECVIM", s.substr(0, at), s.substr(at, len), recvim ? m[3].str() : ""});
      s.erase(0, at + len + 2);
      continue;
    }
    EXPECT_NE(head.rfind("RECV", 0), 0u) << "a RECV form role_at.erl rejects: " << head;
    const size_t e = s.find("\r\n");
    EXPECT_NE(e, std::string::npos) << "a line without \\r\\n: " << head;
    if (e == std::string::npos) break;
    const std::string line = s.substr(0, e);
    EXPECT_EQ(line.find('\n'), std::string::npos) << "bare \\n inside: " << line;
    s.erase(0, e + 2);
    const Form* form = nullptr;
    for (const Form& f : modemLineForms())
      if (std::regex_match(line, f.re)) {
        form = &f;
        break;
      }
    EXPECT_NE(form, nullptr) << "no evins form reads '" << line << "'";
    out.push_back({form ? form->name : "?", line, "", ""});
  }
  return out;
}

// A raw TCP host: writes bytes as given, collects every byte the modem writes.
class RawHost {
 public:
  explicit RawHost(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0)
      throw std::runtime_error("connect");
    fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL, 0) | O_NONBLOCK);
  }
  ~RawHost() { ::close(fd_); }
  void send(const std::string& s) {
    ASSERT_EQ(::send(fd_, s.data(), s.size(), MSG_NOSIGNAL), static_cast<ssize_t>(s.size()));
  }
  // Reads what is there; false once the modem closed the connection.
  bool read() {
    char b[4096];
    for (;;) {
      const ssize_t n = ::recv(fd_, b, sizeof b, 0);
      if (n > 0) {
        got.append(b, static_cast<size_t>(n));
        continue;
      }
      return n < 0;
    }
  }
  std::string got;

 private:
  int fd_ = -1;
};

// A raw TCP modem: one accepted host, bytes written as given.
class RawModem {
 public:
  RawModem() {
    lfd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(lfd_, reinterpret_cast<sockaddr*>(&a), sizeof(a));
    ::listen(lfd_, 1);
    socklen_t l = sizeof(a);
    getsockname(lfd_, reinterpret_cast<sockaddr*>(&a), &l);
    port = ntohs(a.sin_port);
  }
  ~RawModem() {
    if (fd_ >= 0) ::close(fd_);
    ::close(lfd_);
  }
  void accept() { fd_ = ::accept(lfd_, nullptr, nullptr); }
  void send(const std::string& s) {
    ASSERT_EQ(::send(fd_, s.data(), s.size(), MSG_NOSIGNAL), static_cast<ssize_t>(s.size()));
  }
  std::string readSome() {
    char b[4096];
    const ssize_t n = ::recv(fd_, b, sizeof b, MSG_DONTWAIT);
    return n > 0 ? std::string(b, static_cast<size_t>(n)) : std::string();
  }
  int port = 0;

 private:
  int lfd_ = -1, fd_ = -1;
};

std::vector<uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

int count(const std::vector<ModemOutput>& v, const std::string& kind) {
  int n = 0;
  for (const auto& o : v) n += o.kind == kind;
  return n;
}
}  // namespace

// Modem -> host, and host -> modem as role_at.erl sends it: our emulator served with evins'
// own command forms (p<pid>, \n line ends, noack) writes only what role_at.erl reads.
TEST(AtConformance, EmulatorAnswersInTheModemsGrammar) {
  auto ch = std::make_shared<AcousticChannel>(ModemConfig{});
  ch->setPositions({0, 0, 0}, {150, 0, 0});
  EmulatedModem top(ch, 0), veh(ch, 1);
  AtModemServer server(top, 0, 1, 2);
  RawHost host(server.port());
  // role_at.erl from_term_helper: AT*SEND,p<pid>,<len>,<dst>,<data> and
  // AT*SENDIM,p<pid>,<len>,<dst>,<flag>,<data>, with its default line end "\n".
  host.send("AT*SEND,p0,5,2,hello\n");
  host.send("AT?PC\n");
  host.send("AT*SENDIM,p0,4,2,ack,ping\n");
  host.send("AT*SENDIM,p0,4,2,noack,pong\r\n");
  host.send("AT*SEND,3,2,abc\r\n");  // without p<pid> (the S2C manual's form)
  std::vector<ModemEvent> at_vehicle;
  for (double t = 0; t < 6.0; t += 0.05) {
    if (std::abs(t - 3.0) < 1e-6) {
      veh.send(PacketKind::kBurst, bytes("from the vehicle\r\n,"));
      veh.send(PacketKind::kInstant, bytes("im-ack"));
      veh.sendUnacknowledged(bytes("im-noack"));
    }
    server.service(t);
    for (auto& e : veh.poll(t)) at_vehicle.push_back(e);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ASSERT_TRUE(host.read());
  }
  // Then two packets out of range: FAILED,<cnt>,<dst> and FAILEDIM,<dst>.
  ch->setPositions({0, 0, 0}, {5000, 0, 0});
  host.send("AT*SEND,4,2,lost\r\nAT*SENDIM,4,2,ack,gone\r\n");
  for (double t = 6.0; t < 45.0; t += 0.05) {
    server.service(t);
    (void)veh.poll(t);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ASSERT_TRUE(host.read());
  }
  const std::vector<ModemOutput> out = readAsEvins(host.got);
  EXPECT_EQ(server.errors(), 0u);
  EXPECT_EQ(count(out, "OK (sync, singleline)"), 6);
  EXPECT_EQ(count(out, "<value> (sync, singleline, e.g. AT?PC)"), 1);
  EXPECT_EQ(count(out, "DELIVERED,<cnt>,<dst>"), 2);
  EXPECT_EQ(count(out, "DELIVEREDIM,<dst>"), 1);  // the noack message gets none
  EXPECT_EQ(count(out, "FAILED,<cnt>,<dst>"), 1);
  EXPECT_EQ(count(out, "FAILEDIM,<dst>"), 1);
  EXPECT_EQ(count(out, "RECV"), 1);
  EXPECT_EQ(count(out, "RECVIM"), 2);
  std::vector<std::string> lines, flags, data;
  for (const auto& o : out) {
    lines.push_back(o.line);
    if (!o.data.empty()) data.push_back(o.data);
    if (o.kind == "RECVIM") flags.push_back(o.flag);
  }
  // AT?PC answers the counter of the burst just sent; DELIVERED carries it (role_at users
  // match DELIVERED,<cnt> to AT?PC), bursts counted 1, 2, 3 per modem.
  EXPECT_NE(std::find(lines.begin(), lines.end(), "1"), lines.end());
  EXPECT_NE(std::find(lines.begin(), lines.end(), "DELIVERED,1,2"), lines.end());
  EXPECT_NE(std::find(lines.begin(), lines.end(), "DELIVERED,2,2"), lines.end());
  EXPECT_NE(std::find(lines.begin(), lines.end(), "FAILED,3,2"), lines.end());
  EXPECT_EQ(flags, (std::vector<std::string>{"ack", "noack"}));
  EXPECT_EQ(data, (std::vector<std::string>{"from the vehicle\r\n,", "im-ack", "im-noack"}));
  // Velocity written as a decimal (role_at_impl from_term "~.2.0f").
  for (const auto& o : out)
    if (!o.data.empty()) {
      EXPECT_EQ(o.line.substr(o.line.size() - 6), ",0.00,") << o.line;
    }
  // The vehicle end received the host's packets byte for byte, the noack one too.
  std::vector<std::string> rx;
  for (const auto& e : at_vehicle)
    if (e.type == ModemEvent::kReceived) rx.emplace_back(e.data.begin(), e.data.end());
  EXPECT_EQ(rx, (std::vector<std::string>{"hello", "ping", "pong", "abc"}));
  for (const auto& e : at_vehicle)
    if (e.type == ModemEvent::kReceived && e.kind == PacketKind::kInstant) {
      EXPECT_EQ(e.ack, std::string(e.data.begin(), e.data.end()) == "ping");
    }
}

// Host -> modem as our client writes it, read with role_at_impl.erl's at_send_extract forms
// (its line end configured as \r\n, which our client sends).
TEST(AtConformance, ClientCommandsInTheHostGrammar) {
  const std::string eol = "\r\n";
  const std::vector<uint8_t> d = {'a', '\r', '\n', ',', 0, 255, 'z'};
  const std::string send = formatSend(PacketKind::kBurst, 2, d);
  const std::string im = formatSend(PacketKind::kInstant, 2, d);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(send, m, std::regex("^AT\\*SEND(,p([0-9]*))?,([0-9]+),([0-9]+),")));
  EXPECT_EQ(std::stoul(m[3].str()), d.size());
  EXPECT_EQ(send.substr(static_cast<size_t>(m.length(0))), std::string(d.begin(), d.end()) + eol);
  ASSERT_TRUE(
      std::regex_search(im, m, std::regex("^AT\\*SENDIM(,p([0-9]*))?,([0-9]+),([0-9]+),([^,]+),")));
  EXPECT_EQ(std::stoul(m[3].str()), d.size());
  EXPECT_EQ(m[5].str(), "ack");  // binary_to_atom: ack | noack | force
  EXPECT_EQ(im.substr(static_cast<size_t>(m.length(0))), std::string(d.begin(), d.end()) + eol);
}

// Modem -> host as role_at_impl.erl formats it (from_term), read by our parser and client:
// every answer and notification our client uses, the p<pid> forms, and notifications it does
// not use (ignored, counted as unknown, without losing its place).
TEST(AtConformance, ClientReadsEvinsFormattedAnswers) {
  const std::string evins =
      "RECVSTART\r\n"
      "RECV,5,2,1,8000,-50,200,100000,0.00,hello\r\n"        // {recv,...}
      "RECV,p0,5,2,1,8000,-48,190,200000,-0.25,world\r\n"    // {pid,0},{recv,...}
      "RECVIM,4,2,1,ack,32000,-50,200,0.00,ping\r\n"         // {recvim,...}
      "RECVIM,p3,4,2,1,noack,32000,-50,200,1.50,p\r\ng\r\n"  // {pid,3}, data with \r\n
      "SENDSTART,2,im,32000,0\r\n"
      "SENDEND,2,im,123456,32000\r\n"
      "RECVEND,123456,32000,-50,200\r\n"
      "BITRATE,local,8000\r\n"
      "USBLANGLES,1.00,2.00,2,0.10,0.20,0.30,0.40,0.50,0.60,0.70,-50,200,0.01\r\n";
  AtParser p;
  p.push(evins.data(), evins.size());
  std::vector<AtMessage> got;
  while (auto m = p.next()) got.push_back(*m);
  ASSERT_EQ(got.size(), 10u);
  EXPECT_EQ(p.buffered(), 0u);
  EXPECT_EQ(got[1].keyword, "RECV");
  EXPECT_EQ(std::string(got[1].data.begin(), got[1].data.end()), "hello");
  EXPECT_EQ(got[1].pid, -1);
  EXPECT_EQ(got[2].keyword, "RECV");
  EXPECT_EQ(got[2].pid, 0);
  ASSERT_EQ(got[2].fields.size(), 8u);
  EXPECT_EQ(got[2].fields[6], "200000");  // ptime, the same index as without p<pid>
  EXPECT_EQ(got[2].fields[7], "-0.25");
  EXPECT_EQ(got[3].keyword, "RECVIM");
  EXPECT_EQ(got[3].fields[3], "ack");
  EXPECT_EQ(got[4].pid, 3);
  EXPECT_EQ(got[4].fields[3], "noack");
  EXPECT_EQ(std::string(got[4].data.begin(), got[4].data.end()), "p\r\ng");
  for (size_t i : {0u, 5u, 6u, 7u, 8u, 9u}) EXPECT_TRUE(got[i].error.empty()) << got[i].text;

  // The client on a connection from a modem that speaks exactly so.
  RawModem modem;
  AtModemClient client("127.0.0.1", modem.port, 2.0);
  modem.accept();
  const uint32_t b1 = client.send(PacketKind::kBurst, bytes("one"));
  const uint32_t b2 = client.send(PacketKind::kBurst, bytes("two"));
  const uint32_t i1 = client.send(PacketKind::kInstant, bytes("im1"));
  const uint32_t i2 = client.send(PacketKind::kInstant, bytes("im2"));
  const uint32_t b3 = client.send(PacketKind::kBurst, bytes("three"));
  const uint32_t b4 = client.send(PacketKind::kBurst, bytes("four"));
  // What it sent is what role_at_impl.erl's split reads, in order.
  std::string sent;
  for (int i = 0; i < 200 && sent.size() < 120; ++i) {
    sent += modem.readSome();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(
      sent,
      "AT*SEND,3,2,one\r\nAT*SEND,3,2,two\r\nAT*SENDIM,3,2,ack,im1\r\nAT*SENDIM,3,2,ack,im2\r\n"
      "AT*SEND,5,2,three\r\nAT*SEND,4,2,four\r\n");
  modem.send("OK\r\nOK\r\nOK\r\nOK\r\nOK\r\nBUSY BACKOFF STATE\r\n");  // from_term {sync,_,Sync} /
                                                                       // {busy,...}
  modem.send("DELIVERED,1,2\r\nDELIVEREDIM,2\r\nFAILED,2,2\r\nFAILEDIM,2\r\n");
  modem.send(evins);
  std::vector<ModemEvent> ev;
  for (int i = 0; i < 500 && ev.size() < 10; ++i) {
    for (auto& e : client.poll(1.0)) ev.push_back(e);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  // ERROR EFAULT / ERROR OVERLOAD are asynchronous in role_at.erl answer_split, not the answer
  // to a command: the command waiting for its answer keeps waiting.
  const uint32_t b5 = client.send(PacketKind::kBurst, bytes("five"));
  modem.send("DELIVERED,3,2\r\nERROR EFAULT\r\nOK\r\nDELIVERED,4,2\r\n");
  for (int i = 0; i < 500 && ev.size() < 11; ++i) {
    for (auto& e : client.poll(1.0)) ev.push_back(e);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(ev.size(), 11u);
  // BUSY answered the 6th command: b4 not accepted.
  EXPECT_EQ(ev[0].type, ModemEvent::kFailed);
  EXPECT_EQ(ev[0].id, b4);
  EXPECT_EQ(ev[0].reason, "BUSY BACKOFF STATE");
  const std::vector<std::pair<ModemEvent::Type, uint32_t>> notes = {{ModemEvent::kDelivered, b1},
                                                                    {ModemEvent::kDelivered, i1},
                                                                    {ModemEvent::kFailed, b2},
                                                                    {ModemEvent::kFailed, i2}};
  for (size_t k = 0; k < notes.size(); ++k) {
    EXPECT_EQ(ev[1 + k].type, notes[k].first) << k;
    EXPECT_EQ(ev[1 + k].id, notes[k].second) << k;
  }
  for (size_t k = 5; k < 9; ++k) EXPECT_EQ(ev[k].type, ModemEvent::kReceived) << k;
  EXPECT_NEAR(ev[5].propagation_s, 0.1, 1e-9);
  EXPECT_NEAR(ev[6].propagation_s, 0.2, 1e-9);
  EXPECT_EQ(std::string(ev[8].data.begin(), ev[8].data.end()), "p\r\ng");
  EXPECT_EQ(ev[9].type, ModemEvent::kDelivered);
  EXPECT_EQ(ev[9].id, b3);
  EXPECT_EQ(ev[10].type, ModemEvent::kDelivered);
  EXPECT_EQ(ev[10].id, b5);
  EXPECT_EQ(client.pending(), 0u);
  // RECVSTART, SENDSTART, SENDEND, RECVEND, BITRATE, USBLANGLES, ERROR EFAULT: read, ignored.
  EXPECT_EQ(client.unknownLines(), 7u);
}
