// The vehicle interface against the ArduSub peer (test/fake_ardusub.h) on loopback sockets:
// the asserts of issue 17's "Tests" section that this package covers. Every wait is on a
// condition with a bounded (wall-clock) timeout.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <thread>

#include <unistd.h>

#include "fake_ardusub.h"
#include "hrov_ardusub/vehicle_interface.h"
#include "hrov_common/thruster_layout.h"
#include "hrov_control/allocation.h"

using namespace hrov_ardusub;

namespace {

struct Rig {
  enum class Link { Udp, Tcp };
  explicit Rig(Link kind = Link::Udp, const std::string& state_file = "",
               InterfaceConfig cfg = InterfaceConfig()) {
    cfg.state_file = state_file;
    cfg.command_retry_s = 0.2;
    if (kind == Link::Tcp) {
      peer = std::make_unique<FakeArduSub>("tcpin:127.0.0.1:0");  // as ArduSub SITL on 5760
      cfg.url = "tcp:127.0.0.1:" + std::to_string(peer->localPort());
      iface = std::make_unique<VehicleInterface>(cfg);
      hook();
      iface->start();
    } else {
      cfg.url = "udpin:127.0.0.1:0";  // as behind BlueOS
      iface = std::make_unique<VehicleInterface>(cfg);
      hook();
      iface->start();
      peer =
          std::make_unique<FakeArduSub>("udpout:127.0.0.1:" + std::to_string(iface->localPort()));
    }
  }
  void hook() {
    iface->on_alert = [this](const InterfaceAlert& a) { alerts.push_back(a); };
    iface->on_ahrs = [this](const AhrsSample& s) { ahrs.push_back(s); };
    iface->on_depth = [this](double, double d) { depths.push_back(d); };
  }
  void spin() {
    iface->spinOnce(2);
    peer->spinOnce(2);
  }
  bool spinUntil(const std::function<bool()>& done, double timeout_s) {
    const double until = FakeArduSub::now() + timeout_s;
    while (FakeArduSub::now() < until) {
      spin();
      if (done()) return true;
    }
    return false;
  }
  bool active() {
    return spinUntil([&] { return iface->switchState() == ParamSwitch::State::Active; }, 5.0);
  }
  bool armAndWait() {
    std::string why;
    if (!iface->requestArm(true, &why)) return false;
    return spinUntil([&] { return iface->armed(); }, 5.0);
  }
  // Spins until the peer has recorded an override whose motor channels satisfy pred.
  bool overrideWhere(const std::function<bool(const FakeArduSub::Override&)>& pred,
                     double timeout_s) {
    return spinUntil([&] { return !peer->overrides.empty() && pred(peer->overrides.back()); },
                     timeout_s);
  }
  std::unique_ptr<FakeArduSub> peer;
  std::unique_ptr<VehicleInterface> iface;
  bool shutdown() { return shutdownWith(*iface, *peer); }
  // shutdown() spins the interface only: the vehicle answers from its own thread meanwhile.
  static bool shutdownWith(VehicleInterface& iface, FakeArduSub& peer) {
    std::atomic<bool> done{false};
    std::thread vehicle([&] {
      const double end = FakeArduSub::now() + 8.0;
      while (FakeArduSub::now() < end && !done) peer.spinOnce(2);
    });
    const bool ok = iface.shutdown(5.0);
    done = true;
    vehicle.join();
    return ok;
  }
  std::vector<InterfaceAlert> alerts;
  std::vector<AhrsSample> ahrs;
  std::vector<double> depths;
};

float servoFunction(FakeArduSub& p, int k) {
  return p.params["SERVO" + std::to_string(k) + "_FUNCTION"];
}

bool allNeutral(const FakeArduSub::Override& o) {
  for (int k = 0; k < 8; ++k)
    if (o.ch[k] != 1500) return false;
  return true;
}

// Per process: the same test may run in another worktree at the same time.
std::string tmpFile(const std::string& name) {
  const std::string f = testing::TempDir() + std::to_string(getpid()) + "_" + name;
  std::remove(f.c_str());
  return f;
}

}  // namespace

