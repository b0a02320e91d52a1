#include <gtest/gtest.h>

#include <cmath>

#include "hrov_control/inner_loops.h"
#include "hrov_control/pid.h"

using namespace hrov_control;

TEST(Pid, OutputLimits) {
  Pid pid({10, 0, 0, -5, 5});
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0, 0.1), 5.0);
  EXPECT_DOUBLE_EQ(pid.update(-1.0, 0, 0.1), -5.0);
  EXPECT_DOUBLE_EQ(pid.update(0.2, 0, 0.1), 2.0);
}

// A saturated plant (integrator with limited input): with anti-windup the integral stays
// bounded during a long saturation and the output leaves saturation as soon as the error
// changes sign; the naive integrator would keep pushing.
TEST(Pid, AntiWindupRecoversImmediately) {
  PidGains g{1.0, 1.0, 0.0, -1.0, 1.0};
  Pid pid(g);
  for (int i = 0; i < 1000; ++i) pid.update(10.0, 0, 0.01);  // 10 s saturated
  EXPECT_LE(pid.integral(), 1.0 + 1e-9);
  // Error flips: output must go negative within a few steps.
  double out = pid.update(-0.5, 0, 0.01);
  EXPECT_LT(out, 0.6);
  int steps = 1;
  while (out > 0 && steps < 1000) {
    out = pid.update(-0.5, 0, 0.01);
    ++steps;
  }
  EXPECT_LT(steps, 110);  // about (integral - 0.5) / ki / dt
  // The naive integrator would hold 10 * 10 s = 100 of integral and need ~200 s.
}

TEST(Pid, NonFiniteInputGivesZero) {
  Pid pid({1, 1, 1, -1, 1});
  EXPECT_EQ(pid.update(std::nan(""), 0, 0.1), 0.0);
  EXPECT_EQ(pid.update(1, 0, 0.0), 0.0);
}

TEST(InnerLoops, StaleReferenceDisablesLoop) {
  InnerLoopParams p;
  InnerLoops loops(p);
  InnerRefs refs;
  refs.surge = {0.5, true, 10.0};
  Measured m;
  auto tau = loops.update(refs, m, 10.5, 0.05);
  EXPECT_GT(tau[0], 0.0);
  EXPECT_TRUE(loops.active().surge);
  tau = loops.update(refs, m, 11.2, 0.05);  // 1.2 s old
  EXPECT_DOUBLE_EQ(tau[0], 0.0);
  EXPECT_FALSE(loops.active().surge);
  refs.surge = {std::nan(""), true, 11.2};
  tau = loops.update(refs, m, 11.2, 0.05);
  EXPECT_DOUBLE_EQ(tau[0], 0.0);
}

TEST(InnerLoops, DepthOverridesHeaveAndRateOverridesYaw) {
  InnerLoops loops{InnerLoopParams()};
  InnerRefs refs;
  refs.depth = {10.0, true, 0.0};
  refs.heave = {-0.3, true, 0.0};
  refs.yaw = {1.0, true, 0.0};
  refs.yaw_rate = {0.0, true, 0.0};
  Measured m;
  m.depth = 5;
  auto tau = loops.update(refs, m, 0.0, 0.05);
  EXPECT_TRUE(loops.active().depth);
  EXPECT_FALSE(loops.active().heave);
  EXPECT_GT(tau[2], 0.0);  // deeper = push down (+z)
  EXPECT_TRUE(loops.active().yaw_rate);
  EXPECT_FALSE(loops.active().yaw);
  EXPECT_NEAR(tau[5], 0.0, 1e-12);
}

TEST(InnerLoops, SourceChangeClearsSpeedButNotDepthIntegrators) {
  InnerLoops loops{InnerLoopParams()};
  InnerRefs refs;
  refs.surge = {0.5, true, 0.0};
  refs.depth = {10.0, true, 0.0};
  Measured m;
  m.depth = 9.9;  // inside the integral band
  for (int i = 1; i <= 200; ++i) loops.update(refs, m, i * 0.005, 0.005);
  const auto before = loops.update(refs, m, 1.0, 0.005);
  loops.resetSpeedIntegrators();
  const auto after = loops.update(refs, m, 1.0, 0.005);
  EXPECT_LT(after[0], before[0] - 0.5);    // the surge integral is gone
  EXPECT_NEAR(after[2], before[2], 0.05);  // the depth integral is kept
}
