// Modem emulator (timing, half-duplex, loss, bit errors, range, blackout, determinism) and the
// AT command link over loopback TCP.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "hrov_comms/at_modem.h"
#include "hrov_comms/frame.h"
#include "hrov_comms/geo.h"
#include "hrov_comms/link_watch.h"
#include "hrov_comms/modem.h"

using namespace hrov_comms;

namespace {
std::vector<uint8_t> bytes(size_t n, uint8_t seed = 1) {
  std::vector<uint8_t> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<uint8_t>(seed + 31 * i);
  return v;
}

struct Pair {
  std::shared_ptr<AcousticChannel> ch;
  EmulatedModem top, veh;
  explicit Pair(ModemConfig c = {}, double range = 150.0)
      : ch(std::make_shared<AcousticChannel>(c)), top(ch, 0), veh(ch, 1) {
    ch->setPositions({0, 0, 0}, {range, 0, 0});
  }
};

// Runs both ends in 50 ms ticks until t_end; returns every event with its end.
std::vector<std::pair<int, ModemEvent>> run(Pair& p, double t0, double t_end, double dt = 0.05) {
  std::vector<std::pair<int, ModemEvent>> out;
  for (double t = t0; t <= t_end + 1e-9; t += dt) {
    for (auto& e : p.top.poll(t)) out.emplace_back(0, e);
    for (auto& e : p.veh.poll(t)) out.emplace_back(1, e);
  }
  return out;
}
}  // namespace

TEST(ModemEmulator, BurstTimingIsAirtimePlusPropagation) {
  Pair p;  // 150 m: 0.1 s propagation
  const auto data = bytes(1000);
  const uint32_t id = p.veh.send(PacketKind::kBurst, data);
  EXPECT_EQ(p.veh.pending(), 1u);
  const auto ev = run(p, 0.0, 3.0, 0.01);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].first, 0);
  EXPECT_EQ(ev[0].second.type, ModemEvent::kReceived);
  EXPECT_EQ(ev[0].second.data, data);
  const double air = 0.05 + 8000.0 / 8000.0;  // overhead + 8000 bits at 8 kbit/s
  EXPECT_NEAR(ev[0].second.time_s, air + 0.1, 1e-9);
  EXPECT_NEAR(ev[0].second.propagation_s, 0.1, 1e-12);
  EXPECT_EQ(ev[1].first, 1);
  EXPECT_EQ(ev[1].second.type, ModemEvent::kDelivered);
  EXPECT_EQ(ev[1].second.id, id);
  EXPECT_NEAR(ev[1].second.time_s, air + 0.1 + 0.05 + 0.1, 1e-9);
  EXPECT_EQ(p.veh.pending(), 0u);
}

TEST(ModemEmulator, InstantMessagesAreSlowAndLimitedTo64Bytes) {
  Pair p;
  p.top.send(PacketKind::kInstant, bytes(64));
  const auto ev = run(p, 0.0, 2.0, 0.01);
  ASSERT_FALSE(ev.empty());
  EXPECT_NEAR(ev[0].second.time_s, 0.05 + 512.0 / 1000.0 + 0.1, 1e-9);
  EXPECT_THROW(p.top.send(PacketKind::kInstant, bytes(65)), std::invalid_argument);
  EXPECT_THROW(p.top.send(PacketKind::kBurst, bytes(1025)), std::invalid_argument);
  EXPECT_THROW(p.top.send(PacketKind::kBurst, {}), std::invalid_argument);
}

TEST(ModemEmulator, ThroughputIsAtMostTheBurstRate) {
  Pair p(ModemConfig{}, 300.0);
  for (int i = 0; i < 20; ++i) p.veh.send(PacketKind::kBurst, bytes(1024, static_cast<uint8_t>(i)));
  const auto ev = run(p, 0.0, 60.0);
  size_t got = 0;
  double last = 0;
  for (const auto& e : ev)
    if (e.first == 0 && e.second.type == ModemEvent::kReceived) {
      got += e.second.data.size();
      last = e.second.time_s;
    }
  EXPECT_EQ(got, 20u * 1024u);
  const double rate = 8.0 * got / last;
  EXPECT_LT(rate, 8000.0);
  EXPECT_GT(rate, 7500.0);  // streaming: only the per-packet preamble is lost
}