TEST(Loopback, SwitchesConfirmsAndRestoresTheServoFunctions) {
  const std::string state = tmpFile("ardusub_switch.txt");
  Rig rig(Rig::Link::Udp, state);
  ASSERT_TRUE(rig.active()) << rig.iface->switchFailure();
  for (int k = 1; k <= 8; ++k)
    EXPECT_EQ(servoFunction(*rig.peer, k), 1.0f) << "SERVO" << k;  // RCPassThru
  EXPECT_TRUE(std::ifstream(state).good());
  // Message intervals requested and acknowledged (ATTITUDE 50 Hz, SCALED_PRESSURE2 10 Hz,
  // SYS_STATUS 2 Hz).
  ASSERT_TRUE(rig.spinUntil([&] { return rig.peer->intervals_us.size() == 3; }, 5.0));
  EXPECT_FLOAT_EQ(rig.peer->intervals_us[MAVLINK_MSG_ID_ATTITUDE], 20000.0f);
  EXPECT_FLOAT_EQ(rig.peer->intervals_us[MAVLINK_MSG_ID_SCALED_PRESSURE2], 100000.0f);
  EXPECT_FLOAT_EQ(rig.peer->intervals_us[MAVLINK_MSG_ID_SYS_STATUS], 500000.0f);
  // Disarmed: overrides are neutral; none came before the switch was confirmed.
  ASSERT_TRUE(rig.overrideWhere(allNeutral, 2.0));
  for (const auto& o : rig.peer->overrides) EXPECT_TRUE(o.passthrough);
  EXPECT_EQ(rig.iface->neutralReason(), "disarmed");
  ASSERT_TRUE(rig.shutdown());
  for (int k = 1; k <= 8; ++k)
    EXPECT_EQ(servoFunction(*rig.peer, k), float(32 + k)) << "SERVO" << k;
  EXPECT_FALSE(std::ifstream(state).good());
  // The last override released the channels (0 on 1..8).
  ASSERT_TRUE(rig.spinUntil([&] { return rig.peer->overrides.back().ch[0] == 0; }, 2.0));
}

TEST(Loopback, RefusesToDriveWhenAChangeIsNotConfirmed) {
  Rig rig(Rig::Link::Udp);
  rig.peer->refuse_set = {"SERVO3_FUNCTION"};
  ASSERT_TRUE(
      rig.spinUntil([&] { return rig.iface->switchState() == ParamSwitch::State::Failed; }, 8.0));
  EXPECT_NE(rig.iface->switchFailure().find("SERVO3_FUNCTION = 1"), std::string::npos)
      << rig.iface->switchFailure();
  ASSERT_FALSE(rig.alerts.empty());
  EXPECT_EQ(rig.alerts.back().kind, InterfaceAlert::Kind::SwitchFailed);
  EXPECT_NE(rig.alerts.back().text.find("refusing to drive"), std::string::npos);
  std::string why;
  EXPECT_FALSE(rig.iface->requestArm(true, &why));
  EXPECT_NE(why.find("SERVO3_FUNCTION"), std::string::npos) << why;
  rig.iface->setThrusterRpm(std::vector<double>(8, 2000.0));
  for (int i = 0; i < 50; ++i) rig.spin();
  EXPECT_TRUE(
      rig.peer->overrides.empty());  // never an override while ArduSub's mixer has the motors
  EXPECT_FALSE(rig.peer->armed);
  // The changes that did go through are undone at shutdown.
  EXPECT_TRUE(rig.shutdown());
  for (int k = 1; k <= 8; ++k)
    EXPECT_EQ(servoFunction(*rig.peer, k), float(32 + k)) << "SERVO" << k;
}

TEST(Loopback, AnUnexpectedServoFunctionIsRefusedBeforeAnyChange) {
  Rig rig(Rig::Link::Tcp);
  rig.peer->params["SERVO5_FUNCTION"] = 0;  // not Motor5
  ASSERT_TRUE(
      rig.spinUntil([&] { return rig.iface->switchState() == ParamSwitch::State::Failed; }, 8.0));
  EXPECT_NE(rig.iface->switchFailure().find("SERVO5_FUNCTION is 0, expected 37 (Motor5)"),
            std::string::npos)
      << rig.iface->switchFailure();
  EXPECT_EQ(rig.peer->param_sets, 0);
}

