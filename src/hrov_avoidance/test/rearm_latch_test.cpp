#include "hrov_avoidance/rearm_latch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

using hrov_avoidance::RearmLatch;
using hrov_avoidance::RearmRule;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

TEST(RearmLatch, FiresOnceThenNotOnEveryPing) {
  RearmLatch l(10.0, RearmRule{2.0, 5.0, false, 0.0});
  EXPECT_TRUE(l.armed());
  EXPECT_FALSE(l.update(12.0, true, 0.0, true));  // outside the range
  EXPECT_TRUE(l.update(9.0, true, 0.1, true));
  EXPECT_FALSE(l.armed());
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(l.update(8.0, true, 0.2 + 0.1 * i, true));
  EXPECT_DOUBLE_EQ(l.lastFireTime(), 0.1);
}

TEST(RearmLatch, RearmsAfterHysteresisHeldForHoldTime) {
  RearmLatch l(10.0, RearmRule{2.0, 5.0, false, 0.0});
  ASSERT_TRUE(l.update(9.0, true, 0.0, true));
  // 11 m: beyond 10 m but inside the 2 m hysteresis -> never re-arms.
  for (double t = 0.1; t < 20.0; t += 0.1) l.update(11.0, true, t, true);
  EXPECT_FALSE(l.armed());
  // 12.5 m from t = 20: clear, re-arms once clear for 5 s.
  l.update(12.5, true, 20.0, true);
  l.update(12.5, true, 24.9, true);
  EXPECT_FALSE(l.armed());
  l.update(12.5, true, 25.0, true);
  EXPECT_TRUE(l.armed());
  EXPECT_TRUE(l.update(9.5, true, 26.0, true));
}

TEST(RearmLatch, ClearIntervalMustBeContinuous) {
  RearmLatch l(10.0, RearmRule{2.0, 5.0, false, 0.0});
  ASSERT_TRUE(l.update(9.0, true, 0.0, true));
  l.update(13.0, true, 1.0, true);
  l.update(13.0, true, 4.0, true);
  l.update(11.0, true, 4.5, true);  // back inside the hysteresis band: restart
  l.update(13.0, true, 5.0, true);
  l.update(13.0, true, 9.9, true);
  EXPECT_FALSE(l.armed());
  l.update(13.0, true, 10.0, true);
  EXPECT_TRUE(l.armed());
}

TEST(RearmLatch, EmptyFovCountsAsClearAndOptionallyRearmsAtOnce) {
  RearmLatch a(10.0, RearmRule{2.0, 5.0, false, 0.0});
  ASSERT_TRUE(a.update(9.0, true, 0.0, true));
  a.update(kInf, false, 1.0, true);
  EXPECT_FALSE(a.armed());  // flicker-proof: must stay clear for hold_s
  a.update(kInf, false, 6.0, true);
  EXPECT_TRUE(a.armed());

  RearmLatch b(10.0, RearmRule{2.0, 5.0, true, 0.0});
  ASSERT_TRUE(b.update(9.0, true, 0.0, true));
  b.update(kInf, false, 0.1, true);
  EXPECT_TRUE(b.armed());
}

TEST(RearmLatch, MinIntervalRateLimits) {
  RearmLatch l(10.0, RearmRule{0.0, 0.0, true, 10.0});
  ASSERT_TRUE(l.update(9.0, true, 0.0, true));
  l.update(kInf, false, 1.0, true);  // re-armed at once
  EXPECT_TRUE(l.armed());
  EXPECT_FALSE(l.update(9.0, true, 2.0, true));  // too soon
  EXPECT_TRUE(l.update(9.0, true, 10.0, true));
}

TEST(RearmLatch, MayFireFalseKeepsArmedAndBookkeeps) {
  RearmLatch l(10.0, RearmRule{2.0, 1.0, false, 0.0});
  EXPECT_FALSE(l.update(5.0, true, 0.0, false));
  EXPECT_TRUE(l.armed());
  EXPECT_TRUE(l.update(5.0, true, 0.1, true));
  l.update(20.0, true, 0.2, false);
  l.update(20.0, true, 1.2, false);
  EXPECT_TRUE(l.armed());  // re-armed while firing was not allowed
  l.disarm(1.3);
  EXPECT_FALSE(l.armed());
  l.reset();
  EXPECT_TRUE(l.armed());
  EXPECT_TRUE(std::isnan(l.lastFireTime()));
}

TEST(RearmLatch, BadArguments) {
  EXPECT_THROW(RearmLatch(0.0, RearmRule{}), std::invalid_argument);
  EXPECT_THROW(RearmLatch(10.0, RearmRule{-1.0, 5.0, false, 0.0}), std::invalid_argument);
  EXPECT_THROW(RearmLatch(10.0, RearmRule{1.0, NAN, false, 0.0}), std::invalid_argument);
  EXPECT_THROW(RearmLatch(10.0, RearmRule{1.0, 1.0, false, -2.0}), std::invalid_argument);
  RearmLatch l(10.0, RearmRule{});
  EXPECT_THROW(l.update(NAN, true, 0.0, true), std::invalid_argument);
}
