// The references selection's rule for the mode machine's modes (refsel_nodelet.cpp, with
// hrov_common/tick_schedule.h): a mode stamped t is applied at the first tick after t, whether
// it arrives before the selection of tick t or after it (issue 16, exact repetition: the stop
// of an emergency, thesis section 3.2, took effect at t in one run and at t + 0.05 s in the
// other when a mode was applied on arrival).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "hrov_common/tick_schedule.h"
#include "hrov_fsm/reference_selection.h"
#include "mission_refs.h"

using namespace hrov_fsm;

namespace {

constexpr double kDt = 0.05;  // s, the control tick

using hrov_fsm_test::mission;

struct ModeMsg {
  double stamp;
  Mode mode;
  bool stopped;
};

// One run of the selection over ticks 0 .. n-1 (t = k * kDt). Each mode message is delivered
// at the tick of its stamp, before that tick's selection (early) or after it (late), as the
// mode machine's thread and the selection's may run in either order. on_arrival: the rule
// before the fix (setMode when the message is handled) instead of the schedule.
std::vector<Source> run(const std::vector<ModeMsg>& msgs, bool late, bool on_arrival, int n) {
  ReferenceSelector sel;
  sel.setMode(Mode::kAuvT, false);
  hrov::TickSchedule<std::function<void()>> modes;
  auto deliver = [&](const ModeMsg& m) {
    if (on_arrival)
      sel.setMode(m.mode, m.stopped);
    else
      modes.push(m.stamp, [&sel, m] { sel.setMode(m.mode, m.stopped); });
  };
  std::vector<Source> out;
  for (int k = 0; k < n; ++k) {
    const double t = k * kDt;
    auto at_this_tick = [&](const ModeMsg& m) { return std::abs(m.stamp - t) < 1e-9; };
    if (!late)
      for (const ModeMsg& m : msgs)
        if (at_this_tick(m)) deliver(m);
    sel.submit(Source::kMission, mission(t));
    for (const auto& apply : modes.due(t)) apply();
    out.push_back(sel.select(t, 5.0, 0.0).source);
    if (late)
      for (const ModeMsg& m : msgs)
        if (at_this_tick(m)) deliver(m);
  }
  return out;
}

}  // namespace

TEST(ModeSchedule, ModeStampedTIsAppliedAtTheNextTickEarlyOrLate) {
  // The tether's emergency at tick 3 (stop), the operator's answer at tick 6 (ROV-T, running).
  const std::vector<ModeMsg> msgs{{3 * kDt, Mode::kAuvT, true}, {6 * kDt, Mode::kRovT, false}};
  const std::vector<Source> early = run(msgs, false, false, 10);
  const std::vector<Source> late = run(msgs, true, false, 10);
  EXPECT_EQ(early, late);
  // Mission through tick 3, the stop from tick 4 (the first after its stamp), the joystick
  // (none submitted: STOP) from tick 7 on.
  for (int k = 0; k <= 3; ++k) EXPECT_EQ(early[k], Source::kMission) << "tick " << k;
  for (int k = 4; k < 10; ++k) EXPECT_EQ(early[k], Source::kStop) << "tick " << k;
}

TEST(ModeSchedule, AppliedOnArrivalTheTickDependsOnTheOrder) {
  // The defect the schedule removes: on arrival, the stop came at tick 3 or 4.
  const std::vector<ModeMsg> msgs{{3 * kDt, Mode::kAuvT, true}};
  const std::vector<Source> early = run(msgs, false, true, 6);
  const std::vector<Source> late = run(msgs, true, true, 6);
  EXPECT_EQ(early[3], Source::kStop);
  EXPECT_EQ(late[3], Source::kMission);
  EXPECT_NE(early, late);
}

TEST(ModeSchedule, NothingIsLostAndNothingOvertakes) {
  hrov::TickSchedule<int> s;
  s.push(1.0, 1);
  s.push(1.0, 2);                   // same tick: both, in arrival order
  s.push(1.05, 3);                  // the next tick's
  EXPECT_TRUE(s.due(1.0).empty());  // stamped at the tick itself: not yet
  EXPECT_EQ(s.due(1.05), (std::vector<int>{1, 2}));
  EXPECT_EQ(s.due(1.1), (std::vector<int>{3}));
  EXPECT_EQ(s.pending(), 0u);
  // A later tick takes everything due, in order, even several ticks' worth.
  s.push(2.0, 4);
  s.push(2.05, 5);
  EXPECT_EQ(s.due(3.0), (std::vector<int>{4, 5}));
}

TEST(ModeSchedule, AStampFromAnotherClockCannotBlockTheQueue) {
  hrov::TickSchedule<int> s;
  // A wall-clock stamp under simulated time, then a simulated one: both applied at once, in
  // order, rather than the second waiting years behind the first.
  s.push(1.7e9, 1);
  s.push(10.0, 2);
  EXPECT_EQ(s.due(10.05), (std::vector<int>{1, 2}));
  // Within kMaxAheadS it waits (a mode from a process whose clock leads by a tick or two).
  s.push(10.2, 3);
  EXPECT_TRUE(s.due(10.1).empty());
  EXPECT_EQ(s.due(10.25), (std::vector<int>{3}));
  // A non-finite stamp is applied at once too.
  s.push(std::numeric_limits<double>::quiet_NaN(), 4);
  EXPECT_EQ(s.due(10.3), (std::vector<int>{4}));
  // A simulation restarted at 0 (time went back): what is queued from the old run is due.
  s.push(300.0, 5);
  EXPECT_EQ(s.due(0.0), (std::vector<int>{5}));
}
