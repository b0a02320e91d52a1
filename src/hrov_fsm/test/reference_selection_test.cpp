#include <gtest/gtest.h>

#include <cmath>

#include "hrov_fsm/reference_selection.h"

using namespace hrov_fsm;

namespace {
RefSet mission(double t) {
  RefSet r;
  r.surge = {0.5, true};
  r.yaw = {1.0, true};
  r.depth = {10.0, true};
  r.stamp = t;
  return r;
}
RefSet joystick(double t) {
  RefSet r;
  r.surge = {0.2, true};
  r.yaw_rate = {0.1, true};
  r.heave = {0.0, true};
  r.stamp = t;
  return r;
}
RefSet avoidance(double t) {
  RefSet r;
  r.surge = {0.3, true};
  r.yaw_rate = {-0.05, true};
  r.stamp = t;
  return r;
}
}  // namespace

TEST(ReferenceSelection, PrioritiesPerMode) {
  ReferenceSelector s;
  s.submit(Source::kMission, mission(10));
  s.submit(Source::kJoystick, joystick(10));
  s.setMode(Mode::kAuvT, false);
  EXPECT_EQ(s.select(10.2, 5, 0).source, Source::kMission);  // joystick ignored in AUV
  s.submit(Source::kAvoidance, avoidance(10.1));
  Selected a = s.select(10.2, 5, 0);
  EXPECT_EQ(a.source, Source::kAvoidance);
  EXPECT_DOUBLE_EQ(a.refs.surge.value, 0.3);
  EXPECT_TRUE(a.refs.yaw_rate.valid);
  EXPECT_FALSE(a.refs.yaw.valid);           // the heading reference gives way to the yaw rate
  EXPECT_DOUBLE_EQ(a.refs.depth.value, 10);  // the mission's depth stays
  s.setMode(Mode::kRovT, false);
  EXPECT_EQ(s.select(10.2, 5, 0).source, Source::kJoystick);  // avoidance/mission ignored in ROV
  s.setMode(Mode::kRovT, true);
  EXPECT_EQ(s.select(10.2, 5, 0).source, Source::kStop);
  s.setMode(Mode::kAuvUnt, true);
  EXPECT_EQ(s.select(10.2, 5, 0).source, Source::kStop);
}

TEST(ReferenceSelection, StaleSourceFallsBackToHold) {
  ReferenceSelector s;
  s.setMode(Mode::kRovUnt, false);
  s.submit(Source::kJoystick, joystick(10));
  EXPECT_EQ(s.select(10.9, 7, 0.5).source, Source::kJoystick);
  const Selected h = s.select(11.2, 7, 0.5);
  EXPECT_EQ(h.source, Source::kStop);
  EXPECT_DOUBLE_EQ(h.refs.surge.value, 0.0);
  EXPECT_DOUBLE_EQ(h.refs.depth.value, 7.0);
  EXPECT_DOUBLE_EQ(h.refs.yaw.value, 0.5);
  // The hold keeps the values from when it started.
  EXPECT_DOUBLE_EQ(s.select(12.0, 8, 0.9).refs.depth.value, 7.0);
}

TEST(ReferenceSelection, RejectsNanInfAndOutOfRange) {
  ReferenceSelector s;
  s.setMode(Mode::kAuvT, false);
  ASSERT_TRUE(s.submit(Source::kMission, mission(10)));
  RefSet bad = mission(10.5);
  bad.surge.value = std::nan("");
  std::string why;
  EXPECT_FALSE(s.submit(Source::kMission, bad, &why));
  EXPECT_NE(why.find("surge"), std::string::npos);
  bad = mission(10.5);
  bad.depth.value = INFINITY;
  EXPECT_FALSE(s.submit(Source::kMission, bad));
  bad = mission(10.5);
  bad.surge.value = 7.0;
  EXPECT_FALSE(s.submit(Source::kMission, bad));
  bad = mission(10.5);
  bad.depth.value = -2.0;
  EXPECT_FALSE(s.submit(Source::kMission, bad));
  EXPECT_EQ(s.rejected(), 4u);
  // The last good set is still passed while fresh, never the bad values.
  const Selected sel = s.select(10.6, 5, 0);
  EXPECT_EQ(sel.source, Source::kMission);
  EXPECT_DOUBLE_EQ(sel.refs.surge.value, 0.5);
  // An invalid (flag off) NaN field is fine: it is not passed on.
  RefSet ok = mission(10.7);
  ok.sway = {std::nan(""), false};
  EXPECT_TRUE(s.submit(Source::kMission, ok));
  EXPECT_FALSE(s.submit(Source::kStop, ok));
}

// Issue 14: a joystick set stamped far in the future (rostopic pub with header: auto gives a
// wall stamp under simulated time) was stored and never selected, without a rejection being
// counted. It is rejected, counted and named; the previous set stays. Less far ahead (the
// skew between processes on simulated time) it is stored as before.
TEST(ReferenceSelection, FarFutureStampsAreRejectedAndCounted) {
  ReferenceSelector s;
  s.setMode(Mode::kRovT, false);
  ASSERT_TRUE(s.submitAt(100.0, Source::kJoystick, joystick(100.0)));
  std::string why;
  EXPECT_FALSE(s.submitAt(100.1, Source::kJoystick, joystick(1.7e9), &why));  // wall clock stamp
  EXPECT_EQ(s.rejected(), 1u);
  EXPECT_NE(why.find("joystick"), std::string::npos) << why;
  EXPECT_NE(why.find("in the future"), std::string::npos) << why;
  EXPECT_NE(why.find("max_future_stamp_s 5.000 s"), std::string::npos) << why;
  EXPECT_EQ(s.lastRejection(), why);
  EXPECT_EQ(s.select(100.2, 5, 0).source, Source::kJoystick);  // the good set is still selected
  EXPECT_FALSE(s.submitAt(100.3, Source::kJoystick, joystick(105.31), &why));
  EXPECT_EQ(s.rejected(), 2u);
  // Within max_future_s: stored, selected once the clock is within timeout_s of its stamp.
  EXPECT_TRUE(s.submitAt(100.3, Source::kJoystick, joystick(101.5)));
  EXPECT_EQ(s.select(100.4, 5, 0).source, Source::kStop);
  EXPECT_EQ(s.select(100.6, 5, 0).source, Source::kJoystick);
  EXPECT_TRUE(s.submitAt(100.3, Source::kJoystick, joystick(98.0)));  // stale: stored, ages out
  EXPECT_EQ(s.select(100.7, 5, 0).source, Source::kStop);
  EXPECT_EQ(s.rejected(), 2u);
}
