#include "hrov_avoidance/yaw_rate_laws.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace hrov_avoidance;

namespace {
constexpr double kDeg = M_PI / 180.0;
const std::vector<double> kTable{-4, -3, -2, -1, 0, 1, 2, 3, 4};
}  // namespace

TEST(YawRateLaws, SectionTableEq615) {
  for (int s = 1; s <= 9; ++s) EXPECT_DOUBLE_EQ(sectionYawRateDegS(s, kTable), s - 5.0);
  EXPECT_THROW(sectionYawRateDegS(0, kTable), std::invalid_argument);
  EXPECT_THROW(sectionYawRateDegS(10, kTable), std::invalid_argument);
}

TEST(YawRateLaws, UnboundedEq617Eq620) {
  EXPECT_DOUBLE_EQ(unboundedYawRateDegS(-0.1, 3), -3);
  EXPECT_DOUBLE_EQ(unboundedYawRateDegS(0.0, 3), -3);  // psi_target <= 0 -> negative
  EXPECT_DOUBLE_EQ(unboundedYawRateDegS(0.1, 3), 3);
  EXPECT_DOUBLE_EQ(unboundedYawRateDegS(-2.0, 6), -6);
  EXPECT_DOUBLE_EQ(unboundedYawRateDegS(2.0, 6), 6);
  EXPECT_THROW(unboundedYawRateDegS(NAN, 6), std::invalid_argument);
}

TEST(YawRateLaws, PotentialFieldEq618Saturation) {
  EXPECT_DOUBLE_EQ(potentialFieldDegS(20.0, 120, 20), 6.0);  // 120 / 20
  EXPECT_DOUBLE_EQ(potentialFieldDegS(12.0, 120, 20), 10.0);
  EXPECT_DOUBLE_EQ(potentialFieldDegS(6.0, 120, 20), 20.0);  // at the saturation edge
  EXPECT_DOUBLE_EQ(potentialFieldDegS(5.0, 120, 20), 20.0);  // 24 saturated to 20
  EXPECT_DOUBLE_EQ(potentialFieldDegS(0.5, 120, 20), 20.0);
  EXPECT_DOUBLE_EQ(potentialFieldDegS(0.0, 120, 20), 20.0);
  EXPECT_THROW(potentialFieldDegS(-1.0, 120, 20), std::invalid_argument);
  EXPECT_THROW(potentialFieldDegS(NAN, 120, 20), std::invalid_argument);
  EXPECT_THROW(potentialFieldDegS(5.0, 120, -1), std::invalid_argument);
}

TEST(YawRateLaws, ReactiveSignEq619) {
  // Obstacle on the left (bearing < 0): turn right (+phi). On the right: turn left (-phi).
  EXPECT_DOUBLE_EQ(reactiveYawRateDegS(-10 * kDeg, 15.0, 120, 20), 8.0);
  EXPECT_DOUBLE_EQ(reactiveYawRateDegS(10 * kDeg, 15.0, 120, 20), -8.0);
  EXPECT_DOUBLE_EQ(reactiveYawRateDegS(0.0, 15.0, 120, 20), -8.0);  // centre line -> "right" (6.6)
  EXPECT_DOUBLE_EQ(reactiveYawRateDegS(-1 * kDeg, 3.0, 120, 20), 20.0);
  EXPECT_DOUBLE_EQ(reactiveYawRateDegS(1 * kDeg, 3.0, 120, 20), -20.0);
  EXPECT_THROW(reactiveYawRateDegS(NAN, 3.0, 120, 20), std::invalid_argument);
}

TEST(YawRateLaws, GradualEq621) {
  // Hold while dt <= d, then +-1 deg/s toward the target.
  EXPECT_DOUBLE_EQ(gradualYawRateDegS(0.0, 12.0, 0.5, 1), 0.0);
  EXPECT_DOUBLE_EQ(gradualYawRateDegS(12.0, 12.0, 0.5, 1), 0.0);
  EXPECT_DOUBLE_EQ(gradualYawRateDegS(12.01, 12.0, 0.5, 1), 1.0);
  EXPECT_DOUBLE_EQ(gradualYawRateDegS(12.01, 12.0, -0.5, 1), -1.0);
  EXPECT_DOUBLE_EQ(gradualYawRateDegS(20.0, 12.0, 0.0, 1), 0.0);
  // After a BK avoidance: no hold, 2 deg/s.
  EXPECT_DOUBLE_EQ(gradualYawRateDegS(0.0, -1.0, -0.3, 2), -2.0);
  EXPECT_THROW(gradualYawRateDegS(NAN, 1.0, 0.3, 2), std::invalid_argument);
}