TEST(Loopback, ParametersAreRestoredAfterAKill) {
  const std::string state = tmpFile("ardusub_kill.txt");
  FakeArduSub* peer = nullptr;
  std::unique_ptr<FakeArduSub> keep;
  {
    Rig first(Rig::Link::Tcp, state);
    ASSERT_TRUE(first.active());
    keep = std::move(first.peer);  // the vehicle lives on
    peer = keep.get();
  }  // the interface is destroyed without shutdown(): as after SIGKILL
  for (int k = 1; k <= 8; ++k) ASSERT_EQ(servoFunction(*peer, k), 1.0f);
  // The next start finds the state file and takes the originals from it.
  InterfaceConfig cfg;
  cfg.state_file = state;
  cfg.command_retry_s = 0.2;
  cfg.url = "tcp:127.0.0.1:" + std::to_string(peer->localPort());
  VehicleInterface second(cfg);
  second.start();
  const double until = FakeArduSub::now() + 8.0;
  while (second.switchState() != ParamSwitch::State::Active && FakeArduSub::now() < until) {
    second.spinOnce(2);
    peer->spinOnce(2);
  }
  ASSERT_EQ(second.switchState(), ParamSwitch::State::Active) << second.switchFailure();
  EXPECT_TRUE(Rig::shutdownWith(second, *peer));
  for (int k = 1; k <= 8; ++k) EXPECT_EQ(servoFunction(*peer, k), float(32 + k)) << "SERVO" << k;
  EXPECT_FALSE(std::ifstream(state).good());
}

TEST(Loopback, WithoutTheStateFileAKilledRunIsDetected) {
  Rig rig(Rig::Link::Udp);
  for (int k = 1; k <= 8; ++k)
    rig.peer->params["SERVO" + std::to_string(k) + "_FUNCTION"] = 1;  // left switched
  ASSERT_TRUE(
      rig.spinUntil([&] { return rig.iface->switchState() == ParamSwitch::State::Failed; }, 8.0));
  EXPECT_NE(rig.iface->switchFailure().find("SERVO1_FUNCTION is 1, expected 33 (Motor1)"),
            std::string::npos);
}

// Known wrenches through hrov_control's allocation: the PWM on each motor channel is the T200
// curve of the allocated RPM, with Heavy's mapping and MOT_n_DIRECTION; read back through the
// curve, the PWMs give the wrench again. Saturated, they give a wrench of the same direction.
TEST(Loopback, PwmMatchesTheAllocationAndSaturationKeepsTheDirection) {
  Rig rig(Rig::Link::Udp);
  rig.peer->params["MOT_3_DIRECTION"] = -1;
  rig.peer->params["MOT_6_DIRECTION"] = -1;
  ASSERT_TRUE(rig.active());
  ASSERT_TRUE(rig.armAndWait());
  const hrov::ThrusterLayout layout = hrov::ThrusterLayout::blueRovHeavy();
  const hrov_control::ThrustAllocator alloc(layout);
  const MotorMap map = heavyMotorMap();
  const int dir[8] = {1, 1, -1, 1, 1, -1, 1, 1};
  const PwmConfig pwm;
  auto wrenchFromPwm = [&](const FakeArduSub::Override& o) {
    Eigen::VectorXd f(8);
    for (int i = 0; i < 8; ++i) {
      const int n = map[i].motor;
      const double d = o.ch[n - 1] - pwm.neutral_us;  // SERVOn follows channel n
      double rpm = 0;
      if (std::abs(d) > pwm.deadband_us)
        rpm = std::copysign(
            (std::abs(d) - pwm.deadband_us) / (pwm.range_us - pwm.deadband_us) * pwm.max_rpm, d);
      f[i] = layout.curve.thrust(map[i].sign * dir[n - 1] * rpm);
    }
    return Eigen::Matrix<double, 6, 1>(alloc.wrenchOf(f));
  };
  Eigen::Matrix<double, 6, 1> tau;
  tau << 20.0, -5.0, 8.0, 0.0, 0.0, 3.0;  // N, N, N, Nm, Nm, Nm
  const hrov_control::Allocation a = alloc.allocate(tau);
  ASSERT_EQ(a.scale, 1.0);
  std::array<uint16_t, 8> expected;
  for (int i = 0; i < 8; ++i) {
    const int n = map[i].motor;
    const double r = map[i].sign * dir[n - 1] * a.rpm[i];
    expected[n - 1] = uint16_t(std::lround(
        r == 0 ? 1500.0 : 1500.0 + std::copysign(25.0 + std::abs(r) / 3600.0 * 375.0, r)));
  }
  rig.iface->setThrusterRpm(a.rpm);
  ASSERT_TRUE(
      rig.overrideWhere([&](const FakeArduSub::Override& o) { return !allNeutral(o); }, 2.0));
  const FakeArduSub::Override o = rig.peer->overrides.back();
  EXPECT_TRUE(o.armed && o.passthrough);
  for (int k = 0; k < 8; ++k) EXPECT_EQ(o.ch[k], expected[k]) << "channel " << k + 1;
  const Eigen::Matrix<double, 6, 1> back = wrenchFromPwm(o);
  EXPECT_LT((back - tau).norm(), 0.02 * tau.norm()) << back.transpose();  // PWM rounding (1 us)

  // Far beyond the thrusters: the allocation scales, and a reduced PWM limit scales again.
  InterfaceConfig low;
  tau << 300.0, 100.0, -200.0, 0.0, 0.0, 40.0;
  const hrov_control::Allocation big = alloc.allocate(tau);
  ASSERT_LT(big.scale, 1.0);
  rig.iface->setThrusterRpm(big.rpm);
  ASSERT_TRUE(
      rig.overrideWhere([&](const FakeArduSub::Override& x) { return x.ch[0] != o.ch[0]; }, 2.0));
  const FakeArduSub::Override s = rig.peer->overrides.back();
  int peak = 0;
  for (int k = 0; k < 8; ++k) peak = std::max(peak, std::abs(int(s.ch[k]) - 1500));
  EXPECT_EQ(peak, 400);
  const Eigen::Matrix<double, 6, 1> w = wrenchFromPwm(s);
  EXPECT_GT(w.dot(tau) / (w.norm() * tau.norm()), 0.999) << w.transpose();
  EXPECT_TRUE(rig.shutdown());
}