TEST(ModemEmulator, HalfDuplexLosesWhatArrivesWhileTransmitting) {
  ModemConfig c;
  c.burst_retries = 0;
  Pair p(c, 1500.0);  // 1 s propagation: the topside's packet arrives at the vehicle 1.0..1.45 s
  const uint32_t a = p.top.send(PacketKind::kBurst, bytes(400));
  run(p, 0.0, 0.8);
  p.veh.send(PacketKind::kBurst, bytes(400));  // on the air 0.8..1.25 s: deaf to the arrival
  const auto ev = run(p, 0.85, 6.0);
  int failed = 0, received = 0;
  for (const auto& e : ev) {
    if (e.second.type == ModemEvent::kFailed) {
      ++failed;
      EXPECT_EQ(e.second.reason, "half_duplex");
      EXPECT_EQ(e.second.id, a);
      EXPECT_EQ(e.first, 0);
    }
    if (e.second.type == ModemEvent::kReceived) {
      ++received;
      EXPECT_EQ(e.first, 0);  // the vehicle's packet reaches the idle topside
    }
  }
  EXPECT_EQ(failed, 1);
  EXPECT_EQ(received, 1);
  EXPECT_EQ(p.ch->counters(1).lost_half_duplex, 1u);
  EXPECT_EQ(p.ch->counters(0).lost_half_duplex, 0u);
}

TEST(ModemEmulator, CarrierSenseDefersWhileReceiving) {
  Pair p(ModemConfig{}, 150.0);
  p.veh.send(PacketKind::kBurst, bytes(1000));
  // the topside asks to send while the vehicle's packet is arriving (0.1 .. 1.15 s)
  run(p, 0.0, 0.5);
  p.top.send(PacketKind::kBurst, bytes(100));
  const auto ev = run(p, 0.55, 5.0);
  int received = 0;
  for (const auto& e : ev) {
    EXPECT_NE(e.second.type, ModemEvent::kFailed) << e.second.reason;
    if (e.second.type == ModemEvent::kReceived) ++received;
  }
  EXPECT_EQ(received, 2);
}

TEST(ModemEmulator, OutOfRangeAndBlackoutFail) {
  ModemConfig c;
  c.max_range_m = 1000;
  Pair far(c, 1200.0);
  far.veh.send(PacketKind::kBurst, bytes(10));
  auto ev = run(far, 0.0, 10.0);
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev.back().second.type, ModemEvent::kFailed);
  EXPECT_EQ(ev.back().second.reason, "out_of_range");
  EXPECT_EQ(far.ch->counters(1).transmissions, 3u);  // first try + 2 retries

  Pair p;
  p.ch->addBlackout(1.0, 11.0);
  run(p, 0.0, 1.0);
  p.top.send(PacketKind::kInstant, bytes(10));
  p.veh.send(PacketKind::kBurst, bytes(10));
  ev = run(p, 1.05, 10.0);
  for (const auto& e : ev) {
    SCOPED_TRACE(std::to_string(e.second.time_s) + " " + std::to_string(e.second.type) + " " +
                 e.second.reason);
    EXPECT_EQ(e.second.type, ModemEvent::kFailed);
    EXPECT_EQ(e.second.reason, "blackout");
  }
  EXPECT_EQ(ev.size(), 2u);
  p.veh.send(PacketKind::kBurst, bytes(10));  // after the blackout the link works again
  ev = run(p, 11.0, 13.0);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].second.type, ModemEvent::kReceived);
  EXPECT_THROW(p.ch->addBlackout(3.0, 2.0), std::invalid_argument);
}

