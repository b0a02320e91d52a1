// Thruster faults (issue 19): the RPM-telemetry monitor finds a stopped or reversed thruster
// within its hold time and never a healthy one; the allocation over the remaining 7 still gives
// surge, sway and yaw with the failed thruster at 0 RPM; the reduced envelope.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hrov_control/allocation.h"
#include "hrov_control/thruster_monitor.h"

using namespace hrov_control;

namespace {
// The simulator's RPM dynamics: first order, 0.1 s, stepped at 100 Hz, reported at 20 Hz.
struct Esc {
  std::vector<double> rpm = std::vector<double>(8, 0.0);
  void run(const std::vector<double>& cmd, int stalled, bool reversed) {
    for (int k = 0; k < 5; ++k)
      for (size_t i = 0; i < 8; ++i) {
        const double target = static_cast<int>(i) == stalled ? (reversed ? -cmd[i] : 0.0) : cmd[i];
        rpm[i] = target + (rpm[i] - target) * std::exp(-0.01 / 0.1);
      }
  }
};

double firstFailure(int bad, bool reversed, double fault_at, double duration,
                    std::vector<size_t>* which) {
  ThrusterMonitor mon(8, ThrusterMonitorParams());
  Esc esc;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2500, 2500);
  std::vector<double> cmd(8, 0.0);
  for (int k = 0; k * 0.05 < duration; ++k) {
    const double t = k * 0.05;
    if (k % 10 == 0)
      for (double& c : cmd) c = u(rng);  // a command that changes every 0.5 s, hard for the model
    const auto f = mon.feedback(t, esc.rpm);
    if (!f.empty()) {
      *which = f;
      return t;
    }
    mon.command(cmd);
    esc.run(cmd, t >= fault_at ? bad : -1, reversed);
  }
  return -1;
}
}  // namespace

TEST(ThrusterMonitor, HealthyNeverFails) {
  std::vector<size_t> w;
  EXPECT_LT(firstFailure(-1, false, 0, 3600.0, &w), 0);  // one hour of random commands
}

TEST(ThrusterMonitor, StoppedAndReversedFoundWithinHold) {
  std::vector<size_t> w;
  const double t = firstFailure(2, false, 30.0, 60.0, &w);
  ASSERT_GT(t, 0);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], 2u);
  EXPECT_LE(t - 30.0, 1.5);  // 0.5 s hold, plus a command large enough to show it
  const double tr = firstFailure(5, true, 30.0, 60.0, &w);
  ASSERT_GT(tr, 0);
  EXPECT_EQ(w[0], 5u);
  EXPECT_LE(tr - 30.0, 1.5);
}

TEST(Allocation, ReallocatesWithoutAFailedHorizontalThruster) {
  ThrustAllocator a(hrov::ThrusterLayout::blueRovHeavy());
  std::vector<bool> failed(8, false);
  failed[2] = true;  // t3_rear_starboard
  a.setFailed(failed);
  Eigen::Matrix<double, 6, 1> tau;
  tau << 10, -5, 8, 0, 0, 1.5;
  const Allocation al = a.allocate(tau);
  EXPECT_DOUBLE_EQ(al.rpm[2], 0.0);
  EXPECT_LT((a.wrenchOf(al.force) - tau).norm(), 1e-6);  // surge, sway, heave, yaw all still given
  EXPECT_THROW(a.setFailed(std::vector<bool>(3, false)), std::invalid_argument);
}

TEST(Allocation, EnvelopeShrinksButKeepsSurgeSwayYaw) {
  ThrustAllocator a(hrov::ThrusterLayout::blueRovHeavy());
  const Eigen::Matrix<double, 6, 2> h = a.axisEnvelope();
  // Healthy: 4 horizontal thrusters at 45 deg; the reverse thrust limits the pure surge.
  for (int k = 0; k < 6; ++k) {
    EXPECT_GT(h(k, 0), 0.0) << k;
    EXPECT_LT(h(k, 1), 0.0) << k;
  }
  std::vector<bool> failed(8, false);
  failed[0] = true;
  a.setFailed(failed);
  const Eigen::Matrix<double, 6, 2> r = a.axisEnvelope();
  for (int k : {0, 1, 5}) {
    EXPECT_GT(r(k, 0), 0.0) << k;
    EXPECT_LT(r(k, 1), 0.0) << k;
    EXPECT_LT(r(k, 0), h(k, 0)) << k;  // less than healthy
  }
  EXPECT_NEAR(r(2, 0), h(2, 0), 1e-9);  // heave is the vertical thrusters' alone
}
