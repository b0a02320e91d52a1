// modem_emulator: the emulated S2C R 18/34 pair (modem.h) as a process of its own, one AT-command
// TCP server per modem end on 127.0.0.1 (at_modem.h), for the two-master deployment (thesis 7.2:
// the ship and the vehicle each with its own ROS master, joined only by the modems). ROS-free:
// it runs on the wall clock (seconds since start), like a real modem.
//
// Each port serves one client (a modem has one host): a second connection is answered
// "ERROR BUSY ..." and closed while the first is connected. Hostile input is bounded
// (at_modem.h): oversized data commands and overlong lines are answered ERROR and dropped.
//
// Positions (propagation delay = range / sound speed): each end may post its own position with
// the emulator extension AT@HRPOS,<north>,<east>,<depth> (local NED, m; the vehicle gateway posts
// its navigation state or the simulator's ground truth, the topside gateway the ship position
// when it has one); until then --ship / --vehicle (default both 0,0,0) are used.
//
// usage: modem_emulator [--topside-port P] [--vehicle-port P] [--config acoustic.yaml]
//                       [--seed S] [--ship N,E,D] [--vehicle N,E,D] [--rate-hz 500]
// Port 0 (default) picks a free port. The first line on stdout says where it listens:
//   modem_emulator: topside 127.0.0.1:P1 vehicle 127.0.0.1:P2
// --config reads the `modem:` map of an acoustic.yaml (or a file that is that map; a file with
// neither leaves the defaults, which are acoustic.yaml's); unknown modem keys are refused. Runs
// until SIGINT/SIGTERM. Arguments of the form name:=value (roslaunch) are ignored.
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "hrov_comms/at_modem.h"
#include "hrov_comms/modem.h"
#include "tool_util.h"

using namespace hrov_comms;
using namespace hrov_comms::tools;

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

Vec3 parseVec3(const std::string& s, const std::string& what) {
  std::stringstream ss(s);
  std::string part;
  double v[3];
  int n = 0;
  while (std::getline(ss, part, ',')) {
    if (n >= 3) throw UsageError(what + ": expected N,E,D (3 numbers), got '" + s + "'");
    v[n++] = parseDouble(part, what);
  }
  if (n != 3) throw UsageError(what + ": expected N,E,D (3 numbers), got '" + s + "'");
  return Vec3{v[0], v[1], v[2]};
}

