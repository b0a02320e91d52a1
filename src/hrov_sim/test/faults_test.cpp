// Fault injection (hrov_sim/faults.h): the loader refuses bad entries with the key, the value,
// the bound and the line; each kind does what it says to the thrusters and sensors.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "hrov_sim/simulator.h"

using namespace hrov_sim;

namespace {
const std::vector<std::string> kNames =
    Simulator::thrusterNames(hrov::ThrusterLayout::blueRovHeavy());

std::vector<Fault> parse(const std::string& text) {
  return parseFaults(YAML::Load(text)["faults"], kNames);
}

std::string refusal(const std::string& text) {
  try {
    parse(text);
  } catch (const FaultError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Faults, ParsesEveryKind) {
  const auto f = parse(R"(
faults:
  - {kind: stopped, target: t3_rear_starboard, start_s: 60, permanent: true}
  - {kind: weakened, target: t1_front_starboard, start_s: 10, duration_s: 30, fraction: 0.25}
  - {kind: dropout, target: dvl, start_s: 30, duration_s: 60}
  - {kind: bias, target: depth, start_s: 5, duration_s: 2, bias_m: -1.5}
  - {kind: outliers, target: usbl, start_s: 20, duration_s: 60, magnitude_m: 30, probability: 0.5}
)");
  ASSERT_EQ(f.size(), 5u);
  EXPECT_TRUE(f[0].permanent());
  EXPECT_TRUE(f[0].activeAt(1e6));
  EXPECT_FALSE(f[0].activeAt(59.9));
  EXPECT_DOUBLE_EQ(f[1].fraction, 0.25);
  EXPECT_TRUE(f[1].activeAt(39.9));
  EXPECT_FALSE(f[1].activeAt(40.0));
  EXPECT_DOUBLE_EQ(f[3].bias_m, -1.5);
  EXPECT_DOUBLE_EQ(f[4].probability, 0.5);
}

TEST(Faults, RefusesWithKeyValueBoundAndLine) {
  // Unknown thruster: names the target, lists the thrusters, gives the line of the key.
  std::string e =
      refusal("faults:\n  - {kind: stopped, target: t9, start_s: 1, permanent: true}\n");
  EXPECT_NE(e.find("faults[0].target = 't9' is not a thruster"), std::string::npos) << e;
  EXPECT_NE(e.find("t1_front_starboard"), std::string::npos) << e;
  EXPECT_NE(e.find("(line 2)"), std::string::npos) << e;
  // Unknown sensor.
  e = refusal("faults:\n  - {kind: dropout, target: gps, start_s: 1, duration_s: 2}\n");
  EXPECT_NE(e.find("'gps' is not a thruster"), std::string::npos) << e;
  EXPECT_NE(e.find("dvl, depth, ahrs, usbl"), std::string::npos) << e;
  // Negative time: the value and the bound, on the line of that key.
  e = refusal("faults:\n  - kind: dropout\n    target: dvl\n    start_s: -3\n    duration_s: 2\n");
  EXPECT_NE(e.find("faults[0].start_s = -3 is outside [0, 86400] s"), std::string::npos) << e;
  EXPECT_NE(e.find("(line 4)"), std::string::npos) << e;
  e = refusal("faults:\n  - kind: dropout\n    target: dvl\n    start_s: 3\n    duration_s: -2\n");
  EXPECT_NE(e.find("faults[0].duration_s = -2 is outside (0, 86400] s"), std::string::npos) << e;
  EXPECT_NE(e.find("(line 5)"), std::string::npos) << e;
  // Out-of-range fraction.
  e = refusal(
      "faults:\n  - {kind: weakened, target: t2_front_port, start_s: 1, permanent: true, fraction: "
      "1.5}\n");
  EXPECT_NE(e.find("faults[0].fraction = 1.5 is outside [0, 1]"), std::string::npos) << e;
  // An outlier under 20 m, a probability of 0.
  e = refusal(
      "faults:\n  - {kind: outliers, target: usbl, start_s: 1, permanent: true, magnitude_m: 5}\n");
  EXPECT_NE(e.find("magnitude_m = 5 is outside [20, 1000] m"), std::string::npos) << e;
  e = refusal(
      "faults:\n  - {kind: outliers, target: usbl, start_s: 1, permanent: true, probability: 0}\n");
  EXPECT_NE(e.find("probability = 0 is outside (0, 1]"), std::string::npos) << e;
  // A kind that does not apply to the target; an unknown key; duration and permanent both/none.
  e = refusal("faults:\n  - {kind: stuck, target: dvl, start_s: 1, permanent: true}\n");
  EXPECT_NE(e.find("faults[0].kind = 'stuck' does not apply to dvl (kinds: dropout, invalid)"),
            std::string::npos)
      << e;
  e = refusal("faults:\n  - {kind: stuck, target: depth, start_s: 1, permanent: true, strat: 2}\n");
  EXPECT_NE(e.find("unknown key 'strat'"), std::string::npos) << e;
  e = refusal("faults:\n  - {kind: stuck, target: depth, start_s: 1}\n");
  EXPECT_NE(e.find("exactly one of duration_s and permanent"), std::string::npos) << e;
  e = refusal(
      "faults:\n  - {kind: stuck, target: depth, start_s: 1, permanent: true, duration_s: 3}\n");
  EXPECT_NE(e.find("exactly one of duration_s and permanent"), std::string::npos) << e;
  e = refusal("faults:\n  - {kind: stuck, target: depth, start_s: soon, permanent: true}\n");
  EXPECT_NE(e.find("start_s = 'soon' is not a number"), std::string::npos) << e;
  e = refusal("faults:\n  - {kind: stuck, start_s: 1, permanent: true}\n");
  EXPECT_NE(e.find("missing key 'target'"), std::string::npos) << e;
  // The second entry is the bad one: its index and its line.
  e = refusal(
      "faults:\n  - {kind: stuck, target: depth, start_s: 1, permanent: true}\n"
      "  - {kind: drift, target: ahrs, start_s: 1, permanent: true, rate_deg_s: 50}\n");
  EXPECT_NE(e.find("faults[1].rate_deg_s = 50 is outside [-10, 10] deg/s"), std::string::npos) << e;
  EXPECT_NE(e.find("(line 3)"), std::string::npos) << e;
}

// The link as a fault kind (issue 19): `loss` on target link with its loss rate; applied by the
// modem emulator, so the simulator's sensors are untouched by it.
TEST(Faults, LinkLoss) {
  std::string e = refusal(
      "faults:\n  - {kind: loss, target: link, start_s: 30, duration_s: 40, probability: 1.5}\n");
  EXPECT_NE(
      e.find("faults[0].probability = 1.5 is outside (0, 1] (packet loss rate; 1 = blackout)"),
      std::string::npos)
      << e;
  EXPECT_NE(e.find("(line 2)"), std::string::npos) << e;
  e = refusal("faults:\n  - {kind: dropout, target: link, start_s: 30, duration_s: 40}\n");
  EXPECT_NE(e.find("'dropout' does not apply to link (kinds: loss)"), std::string::npos) << e;
  e = refusal("faults:\n  - {kind: loss, target: dvl, start_s: 30, duration_s: 40}\n");
  EXPECT_NE(e.find("'loss' does not apply to dvl"), std::string::npos) << e;
  Fault f;
  f.kind = "loss";
  f.target = "link";
  f.start_s = 30;
  f.duration_s = 40;
  f.probability = 0.8;
  EXPECT_NO_THROW(f.validate(kNames, "f"));
  EXPECT_EQ(f.describe(), "loss link rate 0.8 at 30 s, for 40 s");
}

TEST(Faults, InjectorRefusesAtRunTimeAndStartsNowInThePast) {
  FaultInjector inj({}, kNames, 1);
  Fault f;
  f.kind = "stopped";
  f.target = "t7";
  EXPECT_THROW(inj.add(f, 5.0), FaultError);
  EXPECT_TRUE(inj.empty());
  f.target = "t7_vert_rear_starboard";
  f.start_s = 1.0;
  inj.add(f, 5.0);
  EXPECT_DOUBLE_EQ(inj.faults().back().start_s, 5.0);
  const auto marks = inj.marks(5.0);
  ASSERT_EQ(marks.size(), 1u);
  EXPECT_TRUE(marks[0].start);
  EXPECT_TRUE(inj.marks(6.0).empty());
}

TEST(Faults, ThrusterKindsInTheBank) {
  ThrusterBank b(hrov::ThrusterLayout::blueRovHeavy());
  std::vector<double> cmd(8, 2000.0);
  b.command(cmd);
  std::vector<ThrusterFaultState> s(8);
  s[0].stalled = true;
  s[1].thrust_gain = 0.5;
  s[2].reversed = true;
  b.setFaults(s);
  for (int i = 0; i < 200; ++i) b.step(0.01);
  EXPECT_NEAR(b.rpm()[0], 0.0, 1e-6);      // stopped: does not turn
  EXPECT_NEAR(b.rpm()[1], 2000.0, 1e-3);   // weakened: turns, gives less
  EXPECT_NEAR(b.rpm()[2], -2000.0, 1e-3);  // reversed: turns the wrong way
  ThrusterBank h(hrov::ThrusterLayout::blueRovHeavy());
  h.command(cmd);
  for (int i = 0; i < 200; ++i) h.step(0.01);
  EXPECT_LT(b.wrench().head<2>().norm(), h.wrench().head<2>().norm());
  EXPECT_THROW(b.setFaults(std::vector<ThrusterFaultState>(3)), std::invalid_argument);
}

TEST(Faults, SensorKinds) {
  const auto faults = parse(R"(
faults:
  - {kind: stuck, target: depth, start_s: 2, duration_s: 3}
  - {kind: bias, target: depth, start_s: 6, duration_s: 1, bias_m: 1.5}
  - {kind: drift, target: ahrs, start_s: 1, duration_s: 10, rate_deg_s: 1.0}
  - {kind: invalid, target: dvl, start_s: 1, duration_s: 1}
  - {kind: dropout, target: dvl, start_s: 3, duration_s: 1}
  - {kind: outliers, target: usbl, start_s: 10, duration_s: 10, magnitude_m: 25}
  - {kind: dropout, target: usbl, start_s: 30, duration_s: 10}
)");
  FaultInjector inj(faults, kNames, 3);
  double d = 5.0;
  inj.applyDepth(1.9, d);
  EXPECT_DOUBLE_EQ(d, 5.0);
  d = 6.0;
  inj.applyDepth(2.5, d);
  EXPECT_DOUBLE_EQ(d, 5.0);  // repeats the last value before it stuck
  d = 7.0;
  inj.applyDepth(5.5, d);
  EXPECT_DOUBLE_EQ(d, 7.0);
  d = 7.0;
  inj.applyDepth(6.5, d);
  EXPECT_DOUBLE_EQ(d, 8.5);
  AhrsMeasurement a{0, 0, 0.1, 0, 0, 0};
  inj.applyAhrs(6.0, a);
  EXPECT_NEAR(a.yaw, 0.1 + 5.0 * M_PI / 180.0, 1e-12);
  DvlMeasurement m{0.5, 0, 0, 10, true};
  inj.applyDvl(1.5, m);
  EXPECT_FALSE(m.valid);
  EXPECT_FALSE(inj.dvlDropped(2.5));
  EXPECT_TRUE(inj.dvlDropped(3.5));
  const Eigen::Vector3d ship(0, 0, 0);
  UsblMeasurement u{};
  u.position_ned = {30, 40, 10};
  std::vector<UsblMeasurement> out;
  u.stamp = 5.0;
  inj.applyUsbl({u}, ship, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR((out[0].position_ned - u.position_ned).norm(), 0.0, 1e-12);
  u.stamp = 12.0;
  inj.applyUsbl({u}, ship, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR((out[0].position_ned - u.position_ned).norm(), 25.0, 1e-9);
  EXPECT_NEAR(out[0].range, out[0].position_ned.norm(), 1e-9);
  u.stamp = 35.0;
  inj.applyUsbl({u}, ship, out);
  EXPECT_TRUE(out.empty());
}

TEST(Faults, SimulatorWithoutFaultsIsUnchanged) {
  // A run without faults draws the same noise and gives the same state as before faults existed:
  // two simulators, one with a fault that never starts within the run.
  SimConfig a;
  SimConfig b = a;
  Fault f;
  f.kind = "stopped";
  f.target = kNames[0];
  f.start_s = 1000.0;
  b.faults = {f};
  Simulator sa(a, World()), sb(b, World());
  const std::vector<double> cmd(8, 1500.0);
  for (int k = 0; k < 300; ++k) {
    sa.commandRpm(cmd, sa.time());
    sb.commandRpm(cmd, sb.time());
    sa.step();
    sb.step();
  }
  EXPECT_EQ(sa.state().vec(), sb.state().vec());
  EXPECT_EQ(sa.sensors().depth(sa.state()), sb.sensors().depth(sb.state()));
}