TEST(Loopback, ALimitedPwmRangeKeepsTheWrenchDirection) {
  InterfaceConfig cfg;
  cfg.pwm.limit_us = 150;  // bench test, props off
  Rig rig(Rig::Link::Udp, "", cfg);
  ASSERT_TRUE(rig.active());
  ASSERT_TRUE(rig.armAndWait());
  const hrov::ThrusterLayout layout = hrov::ThrusterLayout::blueRovHeavy();
  const hrov_control::ThrustAllocator alloc(layout);
  Eigen::Matrix<double, 6, 1> tau;
  tau << 40.0, 0.0, 30.0, 0.0, 0.0, 5.0;
  const hrov_control::Allocation a = alloc.allocate(tau);
  rig.iface->setThrusterRpm(a.rpm);
  ASSERT_TRUE(
      rig.overrideWhere([&](const FakeArduSub::Override& o) { return !allNeutral(o); }, 2.0));
  const FakeArduSub::Override o = rig.peer->overrides.back();
  Eigen::VectorXd f(8);
  const MotorMap map = heavyMotorMap();
  int peak = 0;
  for (int i = 0; i < 8; ++i) {
    const double d = o.ch[map[i].motor - 1] - 1500.0;
    peak = std::max(peak, int(std::abs(d)));
    const double rpm = std::abs(d) > 25 ? std::copysign((std::abs(d) - 25) / 375 * 3600, d) : 0.0;
    f[i] = layout.curve.thrust(map[i].sign * rpm);
  }
  EXPECT_EQ(peak, 150);
  const Eigen::Matrix<double, 6, 1> w = alloc.wrenchOf(f);
  EXPECT_GT(w.dot(tau) / (w.norm() * tau.norm()), 0.999) << w.transpose();
  EXPECT_TRUE(rig.shutdown());
}

