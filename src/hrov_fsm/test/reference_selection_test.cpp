#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hrov_common/angles.h"
#include "hrov_fsm/reference_selection.h"
#include "mission_refs.h"

using namespace hrov_fsm;

namespace {
using hrov_fsm_test::mission;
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
  EXPECT_FALSE(a.refs.yaw.valid);            // the heading reference gives way to the yaw rate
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

// ---- Per DOF and co-control (issue 21) -----------------------------------------------------
namespace {
// Which DOF groups each test source gives (mission(): surge, yaw, depth; joystick(): surge,
// heave, yaw rate; avoidance(): surge, yaw rate).
bool gives(Source s, int g) {
  switch (s) {
    case Source::kMission:
      return g == 0 || g == 2 || g == 3;
    case Source::kJoystick:
      return g == 0 || g == 2 || g == 3;
    case Source::kAvoidance:
      return g == 0 || g == 3;
    default:
      return false;
  }
}
// The rules of reference_selection.h for one DOF group, stated per group.
Source expectedSource(Mode mode, bool stopped, uint8_t mask, bool has_m, bool has_j, bool has_a,
                      int g) {
  if (stopped) return Source::kStop;
  if (!isAutonomous(mode))
    return has_j ? (gives(Source::kJoystick, g) ? Source::kJoystick : Source::kNone)
                 : Source::kStop;
  const Source aut = has_a && gives(Source::kAvoidance, g) ? Source::kAvoidance
                     : has_m && gives(Source::kMission, g) ? Source::kMission
                                                           : Source::kNone;
  if (mask == 0) return (has_a || has_m) ? aut : Source::kStop;
  if (mask & (1u << g))
    return has_j && gives(Source::kJoystick, g) ? Source::kJoystick : Source::kStop;
  return aut == Source::kNone ? Source::kStop : aut;
}
double surgeOf(Source s) {
  return s == Source::kMission ? 0.5 : s == Source::kJoystick ? 0.2 : 0.3;
}
}  // namespace

// Every (mode, mask, stop, set of fresh sources) combination: the source of each DOF group,
// the value it carries, and the avoidance conflicts.
TEST(ReferenceSelection, EveryModeMaskSourceCombination) {
  const Mode modes[] = {Mode::kAuvUnt, Mode::kRovUnt, Mode::kAuvT, Mode::kRovT};
  int checked = 0;
  for (Mode mode : modes)
    for (int mask = 0; mask <= kDofAll; ++mask)
      for (int present = 0; present < 8; ++present)
        for (bool stopped : {false, true}) {
          const bool has_m = present & 1, has_j = present & 2, has_a = present & 4;
          ReferenceSelector s;
          s.setMode(mode, stopped, static_cast<uint8_t>(mask));
          if (has_m) {
            ASSERT_TRUE(s.submit(Source::kMission, mission(10)));
          }
          if (has_j) {
            ASSERT_TRUE(s.submit(Source::kJoystick, joystick(10)));
          }
          if (has_a) {
            ASSERT_TRUE(s.submit(Source::kAvoidance, avoidance(10)));
          }
          NavSample nav;
          nav.north = 3;
          nav.east = 4;
          nav.depth = 7;
          nav.yaw = 0.25;
          const Selected sel = s.select(10.2, nav);
          const uint8_t eff_mask = isAutonomous(mode) ? mask : 0;
          EXPECT_EQ(sel.mask, eff_mask);
          const std::string what = std::string(modeName(mode)) + " mask " + maskName(mask) + " m" +
                                   std::to_string(has_m) + " j" + std::to_string(has_j) + " a" +
                                   std::to_string(has_a) + (stopped ? " stopped" : "");
          uint8_t conflict = 0;
          for (int g = 0; g < kDofCount; ++g) {
            const Source e = expectedSource(mode, stopped, eff_mask, has_m, has_j, has_a, g);
            EXPECT_EQ(sel.dof_source[g], e) << what << " dof " << dofName(g);
            if (!stopped && eff_mask & (1u << g) && has_a && gives(Source::kAvoidance, g))
              conflict |= 1u << g;
            const RefSet& r = sel.refs;
            switch (g) {
              case 0:
                EXPECT_EQ(r.surge.valid, e != Source::kNone) << what;
                if (e == Source::kStop) {
                  EXPECT_DOUBLE_EQ(r.surge.value, 0.0) << what;
                }  // at the held point
                else if (e != Source::kNone) {
                  EXPECT_DOUBLE_EQ(r.surge.value, surgeOf(e)) << what;
                }
                break;
              case 1:  // no test source gives sway: held in co-control and STOP, else off
                EXPECT_EQ(r.sway.valid, e == Source::kStop) << what;
                if (e == Source::kStop) {
                  EXPECT_DOUBLE_EQ(r.sway.value, 0.0) << what;
                }
                break;
              case 2:
                if (e == Source::kStop) {
                  EXPECT_TRUE(r.depth.valid && r.depth.value == 7.0 && !r.heave.valid) << what;
                }
                if (e == Source::kMission) {
                  EXPECT_TRUE(r.depth.valid && r.depth.value == 10.0) << what;
                }
                if (e == Source::kJoystick) {
                  EXPECT_TRUE(r.heave.valid && !r.depth.valid) << what;
                }
                break;
              default:
                if (e == Source::kStop) {
                  EXPECT_TRUE(r.yaw.valid && r.yaw.value == 0.25 && !r.yaw_rate.valid) << what;
                }
                if (e == Source::kMission) {
                  EXPECT_TRUE(r.yaw.valid && r.yaw.value == 1.0 && !r.yaw_rate.valid) << what;
                }
                if (e == Source::kJoystick) {
                  EXPECT_TRUE(r.yaw_rate.valid && r.yaw_rate.value == 0.1 && !r.yaw.valid) << what;
                }
                if (e == Source::kAvoidance) {
                  EXPECT_TRUE(r.yaw_rate.valid && r.yaw_rate.value == -0.05 && !r.yaw.valid)
                      << what;
                }
                break;
            }
          }
          EXPECT_EQ(sel.avoidance_conflict, conflict) << what;
          ++checked;
        }
  EXPECT_EQ(checked, 4 * 16 * 8 * 2);
}

// A stale joystick holds only the operator's DOF (here yaw, at the heading of when it went
// stale); the mission keeps the others.
TEST(ReferenceSelection, StaleJoystickHoldsOnlyTheOperatorsDof) {
  ReferenceSelector s;
  s.setMode(Mode::kAuvT, false, kDofYaw);
  s.submit(Source::kJoystick, joystick(10));
  NavSample nav;
  nav.depth = 9;
  nav.yaw = 0.4;
  for (double t = 10; t <= 13; t += 0.1) {
    s.submit(Source::kMission, mission(t));
    const Selected sel = s.select(t + 0.05, nav);
    const bool fresh = t + 0.05 - 10 <= 1.0;
    EXPECT_EQ(sel.dof_source[3], fresh ? Source::kJoystick : Source::kStop) << t;
    EXPECT_EQ(sel.dof_source[0], Source::kMission) << t;
    EXPECT_EQ(sel.dof_source[2], Source::kMission) << t;
    EXPECT_EQ(sel.source, Source::kMission);
    EXPECT_DOUBLE_EQ(sel.refs.surge.value, 0.5);
    EXPECT_DOUBLE_EQ(sel.refs.depth.value, 10.0);
    if (!fresh) {
      EXPECT_DOUBLE_EQ(sel.refs.yaw.value, 0.4) << t;
    }
    if (!fresh) nav.yaw = 0.9;  // the held heading is the one of when the hold began
  }
}

// An invalid value on one DOF is rejected (and counted) without touching the others: the
// set's good DOFs are taken, the bad one keeps its last good value and ages out alone (then
// held), and the other sources are not touched.
TEST(ReferenceSelection, InvalidDofRejectedAlone) {
  ReferenceSelector s;
  s.setMode(Mode::kAuvT, false, kDofSurge | kDofYaw);
  ASSERT_TRUE(s.submit(Source::kJoystick, joystick(10)));
  RefSet bad = joystick(10.5);
  bad.surge.value = 0.4;
  bad.yaw_rate.value = std::nan("");
  std::string why;
  EXPECT_FALSE(s.submit(Source::kJoystick, bad, &why));
  EXPECT_NE(why.find("yaw_rate is not finite"), std::string::npos) << why;
  bad = joystick(10.6);
  bad.surge.value = 0.4;
  bad.yaw_rate.value = 5.0;  // out of bounds
  EXPECT_FALSE(s.submit(Source::kJoystick, bad, &why));
  EXPECT_NE(why.find("yaw_rate = 5.000000 outside [-1.000000, 1.000000]"), std::string::npos)
      << why;
  EXPECT_EQ(s.rejected(), 2u);
  s.submit(Source::kMission, mission(10.6));
  Selected sel = s.select(10.7, 5, 0.3);
  EXPECT_DOUBLE_EQ(sel.refs.surge.value, 0.4);     // the good DOF of the bad sets taken
  EXPECT_DOUBLE_EQ(sel.refs.yaw_rate.value, 0.1);  // the bad one: its last good value
  EXPECT_DOUBLE_EQ(sel.refs.depth.value, 10.0);    // the mission's DOF untouched
  EXPECT_EQ(sel.dof_source[3], Source::kJoystick);
  s.submit(Source::kMission, mission(11.2));
  sel = s.select(11.3, 5, 0.3);  // the yaw rate of t = 10 has aged out, the surge of 10.6 not
  EXPECT_EQ(sel.dof_source[3], Source::kStop);
  EXPECT_DOUBLE_EQ(sel.refs.yaw.value, 0.3);
  EXPECT_EQ(sel.dof_source[0], Source::kJoystick);
  EXPECT_DOUBLE_EQ(sel.refs.surge.value, 0.4);
  EXPECT_EQ(sel.dof_source[2], Source::kMission);
  // Outside co-control too: the mission's stale DOF is held, its fresh ones pass.
  ReferenceSelector a;
  a.setMode(Mode::kAuvT, false);
  ASSERT_TRUE(a.submit(Source::kMission, mission(20)));
  RefSet nan_depth = mission(20.8);
  nan_depth.depth.value = std::nan("");
  EXPECT_FALSE(a.submit(Source::kMission, nan_depth));
  sel = a.select(21.5, 6, 0);
  EXPECT_EQ(sel.source, Source::kMission);
  EXPECT_EQ(sel.dof_source[2], Source::kStop);
  EXPECT_DOUBLE_EQ(sel.refs.depth.value, 6.0);
  EXPECT_DOUBLE_EQ(sel.refs.surge.value, 0.5);
}

// Co-control holds the station on the position of when the hold began: body speeds towards it,
// saturated at hold_max_speed, whatever the heading.
TEST(ReferenceSelection, CoControlStationKeeping) {
  RefLimits lim;
  ReferenceSelector s(lim);
  s.setMode(Mode::kAuvUnt, false, kDofYaw);
  NavSample nav;
  nav.north = 10;
  nav.east = 20;
  nav.depth = 12;
  nav.yaw = 0;
  s.submit(Source::kJoystick, joystick(1));
  Selected sel = s.select(1.1, nav);  // the hold begins here
  EXPECT_EQ(sel.dof_source[0], Source::kStop);
  EXPECT_DOUBLE_EQ(sel.refs.surge.value, 0.0);
  nav.north = 9.5;  // 0.5 m south of the point, heading east
  nav.yaw = hrov::kPi / 2;
  s.submit(Source::kJoystick, joystick(1.2));
  sel = s.select(1.3, nav);
  EXPECT_NEAR(sel.refs.surge.value, 0.0, 1e-12);
  EXPECT_NEAR(sel.refs.sway.value, -lim.hold_gain * 0.5, 1e-12);  // north is to port
  EXPECT_DOUBLE_EQ(sel.refs.depth.value, 12.0);
  nav.north = 0;  // 10 m off: saturated
  nav.yaw = 0;
  sel = s.select(1.4, nav);
  EXPECT_NEAR(sel.refs.surge.value, lim.hold_max_speed, 1e-12);
  // Plain AUV with no source is the STOP of Fig. 7.1: zero speeds, no station keeping.
  s.setMode(Mode::kAuvUnt, false, 0);
  sel = s.select(1.5, nav);
  EXPECT_EQ(sel.source, Source::kStop);
  EXPECT_DOUBLE_EQ(sel.refs.surge.value, 0.0);
}

// Issue 19: surfacing overrides every source: zero speeds, the heading held, the depth reference
// a ramp from the depth of when it began to 0 at surface_rate, then the sources again.
TEST(ReferenceSelection, SurfacingRampsTheDepthToZero) {
  RefLimits lim;
  lim.surface_rate = 0.25;
  ReferenceSelector s(lim);
  s.setMode(Mode::kAuvUnt, false);
  NavSample nav;
  nav.north = 3;
  nav.east = 4;
  nav.depth = 8.0;
  nav.yaw = 0.7;
  s.submit(Source::kMission, mission(10.0));
  EXPECT_EQ(s.select(10.0, nav).source, Source::kMission);
  s.setSurfacing(true);
  s.setMode(Mode::kAuvUnt, true);  // the mode machine is stopped while surfacing
  double last = 1e9;
  for (int k = 0; k <= 800; ++k) {
    const double t = 10.05 + 0.05 * k;
    s.submit(Source::kMission, mission(t));
    s.submit(Source::kJoystick, joystick(t));
    const Selected sel = s.select(t, nav);
    ASSERT_EQ(sel.source, Source::kSurface);
    EXPECT_EQ(sel.dof_source[2], Source::kSurface);
    EXPECT_EQ(sel.dof_source[0], Source::kStop);
    ASSERT_TRUE(sel.refs.depth.valid);
    EXPECT_FALSE(sel.refs.heave.valid);
    EXPECT_NEAR(sel.refs.depth.value, std::max(0.0, 8.0 - 0.25 * (t - 10.05)), 1e-9);
    EXPECT_LE(sel.refs.depth.value, last);
    last = sel.refs.depth.value;
    EXPECT_DOUBLE_EQ(sel.refs.surge.value, 0.0);
    EXPECT_DOUBLE_EQ(sel.refs.sway.value, 0.0);
    EXPECT_NEAR(sel.refs.yaw.value, 0.7, 1e-12);
    nav.depth = std::max(0.0, nav.depth - 0.0125);  // the vehicle follows at the rate
  }
  EXPECT_DOUBLE_EQ(last, 0.0);
  // Surfacing ends: the mission again.
  s.setSurfacing(false);
  s.setMode(Mode::kAuvUnt, false);
  s.submit(Source::kMission, mission(60.0));
  const Selected sel = s.select(60.0, nav);
  EXPECT_EQ(sel.source, Source::kMission);
  EXPECT_DOUBLE_EQ(sel.refs.depth.value, 10.0);
  EXPECT_STREQ(sourceName(Source::kSurface), "surface");
}
