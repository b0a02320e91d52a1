// Tests of the tether supervisor (tether_supervisor.h): one test per rule of the tether nodelet's
// connection and emergency policy, ROS-free. The cable is the shipped one (config/tether.yaml)
// without current, 40 m north of the ship at 10 m depth (as tether_coupling.test).
#include "hrov_tether/tether_supervisor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

using namespace hrov_tether;

namespace {

constexpr double kDt = 0.05;  // control tick

TetherConfig baseConfig() {
  TetherConfig c = loadTetherConfigFile(std::string(HROV_TETHER_CONFIG_DIR) + "/tether.yaml");
  c.cable.inflow_m_s = Eigen::Vector3d::Zero();  // fast start-up; the policy does not depend on it
  return c;
}

VehicleState initialPose() {
  VehicleState v;
  v.position_ned = Eigen::Vector3d(40.0, 0.0, 10.0);
  return v;
}

VehicleSample atRest() {
  VehicleSample s;
  s.position_ned = initialPose().position_ned;
  return s;
}

ModeInput mode(double stamp, OperationalMode m, uint32_t pending = 0) {
  ModeInput i;
  i.stamp = stamp;
  i.mode = m;
  i.pending_alert = pending;
  return i;
}

bool logHas(const TickResult& r, const std::string& what) {
  for (const LogLine& l : r.log)
    if (l.text.find(what) != std::string::npos) return true;
  return false;
}

// |Fx| of the cable at rest in this geometry, measured once.
double restFx() {
  static double fx = [] {
    TetherSupervisor s(baseConfig(), Eigen::Vector3d::Zero(), initialPose());
    s.initialize();
    return s.tick(0.0, atRest()).wrench_body[0];
  }();
  return fx;
}

// A supervisor whose threshold is half the resting |Fx|: the emergency fires at once in a tethered
// mode.
struct Fixture {
  explicit Fixture(bool low_threshold = false, const std::string& source = "measured") {
    TetherConfig c = baseConfig();
    if (low_threshold) c.emergency.threshold_N = 0.5 * std::abs(restFx());
    c.node.emergency_source = source;
    sup = std::make_unique<TetherSupervisor>(c, Eigen::Vector3d::Zero(), initialPose());
    sup->initialize();
  }
  TickResult tick() {
    const TickResult r = sup->tick(t, atRest());
    t += kDt;
    return r;
  }
  std::unique_ptr<TetherSupervisor> sup;
  double t = 0.0;
};

}  // namespace

TEST(TetherSupervisor, RestingCablePullsTheVehicleTowardsTheShip) {
  const double fx = restFx();
  EXPECT_LT(fx, -0.1);  // the ship is astern (yaw 0, ship 40 m south): the cable pulls back
  EXPECT_TRUE(std::isfinite(fx));
}