TEST(ModemEmulator, SeededLossAndBitErrorsRepeat) {
  auto once = [](uint64_t seed) {
    ModemConfig c;
    c.packet_loss = 0.3;
    c.bit_error_rate = 1e-3;
    c.burst_retries = 0;
    c.seed = seed;
    Pair p(c);
    std::vector<std::vector<uint8_t>> got;
    double t = 0;
    for (int i = 0; i < 200; ++i) {
      p.veh.send(PacketKind::kBurst, bytes(100, static_cast<uint8_t>(i)));
      const auto ev = run(p, t, t + 0.5);
      t += 0.55;
      for (const auto& e : ev)
        if (e.second.type == ModemEvent::kReceived) got.push_back(e.second.data);
    }
    return std::make_pair(got, p.ch->counters(0));
  };
  const auto a = once(7), b = once(7), c = once(8);
  EXPECT_EQ(a.first, b.first);
  EXPECT_NE(a.first, c.first);
  // 30 % loss: about 140 of 200 arrive; with 800 bits at 1e-3 most of those are corrupted
  EXPECT_GT(a.first.size(), 110u);
  EXPECT_LT(a.first.size(), 170u);
  EXPECT_EQ(a.second.lost_random, 200u - a.first.size());
  EXPECT_GT(a.second.corrupted, a.first.size() / 2);
  // The frame CRC catches the flips (bad_crc), it does not let them through.
}

// Issue 19, the link as a fault kind: a loss window raises the loss rate over its interval only,
// and a channel with a window that never applies draws exactly what it drew without one.
TEST(ModemEmulator, LossWindowRaisesTheLossRateOverItsInterval) {
  auto once = [](bool window, double p_win) {
    ModemConfig c;
    c.packet_loss = 0.1;
    c.burst_retries = 0;
    c.seed = 3;
    Pair p(c);
    if (window) p.ch->addLossWindow(40.0, 80.0, p_win);
    std::vector<int> got;  // index of each packet that arrived
    double t = 0;
    for (int i = 0; i < 200; ++i) {
      p.veh.send(PacketKind::kBurst, bytes(50, static_cast<uint8_t>(i)));
      for (const auto& e : run(p, t, t + 0.5))
        if (e.second.type == ModemEvent::kReceived) got.push_back(e.second.data[0]);
      t += 0.55;
    }
    return got;
  };
  const auto base = once(false, 0), blackout = once(true, 1.0), half = once(true, 0.5),
             never = once(true, 0.1);
  // The same draws: a window at the configured rate changes nothing.
  EXPECT_EQ(never, base);
  // Sent at i * 0.55 s: packets 73..145 arrive inside [40, 80) s.
  auto inside = [](const std::vector<int>& v) {
    int n = 0;
    for (int i : v) n += (i >= 73 && i <= 144) ? 1 : 0;
    return n;
  };
  EXPECT_EQ(inside(blackout), 0);
  EXPECT_GT(inside(base), 55);
  EXPECT_LT(inside(half), inside(base) * 3 / 4);
  EXPECT_GT(inside(half), 20);
  // Outside the window nothing changes.
  auto outside = [](const std::vector<int>& v) {
    std::vector<int> o;
    for (int i : v)
      if (i < 72 || i > 145) o.push_back(i);
    return o;
  };
  EXPECT_EQ(outside(blackout), outside(base));
  EXPECT_EQ(outside(half), outside(base));
  Pair p{ModemConfig()};
  EXPECT_THROW(p.ch->addLossWindow(5.0, 5.0, 1.0), std::invalid_argument);
  EXPECT_THROW(p.ch->addLossWindow(5.0, 6.0, 1.5), std::invalid_argument);
  EXPECT_NO_THROW(p.ch->addLossWindow(5.0, std::numeric_limits<double>::infinity(), 1.0));
}