TEST(Loopback, HeartbeatLossStopsTheVehicleAndRaisesTheAlert) {
  Rig rig(Rig::Link::Udp);
  ASSERT_TRUE(rig.active());
  ASSERT_TRUE(rig.armAndWait());
  const std::vector<double> rpm = {1000, 1000, 1000, 1000, 0, 0, 0, 0};
  rig.iface->setThrusterRpm(rpm);
  ASSERT_TRUE(
      rig.overrideWhere([&](const FakeArduSub::Override& o) { return !allNeutral(o); }, 2.0));
  rig.peer->heartbeat_enabled = false;
  const double last_hb = rig.peer->last_heartbeat;
  // Keep commanding, as the controller would.
  ASSERT_TRUE(rig.spinUntil(
      [&] {
        rig.iface->setThrusterRpm(rpm);
        return !rig.alerts.empty();
      },
      4.0));
  const double after = FakeArduSub::now() - last_hb;
  EXPECT_EQ(rig.alerts.back().kind, InterfaceAlert::Kind::HeartbeatLost);
  EXPECT_TRUE(rig.alerts.back().stops_vehicle);
  EXPECT_GT(after, 2.0);
  EXPECT_LT(after, 3.0);  // 2 s + one spin; generous for a loaded machine
  ASSERT_TRUE(rig.overrideWhere(allNeutral, 1.0));
  // The heartbeat comes back: still stopped until the operator answers.
  rig.peer->heartbeat_enabled = true;
  ASSERT_TRUE(rig.spinUntil([&] { return rig.iface->heartbeatAlive(); }, 3.0));
  for (int i = 0; i < 20; ++i) {
    rig.iface->setThrusterRpm(rpm);
    rig.spin();
  }
  EXPECT_TRUE(allNeutral(rig.peer->overrides.back()));
  EXPECT_NE(rig.iface->neutralReason().find("waiting for the operator"), std::string::npos);
  rig.iface->clearHold();
  ASSERT_TRUE(rig.overrideWhere(
      [&](const FakeArduSub::Override& o) {
        rig.iface->setThrusterRpm(rpm);
        return !allNeutral(o);
      },
      2.0));
  EXPECT_TRUE(rig.shutdown());
}

TEST(Loopback, StaleCommandsGiveNeutral) {
  Rig rig(Rig::Link::Udp);
  ASSERT_TRUE(rig.active());
  ASSERT_TRUE(rig.armAndWait());
  rig.iface->setThrusterRpm({1000, 1000, 1000, 1000, 0, 0, 0, 0});
  ASSERT_TRUE(
      rig.overrideWhere([&](const FakeArduSub::Override& o) { return !allNeutral(o); }, 2.0));
  const double t0 = FakeArduSub::now();
  ASSERT_TRUE(rig.overrideWhere(allNeutral, 2.0));  // command_timeout_s = 0.5
  EXPECT_GT(FakeArduSub::now() - t0, 0.3);
  EXPECT_EQ(rig.iface->neutralReason(), "no fresh thruster command");
  EXPECT_THROW(rig.iface->setThrusterRpm({1, 2, 3}), std::invalid_argument);
  EXPECT_TRUE(rig.shutdown());
}

TEST(Loopback, BadCrcOtherSystemAndGarbageAreIgnored) {
  Rig rig(Rig::Link::Udp);
  ASSERT_TRUE(rig.spinUntil([&] { return rig.iface->heartbeatAlive(); }, 3.0));
  const double t_sent = FakeArduSub::now();
  rig.peer->sendAttitude(1000, 0.1f, 0.2f, 0.3f, 0.0f, 0.0f, 0.0f);
  // A corrupted ATTITUDE (one payload byte flipped) and one from another system.
  mavlink_attitude_t a{};
  a.roll = 9.0f;
  mavlink_status_t st{};
  mavlink_message_t m;
  mavlink_msg_attitude_encode_status(1, 1, &st, &m, &a);
  uint8_t buf[MAVLINK_MAX_PACKET_LEN];
  uint16_t n = mavlink_msg_to_send_buffer(buf, &m);
  buf[14] ^= 0x40;
  rig.peer->link().sendRaw(buf, n);
  mavlink_msg_attitude_encode_status(42, 1, &st, &m, &a);
  n = mavlink_msg_to_send_buffer(buf, &m);
  rig.peer->link().sendRaw(buf, n);
  const uint8_t garbage[] = {0x01, 0x02, 0x03, 0x55, 0xaa, 0x10};
  rig.peer->link().sendRaw(garbage, sizeof(garbage));
  rig.peer->sendAttitude(1100, 0.4f, 0.5f, 0.6f, 0.0f, 0.0f, 0.0f);
  ASSERT_TRUE(rig.spinUntil([&] { return rig.ahrs.size() == 2; }, 2.0));
  for (int i = 0; i < 20; ++i) rig.spin();
  ASSERT_EQ(rig.ahrs.size(), 2u);
  EXPECT_NEAR(rig.ahrs[0].roll, 0.1, 1e-6);
  EXPECT_NEAR(rig.ahrs[1].roll, 0.4, 1e-6);
  // Stamped on the local clock through time_boot_ms: in order, none later than its reception.
  EXPECT_GE(rig.ahrs[0].stamp, t_sent);
  EXPECT_LE(rig.ahrs[0].stamp, rig.ahrs[1].stamp);
  EXPECT_LE(rig.ahrs[1].stamp, FakeArduSub::now());
  const LinkStats s = rig.iface->linkStats();
  EXPECT_EQ(s.bad_crc, 1u);
  EXPECT_EQ(s.frames_foreign, 1u);
  EXPECT_EQ(s.garbage_bytes, sizeof(garbage));
}

