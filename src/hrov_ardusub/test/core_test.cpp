// Unit tests of the ROS-free core (no sockets): URL parsing, framing, conversions, PWM and the
// motor mapping, and the passthrough state machine.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include <unistd.h>

#include "hrov_ardusub/conversions.h"
#include "hrov_ardusub/mavlink_link.h"
#include "hrov_ardusub/mavlink_url.h"
#include "hrov_ardusub/param_switch.h"
#include "hrov_ardusub/thruster_pwm.h"
#include "hrov_ardusub/vehicle_interface.h"
#include "hrov_common/thruster_layout.h"

using namespace hrov_ardusub;

namespace {

std::string errorOf(const std::string& url) {
  try {
    parseMavlinkUrl(url);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// A transport that keeps what is written (the link's encoder under test) and reads nothing.
class CaptureTransport : public Transport {
 public:
  std::vector<uint8_t> out;
  size_t read(uint8_t*, size_t, int) override { return 0; }
  bool write(const uint8_t* b, size_t n) override {
    out.insert(out.end(), b, b + n);
    return true;
  }
  bool connected() const override { return true; }
  int localPort() const override { return 0; }
  std::string describe() const override { return "capture"; }
};

std::vector<uint8_t> attitudeFrame(uint8_t sysid, float yaw) {
  auto cap = std::make_unique<CaptureTransport>();
  CaptureTransport* c = cap.get();
  MavlinkLink tx(std::move(cap), sysid, 1, 0);
  mavlink_attitude_t a{};
  a.yaw = yaw;
  tx.send(&mavlink_msg_attitude_encode_status, a);
  return c->out;
}

}  // namespace

TEST(MavlinkUrl, ParsesEveryScheme) {
  MavlinkUrl u = parseMavlinkUrl("udpin:0.0.0.0:14550");
  EXPECT_EQ(u.kind, MavlinkUrl::Kind::UdpIn);
  EXPECT_EQ(u.host, "0.0.0.0");
  EXPECT_EQ(u.port, 14550);
  u = parseMavlinkUrl("udpout:192.168.2.1:14770");
  EXPECT_EQ(u.kind, MavlinkUrl::Kind::UdpOut);
  u = parseMavlinkUrl("tcp:localhost:5760");
  EXPECT_EQ(u.kind, MavlinkUrl::Kind::Tcp);
  EXPECT_EQ(u.host, "127.0.0.1");
  u = parseMavlinkUrl("serial:/dev/ttyACM0:115200");
  EXPECT_EQ(u.kind, MavlinkUrl::Kind::Serial);
  EXPECT_EQ(u.device, "/dev/ttyACM0");
  EXPECT_EQ(u.baud, 115200);
  EXPECT_EQ(parseMavlinkUrl("udpin:127.0.0.1:0").port, 0);  // any free port (listening only)
}

TEST(MavlinkUrl, RejectsBadInputNamingIt) {
  EXPECT_NE(errorOf("udp:1.2.3.4:5").find("unknown scheme 'udp'"), std::string::npos);
  EXPECT_NE(errorOf("tcp:127.0.0.1:70000").find("port 70000 is outside [1, 65535]"),
            std::string::npos);
  EXPECT_NE(errorOf("tcp:127.0.0.1:0").find("port 0 is outside [1, 65535]"), std::string::npos);
  EXPECT_NE(errorOf("tcp:127.0.0.1:-5").find("'-5' is not a whole number"), std::string::npos);
  EXPECT_NE(errorOf("tcp:127.0.0.1:").find("port is empty"), std::string::npos);
  EXPECT_NE(errorOf("udpin:bluerov:14550").find("host 'bluerov' is not an IPv4 address"),
            std::string::npos);
  EXPECT_NE(errorOf("serial:/dev/ttyACM0:12345").find("baud 12345 is not a standard"),
            std::string::npos);
  EXPECT_NE(errorOf("serial:/dev/ttyACM0:99999999").find("outside [1, 4000000]"),
            std::string::npos);
  EXPECT_NE(errorOf("serial:ttyACM0:115200").find("absolute path"), std::string::npos);
  EXPECT_NE(errorOf("tcp5760").find("expected SCHEME"), std::string::npos);
  EXPECT_NE(errorOf("tcp:5760").find("expected tcp:HOST:PORT"), std::string::npos);
}

TEST(MavlinkLink, IgnoresAndCountsGarbageBadCrcAndOtherSystems) {
  MavlinkLink rx(std::make_unique<CaptureTransport>(), 255, 191, 1);
  std::vector<float> yaws;
  std::vector<int> foreign;
  rx.setHandler(
      [&](const mavlink_message_t& m) { yaws.push_back(mavlink_msg_attitude_get_yaw(&m)); });
  rx.setForeignHandler([&](const mavlink_message_t& m) { foreign.push_back(m.sysid); });
  std::vector<uint8_t> stream;
  const uint8_t garbage[] = {0x00, 0x11, 0x42, 0xff, 0x13, 0x37, 0x20};
  stream.insert(stream.end(), garbage, garbage + sizeof(garbage));
  auto good1 = attitudeFrame(1, 0.5f);
  stream.insert(stream.end(), good1.begin(), good1.end());
  auto bad = attitudeFrame(1, 0.7f);
  bad[12] ^= 0x5a;  // a payload byte: the CRC no longer checks
  stream.insert(stream.end(), bad.begin(), bad.end());
  auto other = attitudeFrame(7, 0.9f);
  stream.insert(stream.end(), other.begin(), other.end());
  auto good2 = attitudeFrame(1, -0.25f);
  stream.insert(stream.end(), good2.begin(), good2.end());
  // Fed in awkward pieces, as a stream arrives.
  for (size_t i = 0; i < stream.size(); i += 5)
    rx.feed(stream.data() + i, std::min<size_t>(5, stream.size() - i));
  ASSERT_EQ(yaws.size(), 2u);
  EXPECT_FLOAT_EQ(yaws[0], 0.5f);
  EXPECT_FLOAT_EQ(yaws[1], -0.25f);
  ASSERT_EQ(foreign.size(), 1u);
  EXPECT_EQ(foreign[0], 7);
  EXPECT_EQ(rx.stats().garbage_bytes, sizeof(garbage));
  EXPECT_EQ(rx.stats().bad_crc, 1u);
  EXPECT_EQ(rx.stats().frames_foreign, 1u);
  EXPECT_EQ(rx.stats().frames_ok, 2u);
}

TEST(Conversions, AttitudeIsTheStacksAhrsConvention) {
  const AhrsSample s = attitudeToAhrs(0.1f, -0.2f, 3.5f, 0.01f, 0.02f, -0.03f, 12.5);
  EXPECT_NEAR(s.roll, 0.1, 1e-7);
  EXPECT_NEAR(s.pitch, -0.2, 1e-7);
  EXPECT_NEAR(s.yaw, 3.5 - 2 * M_PI, 1e-6);  // wrapped to (-pi, pi], as hrov_sim publishes it
  EXPECT_NEAR(s.p, 0.01, 1e-7);
  EXPECT_NEAR(s.q, 0.02, 1e-7);
  EXPECT_NEAR(s.r, -0.03, 1e-7);
  EXPECT_EQ(s.stamp, 12.5);
  EXPECT_THROW(attitudeToAhrs(NAN, 0, 0, 0, 0, 0, 0), std::invalid_argument);
}

TEST(Conversions, BootClockTakesTheLeastDelayedSampleAndResetsOnReboot) {
  BootClock c;
  EXPECT_DOUBLE_EQ(c.toLocal(1000, 100.05), 100.05);  // offset 99.05
  EXPECT_DOUBLE_EQ(c.toLocal(2000, 101.01), 101.01);  // less delay: offset 99.01
  EXPECT_DOUBLE_EQ(c.toLocal(3000, 102.30), 102.01);  // a late packet keeps the best offset
  EXPECT_DOUBLE_EQ(c.toLocal(500, 200.0), 200.0);     // reboot: boot time went back
}

TEST(Conversions, PressureToDepthWithSurfaceCalibration) {
  DepthConfig cfg;
  cfg.water_density_kg_m3 = 1025.0;
  cfg.calibration_samples = 4;
  DepthFromPressure d(cfg);
  double depth = -1;
  for (float p : {1069.0f, 1071.0f, 1070.0f}) EXPECT_FALSE(d.update(p, &depth));  // calibrating
  EXPECT_TRUE(d.update(1070.0, &depth));
  EXPECT_DOUBLE_EQ(d.surfaceHpa(), 1070.0);
  EXPECT_NEAR(depth, 0.0, 1e-12);
  // 10 m of sea water: rho g h = 1025 * 9.80665 * 10 Pa = 1005.18 hPa.
  ASSERT_TRUE(d.update(1070.0 + 1025.0 * 9.80665 * 10.0 / 100.0, &depth));
  EXPECT_NEAR(depth, 10.0, 1e-9);
  EXPECT_FALSE(d.update(NAN, &depth));
  EXPECT_FALSE(d.update(40000.0, &depth));  // beyond the Bar30's 30 bar
  EXPECT_FALSE(d.update(0.0, &depth));
  EXPECT_EQ(d.rejected(), 3u);
  // A given surface pressure needs no calibration; fresh water.
  cfg.surface_pressure_hpa = 1013.25;
  cfg.water_density_kg_m3 = 997.0;
  DepthFromPressure f(cfg);
  ASSERT_TRUE(f.update(1013.25 + 997.0 * 9.80665 * 2.0 / 100.0, &depth));
  EXPECT_NEAR(depth, 2.0, 1e-9);
}

TEST(Conversions, DepthConfigBoundsAreNamed) {
  DepthConfig c;
  c.water_density_kg_m3 = 1.2;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("water_density_kg_m3 = 1.2 is outside [990, 1050]"),
              std::string::npos);
  }
  c = DepthConfig();
  c.surface_pressure_hpa = 500;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(ThrusterPwm, T200CurveNeutralDeadbandLimits) {
  PwmConfig c;
  EXPECT_EQ(rpmToPwm(c, 0.0), 1500.0);
  EXPECT_DOUBLE_EQ(rpmToPwm(c, 1e-3), 1525.0 + 1e-3 / 3600 * 375);  // starts at the deadband's edge
  EXPECT_DOUBLE_EQ(rpmToPwm(c, -1e-3), 1475.0 - 1e-3 / 3600 * 375);
  EXPECT_DOUBLE_EQ(rpmToPwm(c, 3600), 1900.0);
  EXPECT_DOUBLE_EQ(rpmToPwm(c, -3600), 1100.0);
  EXPECT_DOUBLE_EQ(rpmToPwm(c, 1800), 1525.0 + 187.5);
  EXPECT_DOUBLE_EQ(rpmToPwm(c, 9000), 1900.0);  // clamped to the full scale
  c.limit_us = 200;                             // e.g. a bench test at reduced power
  EXPECT_DOUBLE_EQ(rpmToPwm(c, rpmLimit(c)), 1700.0);
  std::vector<double> rpm = {3000, -1500, 0, 600};
  const double s = scaleToLimit(c, &rpm);
  EXPECT_NEAR(s, rpmLimit(c) / 3000, 1e-12);
  EXPECT_NEAR(rpm[1] / rpm[0], -0.5, 1e-12);  // one factor for all
  c.limit_us = 450;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  std::vector<double> bad = {1, NAN};
  EXPECT_THROW(scaleToLimit(PwmConfig(), &bad), std::invalid_argument);
}

// The mapping of the stack's thrusters onto ArduSub's Heavy motors, checked against ArduSub's
// own factor table: for each thruster, sign * (ArduSub's factors, as a wrench direction in FRD)
// has the sign pattern of the stack's column of T.
TEST(ThrusterPwm, MotorMapMatchesArduSubHeavyFactors) {
  const hrov::ThrusterLayout layout = hrov::ThrusterLayout::blueRovHeavy();
  const Eigen::MatrixXd t = layout.configurationMatrix();
  const MotorMap map = heavyMotorMap();
  validateMotorMap(map);
  const auto f = ardusubHeavyFactors();
  for (int i = 0; i < 8; ++i) {
    const auto& a = f[map[i].motor - 1];
    // ArduSub (roll, pitch, yaw, throttle up, forward, lateral) -> FRD (X, Y, Z, K, M, N).
    const double w[6] = {a[4], a[5], -a[3], a[0], a[1], a[2]};
    for (int r = 0; r < 6; ++r) {
      const double col = t(r, i);
      if (std::abs(w[r]) < 0.5) {
        // ArduSub has no factor here: the stack's column is zero or a small coupling (the
        // horizontal thrusters' roll/pitch moments from z = 0.085 m).
        if (r < 3) {
          EXPECT_NEAR(col, 0.0, 1e-12) << "thruster " << i + 1 << " row " << r;
        }
        continue;
      }
      EXPECT_GT(map[i].sign * w[r] * col, 0.0)
          << "thruster " << i + 1 << " (" << layout.thrusters[i].name << ") row " << r;
    }
  }
  MotorMap twice = map;
  twice[1].motor = 1;
  EXPECT_THROW(validateMotorMap(twice), std::invalid_argument);
}

TEST(ThrusterPwm, MotorDirectionsAndSignsApply) {
  PwmConfig c;
  std::array<int, 8> dir;
  dir.fill(1);
  dir[2] = -1;  // MOT_3_DIRECTION = -1
  const std::vector<double> rpm = {1800, 1800, 1800, 1800, -3600, 0, 0, 0};
  const auto pwm = motorPwm(c, heavyMotorMap(), dir, rpm);
  EXPECT_DOUBLE_EQ(pwm[0], 1500 - 212.5);  // thruster 1 -> Motor1, sign -1
  EXPECT_DOUBLE_EQ(pwm[1], 1500 - 212.5);
  EXPECT_DOUBLE_EQ(pwm[2], 1500 - 212.5);  // sign +1, MOT_3_DIRECTION -1
  EXPECT_DOUBLE_EQ(pwm[3], 1500 + 212.5);
  EXPECT_DOUBLE_EQ(pwm[4], 1100);
  EXPECT_DOUBLE_EQ(pwm[5], 1500);
  EXPECT_THROW(motorPwm(c, heavyMotorMap(), dir, {1, 2, 3}), std::invalid_argument);
}

namespace {

std::vector<ParamSpec> twoServos() {
  return {{"SERVO1_FUNCTION", 1.0f}, {"SERVO2_FUNCTION", 1.0f}, {"MOT_1_DIRECTION", {}}};
}

void answerAll(ParamSwitch& s, std::map<std::string, float>& vehicle, double t,
               const std::set<std::string>& refuse = {}) {
  for (const ParamRequest& r : s.takeRequests()) {
    if (r.kind == ParamRequest::Kind::Set && !refuse.count(r.name)) vehicle[r.name] = r.value;
    s.onParamValue(r.name, vehicle[r.name], t);
  }
}

}  // namespace

TEST(ParamSwitch, ReadsSetsConfirmsAndRestores) {
  // In a directory that does not exist yet (~/.hrov on a fresh companion computer).
  const std::string file =
      testing::TempDir() + std::to_string(getpid()) + "_new_dir/param_switch_a.txt";
  std::remove(file.c_str());
  std::map<std::string, float> v = {
      {"SERVO1_FUNCTION", 33}, {"SERVO2_FUNCTION", 34}, {"MOT_1_DIRECTION", -1}};
  ParamSwitch s(twoServos(), file, nullptr);
  s.start(0);
  EXPECT_EQ(s.state(), ParamSwitch::State::ReadingOriginals);
  answerAll(s, v, 0);  // the reads
  EXPECT_EQ(s.state(), ParamSwitch::State::Setting);
  EXPECT_TRUE(std::ifstream(file).good());  // originals saved before the first set
  answerAll(s, v, 0);
  EXPECT_EQ(s.state(), ParamSwitch::State::Active);
  EXPECT_EQ(v["SERVO1_FUNCTION"], 1.0f);
  EXPECT_EQ(*s.original("MOT_1_DIRECTION"), -1.0f);
  s.restore(1);
  answerAll(s, v, 1);
  EXPECT_EQ(s.state(), ParamSwitch::State::Restored);
  EXPECT_EQ(v["SERVO1_FUNCTION"], 33.0f);
  EXPECT_EQ(v["SERVO2_FUNCTION"], 34.0f);
  EXPECT_FALSE(std::ifstream(file).good());
  std::filesystem::remove_all(std::filesystem::path(file).parent_path());
}

TEST(ParamSwitch, UnconfirmedChangeFailsNamingTheParameter) {
  std::map<std::string, float> v = {
      {"SERVO1_FUNCTION", 33}, {"SERVO2_FUNCTION", 34}, {"MOT_1_DIRECTION", 1}};
  ParamSwitch s(twoServos(), "", nullptr, 0.5, 3);
  s.start(0);
  answerAll(s, v, 0);
  double t = 0;
  for (int i = 0; i < 10 && s.state() == ParamSwitch::State::Setting; ++i) {
    answerAll(s, v, t, {"SERVO2_FUNCTION"});
    t += 0.6;
    s.tick(t);
  }
  EXPECT_EQ(s.state(), ParamSwitch::State::Failed);
  EXPECT_NE(s.failure().find("SERVO2_FUNCTION = 1 was answered with 34"), std::string::npos)
      << s.failure();
}

TEST(ParamSwitch, SilenceFailsAfterTheRetries) {
  ParamSwitch s(twoServos(), "", nullptr, 0.5, 3);
  s.start(0);
  for (double t = 0; t < 3; t += 0.1) s.tick(t);
  EXPECT_EQ(s.state(), ParamSwitch::State::Failed);
  EXPECT_NE(s.failure().find("no PARAM_VALUE for SERVO1_FUNCTION after 3 tries"), std::string::npos)
      << s.failure();
  EXPECT_EQ(s.takeRequests().size(), 9u);  // 3 parameters x 3 tries
}

TEST(ParamSwitch, ValidatorRefusesAnUnexpectedOriginal) {
  std::map<std::string, float> v = {
      {"SERVO1_FUNCTION", 0}, {"SERVO2_FUNCTION", 34}, {"MOT_1_DIRECTION", 1}};
  ParamSwitch s(twoServos(), "", [](const std::string& n, float x) {
    return n == "SERVO1_FUNCTION" && x != 33 ? std::string("SERVO1_FUNCTION is not Motor1")
                                             : std::string();
  });
  s.start(0);
  answerAll(s, v, 0);
  EXPECT_EQ(s.state(), ParamSwitch::State::Failed);
  EXPECT_EQ(s.failure(), "switching to passthrough: SERVO1_FUNCTION is not Motor1");
  EXPECT_EQ(v["SERVO2_FUNCTION"], 34.0f);  // nothing was set
}

TEST(ParamSwitch, StateFileOfAKilledRunGivesTheOriginals) {
  const std::string file = testing::TempDir() + std::to_string(getpid()) + "_param_switch_kill.txt";
  std::remove(file.c_str());
  std::map<std::string, float> v = {
      {"SERVO1_FUNCTION", 33}, {"SERVO2_FUNCTION", 34}, {"MOT_1_DIRECTION", 1}};
  {
    ParamSwitch first(twoServos(), file, nullptr);
    first.start(0);
    answerAll(first, v, 0);
    answerAll(first, v, 0);
    ASSERT_EQ(first.state(), ParamSwitch::State::Active);
  }  // killed: no restore
  ASSERT_EQ(v["SERVO1_FUNCTION"], 1.0f);
  ParamSwitch second(twoServos(), file, nullptr);
  second.start(10);
  answerAll(second, v, 10);
  answerAll(second, v, 10);
  ASSERT_EQ(second.state(), ParamSwitch::State::Active);
  EXPECT_TRUE(second.recoveredFromStateFile());
  EXPECT_EQ(*second.original("SERVO1_FUNCTION"), 33.0f);
  second.restore(11);
  answerAll(second, v, 11);
  EXPECT_EQ(second.state(), ParamSwitch::State::Restored);
  EXPECT_EQ(v["SERVO1_FUNCTION"], 33.0f);
  EXPECT_EQ(v["SERVO2_FUNCTION"], 34.0f);
}

TEST(InterfaceConfig, BadValuesAreNamedWithTheirBounds) {
  auto err = [](const std::function<void(InterfaceConfig&)>& f) {
    InterfaceConfig c;
    f(c);
    try {
      c.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(err([](InterfaceConfig&) {}), "");
  EXPECT_NE(err([](InterfaceConfig& c) {
              c.rc_channels[2] = 17;
            }).find("rc_channels[2] = 17 is outside [1, 16]"),
            std::string::npos);
  EXPECT_NE(err([](InterfaceConfig& c) {
              c.servo_outputs[1] = 1;
            }).find("servo_outputs: 1 is used twice"),
            std::string::npos);
  EXPECT_NE(err([](InterfaceConfig& c) {
              c.heartbeat_timeout_s = 60;
            }).find("heartbeat_timeout_s = 60 is outside [0.5, 10]"),
            std::string::npos);
  EXPECT_NE(
      err([](InterfaceConfig& c) { c.sysid = 1; }).find("sysid and autopilot_sysid are both 1"),
      std::string::npos);
  EXPECT_NE(err([](InterfaceConfig& c) { c.url = "tcp:1.2.3.4:99999"; }).find("port 99999"),
            std::string::npos);
  EXPECT_NE(err([](InterfaceConfig& c) { c.pwm.limit_us = 0; }).find("limit_us = 0"),
            std::string::npos);
  EXPECT_NE(err([](InterfaceConfig& c) {
              c.flight_mode = 2;
            }).find("flight_mode ALT_HOLD (2) in thruster mode: only MANUAL (19)"),
            std::string::npos);
  EXPECT_EQ(err([](InterfaceConfig& c) {
              c.mode = InterfaceConfig::Mode::Wrench;
              c.flight_mode = 2;
            }),
            "");
  EXPECT_NE(err([](InterfaceConfig& c) {
              c.mode = InterfaceConfig::Mode::Wrench;
              c.flight_mode = 4;
            }).find("flight_mode GUIDED (4) in wrench mode"),
            std::string::npos);
  EXPECT_EQ(arduSubModeNumber("ALT_HOLD"), 2u);
  EXPECT_EQ(arduSubModeName(19), "MANUAL");
  EXPECT_EQ(arduSubModeName(5), "MODE 5");
  try {
    arduSubModeNumber("manual");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("flight_mode 'manual' is not an ArduSub mode (STABILIZE, ACRO"),
        std::string::npos)
        << e.what();
  }
  EXPECT_NE(err([](InterfaceConfig& c) {
              c.depth.water_density_kg_m3 = 2000;
            }).find("water_density_kg_m3 = 2000"),
            std::string::npos);
  InterfaceConfig bad;
  bad.attitude_hz = 0;
  EXPECT_THROW(VehicleInterface v(bad), std::invalid_argument);  // the constructor validates
}