// The vehicle side's link watch: silent after bound_s without a frame, back on the next frame;
// not counted while tethered; the clock starts when the link comes into use.
TEST(LinkSilence, SilentAfterTheBoundBackOnTheNextFrame) {
  LinkSilence w(15.0);
  using C = LinkSilence::Change;
  EXPECT_EQ(w.check(0.0, false), C::kNone);
  EXPECT_EQ(w.check(100.0, false), C::kNone);  // tethered: never silent
  EXPECT_EQ(w.check(100.05, true), C::kNone);  // untethered from 100 s: counted from there
  EXPECT_EQ(w.check(115.0, true), C::kNone);
  EXPECT_EQ(w.check(115.1, true), C::kSilent);
  EXPECT_TRUE(w.silent());
  EXPECT_EQ(w.check(120.0, true), C::kNone);  // once
  w.heard(121.0);
  EXPECT_EQ(w.check(121.0, true), C::kBack);
  for (double t = 121.0; t < 200.0; t += 3.0) {  // a frame every 3 s: never silent
    w.heard(t);
    EXPECT_EQ(w.check(t + 0.05, true), C::kNone);
  }
  EXPECT_EQ(w.check(230.0, true), C::kSilent);
  EXPECT_EQ(w.check(231.0, false), C::kBack);  // tethered again
  EXPECT_THROW(LinkSilence(0.0), std::invalid_argument);
  EXPECT_THROW(LinkSilence(std::nan("")), std::invalid_argument);
}

TEST(ModemEmulator, ConfigIsValidated) {
  ModemConfig c;
  c.packet_loss = 1.5;
  EXPECT_THROW(AcousticChannel{c}, std::invalid_argument);
  c = ModemConfig{};
  c.max_instant_bytes = 100;
  EXPECT_THROW(AcousticChannel{c}, std::invalid_argument);
  c = ModemConfig{};
  c.blackouts = {{5.0, 1.0}};
  EXPECT_THROW(AcousticChannel{c}, std::invalid_argument);
}

TEST(AtParser, ParsesBinaryDataAndPlainLines) {
  AtParser p;
  std::vector<uint8_t> d = {'a', '\r', '\n', ',', 0, 255};
  const std::string s = formatSend(PacketKind::kBurst, 2, d) + "OK\r\nDELIVERED,2\r\n" +
                        formatRecv(PacketKind::kInstant, 2, 1, d, 0.1, 1000) +
                        "AT*SEND,x,2,abc\r\n";
  // fed byte by byte: nothing comes out before a message is complete
  std::vector<AtMessage> got;
  for (char c : s) {
    p.push(&c, 1);
    while (auto m = p.next()) got.push_back(*m);
  }
  ASSERT_EQ(got.size(), 5u);
  EXPECT_EQ(got[0].keyword, "AT*SEND");
  EXPECT_EQ(got[0].data, d);
  EXPECT_EQ(got[1].keyword, "OK");
  EXPECT_EQ(got[2].keyword, "DELIVERED");
  ASSERT_EQ(got[2].fields.size(), 1u);
  EXPECT_EQ(got[3].keyword, "RECVIM");
  EXPECT_EQ(got[3].data, d);
  EXPECT_EQ(got[4].keyword, "");  // malformed length: reported, stream resynchronised
  EXPECT_EQ(p.buffered(), 0u);
}