TEST(Loopback, ASecondGcsSendingOverridesIsReported) {
  Rig rig(Rig::Link::Udp);
  ASSERT_TRUE(rig.active());
  // QGroundControl's joystick (system 254) heard through the router.
  mavlink_rc_channels_override_t o{};
  o.chan1_raw = 1600;
  mavlink_status_t st{};
  mavlink_message_t m;
  mavlink_msg_rc_channels_override_encode_status(254, 190, &st, &m, &o);
  rig.peer->link().sendMessage(m);
  ASSERT_TRUE(rig.spinUntil([&] { return !rig.alerts.empty(); }, 2.0));
  EXPECT_EQ(rig.alerts.back().kind, InterfaceAlert::Kind::SecondGcs);
  EXPECT_NE(rig.alerts.back().text.find("system 254"), std::string::npos);
  EXPECT_EQ(rig.alerts.back().value, 254);
  EXPECT_TRUE(rig.shutdown());
}

TEST(Loopback, PressureBecomesDepthAfterTheSurfaceCalibration) {
  InterfaceConfig cfg;
  cfg.depth.calibration_samples = 5;
  cfg.depth.water_density_kg_m3 = 1000.0;
  Rig rig(Rig::Link::Tcp, "", cfg);
  ASSERT_TRUE(rig.spinUntil([&] { return rig.iface->heartbeatAlive(); }, 3.0));
  for (int i = 0; i < 5; ++i) rig.peer->sendPressure2(1000 + 100 * i, 1070.0f);  // SITL's surface
  rig.peer->sendPressure2(1600, float(1070.0 + 1000.0 * 9.80665 * 3.0 / 100.0));
  ASSERT_TRUE(rig.spinUntil([&] { return rig.depths.size() == 2; }, 2.0));
  EXPECT_NEAR(rig.depths[0], 0.0, 1e-9);
  EXPECT_NEAR(rig.depths[1], 3.0, 1e-4);  // float pressure resolution
}

// Wrench mode: no parameter is touched; MANUAL_CONTROL follows the normalised wrench when
// armed in MANUAL, stays neutral otherwise (disarmed, another mode, a stale command).
TEST(Loopback, WrenchModeSendsManualControl) {
  InterfaceConfig cfg;
  cfg.mode = InterfaceConfig::Mode::Wrench;
  Rig rig(Rig::Link::Udp, "", cfg);
  ASSERT_TRUE(
      rig.spinUntil([&] { return rig.iface->heartbeatAlive() && !rig.peer->manual.empty(); }, 3.0));
  EXPECT_EQ(rig.iface->switchState(), ParamSwitch::State::Idle);
  EXPECT_EQ(rig.peer->param_sets, 0);
  EXPECT_EQ(rig.peer->manual.back().z, 500);  // neutral while disarmed
  EXPECT_THROW(rig.iface->setThrusterRpm(std::vector<double>(8, 0.0)), std::logic_error);
  ASSERT_TRUE(rig.armAndWait());
  auto live = [&](const std::array<double, 4>& w, int x, int y, int z, int r) {
    return rig.spinUntil(
        [&] {
          rig.iface->setWrench(w);
          const auto& m = rig.peer->manual.back();
          return m.x == x && m.y == y && m.z == z && m.r == r;
        },
        2.0);
  };
  EXPECT_TRUE(
      live({{0.5, -0.25, 0.2, 0.1}}, 500, -250, 400, 100));     // heave down: throttle below 500
  EXPECT_TRUE(live({{2.0, 0.0, -1.0, 0.0}}, 1000, 0, 750, 0));  // scaled by 1/2: direction kept
  EXPECT_THROW(rig.iface->setWrench({{NAN, 0, 0, 0}}), std::invalid_argument);
  rig.peer->custom_mode = 7;  // not a pilot mode
  ASSERT_TRUE(rig.spinUntil(
      [&] {
        rig.iface->setWrench({{0.5, 0, 0, 0}});
        return rig.peer->manual.back().x == 0;
      },
      3.0));
  EXPECT_NE(rig.iface->neutralReason().find("ArduSub mode CIRCLE (7), not MANUAL (19)"),
            std::string::npos)
      << rig.iface->neutralReason();
  EXPECT_TRUE(rig.shutdown());
  EXPECT_FALSE(rig.peer->armed);
}

