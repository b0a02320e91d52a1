#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hrov_fsm/mode_watch.h"

using namespace hrov_fsm;

TEST(ModeWatch, LostOnceAfterTheTimeoutThenRecovered) {
  ModeWatch w(2.0);
  EXPECT_EQ(w.check(100.0), ModeWatch::Change::kNone);  // nothing seen yet: not armed
  w.beat(100.0);
  EXPECT_EQ(w.check(101.9), ModeWatch::Change::kNone);
  w.beat(101.9);
  EXPECT_EQ(w.check(103.9), ModeWatch::Change::kNone);  // exactly the timeout: still alive
  EXPECT_EQ(w.check(103.95), ModeWatch::Change::kLost);
  EXPECT_TRUE(w.lost());
  EXPECT_NEAR(w.age(103.95), 2.05, 1e-9);
  EXPECT_EQ(w.check(110.0), ModeWatch::Change::kNone);  // reported once
  w.beat(111.0);
  EXPECT_FALSE(w.lost());
  EXPECT_EQ(w.check(111.0), ModeWatch::Change::kRecovered);
  EXPECT_EQ(w.check(111.1), ModeWatch::Change::kNone);
  EXPECT_EQ(w.check(113.2), ModeWatch::Change::kLost);  // and again
}

TEST(ModeWatch, TimeoutIsBounded) {
  EXPECT_THROW(ModeWatch(0.0), std::invalid_argument);
  EXPECT_THROW(ModeWatch(-1.0), std::invalid_argument);
  EXPECT_THROW(ModeWatch(61.0), std::invalid_argument);
  EXPECT_THROW(ModeWatch(std::nan("")), std::invalid_argument);
  try {
    ModeWatch w(1e308);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mode_heartbeat_timeout_s"), std::string::npos);
  }
  EXPECT_TRUE(std::isinf(ModeWatch(1.0).age(5.0)));
}
