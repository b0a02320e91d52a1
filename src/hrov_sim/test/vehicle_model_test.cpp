#include <gtest/gtest.h>

#include <cmath>

#include "hrov_sim/simulator.h"
#include "hrov_sim/vehicle_model.h"

using namespace hrov_sim;

namespace {
// Root of tau = d(x) x with d(x) = a + b|x| (x >= 0): b x^2 + a x - tau = 0.
double steady(double tau, double a, double b) {
  return (-a + std::sqrt(a * a + 4 * b * tau)) / (2 * b);
}
}  // namespace

TEST(VehicleModel, SteadySurgeSpeedIsRootOfDamping) {
  VehicleParams p;
  VehicleModel m(p);
  for (double tau : {2.0, 5.0, 10.0}) {
    VehicleState s;
    VehicleInput in;
    in.tau[0] = tau;
    for (int i = 0; i < 6000; ++i) s = m.step(s, in, 0.01);  // 60 s
    const double expected = steady(tau, -p.x_u, -p.x_uu);
    EXPECT_NEAR(s.u, expected, 1e-6) << "tau_u = " << tau;
    EXPECT_NEAR(s.v, 0.0, 1e-12);
    EXPECT_NEAR(s.r, 0.0, 1e-12);
  }
}

TEST(VehicleModel, YawRateStepResponse) {
  VehicleParams p;
  VehicleModel m(p);
  const double tau = 0.3;
  const double r_ss = steady(tau, -p.n_r, -p.n_rr);
  VehicleState s;
  VehicleInput in;
  in.tau[5] = tau;
  // Monotone rise without overshoot, 63 % of the final value after about one local time
  // constant m_r / d_r(r_ss), settled after 20 s.
  double prev = 0.0, t63 = -1.0;
  for (int i = 1; i <= 2000; ++i) {
    s = m.step(s, in, 0.01);
    EXPECT_GE(s.r, prev - 1e-12);
    prev = s.r;
    if (t63 < 0 && s.r >= 0.632 * r_ss) t63 = i * 0.01;
  }
  EXPECT_NEAR(s.r, r_ss, 1e-4);
  const double tc_lin = p.mr() / (-p.n_r);                     // linearised at r = 0 (slowest)
  const double tc_ss = p.mr() / (-p.n_r - 2 * p.n_rr * r_ss);  // linearised at r_ss (fastest)
  EXPECT_GT(t63, tc_ss * 0.9);
  EXPECT_LT(t63, tc_lin * 1.1);
}

TEST(VehicleModel, LinearModelHasNoQuadraticDamping) {
  VehicleParams p;
  p.linear = true;
  VehicleModel m(p);
  VehicleState s;
  VehicleInput in;
  in.tau[0] = 1.0;
  for (int i = 0; i < 40000; ++i) s = m.step(s, in, 0.01);
  EXPECT_NEAR(s.u, 1.0 / -p.x_u, 1e-3);  // eq. (2.20): u_ss = tau / d_u
}

TEST(VehicleModel, HeaveSettlesAgainstNetWeight) {
  VehicleParams p;
  VehicleModel m(p);
  VehicleState s;
  s.z = 10;
  VehicleInput in;
  in.tau[2] = 3.0;  // push down
  for (int i = 0; i < 6000; ++i) s = m.step(s, in, 0.01);
  EXPECT_NEAR(s.w, steady(3.0 - p.net_weight_n, -p.z_w, -p.z_ww), 1e-6);
}

TEST(VehicleModel, CurrentDriftsUnactuatedVehicle) {
  VehicleParams p;
  VehicleModel m(p);
  VehicleState s;
  VehicleInput in;
  in.current_ned = {0.2, 0.0, 0.0};
  for (int i = 0; i < 12000; ++i) s = m.step(s, in, 0.01);
  EXPECT_NEAR(s.u, 0.2, 1e-3);  // the vehicle ends up moving with the water
}

TEST(VehicleModel, RejectsBadParameters) {
  VehicleParams p;
  p.m = -1;
  EXPECT_THROW(VehicleModel{p}, std::invalid_argument);
  p = VehicleParams();
  p.n_rdot = 1.0;  // as printed in Table 2.2: negative yaw inertia
  EXPECT_THROW(VehicleModel{p}, std::invalid_argument);
  p = VehicleParams();
  p.x_uu = std::nan("");
  EXPECT_THROW(VehicleModel{p}, std::invalid_argument);
}

TEST(Simulator, StaleCommandStopsThrusters) {
  SimConfig c;
  World w;
  Simulator sim(c, w);
  sim.commandRpm(std::vector<double>(8, 2000.0), 0.0);
  for (int i = 0; i < 20; ++i) sim.step();
  EXPECT_GT(sim.thrusters().rpm()[0], 1000.0);
  for (int i = 0; i < 200; ++i) sim.step();  // 2.2 s after the command
  EXPECT_TRUE(sim.commandStale());
  EXPECT_NEAR(sim.thrusters().rpm()[0], 0.0, 1.0);
}

TEST(Simulator, SameSeedSameSensors) {
  SimConfig c;
  c.current.gm_sigma = 0.05;
  World w;
  Simulator a(c, w), b(c, w);
  for (int i = 0; i < 300; ++i) {
    a.step();
    b.step();
    EXPECT_EQ(a.sensors().depth(a.state()), b.sensors().depth(b.state()));
  }
  EXPECT_EQ(a.current().x(), b.current().x());
  c.seed = 2;
  Simulator d(c, w);
  for (int i = 0; i < 300; ++i) d.step();
  EXPECT_NE(a.current().x(), d.current().x());
}

TEST(Sensors, UsblLatencyAndPeriod) {
  SensorNoise n;
  SensorSuite s(n, 3);
  VehicleState v;
  v.x = 150;
  v.z = 20;
  int fixes = 0;
  double first_available = -1;
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * 0.01;
    for (const auto& f : s.usbl(t, v, Eigen::Vector3d::Zero())) {
      if (first_available < 0) first_available = t;
      EXPECT_NEAR(f.position_ned.x(), 150, 3.0);
      EXPECT_NEAR(f.range, std::hypot(150.0, 20.0), 2.0);
      ++fixes;
    }
  }
  EXPECT_NEAR(first_available, n.usbl_processing_latency_s + 2 * std::hypot(150.0, 20.0) / 1500.0,
              0.011);
  EXPECT_GE(fixes, 9);
  EXPECT_LE(fixes, 10);
}