// checkStart(): the nodelet refuses a bad start geometry when it loads, before it solves the
// cable on another thread; the same error initialize() gives, and no solve.
TEST(TetherSupervisor, CheckStartRefusesAnOutOfReachStartWithoutSolving) {
  VehicleState far;
  far.position_ned = Eigen::Vector3d(120.0, 0.0, 10.0);  // the shipped cable reaches 110 m
  TetherSupervisor s(baseConfig(), Eigen::Vector3d::Zero(), far);
  try {
    s.checkStart();
    FAIL() << "an out-of-reach start was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("beyond the reach of the cable"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(s.initialize(), std::exception);
  TetherSupervisor ok(baseConfig(), Eigen::Vector3d::Zero(), initialPose());
  EXPECT_NO_THROW(ok.checkStart());
}

TEST(TetherSupervisor, InitialVehicleStateWrapsTheSimulatorYaw) {
  const VehicleState v = initialVehicleState(40.0, -3.0, 10.0, 270.0);
  EXPECT_EQ(v.position_ned, Eigen::Vector3d(40.0, -3.0, 10.0));
  EXPECT_NEAR(v.yaw_rad, -M_PI / 2.0, 1e-15);  // 270 deg = -90 deg
  EXPECT_NEAR(initialVehicleState(0, 0, 0, -190.0).yaw_rad, 170.0 * M_PI / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(initialVehicleState(0, 0, 0, 45.0).yaw_rad, M_PI / 4.0);
  EXPECT_EQ(v.velocity_ned, Eigen::Vector3d::Zero());
  EXPECT_EQ(v.yaw_rate_rad_s, 0.0);
}

TEST(TetherSupervisor, InitialSolveSummaryNamesTheGeometryAndTheResult) {
  TetherSupervisor s(baseConfig(), Eigen::Vector3d::Zero(), initialPose());
  const InitResult r = s.initialize();
  EXPECT_NE(r.summary.find("ship end [0.00 0.00 0.00] m"), std::string::npos) << r.summary;
  EXPECT_NE(r.summary.find("vehicle [40.00 0.00 10.00] m NED"), std::string::npos) << r.summary;
  EXPECT_GT(r.span_m, 40.0);
  EXPECT_LT(r.span_m, std::hypot(40.0, 10.0));  // the attachment point is aft of the origin
  EXPECT_NE(r.summary.find("(" + s.config().startup.method + ")"), std::string::npos) << r.summary;
  char force[64];
  std::snprintf(force, sizeof force, "span %.1f m", r.span_m);
  EXPECT_NE(r.summary.find(force), std::string::npos) << r.summary;
  std::snprintf(force, sizeof force, "|F| = %.3f N", r.force_ned.norm());
  EXPECT_NE(r.summary.find(force), std::string::npos) << r.summary;
}

TEST(TetherSupervisor, TetheredModeKeepsTheCableConnectedUntetheredDisconnects) {
  Fixture f;
  EXPECT_TRUE(f.sup->connected());  // the static solve connects the cable
  f.sup->onMode(mode(0.0, OperationalMode::kAuvTethered));
  TickResult r = f.tick();
  EXPECT_TRUE(r.connected);
  EXPECT_TRUE(r.connected_published.empty());  // no change
  EXPECT_NE(r.wrench_body[0], 0.0);
  EXPECT_GT(r.span_m, 40.0);
  f.sup->onMode(mode(0.02, OperationalMode::kRovUntethered));
  r = f.tick();  // t = 0.05 > 0.02
  EXPECT_FALSE(r.connected);
  ASSERT_EQ(r.connected_published.size(), 1u);
  EXPECT_FALSE(r.connected_published[0]);
  EXPECT_EQ(r.wrench_body, Vector6d::Zero());  // exactly zero force when disconnected
  EXPECT_EQ(r.force_ned, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.span_m, 0.0);
  EXPECT_EQ(r.detector_state, "armed");
  EXPECT_TRUE(logHas(r, "cable disconnected (operational mode)"));
}

TEST(TetherSupervisor, FirstUntetheredModeDisconnectsAtTheFirstTick) {
  Fixture f;
  f.sup->onMode(
      mode(5.0, OperationalMode::kAuvUntethered));  // stamped after the tick: applied anyway
  const TickResult r = f.tick();
  EXPECT_FALSE(r.connected);
  EXPECT_EQ(r.wrench_body, Vector6d::Zero());
}

TEST(TetherSupervisor, AModeTakesEffectAtTheFirstTickAfterItsStamp) {
  Fixture f;
  f.sup->onMode(mode(0.0, OperationalMode::kAuvTethered));
  f.tick();                                                    // t = 0
  f.sup->onMode(mode(0.05, OperationalMode::kAuvUntethered));  // stamped at the next tick itself
  EXPECT_TRUE(f.tick().connected);                             // t = 0.05: not yet (s < t required)
  EXPECT_FALSE(f.tick().connected);                            // t = 0.10
}

TEST(TetherSupervisor, TetheredToTetheredKeepsTheConnection) {
  Fixture f;
  f.sup->onMode(mode(0.0, OperationalMode::kAuvTethered));
  f.tick();
  f.sup->onMode(mode(0.01, OperationalMode::kRovTethered));
  const TickResult r = f.tick();
  EXPECT_TRUE(r.connected);
  EXPECT_TRUE(r.connected_published.empty());
}

TEST(TetherSupervisor, ReconnectionResolvesTheStaticsAndRearmsTheDetector) {
  Fixture f(true);
  f.sup->onMode(mode(0.0, OperationalMode::kAuvTethered));
  ASSERT_TRUE(f.tick().alert);
  f.sup->onMode(mode(0.01, OperationalMode::kAuvUntethered));
  TickResult r = f.tick();
  EXPECT_FALSE(r.connected);
  EXPECT_EQ(r.detector_state, "inactive");  // disconnecting answers the alert with disconnect
  f.sup->onMode(mode(0.06, OperationalMode::kAuvTethered));
  r = f.tick();
  EXPECT_TRUE(r.connected);
  ASSERT_EQ(r.connected_published.size(), 1u);
  EXPECT_TRUE(r.connected_published[0]);
  EXPECT_TRUE(logHas(r, "cable connected (operational mode)"));
  EXPECT_NEAR(r.wrench_body[0], restFx(),
              1e-3 * std::abs(restFx()));  // same geometry, same statics
  EXPECT_TRUE(r.alert);                    // re-armed: fires again in the same tick
}

TEST(TetherSupervisor, EmergencyFiresOnlyConnectedInATetheredMode) {
  {
    Fixture f(true);  // no mode yet: nothing is tested
    const TickResult r = f.tick();
    EXPECT_FALSE(r.alert);
    EXPECT_EQ(r.detector_state, "armed");
  }
  {
    Fixture f(true);
    f.sup->onMode(mode(0.0, OperationalMode::kRovUntethered));
    EXPECT_FALSE(f.tick().alert);
  }
  Fixture f(true);
  f.sup->onMode(mode(0.0, OperationalMode::kAuvTethered));
  const TickResult r = f.tick();
  ASSERT_TRUE(r.alert);
  EXPECT_DOUBLE_EQ(r.alert->fx_body_N, r.wrench_body[0]);
  EXPECT_NE(r.alert->text.find("tether force Fx = "), std::string::npos);
  EXPECT_EQ(r.detector_state, "alerting");
  EXPECT_FALSE(f.tick().alert);  // one alert, not one per tick
}

TEST(TetherSupervisor, EchoBindsTheAlertAndAModeWithoutPendingAlertDismissesIt) {
  Fixture f(true);
  f.sup->onMode(mode(0.0, OperationalMode::kAuvTethered));
  ASSERT_TRUE(f.tick().alert);  // t = 0
  f.sup->onAlertEcho(0.01, 7);
  f.sup->onMode(mode(0.01, OperationalMode::kAuvTethered, 7));  // pending: no answer yet
  TickResult r = f.tick();                                      // t = 0.05
  EXPECT_EQ(f.sup->alertId(), 7u);
  EXPECT_EQ(r.detector_state, "alerting");
  EXPECT_TRUE(logHas(r, "raised by the mode machine as alert 7"));
  f.sup->onMode(mode(0.06, OperationalMode::kAuvTethered, 0));  // the operator answered "continue"
  r = f.tick();                                                 // t = 0.10
  EXPECT_TRUE(logHas(r, "alert 7 answered (dismiss)"));
  EXPECT_EQ(r.detector_state, "rearming");
  EXPECT_TRUE(r.connected);
  EXPECT_EQ(f.sup->alertId(), 0u);
}

TEST(TetherSupervisor, AutonomousToRovAnswersSwitchToRov) {
  Fixture f(true);
  f.sup->onMode(mode(0.0, OperationalMode::kAuvTethered));
  ASSERT_TRUE(f.tick().alert);
  f.sup->onAlertEcho(0.01, 3);
  f.sup->onMode(mode(0.02, OperationalMode::kRovTethered, 0));
  const TickResult r = f.tick();
  EXPECT_TRUE(logHas(r, "alert 3 answered (switch_to_rov)"));
  EXPECT_EQ(r.detector_state, "rearming");
  EXPECT_TRUE(r.connected);
}

TEST(TetherSupervisor, UntetheredAnswerDisconnects) {
  Fixture f(true);
  f.sup->onMode(mode(0.0, OperationalMode::kAuvTethered));
  ASSERT_TRUE(f.tick().alert);
  f.sup->onAlertEcho(0.01, 4);
  f.sup->onMode(mode(0.02, OperationalMode::kAuvUntethered, 0));
  const TickResult r = f.tick();
  // The disconnection itself answers the alert (disconnect) before the answer rule is reached.
  EXPECT_TRUE(logHas(r, "cable disconnected (operational mode)"));
  EXPECT_FALSE(r.connected);
  EXPECT_EQ(r.detector_state, "inactive");
  EXPECT_EQ(r.wrench_body, Vector6d::Zero());
}

TEST(TetherSupervisor, AnEchoWhileNotAlertingIsIgnored) {
  Fixture f;  // normal threshold: no alert
  f.sup->onMode(mode(0.0, OperationalMode::kAuvTethered));
  f.tick();
  f.sup->onAlertEcho(0.01, 9);
  f.sup->onAlertEcho(0.01, 0);  // id 0 is no alert
  f.tick();
  EXPECT_EQ(f.sup->alertId(), 0u);
}

TEST(TetherSupervisor, WithoutAnEchoTheAlertTimesOutAsDismissed) {
  Fixture f(true);
  f.sup->onMode(mode(0.0, OperationalMode::kAuvTethered));
  ASSERT_TRUE(f.tick().alert);  // t = 0
  const double timeout = f.sup->config().node.alert_timeout_s;
  TickResult r;
  while (f.t <= timeout + 1e-9) {
    r = f.tick();
    ASSERT_EQ(r.detector_state, "alerting") << "t = " << f.t - kDt;
  }
  r = f.tick();  // first tick with t - alert time > timeout
  EXPECT_EQ(r.detector_state, "rearming");
  EXPECT_TRUE(logHas(r, "did not raise the tether alert"));
}

TEST(TetherSupervisor, EstimatedSourceUsesTheNewestEstimateStampedBeforeTheTick) {
  Fixture f(false, "estimated");
  const double threshold = f.sup->config().emergency.threshold_N;
  f.sup->onMode(mode(0.0, OperationalMode::kAuvTethered));
  EXPECT_FALSE(f.tick().alert);  // t = 0: no estimate yet, nothing to test
  EXPECT_FALSE(f.sup->onEstimate(0.0, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(f.sup->onEstimate(0.0, -0.5 * threshold));
  EXPECT_TRUE(
      f.sup->onEstimate(0.05, -2.0 * threshold));  // the estimate of tick 0.05: used at 0.10
  EXPECT_FALSE(f.tick().alert);                    // t = 0.05 sees the one of t = 0
  const TickResult r = f.tick();                   // t = 0.10
  ASSERT_TRUE(r.alert);
  EXPECT_DOUBLE_EQ(r.alert->fx_body_N, -2.0 * threshold);
  EXPECT_NE(r.alert->text.find("estimated tether force"), std::string::npos);
}

TEST(TetherSupervisor, BenchRequestAppliesAtTheNextTickAfterTheModes) {
  Fixture f;
  f.sup->onMode(mode(0.0, OperationalMode::kAuvTethered));
  f.tick();
  f.sup->requestConnected(false);
  TickResult r = f.tick();
  EXPECT_FALSE(r.connected);
  EXPECT_TRUE(logHas(r, "cable disconnected (service)"));
  f.sup->requestConnected(true);
  r = f.tick();
  EXPECT_TRUE(r.connected);
  EXPECT_TRUE(logHas(r, "cable connected (service)"));
  // The same tick's mode comes first: untethered then the bench connects it again.
  f.sup->onMode(mode(f.t - 0.01, OperationalMode::kAuvUntethered));
  f.sup->requestConnected(true);
  r = f.tick();
  EXPECT_TRUE(r.connected);
  ASSERT_EQ(r.connected_published.size(), 2u);
  EXPECT_FALSE(r.connected_published[0]);
  EXPECT_TRUE(r.connected_published[1]);
}

TEST(TetherSupervisor, ANewShipPositionResolvesTheStatics) {
  Fixture f;
  EXPECT_FALSE(f.sup->setShip(0.005, 0.0));  // within 1 cm: the same ship
  f.tick();
  EXPECT_TRUE(f.sup->setShip(10.0, 0.0));
  const TickResult r = f.tick();
  EXPECT_TRUE(logHas(r, "re-solving the static equilibrium"));
  // Attachment 0.228 m behind the vehicle (40 m north, 10 m deep); ship 10 m north at the surface.
  EXPECT_NEAR(r.span_m, std::hypot(40.0 - 0.228 - 10.0, 10.0), 1e-6);
}

TEST(TetherSupervisor, AFirstStateAwayFromTheInitialPoseResolvesTheStatics) {
  Fixture f;
  VehicleSample s = atRest();
  s.position_ned.x() += 1.0;
  EXPECT_TRUE(logHas(f.sup->tick(0.0, s), "re-solving the static equilibrium"));
  Fixture g;
  EXPECT_FALSE(logHas(g.sup->tick(0.0, atRest()), "re-solving"));
}

TEST(TetherSupervisor, ANonFiniteVehicleStateIsIgnored) {
  Fixture f;
  f.tick();
  VehicleSample s = atRest();
  s.velocity_body.x() = std::numeric_limits<double>::quiet_NaN();
  const TickResult r = f.sup->tick(f.t, s);
  EXPECT_TRUE(r.ignored);
  EXPECT_TRUE(f.sup->connected());
  EXPECT_FALSE(f.sup->tick(f.t, atRest()).ignored);
}

TEST(TetherSupervisor, AnUnreachableVehicleDisconnectsFailSafe) {
  Fixture f;
  f.sup->onMode(mode(0.0, OperationalMode::kAuvTethered));
  f.tick();
  // Beyond the cable's reach (length * (1 + breaking strain) = 110 m): the step throws.
  VehicleSample far = atRest();
  far.position_ned = Eigen::Vector3d(200.0, 0.0, 10.0);
  const TickResult r = f.sup->tick(f.t, far);
  EXPECT_FALSE(r.ignored);
  EXPECT_FALSE(r.connected);
  EXPECT_EQ(r.wrench_body, Vector6d::Zero());
  ASSERT_FALSE(r.connected_published.empty());
  EXPECT_FALSE(r.connected_published.back());
  bool error = false;
  for (const LogLine& l : r.log) error = error || l.level == LogLine::kError;
  EXPECT_TRUE(error);
}

TEST(TetherSupervisor, TheShapeIsDueEveryShapePeriod) {
  Fixture f;
  const double period = f.sup->config().node.shape_period_s;
  int due = 0;
  double lowest = 0.0;
  const int ticks = static_cast<int>(std::lround(2.0 * period / kDt));
  for (int i = 0; i < ticks; ++i) {
    const TickResult r = f.tick();
    if (r.shape_due) {
      ++due;
      EXPECT_EQ(
          r.shape.size(),
          static_cast<size_t>(
              f.sup->config().cable.elements * f.sup->config().node.shape_points_per_element + 1));
      lowest = r.lowest_depth_m;
    } else {
      EXPECT_TRUE(r.shape.empty());
      EXPECT_EQ(r.lowest_depth_m, lowest);  // held from the last shape
    }
  }
  EXPECT_EQ(due, 2);
  EXPECT_GT(lowest, 10.0);  // a slack cable sags below the vehicle
}

TEST(TetherSupervisor, ModeHelpers) {
  EXPECT_TRUE(tetheredMode(OperationalMode::kAuvTethered));
  EXPECT_TRUE(tetheredMode(OperationalMode::kRovTethered));
  EXPECT_FALSE(tetheredMode(OperationalMode::kAuvUntethered));
  EXPECT_FALSE(tetheredMode(OperationalMode::kRovUntethered));
  EXPECT_TRUE(autonomousMode(OperationalMode::kAuvUntethered));
  EXPECT_FALSE(autonomousMode(OperationalMode::kRovTethered));
}

TEST(TetherSupervisor, ABadNodeSettingIsRefused) {
  TetherConfig c = baseConfig();
  c.node.emergency_source = "load_cell";
  EXPECT_THROW(TetherSupervisor(c, Eigen::Vector3d::Zero(), initialPose()), ConfigError);
}