TEST(AtModem, ClientAgainstEmulatorOnLoopback) {
  auto ch = std::make_shared<AcousticChannel>(ModemConfig{});
  ch->setPositions({0, 0, 0}, {150, 0, 0});
  EmulatedModem top(ch, 0), veh(ch, 1);
  AtModemServer server(top, 0);
  ASSERT_GT(server.port(), 0);
  AtModemClient client("127.0.0.1", server.port(), 2.0);
  std::vector<uint8_t> frame = bytes(700);
  frame[10] = '\n';
  const uint32_t id = client.send(PacketKind::kBurst, frame);
  const uint32_t im = client.send(PacketKind::kInstant, bytes(40));
  EXPECT_THROW(client.send(PacketKind::kInstant, bytes(65)), std::invalid_argument);
  std::vector<ModemEvent> at_client, at_vehicle;
  auto wall0 = std::chrono::steady_clock::now();
  for (double t = 0; t < 6.0; t += 0.05) {
    if (std::abs(t - 2.5) < 1e-6) veh.send(PacketKind::kBurst, bytes(300, 9));
    // each tick: the server runs the topside end in simulation time, the client reads
    server.service(t);
    for (auto& e : veh.poll(t)) at_vehicle.push_back(e);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    for (auto& e : client.poll(t)) at_client.push_back(e);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  EXPECT_LT(wall, 5.0);
  // vehicle got both packets, byte for byte
  std::vector<std::vector<uint8_t>> rx;
  for (auto& e : at_vehicle)
    if (e.type == ModemEvent::kReceived) rx.push_back(e.data);
  ASSERT_EQ(rx.size(), 2u);
  EXPECT_EQ(rx[0], frame);
  EXPECT_EQ(rx[1], bytes(40));
  // client: RECV of the vehicle's packet and the two notifications with its own ids
  int delivered = 0, received = 0;
  for (auto& e : at_client) {
    if (e.type == ModemEvent::kDelivered) {
      EXPECT_TRUE(e.id == id || e.id == im);
      ++delivered;
    }
    if (e.type == ModemEvent::kReceived) {
      EXPECT_EQ(e.data, bytes(300, 9));
      EXPECT_NEAR(e.propagation_s, 0.1, 1e-6);
      ++received;
    }
    EXPECT_NE(e.type, ModemEvent::kFailed);
  }
  EXPECT_EQ(delivered, 2);
  EXPECT_EQ(received, 1);
  EXPECT_EQ(client.pending(), 0u);
  EXPECT_EQ(server.errors(), 0u);
}

TEST(AtModem, ConnectFailureNamesTheAddress) {
  int port;
  {
    auto ch = std::make_shared<AcousticChannel>(ModemConfig{});
    EmulatedModem top(ch, 0);
    AtModemServer s(top, 0);
    port = s.port();
  }
  try {
    AtModemClient c("127.0.0.1", port, 0.2);
    FAIL() << "connected to a closed port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(port)), std::string::npos);
  }
  EXPECT_THROW(AtModemClient("not-an-ip", 1000, 0.1), std::runtime_error);
}

TEST(Geo, OriginMapsLocalFrameIntoTableRanges) {
  GeoOrigin g;
  EXPECT_DOUBLE_EQ(g.northing(0), 4300000.0);
  EXPECT_DOUBLE_EQ(g.easting(0), 492000.0);
  EXPECT_GE(g.northing(-10000), 4290000.0);
  EXPECT_LE(g.easting(1000), 493000.0);
  EXPECT_NEAR(g.north(g.northing(123.456)), 123.456, 1e-9);
  EXPECT_NEAR(g.northFromLatitude(g.latitude(250.0)), 250.0, 1e-9);
  EXPECT_NEAR(g.eastFromLongitude(g.longitude(-80.0)), -80.0, 1e-9);
  EXPECT_NEAR(g.metresPerDegLat(), 111000, 300);
}

// Emulator extension AT@HRPOS: the client posts its end's position, the server's handler sets
// the channel geometry (so the two-master emulator has the range for the propagation delay).
TEST(AtModem, PositionExtensionSetsTheRange) {
  auto ch = std::make_shared<AcousticChannel>(ModemConfig{});
  EmulatedModem top(ch, 0), veh(ch, 1);
  Vec3 ship{0, 0, 0}, vehicle{0, 0, 0};
  AtModemServer server(top, 0);
  server.setPositionHandler([&](const Vec3& p) { ship = p; });
  AtModemClient client("127.0.0.1", server.port(), 2.0);
  client.postPosition(Vec3{-300, 0, 0});  // ship 300 m from the vehicle at the origin
  EXPECT_THROW(client.postPosition(Vec3{std::nan(""), 0, 0}), std::invalid_argument);
  std::vector<ModemEvent> at_client;
  for (double t = 0; t < 3.0; t += 0.05) {
    ch->setPositions(ship, vehicle);
    if (std::abs(t - 0.5) < 1e-6) veh.send(PacketKind::kBurst, bytes(100, 3));
    server.service(t);
    (void)veh.poll(t);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    for (auto& e : client.poll(t)) at_client.push_back(e);
  }
  EXPECT_DOUBLE_EQ(ship.x, -300.0);
  ASSERT_EQ(at_client.size(), 1u);  // the RECV only: the position's OK makes no event
  EXPECT_EQ(at_client[0].type, ModemEvent::kReceived);
  EXPECT_NEAR(at_client[0].propagation_s, 0.2, 1e-6);  // 300 m / 1500 m/s
  EXPECT_EQ(client.positionErrors(), 0u);
  EXPECT_EQ(client.unknownLines(), 0u);

  // A modem without the extension answers ERROR: counted, still no event.
  AtModemServer plain(veh, 0);
  AtModemClient c2("127.0.0.1", plain.port(), 2.0);
  c2.postPosition(Vec3{1, 2, 3});
  std::vector<ModemEvent> ev;
  for (int i = 0; i < 50 && c2.positionErrors() == 0; ++i) {
    plain.service(3.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    for (auto& e : c2.poll(3.0)) ev.push_back(e);
  }
  EXPECT_EQ(c2.positionErrors(), 1u);
  EXPECT_TRUE(ev.empty());
}

// ReconnectingAtModem: starts before its modem, connects when it comes up, reports packets in
// flight as FAILED when the connection drops, and reconnects to a restarted modem.
TEST(AtModem, ReconnectingClientSurvivesModemRestart) {
  int port;
  {
    auto ch = std::make_shared<AcousticChannel>(ModemConfig{});
    EmulatedModem top(ch, 0);
    AtModemServer s(top, 0);
    port = s.port();
  }
  EXPECT_THROW(ReconnectingAtModem("256.0.0.1", port), std::invalid_argument);
  EXPECT_THROW(ReconnectingAtModem("127.0.0.1", 0), std::invalid_argument);
  ReconnectingAtModem link("127.0.0.1", port);
  EXPECT_TRUE(link.poll(0).empty());  // nobody listening
  EXPECT_FALSE(link.connected());
  EXPECT_THROW(link.send(PacketKind::kBurst, bytes(10)), std::runtime_error);
  EXPECT_FALSE(link.postPosition(Vec3{}));
  for (int round = 0; round < 2; ++round) {
    auto ch = std::make_shared<AcousticChannel>(ModemConfig{});
    ch->setPositions({0, 0, 0}, {150, 0, 0});
    EmulatedModem top(ch, 0), veh(ch, 1);
    auto server = std::make_unique<AtModemServer>(top, port);
    for (int i = 0; i < 50 && !link.connected(); ++i) {
      (void)link.poll(0);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_TRUE(link.connected()) << link.lastError();
    EXPECT_EQ(link.connects(), static_cast<uint64_t>(round + 1));
    // one packet delivered
    const uint32_t a = link.send(PacketKind::kBurst, bytes(200));
    std::vector<ModemEvent> ev;
    for (double t = 0; t < 1.5; t += 0.05) {
      server->service(t);
      (void)veh.poll(t);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      for (auto& e : link.poll(t)) ev.push_back(e);
    }
    ASSERT_EQ(ev.size(), 1u);
    EXPECT_EQ(ev[0].type, ModemEvent::kDelivered);
    EXPECT_EQ(ev[0].id, a);
    // one in flight when the modem goes away: FAILED
    const uint32_t b = link.send(PacketKind::kBurst, bytes(200));
    EXPECT_NE(b, a);
    server->service(1.5);
    server.reset();
    ev.clear();
    for (int i = 0; i < 50 && ev.empty(); ++i) {
      for (auto& e : link.poll(2.0)) ev.push_back(e);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_EQ(ev.size(), 1u);
    EXPECT_EQ(ev[0].type, ModemEvent::kFailed);
    EXPECT_EQ(ev[0].id, b);
    EXPECT_EQ(ev[0].reason, "modem connection lost");
    EXPECT_FALSE(link.connected());
  }
}

// Issue 14: the parser's buffer is bounded whatever comes in. A 10 MB line without a line end
// and a data command announcing 999999999 bytes are each rejected once with the reason, the
// rest of their line is dropped, and the next command parses.
TEST(AtParser, HostileInputIsRejectedWithABoundedBuffer) {
  AtParser p(1024);
  std::vector<AtMessage> got;
  auto feed = [&](const std::string& s) {
    for (size_t i = 0; i < s.size(); i += 4096) {
      const std::string chunk = s.substr(i, 4096);
      p.push(chunk.data(), chunk.size());
      while (auto m = p.next()) got.push_back(*m);
    }
  };
  feed(std::string(10u << 20, 'y'));
  feed("\nAT*SEND,999999999,2,");
  feed(std::string(3u << 20, 'x') + "\r\n");
  feed("AT*SEND,p0,5,2,hello\r\n");
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].keyword, "");
  EXPECT_NE(got[0].error.find("line longer than 1024 bytes"), std::string::npos) << got[0].error;
  EXPECT_EQ(got[1].keyword, "");
  EXPECT_NE(got[1].error.find("length 999999999 exceeds the maximum of 1024 bytes"),
            std::string::npos)
      << got[1].error;
  EXPECT_EQ(got[2].keyword, "AT*SEND");
  EXPECT_EQ(got[2].pid, 0);
  EXPECT_EQ(got[2].data, (std::vector<uint8_t>{'h', 'e', 'l', 'l', 'o'}));
  EXPECT_EQ(p.buffered(), 0u);
  EXPECT_LE(p.highWater(), 1024u + AtParser::kDefaultMaxLine + 4096u);
  // A data line that is complete but malformed (p<pid> not a number, no length) resynchronises.
  got.clear();
  feed("AT*SEND,px,5,2,hello\r\nAT*SENDIM,4,2\r\nOK\r\n");
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].error, "WRONG FORMAT");
  EXPECT_EQ(got[1].error, "WRONG FORMAT");
  EXPECT_EQ(got[2].keyword, "OK");
}