// Motors on RC channels 9..16 (RCIN9..RCIN16), clear of ArduSub's pilot axes 1..6: the
// functions are set to 59..66 and the PWMs travel on chan9..chan16, channels 1..8 untouched.
TEST(Loopback, MotorsOnChannelsNineToSixteen) {
  InterfaceConfig cfg;
  cfg.rc_channels = {{9, 10, 11, 12, 13, 14, 15, 16}};
  Rig rig(Rig::Link::Udp, "", cfg);
  ASSERT_TRUE(rig.active()) << rig.iface->switchFailure();
  for (int k = 1; k <= 8; ++k)
    EXPECT_EQ(servoFunction(*rig.peer, k), float(58 + k)) << "SERVO" << k;
  ASSERT_TRUE(rig.armAndWait());
  rig.iface->setThrusterRpm({0, 0, 1000, 0, 0, 0, 0, 0});
  ASSERT_TRUE(
      rig.overrideWhere([&](const FakeArduSub::Override& o) { return o.ch[10] != 1500; }, 2.0));
  const FakeArduSub::Override o = rig.peer->overrides.back();
  for (int k = 0; k < 8; ++k)
    EXPECT_EQ(o.ch[k], UINT16_MAX) << "channel " << k + 1 << " must be left alone";
  EXPECT_EQ(o.ch[10], 1500 + std::lround(25.0 + 1000.0 / 3600.0 * 375.0));  // Motor3, sign +1
  EXPECT_TRUE(rig.shutdown());
  for (int k = 1; k <= 8; ++k)
    EXPECT_EQ(servoFunction(*rig.peer, k), float(32 + k)) << "SERVO" << k;
}

// The flight mode (item of issue 17's SITL check): ArduSub starts in another mode, the interface
// asks for MANUAL with MAV_CMD_DO_SET_MODE, and drives and arms only once the heartbeat shows it.
TEST(Loopback, FlightModeIsSetAndConfirmedBeforeDriving) {
  Rig rig(Rig::Link::Udp);
  rig.peer->custom_mode = 2;  // ALT_HOLD, as a pilot may have left it
  ASSERT_TRUE(rig.spinUntil([&] { return rig.iface->heartbeatAlive(); }, 3.0));
  EXPECT_FALSE(rig.iface->flightModeConfirmed());
  std::string why;
  EXPECT_FALSE(rig.iface->requestArm(true, &why));
  EXPECT_NE(why.find("ArduSub mode ALT_HOLD (2), waiting for MANUAL (19)"), std::string::npos)
      << why;
  ASSERT_TRUE(rig.spinUntil([&] { return rig.iface->flightModeConfirmed(); }, 5.0));
  EXPECT_EQ(rig.peer->custom_mode, 19u);
  EXPECT_EQ(rig.peer->mode_requests, 1);
  ASSERT_TRUE(rig.active());
  ASSERT_TRUE(rig.armAndWait());
  const std::vector<double> rpm = {1000, 1000, 1000, 1000, 0, 0, 0, 0};
  ASSERT_TRUE(rig.overrideWhere(
      [&](const FakeArduSub::Override& o) {
        rig.iface->setThrusterRpm(rpm);
        return !allNeutral(o);
      },
      2.0));
  EXPECT_TRUE(rig.shutdown());
}

