#include "hrov_tether/emergency_detector.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace hrov_tether;

TEST(Emergency, FiresAtFirstSampleAbove50N) {
  TensionEmergencyDetector d;
  EXPECT_FALSE(d.update(0.0, 10.0));
  EXPECT_FALSE(d.update(0.1, 49.99));
  EXPECT_FALSE(d.update(0.2, 50.0));  // "exceeds": 50 N itself does not fire
  EXPECT_FALSE(d.update(0.3, -50.0));
  const auto ev = d.update(0.4, 50.01);
  ASSERT_TRUE(ev.has_value());
  EXPECT_DOUBLE_EQ(ev->time_s, 0.4);
  EXPECT_DOUBLE_EQ(ev->fx_body_N, 50.01);
  EXPECT_EQ(d.state(), DetectorState::kAlerting);
  EXPECT_FALSE(d.update(0.5, 80.0));  // pending: no second event
}

TEST(Emergency, NegativeForceAlsoCounts) {
  TensionEmergencyDetector d;
  EXPECT_TRUE(d.update(0.0, -60.0).has_value());
}

TEST(Emergency, DismissDoesNotRefireEverySampleAndRearmsWithHysteresis) {
  EmergencyConfig c;  // 50 N, re-arm below 40 N held 5 s
  TensionEmergencyDetector d(c);
  ASSERT_TRUE(d.update(0.0, 55.0));
  d.acknowledge(OperatorResponse::kDismiss, 0.0);
  EXPECT_EQ(d.state(), DetectorState::kRearming);
  int events = 0;
  double t = 0.0;
  for (; t < 30.0; t += 0.02) events += d.update(t, 60.0).has_value();  // still pulling
  EXPECT_EQ(events, 0);
  // Drops to 45 N (below 50, above the 40 N re-arm level): still not re-armed.
  for (double u = 0; u < 10.0; u += 0.02) d.update(t += 0.02, 45.0);
  EXPECT_EQ(d.state(), DetectorState::kRearming);
  // Below 40 N for 4 s, then a spike: the hold restarts.
  for (double u = 0; u < 4.0; u += 0.02) d.update(t += 0.02, 30.0);
  EXPECT_FALSE(d.update(t += 0.02, 60.0));
  EXPECT_EQ(d.state(), DetectorState::kRearming);
  const double start = t + 0.02;
  while (d.state() != DetectorState::kArmed && t < start + 20.0) d.update(t += 0.02, 30.0);
  EXPECT_EQ(d.state(), DetectorState::kArmed);
  EXPECT_NEAR(t - start, 5.0, 0.03);
  // A new pull fires again.
  EXPECT_TRUE(d.update(t += 0.02, 51.0).has_value());
}

TEST(Emergency, SwitchToRovRearmsLikeDismissAndDisconnectDeactivates) {
  TensionEmergencyDetector d;
  ASSERT_TRUE(d.update(0.0, 70.0));
  d.acknowledge(OperatorResponse::kSwitchToRov, 0.0);
  EXPECT_EQ(d.state(), DetectorState::kRearming);
  EXPECT_FALSE(d.update(1.0, 70.0));
  d.reset();
  ASSERT_TRUE(d.update(2.0, 70.0));
  d.acknowledge(OperatorResponse::kDisconnect, 2.0);
  EXPECT_EQ(d.state(), DetectorState::kInactive);
  EXPECT_FALSE(d.update(3.0, 500.0));
  EXPECT_THROW(d.acknowledge(OperatorResponse::kDismiss, 3.0), std::logic_error);
}

TEST(Emergency, BadInput) {
  EmergencyConfig c;
  c.threshold_N = -1;
  EXPECT_THROW(TensionEmergencyDetector{c}, std::invalid_argument);
  TensionEmergencyDetector d;
  EXPECT_THROW(d.update(0.0, std::nan("")), std::invalid_argument);
  d.update(1.0, 0.0);
  EXPECT_THROW(d.update(0.5, 0.0), std::invalid_argument);
}