// Issue 14: a second client on a served port is refused with an ERROR line (it used to
// replace the first silently); the first keeps working, and once it has gone the port serves
// the next (test_modem_emulator_hostile.py checks the ERROR answers on the process).
TEST(AtModem, OneClientPerPortAndErrorsForHostileLines) {
  auto ch = std::make_shared<AcousticChannel>(ModemConfig{});
  ch->setPositions({0, 0, 0}, {150, 0, 0});
  EmulatedModem top(ch, 0), veh(ch, 1);
  AtModemServer server(top, 0);
  auto first = std::make_unique<AtModemClient>("127.0.0.1", server.port(), 2.0);
  server.service(0.0);
  AtModemClient second("127.0.0.1", server.port(), 2.0);
  for (int i = 0; i < 200 && second.connected(); ++i) {
    server.service(0.0);
    (void)second.poll(0.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_FALSE(second.connected());
  EXPECT_EQ(second.unknownLines(), 1u);  // the ERROR BUSY line, answering nothing it sent
  EXPECT_EQ(server.refusedClients(), 1u);
  const uint32_t id = first->send(PacketKind::kBurst, bytes(100));
  std::vector<ModemEvent> ev;
  for (double t = 0; t < 1.5 && ev.empty(); t += 0.05) {
    server.service(t);
    (void)veh.poll(t);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    for (auto& e : first->poll(t)) ev.push_back(e);
  }
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].type, ModemEvent::kDelivered);
  EXPECT_EQ(ev[0].id, id);
  first.reset();
  AtModemClient third("127.0.0.1", server.port(), 2.0);
  for (int i = 0; i < 20; ++i) {
    server.service(2.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_TRUE(server.connected());
  EXPECT_EQ(server.refusedClients(), 1u);
  (void)third.poll(2.0);
  EXPECT_TRUE(third.connected());
  EXPECT_LE(server.bufferHighWater(), 1024u + AtParser::kDefaultMaxLine + 4096u);
}