// The `modem:` map of config/acoustic.yaml (same keys as the nodelet's modem/* parameters).
ModemConfig loadModemYaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot read " + path + ": " + e.what());
  }
  ModemConfig c;
  const std::set<std::string> known = {"burst_bit_rate",
                                       "instant_bit_rate",
                                       "burst_overhead_s",
                                       "instant_overhead_s",
                                       "ack_s",
                                       "sound_speed_m_s",
                                       "max_range_m",
                                       "max_burst_bytes",
                                       "max_instant_bytes",
                                       "burst_retries",
                                       "retry_backoff_s",
                                       "packet_loss",
                                       "bit_error_rate",
                                       "blackouts_s",
                                       "seed",
                                       "max_queue"};
  if (!root.IsMap()) throw std::runtime_error(path + ": not a YAML map");
  // An acoustic config (gateway keys + `modem:`), or just the modem map. A config variant
  // without a `modem:` map (it changes only gateway parameters) leaves the defaults.
  bool bare = false;
  for (const auto& kv : root) bare = bare || known.count(kv.first.as<std::string>());
  if (!root["modem"] && !bare) return c;
  const YAML::Node m = root["modem"] ? root["modem"] : root;
  if (!m.IsMap()) throw std::runtime_error(path + ": `modem` must be a map");
  for (const auto& kv : m) {
    const std::string k = kv.first.as<std::string>();
    if (!known.count(k)) throw std::runtime_error(path + ": unknown modem key '" + k + "'");
  }
  try {
    auto num = [&](const char* k, double& v) {
      if (m[k]) v = m[k].as<double>();
    };
    num("burst_bit_rate", c.burst_bit_rate);
    num("instant_bit_rate", c.instant_bit_rate);
    num("burst_overhead_s", c.burst_overhead_s);
    num("instant_overhead_s", c.instant_overhead_s);
    num("ack_s", c.ack_s);
    num("sound_speed_m_s", c.sound_speed_m_s);
    num("max_range_m", c.max_range_m);
    num("retry_backoff_s", c.retry_backoff_s);
    num("packet_loss", c.packet_loss);
    num("bit_error_rate", c.bit_error_rate);
    if (m["max_burst_bytes"]) c.max_burst_bytes = m["max_burst_bytes"].as<size_t>();
    if (m["max_instant_bytes"]) c.max_instant_bytes = m["max_instant_bytes"].as<size_t>();
    if (m["max_queue"]) c.max_queue = m["max_queue"].as<size_t>();
    if (m["burst_retries"]) c.burst_retries = m["burst_retries"].as<int>();
    if (m["seed"]) c.seed = m["seed"].as<uint64_t>();
    if (m["blackouts_s"]) {
      for (const auto& b : m["blackouts_s"]) {
        if (!b.IsSequence() || b.size() != 2)
          throw std::runtime_error("blackouts_s entries must be [start, end]");
        c.blackouts.emplace_back(b[0].as<double>(), b[1].as<double>());
      }
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": bad modem value: " + e.what());
  }
  c.validate();
  return c;
}
}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<char*> args;  // drop roslaunch's __name:=... / __log:=... remappings
    for (int i = 0; i < argc; ++i)
      if (i == 0 || std::string(argv[i]).find(":=") == std::string::npos) args.push_back(argv[i]);
    const Args a(static_cast<int>(args.size()), args.data(), 1,
                 {"--topside-port", "--vehicle-port", "--config", "--seed", "--ship", "--vehicle",
                  "--rate-hz"});
    if (!a.pos.empty()) throw UsageError("unexpected argument '" + a.pos[0] + "'");
    ModemConfig mc = a.has("--config") ? loadModemYaml(a.get("--config")) : ModemConfig{};
    if (a.has("--seed"))
      mc.seed = static_cast<uint64_t>(parseInt(a.get("--seed"), "--seed", 0, 1L << 40));
    mc.validate();
    const int top_port =
        static_cast<int>(parseInt(a.get("--topside-port", "0"), "--topside-port", 0, 65535));
    const int veh_port =
        static_cast<int>(parseInt(a.get("--vehicle-port", "0"), "--vehicle-port", 0, 65535));
    const double rate = parseDouble(a.get("--rate-hz", "500"), "--rate-hz");
    if (!(rate >= 1 && rate <= 10000)) throw UsageError("--rate-hz must be in 1..10000");
    Vec3 ship = a.has("--ship") ? parseVec3(a.get("--ship"), "--ship") : Vec3{};
    Vec3 vehicle = a.has("--vehicle") ? parseVec3(a.get("--vehicle"), "--vehicle") : Vec3{};

    auto channel = std::make_shared<AcousticChannel>(mc);
    EmulatedModem top(channel, 0), veh(channel, 1);
    // Addresses as on the pair: topside modem 1 talks to 2, vehicle modem 2 to 1.
    AtModemServer top_srv(top, top_port, 1, 2), veh_srv(veh, veh_port, 2, 1);
    top_srv.setPositionHandler([&](const Vec3& p) { ship = p; });
    veh_srv.setPositionHandler([&](const Vec3& p) { vehicle = p; });
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::printf("modem_emulator: topside 127.0.0.1:%d vehicle 127.0.0.1:%d\n", top_srv.port(),
                veh_srv.port());
    std::fflush(stdout);
    std::fprintf(
        stderr,
        "modem_emulator: burst %.0f bit/s, instant %.0f bit/s, loss %.3f, BER %.1e, range %.0f m, "
        "%zu blackouts, seed %llu\n",
        mc.burst_bit_rate, mc.instant_bit_rate, mc.packet_loss, mc.bit_error_rate, mc.max_range_m,
        mc.blackouts.size(), static_cast<unsigned long long>(mc.seed));
    const auto t0 = std::chrono::steady_clock::now();
    const auto step = std::chrono::duration<double>(1.0 / rate);
    auto next = t0;
    while (!g_stop) {
      const double now =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      channel->setPositions(ship, vehicle);
      top_srv.service(now);
      veh_srv.service(now);
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(step);
      const auto n = std::chrono::steady_clock::now();
      if (next < n) next = n;  // fell behind: do not try to catch up
      std::this_thread::sleep_until(next);
    }
    const auto& ct = channel->counters(0);
    const auto& cv = channel->counters(1);
    std::fprintf(stderr,
                 "modem_emulator: stopped; topside sent %llu received %llu, vehicle sent %llu "
                 "received %llu packets\n",
                 static_cast<unsigned long long>(ct.sent_packets),
                 static_cast<unsigned long long>(ct.received_packets),
                 static_cast<unsigned long long>(cv.sent_packets),
                 static_cast<unsigned long long>(cv.received_packets));
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "modem_emulator: " << e.what()
              << "\nusage: modem_emulator [--topside-port P] [--vehicle-port P] [--config FILE] "
                 "[--seed S]"
                 " [--ship N,E,D] [--vehicle N,E,D] [--rate-hz 500]\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "modem_emulator: " << e.what() << "\n";
    return 1;
  }
}