TEST(Loopback, ARefusedFlightModeRefusesToDriveAndToArm) {
  Rig rig(Rig::Link::Udp);
  rig.peer->custom_mode = 0;  // STABILIZE
  rig.peer->refuse_mode_change = true;
  ASSERT_TRUE(rig.spinUntil(
      [&] {
        return !rig.alerts.empty() &&
               rig.alerts.back().kind == InterfaceAlert::Kind::FlightModeFailed;
      },
      5.0));
  EXPECT_TRUE(rig.alerts.back().stops_vehicle);
  EXPECT_NE(rig.alerts.back().text.find(
                "refusing to drive: ArduSub refused flight mode MANUAL (19) (MAV_RESULT 4)"),
            std::string::npos)
      << rig.alerts.back().text;
  ASSERT_TRUE(rig.active());  // the passthrough switch is independent of the mode
  EXPECT_NE(rig.iface->neutralReason().find("flight mode: ArduSub refused"), std::string::npos)
      << rig.iface->neutralReason();
  std::string why;
  EXPECT_FALSE(rig.iface->requestArm(true, &why));
  EXPECT_NE(why.find("ArduSub refused flight mode MANUAL"), std::string::npos) << why;
  EXPECT_FALSE(rig.peer->armed);
  // The operator's answer asks again; now ArduSub accepts.
  rig.peer->refuse_mode_change = false;
  rig.iface->clearHold();
  ASSERT_TRUE(rig.spinUntil([&] { return rig.iface->flightModeConfirmed(); }, 5.0));
  EXPECT_EQ(rig.peer->custom_mode, 19u);
  EXPECT_EQ(rig.iface->neutralReason(), "disarmed");
  EXPECT_TRUE(rig.shutdown());
}

// Someone else (a GCS, an ArduSub failsafe) changes the mode while the stack drives: neutral and
// a stop-and-ask alert at once; the interface does not fight the change, it asks for MANUAL
// again only after the operator's answer.
TEST(Loopback, AFlightModeChangeByAnotherGcsStopsAndAsks) {
  Rig rig(Rig::Link::Udp);
  ASSERT_TRUE(rig.active());
  ASSERT_TRUE(rig.armAndWait());
  EXPECT_EQ(rig.peer->mode_requests, 0);  // already MANUAL: nothing asked
  const std::vector<double> rpm = {1000, 1000, 1000, 1000, 0, 0, 0, 0};
  ASSERT_TRUE(rig.overrideWhere(
      [&](const FakeArduSub::Override& o) {
        rig.iface->setThrusterRpm(rpm);
        return !allNeutral(o);
      },
      2.0));
  rig.peer->custom_mode = 2;  // ALT_HOLD from QGroundControl
  ASSERT_TRUE(rig.spinUntil(
      [&] {
        rig.iface->setThrusterRpm(rpm);
        return !rig.alerts.empty();
      },
      3.0));
  EXPECT_EQ(rig.alerts.back().kind, InterfaceAlert::Kind::FlightModeChanged);
  EXPECT_TRUE(rig.alerts.back().stops_vehicle);
  EXPECT_NE(rig.alerts.back().text.find("ArduSub switched to ALT_HOLD (2)"), std::string::npos)
      << rig.alerts.back().text;
  ASSERT_TRUE(rig.overrideWhere(allNeutral, 1.0));
  // Two more heartbeats: still neutral, the mode not asked for.
  const double until = FakeArduSub::now() + 2.2;
  while (FakeArduSub::now() < until) {
    rig.iface->setThrusterRpm(rpm);
    rig.spin();
  }
  EXPECT_TRUE(allNeutral(rig.peer->overrides.back()));
  EXPECT_EQ(rig.peer->mode_requests, 0);
  EXPECT_EQ(rig.peer->custom_mode, 2u);
  EXPECT_NE(rig.iface->neutralReason().find(
                "ArduSub mode ALT_HOLD (2), not MANUAL (19): waiting for the operator"),
            std::string::npos)
      << rig.iface->neutralReason();
  rig.iface->clearHold();
  ASSERT_TRUE(rig.overrideWhere(
      [&](const FakeArduSub::Override& o) {
        rig.iface->setThrusterRpm(rpm);
        return !allNeutral(o);
      },
      4.0));
  EXPECT_EQ(rig.peer->custom_mode, 19u);
  EXPECT_EQ(rig.peer->mode_requests, 1);
  EXPECT_TRUE(rig.shutdown());
}
