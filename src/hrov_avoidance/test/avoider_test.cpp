#include "hrov_avoidance/avoider.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

using namespace hrov_avoidance;

namespace {
constexpr double kDeg = M_PI / 180.0;

Obstacle obs(double bearing_deg, double dist, double extent_deg = 0.0) {
  Obstacle o;
  o.bearing_rad = bearing_deg * kDeg;
  o.distance_m = dist;
  o.extent_rad = extent_deg * kDeg;
  return o;
}
Obstacle obsSections(std::vector<int> s, double dist, double bearing_deg) {
  Obstacle o = obs(bearing_deg, dist);
  o.sections = std::move(s);
  return o;
}
Target tgt(double bearing_deg, int in_fov = -1) {
  Target t;
  t.bearing_rad = bearing_deg * kDeg;
  t.in_fov = in_fov;
  return t;
}
double degS(const AvoidanceOutput& o) { return o.yaw_rate_ref_rad_s / kDeg; }
// The thesis's laws alone, without our turn latch (tests of the equations, which flip sides
// between updates of one Avoider).
AvoidanceParams lawsOnly() {
  AvoidanceParams p;
  p.near_turn_latch = false;
  return p;
}
const std::vector<Obstacle> kNone;
}  // namespace

// ---------------- Fig. 6.7 branches ----------------

TEST(Avoider, NoObstacleNothingToDo) {
  Avoider a;
  const AvoidanceOutput o = a.update(kNone, tgt(10), 0.0, 0.0);
  EXPECT_FALSE(o.active);
  EXPECT_EQ(o.method, Method::kNone);
  EXPECT_TRUE(std::isinf(o.closest_distance_m));
  EXPECT_STREQ(methodName(o.method), "none");
}

TEST(Avoider, ObstacleBeyondDecisionRangeIgnored) {
  Avoider a;
  const AvoidanceOutput o = a.update({obs(0, 45)}, tgt(0), 0.0, 0.0);
  EXPECT_FALSE(o.active);
  EXPECT_EQ(o.method, Method::kNone);
  EXPECT_DOUBLE_EQ(o.closest_distance_m, 45.0);
}

TEST(Avoider, BkWorkedExampleThroughAvoider) {
  // Obstacles over S1-S3 and S7-S8 at 35 m, target in the middle of S4 (Fig. 6.6).
  Avoider a;
  const SectionGeometry& g = a.geometry();
  const std::vector<Obstacle> o{obsSections({1, 2, 3}, 35, -20), obsSections({7, 8}, 38, 17)};
  const AvoidanceOutput r = a.update(o, Target{g.centre(4), -1}, 0.0, 0.0);
  EXPECT_TRUE(r.active);
  EXPECT_EQ(r.method, Method::kBkFuzzy);
  EXPECT_EQ(r.safety, std::vector<int>({4, 4, 4, 2, 1, 2, 4, 4, 2}));
  EXPECT_EQ(r.remoteness, std::vector<int>({1, 2, 3, 4, 3, 2, 1, 1, 1}));
  EXPECT_NEAR(r.alpha, 0.9855, 1e-12);
  EXPECT_EQ(r.section, 4);
  EXPECT_NEAR(degS(r), -1.0, 1e-12);  // (6.15)
  EXPECT_DOUBLE_EQ(r.surge_ref_m_s, 0.3);
  EXPECT_STREQ(methodName(r.method), "bk_fuzzy");
}

TEST(Avoider, BkExtentMarksSections) {
  // One obstacle 14 deg wide centred on the bow at 30 m covers S4-S6; target ahead.
  Avoider a;
  const AvoidanceOutput r = a.update({obs(0, 30, 14)}, tgt(0), 0.0, 0.0);
  ASSERT_EQ(r.method, Method::kBkFuzzy);
  EXPECT_EQ(r.safety, std::vector<int>({1, 1, 2, 4, 4, 4, 2, 1, 1}));
  EXPECT_TRUE(r.section <= 3 || r.section >= 7);
  EXPECT_NEAR(degS(r), r.section - 5.0, 1e-12);
}

TEST(Avoider, BkObstacleFarOffTheTargetKeepsTargetSection) {
  Avoider a;
  const AvoidanceOutput r = a.update({obs(-25, 30)}, tgt(12), 0.0, 0.0);
  ASSERT_EQ(r.method, Method::kBkFuzzy);
  EXPECT_EQ(r.section, 7);  // 12 deg lies in S7
  EXPECT_NEAR(degS(r), 2.0, 1e-12);
}

TEST(Avoider, TargetOutsideFovEq616) {
  // Target 90 deg to port, obstacle on the right: S1 is chosen, -4 deg/s.
  Avoider a;
  AvoidanceOutput r = a.update({obs(20, 30)}, tgt(-90), 0.0, 0.0);
  ASSERT_EQ(r.method, Method::kBkFuzzy);
  EXPECT_EQ(r.remoteness, std::vector<int>({4, 3, 2, 1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(r.section, 1);
  EXPECT_NEAR(degS(r), -4.0, 1e-12);
  // Target behind to starboard, obstacle in S9: the BK relation avoids S9 (default reading).
  r = a.update({obs(28, 30)}, tgt(150), 0.0, 1.0);
  EXPECT_EQ(r.remoteness.back(), 4);
  EXPECT_NE(r.section, 9);
  EXPECT_EQ(r.section, 8);
  // Literal reading: S9 regardless.
  AvoidanceParams p;
  p.outside_fov_direct = true;
  Avoider lit(p);
  r = lit.update({obs(28, 30)}, tgt(150), 0.0, 0.0);
  EXPECT_EQ(r.section, 9);
  EXPECT_NEAR(degS(r), 4.0, 1e-12);
  EXPECT_TRUE(std::isnan(r.alpha));
  // in_fov given explicitly by the caller overrides the bearing test (here: inside).
  r = lit.update({obs(28, 30)}, tgt(150, 1), 0.0, 1.0);
  EXPECT_EQ(r.section, 8);
}

TEST(Avoider, UnboundedBkEq617) {
  Avoider a(lawsOnly());
  AvoidanceOutput r = a.update({obs(0, 30, 70)}, tgt(-10), 0.0, 0.0);
  EXPECT_EQ(r.method, Method::kUnbounded);
  EXPECT_TRUE(r.unbounded);
  EXPECT_FALSE(r.reactive_zone);
  EXPECT_NEAR(degS(r), -3.0, 1e-12);
  r = a.update({obs(0, 30, 70)}, tgt(0), 0.0, 0.1);
  EXPECT_NEAR(degS(r), -3.0, 1e-12);  // psi_target <= 0
  r = a.update({obs(0, 30, 70)}, tgt(5), 0.0, 0.2);
  EXPECT_NEAR(degS(r), 3.0, 1e-12);
  // Several obstacles together blocking every section are unbounded too.
  r = a.update({obs(-20, 35, 21), obs(0, 30, 21), obs(20, 38, 21)}, tgt(5), 0.0, 0.3);
  EXPECT_EQ(r.method, Method::kUnbounded);
  EXPECT_STREQ(methodName(r.method), "unbounded");
}

TEST(Avoider, ReactiveEq618Eq619) {
  Avoider a(lawsOnly());
  AvoidanceOutput r = a.update({obs(-5, 15)}, tgt(0), 0.0, 0.0);
  EXPECT_EQ(r.method, Method::kReactive);
  EXPECT_TRUE(r.reactive_zone);
  EXPECT_NEAR(degS(r), 8.0, 1e-12);  // left obstacle -> +120/15
  r = a.update({obs(5, 15)}, tgt(0), 0.0, 0.1);
  EXPECT_NEAR(degS(r), -8.0, 1e-12);  // right obstacle -> -phi
  r = a.update({obs(3, 20)}, tgt(0), 0.0, 0.2);
  EXPECT_EQ(r.method, Method::kReactive);  // 20 m is inside "within 20 m"
  EXPECT_NEAR(degS(r), -6.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.surge_ref_m_s, 0.3);
  // The closest obstacle decides the side.
  r = a.update({obs(-10, 18), obs(12, 11), obs(-2, 30)}, tgt(0), 0.0, 0.3);
  EXPECT_NEAR(degS(r), -120.0 / 11.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.closest_distance_m, 11.0);
  EXPECT_STREQ(methodName(r.method), "reactive");
}

TEST(Avoider, ReactiveUnboundedEq620) {
  Avoider a(lawsOnly());
  AvoidanceOutput r = a.update({obs(0, 15, 80)}, tgt(20), 0.0, 0.0);
  EXPECT_EQ(r.method, Method::kUnbounded);
  EXPECT_TRUE(r.reactive_zone);
  EXPECT_NEAR(degS(r), 6.0, 1e-12);
  r = a.update({obs(0, 15, 80)}, tgt(-20), 0.0, 0.1);
  EXPECT_NEAR(degS(r), -6.0, 1e-12);
}

TEST(Avoider, ReactiveSaturationAfterDeclinedEmergency) {
  Avoider a(lawsOnly());
  AvoidanceOutput r = a.update({obs(-5, 8)}, tgt(0), 0.0, 0.0);
  ASSERT_TRUE(r.emergency_request);
  a.declineEmergency(0.5);
  r = a.update({obs(-5, 8)}, tgt(0), 0.0, 1.0);
  EXPECT_EQ(r.method, Method::kReactive);
  EXPECT_NEAR(degS(r), 15.0, 1e-12);  // 120 / 8
  r = a.update({obs(-5, 4)}, tgt(0), 0.0, 1.1);
  EXPECT_NEAR(degS(r), 20.0, 1e-12);  // 30 saturated
  r = a.update({obs(5, 2)}, tgt(0), 0.0, 1.2);
  EXPECT_NEAR(degS(r), -20.0, 1e-12);
  EXPECT_FALSE(r.emergency_request);
}

// ---------------- emergency (6.3.4) and proximity alert (3.2) ----------------

TEST(Avoider, EmergencyStopsAndAsks) {
  Avoider a;
  AvoidanceOutput r = a.update({obs(0, 9.5)}, tgt(0), 0.0, 0.0);
  EXPECT_TRUE(r.emergency_request);
  EXPECT_TRUE(r.emergency_pending);
  EXPECT_EQ(r.method, Method::kEmergency);
  EXPECT_DOUBLE_EQ(r.surge_ref_m_s, 0.0);
  EXPECT_DOUBLE_EQ(r.yaw_rate_ref_rad_s, 0.0);
  EXPECT_FALSE(r.proximity_alert);
  EXPECT_STREQ(methodName(r.method), "emergency");
  // Pending: still stopped, the request is not repeated, even if the obstacle goes away.
  for (int i = 1; i <= 20; ++i) {
    r = a.update(i < 10 ? std::vector<Obstacle>{obs(0, 9.5)} : kNone, tgt(0), 0.0, 0.1 * i);
    EXPECT_FALSE(r.emergency_request);
    EXPECT_EQ(r.method, Method::kEmergency);
    EXPECT_DOUBLE_EQ(r.surge_ref_m_s, 0.0);
  }
  EXPECT_TRUE(a.emergencyPending());
}

TEST(Avoider, DeclinedEmergencyDoesNotRefireUntilRearmed) {
  Avoider a;  // re-arm: beyond 12 m for 5 s
  ASSERT_TRUE(a.update({obs(0, 9)}, tgt(0), 0.0, 0.0).emergency_request);
  a.declineEmergency(1.0);
  EXPECT_FALSE(a.emergencyPending());
  double t = 1.0;
  int fired = 0;
  for (; t < 30.0; t += 0.1) fired += a.update({obs(0, 9)}, tgt(0), 0.0, t).emergency_request;
  EXPECT_EQ(fired, 0);  // every ping within 10 m for 29 s: no re-fire
  // Obstacle at 11.5 m (inside the hysteresis) for 10 s: still not re-armed.
  for (; t < 40.0; t += 0.1) a.update({obs(0, 11.5)}, tgt(0), 0.0, t);
  EXPECT_FALSE(a.emergencyArmed());
  // 13 m for 4.9 s: not yet; at 5 s: re-armed.
  const double t0 = t;
  for (; t < t0 + 4.9; t += 0.1) a.update({obs(0, 13)}, tgt(0), 0.0, t);
  EXPECT_FALSE(a.emergencyArmed());
  a.update({obs(0, 13)}, tgt(0), 0.0, t0 + 5.0);
  EXPECT_TRUE(a.emergencyArmed());
  EXPECT_TRUE(a.update({obs(0, 9.9)}, tgt(0), 0.0, t0 + 5.1).emergency_request);
}

TEST(Avoider, EmergencyRearmOnEmptyFovOption) {
  AvoidanceParams p;
  p.emergency_rearm.rearm_when_fov_empty = true;
  Avoider a(p);
  ASSERT_TRUE(a.update({obs(0, 9)}, tgt(0), 0.0, 0.0).emergency_request);
  a.declineEmergency(0.1);
  EXPECT_FALSE(a.update({obs(0, 9)}, tgt(0), 0.0, 0.2).emergency_request);
  a.update(kNone, tgt(0), 0.0, 0.3);  // the obstacle left the field of view
  EXPECT_TRUE(a.emergencyArmed());
  EXPECT_TRUE(a.update({obs(0, 9)}, tgt(0), 0.0, 0.4).emergency_request);
}

TEST(Avoider, AcceptedEmergencyThenRovModeNoAlertStorm) {
  Avoider a;
  ASSERT_TRUE(a.update({obs(0, 9)}, tgt(0), 0.0, 0.0).emergency_request);
  a.acceptEmergency(1.0);
  a.setAutonomous(false);  // the mode state machine switches to ROV
  int alerts = 0;
  for (double t = 1.0; t < 20.0; t += 0.1) {
    const AvoidanceOutput r = a.update({obs(0, 8)}, tgt(0), 0.0, t);
    EXPECT_FALSE(r.active);
    EXPECT_EQ(r.method, Method::kNone);
    EXPECT_FALSE(r.emergency_request);
    alerts += r.proximity_alert;
  }
  EXPECT_EQ(alerts, 0);  // the operator already knows about this obstacle
  // Back to AUV near the obstacle: no immediate re-fire (the latch is still disarmed).
  a.setAutonomous(true);
  const AvoidanceOutput r = a.update({obs(0, 8)}, tgt(0), 0.0, 20.0);
  EXPECT_FALSE(r.emergency_request);
  EXPECT_EQ(r.method, Method::kReactive);
}

TEST(Avoider, LeavingAutonomousWhilePendingCountsAsAccept) {
  Avoider a;
  ASSERT_TRUE(a.update({obs(0, 9)}, tgt(0), 0.0, 0.0).emergency_request);
  a.setAutonomous(false);
  EXPECT_FALSE(a.emergencyPending());
  EXPECT_FALSE(a.proximityArmed());
}

TEST(Avoider, ProximityAlertInRovModeRateLimited) {
  Avoider a;  // proximity: re-arm beyond 12 m for 5 s, >= 10 s between alerts
  a.setAutonomous(false);
  AvoidanceOutput r = a.update({obs(0, 9)}, tgt(0), 0.0, 0.0);
  EXPECT_TRUE(r.proximity_alert);
  EXPECT_FALSE(r.emergency_request);
  EXPECT_FALSE(r.active);
  int alerts = 0;
  double t = 0.1;
  for (; t < 3.0; t += 0.1) alerts += a.update({obs(0, 9)}, tgt(0), 0.0, t).proximity_alert;
  EXPECT_EQ(alerts, 0);
  for (; t < 8.5; t += 0.1) a.update({obs(0, 15)}, tgt(0), 0.0, t);  // clear > 5 s
  EXPECT_TRUE(a.proximityArmed());
  EXPECT_FALSE(a.update({obs(0, 9)}, tgt(0), 0.0, 8.6).proximity_alert);  // < 10 s since last
  EXPECT_TRUE(a.update({obs(0, 9)}, tgt(0), 0.0, 10.0).proximity_alert);
}

TEST(Avoider, AvoidanceOffGivesNoManoeuvreButProximityAlert) {
  Avoider a;
  a.setAvoidanceEnabled(false);
  AvoidanceOutput r = a.update({obs(0, 5)}, tgt(0), 0.0, 0.0);
  EXPECT_FALSE(r.active);
  EXPECT_EQ(r.method, Method::kNone);
  EXPECT_FALSE(r.emergency_request);
  EXPECT_TRUE(r.proximity_alert);
  r = a.update({obs(0, 15)}, tgt(0), 0.0, 0.1);
  EXPECT_EQ(r.method, Method::kNone);
  a.setAvoidanceEnabled(true);
  r = a.update({obs(0, 15)}, tgt(0), 0.0, 0.2);
  EXPECT_EQ(r.method, Method::kReactive);
}

// ---------------- gradual manoeuvre (6.3.3, 6.21) ----------------

TEST(Avoider, GradualNearHoldThenTurn) {
  Avoider a;
  a.update({obs(-15, 16)}, tgt(30), 0.0, 0.0);
  AvoidanceOutput r = a.update({obs(-25, 12)}, tgt(30), 0.0, 1.0);  // last seen at 12 m
  ASSERT_EQ(r.method, Method::kReactive);
  const double yaw_left = 0.7;
  r = a.update(kNone, tgt(30), yaw_left, 2.0);  // left the image at t = 2
  EXPECT_EQ(r.method, Method::kGradual);
  EXPECT_TRUE(r.active);
  EXPECT_TRUE(r.gradual_holding);
  EXPECT_TRUE(r.has_yaw_ref);
  EXPECT_DOUBLE_EQ(r.yaw_ref_rad, yaw_left);
  EXPECT_DOUBLE_EQ(r.yaw_rate_ref_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(r.surge_ref_m_s, 0.3);
  r = a.update(kNone, tgt(30), 0.71, 14.0);  // dt = 12 = d: still holding (dt <= d)
  EXPECT_TRUE(r.gradual_holding);
  EXPECT_DOUBLE_EQ(r.yaw_ref_rad, yaw_left);
  EXPECT_DOUBLE_EQ(r.yaw_rate_ref_rad_s, 0.0);
  r = a.update(kNone, tgt(30), 0.71, 14.1);  // dt > d: turn toward the target, 1 deg/s
  EXPECT_FALSE(r.gradual_holding);
  EXPECT_FALSE(r.has_yaw_ref);
  EXPECT_NEAR(degS(r), 1.0, 1e-12);
  r = a.update(kNone, tgt(10), 0.9, 20.0);
  EXPECT_NEAR(degS(r), 1.0, 1e-12);
  EXPECT_STREQ(methodName(r.method), "gradual");
  // Aligned with the target: the manoeuvre ends.
  r = a.update(kNone, tgt(1.5), 1.0, 25.0);
  EXPECT_EQ(r.method, Method::kNone);
  EXPECT_FALSE(r.active);
  r = a.update(kNone, tgt(20), 1.0, 26.0);
  EXPECT_EQ(r.method, Method::kNone);  // stays off until a new encounter
}

TEST(Avoider, GradualNearTurnsToPortForPortTarget) {
  Avoider a;
  a.update({obs(10, 15)}, tgt(-40), 0.0, 0.0);
  a.update(kNone, tgt(-40), 0.0, 1.0);
  EXPECT_DOUBLE_EQ(a.update(kNone, tgt(-40), 0.0, 16.0).yaw_rate_ref_rad_s, 0.0);
  EXPECT_NEAR(degS(a.update(kNone, tgt(-40), 0.0, 16.1)), -1.0, 1e-12);
}

TEST(Avoider, GradualHoldScalesWithParameter) {
  AvoidanceParams p;
  p.gradual_hold_s_per_m = 0.5;
  Avoider a(p);
  a.update({obs(10, 16)}, tgt(-40), 0.0, 0.0);
  a.update(kNone, tgt(-40), 0.0, 1.0);
  EXPECT_TRUE(a.update(kNone, tgt(-40), 0.0, 9.0).gradual_holding);
  EXPECT_NEAR(degS(a.update(kNone, tgt(-40), 0.0, 9.1)), -1.0, 1e-12);
}

TEST(Avoider, GradualFarAfterBkTurnsAtOnceAt2DegS) {
  Avoider a;
  AvoidanceOutput r = a.update({obs(0, 30)}, tgt(-20), 0.0, 0.0);
  ASSERT_EQ(r.method, Method::kBkFuzzy);
  r = a.update(kNone, tgt(-20), 0.0, 0.1);
  EXPECT_EQ(r.method, Method::kGradual);
  EXPECT_FALSE(r.gradual_holding);
  EXPECT_NEAR(degS(r), -2.0, 1e-12);
  r = a.update(kNone, tgt(-12), 0.0, 2.0);
  EXPECT_NEAR(degS(r), -2.0, 1e-12);
  // The target crosses the bow between two updates: the manoeuvre ends (no overshoot chase).
  r = a.update(kNone, tgt(3), 0.0, 9.0);
  EXPECT_EQ(r.method, Method::kNone);
}

TEST(Avoider, ObstacleReturningInterruptsGradual) {
  Avoider a;
  a.update({obs(-15, 14)}, tgt(30), 0.0, 0.0);
  EXPECT_EQ(a.update(kNone, tgt(30), 0.0, 1.0).method, Method::kGradual);
  EXPECT_EQ(a.update({obs(10, 35)}, tgt(30), 0.0, 2.0).method, Method::kBkFuzzy);
  // This new encounter was BK-only: far gradual (2 deg/s, no hold).
  const AvoidanceOutput r = a.update(kNone, tgt(30), 0.0, 3.0);
  EXPECT_EQ(r.method, Method::kGradual);
  EXPECT_NEAR(degS(r), 2.0, 1e-12);
}

TEST(Avoider, GradualAfterObstaclesRecedeBeyondDecisionRange) {
  // Obstacles still visible but beyond 40 m count as "left": gradual manoeuvre.
  Avoider a;
  a.update({obs(0, 35)}, tgt(20), 0.0, 0.0);
  const AvoidanceOutput r = a.update({obs(-28, 45)}, tgt(20), 0.0, 0.1);
  EXPECT_EQ(r.method, Method::kGradual);
  EXPECT_DOUBLE_EQ(r.closest_distance_m, 45.0);
}

TEST(Avoider, OccupancyVetoHoldsTheTurn) {
  Avoider a;
  struct Call {
    double r, lo, hi;
  };
  std::vector<Call> calls;
  bool occupied = true;
  a.setOccupancyQuery([&](double r, double lo, double hi) {
    calls.push_back({r, lo, hi});
    return occupied;
  });
  a.update({obs(25, 10.5)}, tgt(40), 0.0, 0.0);  // reactive; 10.5 m
  AvoidanceOutput r = a.update(kNone, tgt(40), 0.0, 1.0);
  EXPECT_TRUE(r.gradual_holding);
  EXPECT_TRUE(calls.empty());               // no query during the hold
  r = a.update(kNone, tgt(40), 0.0, 11.6);  // dt = 10.6 > 10.5: wants to turn right
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_DOUBLE_EQ(calls[0].r, 20.0);
  EXPECT_NEAR(calls[0].lo, 0.0, 1e-12);
  EXPECT_NEAR(calls[0].hi, 50.0 * kDeg, 1e-12);  // target bearing + 10 deg margin
  EXPECT_TRUE(r.vetoed);
  EXPECT_TRUE(r.gradual_holding);
  EXPECT_EQ(r.method, Method::kGradual);
  EXPECT_DOUBLE_EQ(r.yaw_rate_ref_rad_s, 0.0);
  occupied = false;
  r = a.update(kNone, tgt(40), 0.0, 12.0);
  EXPECT_FALSE(r.vetoed);
  EXPECT_NEAR(degS(r), 1.0, 1e-12);
  // Port-side target and a wide bearing: sector [-120 deg, 0] (capped).
  Avoider b;
  b.setOccupancyQuery([&](double r, double lo, double hi) {
    calls.push_back({r, lo, hi});
    return false;
  });
  b.update({obs(0, 30)}, tgt(-170), 0.0, 0.0);
  b.update(kNone, tgt(-170), 0.0, 1.0);
  EXPECT_NEAR(calls.back().lo, -120.0 * kDeg, 1e-12);
  EXPECT_NEAR(calls.back().hi, 0.0, 1e-12);
}

// ---------------- state handling and bad input ----------------

TEST(Avoider, ModeChangeClearsManoeuvre) {
  Avoider a;
  a.update({obs(-15, 14)}, tgt(30), 0.0, 0.0);
  a.setAutonomous(false);
  a.setAutonomous(true);
  EXPECT_EQ(a.update(kNone, tgt(30), 0.0, 1.0).method, Method::kNone);
}

TEST(Avoider, ResetAllowsTimeRestart) {
  Avoider a;
  a.update(kNone, tgt(0), 0.0, 10.0);
  EXPECT_THROW(a.update(kNone, tgt(0), 0.0, 9.0), std::invalid_argument);
  a.reset();
  EXPECT_NO_THROW(a.update(kNone, tgt(0), 0.0, 0.0));
}

TEST(Avoider, BadInputThrowsWithMessage) {
  Avoider a;
  EXPECT_THROW(a.update({obs(0, -1)}, tgt(0), 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(a.update({obs(0, NAN)}, tgt(0), 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(a.update({obs(400, 5)}, tgt(0), 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(a.update({obs(0, 5, -3)}, tgt(0), 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(a.update({obsSections({0}, 20, 0)}, tgt(0), 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(a.update(kNone, tgt(NAN), 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(a.update(kNone, tgt(0, 2), 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(a.update(kNone, tgt(0), NAN, 0.0), std::invalid_argument);
  EXPECT_THROW(a.update(kNone, tgt(0), 0.0, INFINITY), std::invalid_argument);
  try {
    a.update({obs(0, 10), obs(0, -2)}, tgt(0), 0.0, 0.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle 1"), std::string::npos) << e.what();
  }
  AvoidanceParams p;
  p.reactive_range_m = 50;
  EXPECT_THROW(Avoider{p}, std::invalid_argument);
}

// ---------------- turn latch (our addition, near_turn_latch) ----------------

TEST(Avoider, TurnLatchKeepsTheFirstNearTurnForTheEncounter) {
  Avoider a;  // near_turn_latch: true by default
  AvoidanceOutput r = a.update({obs(0, 30)}, tgt(-20), 0.0, 0.0);
  ASSERT_EQ(r.method, Method::kBkFuzzy);
  EXPECT_EQ(a.latchedTurnDirection(), 0);  // BK does not latch
  const double bk = degS(r);
  r = a.update({obs(-5, 15)}, tgt(0), 0.0, 0.1);  // (6.19): obstacle to port -> starboard
  EXPECT_NEAR(degS(r), 8.0, 1e-12);
  EXPECT_EQ(r.turn_direction, 1);
  EXPECT_FALSE(r.turn_corrected);
  r = a.update({obs(5, 15)}, tgt(0), 0.0, 0.2);  // the centroid flipped sides: law says port
  EXPECT_NEAR(degS(r), 8.0, 1e-12);              // magnitude of (6.18), latched sign
  EXPECT_TRUE(r.turn_corrected);
  r = a.update({obs(0, 15, 80)}, tgt(-20), 0.0, 0.3);  // (6.20) unbounded, target to port
  EXPECT_EQ(r.method, Method::kUnbounded);
  EXPECT_NEAR(degS(r), 6.0, 1e-12);
  r = a.update({obs(0, 30)}, tgt(-20), 0.0, 0.4);  // back to BK: its section choice unchanged
  EXPECT_EQ(r.method, Method::kBkFuzzy);
  EXPECT_NEAR(degS(r), bk, 1e-12);
  EXPECT_EQ(a.latchedTurnDirection(), 1);   // still the same encounter
  r = a.update(kNone, tgt(-20), 0.0, 0.5);  // the obstacle left: gradual releases the latch
  EXPECT_EQ(r.method, Method::kGradual);
  EXPECT_EQ(a.latchedTurnDirection(), 0);
  r = a.update({obs(5, 15)}, tgt(0), 0.0, 20.0);  // a new encounter chooses again
  EXPECT_NEAR(degS(r), -8.0, 1e-12);
  EXPECT_EQ(r.turn_direction, -1);
}

TEST(Avoider, TurnLatchOffGivesTheThesisLaws) {
  Avoider a(lawsOnly());
  a.update({obs(-5, 15)}, tgt(0), 0.0, 0.0);
  const AvoidanceOutput r = a.update({obs(5, 15)}, tgt(0), 0.0, 0.1);
  EXPECT_NEAR(degS(r), -8.0, 1e-12);
  EXPECT_EQ(r.turn_direction, 0);
  EXPECT_FALSE(r.turn_corrected);
  EXPECT_EQ(a.latchedTurnDirection(), 0);
}

TEST(Avoider, TurnLatchReleasedByEmergencyModeAndParamFromYaml) {
  Avoider a;
  a.update({obs(-5, 15)}, tgt(0), 0.0, 0.0);
  EXPECT_EQ(a.latchedTurnDirection(), 1);
  ASSERT_TRUE(a.update({obs(0, 9)}, tgt(0), 0.0, 0.1).emergency_request);
  EXPECT_EQ(a.latchedTurnDirection(), 0);
  a.declineEmergency(0.2);
  a.update({obs(5, 15)}, tgt(0), 0.0, 0.3);
  EXPECT_EQ(a.latchedTurnDirection(), -1);
  a.setAutonomous(false);  // leaving the autonomous modes ends the encounter
  EXPECT_EQ(a.latchedTurnDirection(), 0);
  EXPECT_FALSE(paramsFromYamlString("near_turn_latch: false").near_turn_latch);
  EXPECT_TRUE(paramsFromYamlString("{}").near_turn_latch);
  EXPECT_THROW(paramsFromYamlString("near_turn_latch: 3"), std::invalid_argument);
}

// ---------------- emergency corridor (our reading of 6.3.4) ----------------

TEST(Avoider, CorridorTestLateralExtent) {
  const double w = 2.5;
  EXPECT_TRUE(inEmergencyCorridor(obs(0, 9), w));
  EXPECT_TRUE(inEmergencyCorridor(obs(15, 9), w));   // 9 sin 15 = 2.33 m
  EXPECT_FALSE(inEmergencyCorridor(obs(17, 9), w));  // 2.63 m
  EXPECT_FALSE(inEmergencyCorridor(obs(-17, 9), w));
  // Measured in campaign world 0 (seed 1): a hull corner at the starboard edge of the field of
  // view, 9.4 m, bearings 26-29.2 deg: 4.1-4.6 m abeam of the path.
  EXPECT_FALSE(inEmergencyCorridor(obs(27.6, 9.4, 3.2), w));
  EXPECT_TRUE(inEmergencyCorridor(obs(27.6, 9.4, 3.2), 5.0));
  // A wide hull whose centroid is off the path but whose extent covers the bow.
  EXPECT_TRUE(inEmergencyCorridor(obs(25, 9, 60), w));
  // Explicit bounds override the centred extent.
  Obstacle o = obs(25, 9, 60);
  o.bearing_min_rad = 20 * kDeg;
  o.bearing_max_rad = 30 * kDeg;
  EXPECT_FALSE(inEmergencyCorridor(o, w));
  o.bearing_min_rad = -1 * kDeg;
  EXPECT_TRUE(inEmergencyCorridor(o, w));
  // Behind the beam: never; partly behind: the part ahead counts.
  EXPECT_FALSE(inEmergencyCorridor(obs(150, 3, 20), w));
  EXPECT_TRUE(inEmergencyCorridor(obs(85, 2.4, 20), w));  // 2.4 m at the beam, reaches 75 deg
  EXPECT_FALSE(inEmergencyCorridor(obs(85, 3, 2), w));
  EXPECT_TRUE(inEmergencyCorridor(obs(0, 0), 0.0));
  EXPECT_THROW(inEmergencyCorridor(obs(0, 9), -1.0), std::invalid_argument);
  EXPECT_THROW(inEmergencyCorridor(obs(0, 9), NAN), std::invalid_argument);
}

TEST(Avoider, GapBetweenTwoHullsNoEmergencyShipAheadStops) {
  // 15 m gap, vehicle centred: both hulls 7.5 m abeam, seen at 9 m and 28-40 deg, after the
  // reactive method has acted on them at 15 m.
  Avoider a;
  const std::vector<Obstacle> gap{obs(-34, 9, 12), obs(34, 9, 12)};
  AvoidanceOutput r = a.update({obs(-20, 15, 8), obs(20, 15, 8)}, tgt(0), 0.0, 0.0);
  ASSERT_EQ(r.method, Method::kReactive);
  r = a.update(gap, tgt(0), 0.0, 0.05);
  EXPECT_FALSE(r.emergency_request);
  EXPECT_EQ(r.method, Method::kReactive);  // the avoidance handles it
  EXPECT_DOUBLE_EQ(r.closest_distance_m, 9.0);
  EXPECT_TRUE(std::isinf(r.emergency_distance_m));
  EXPECT_TRUE(a.emergencyArmed());
  // A ship stops across the path 8 m ahead (dynamic_obstacle_emergency).
  r = a.update({obs(-34, 9, 12), obs(5, 8, 50)}, tgt(0), 0.0, 0.1);
  EXPECT_TRUE(r.emergency_request);
  EXPECT_DOUBLE_EQ(r.emergency_distance_m, 8.0);
  // The literal reading: the gap itself stops the vehicle.
  AvoidanceParams p;
  p.emergency_corridor = false;
  Avoider lit(p);
  lit.update({obs(-20, 15, 8), obs(20, 15, 8)}, tgt(0), 0.0, 0.0);
  r = lit.update(gap, tgt(0), 0.0, 0.05);
  EXPECT_TRUE(r.emergency_request);
  EXPECT_DOUBLE_EQ(r.emergency_distance_m, 9.0);
  // A wider corridor (half width 6 m) also counts these hulls.
  p.emergency_corridor = true;
  p.emergency_corridor_half_width_m = 6.0;
  Avoider wide(p);
  wide.update({obs(-20, 15, 8), obs(20, 15, 8)}, tgt(0), 0.0, 0.0);
  EXPECT_TRUE(wide.update(gap, tgt(0), 0.0, 0.05).emergency_request);
}

TEST(Avoider, ObstacleEmergingInsideTheDangerZoneStops) {
  // dynamic_obstacle_emergency: the crossing ship appears at 9.4 m at the port edge of the field
  // of view (bearings -30 .. -25 deg, 4-4.7 m off the path) with nothing avoided before: it has
  // not been steered clear of, so it counts although it is outside the corridor.
  const Obstacle ship = obs(-27.5, 9.4, 5);
  ASSERT_FALSE(inEmergencyCorridor(ship, 2.5));
  Avoider a;
  EXPECT_EQ(a.update(kNone, tgt(0), 0.0, 0.0).method, Method::kNone);
  AvoidanceOutput r = a.update({ship}, tgt(0), 0.0, 0.05);
  EXPECT_TRUE(r.emergency_request);
  EXPECT_DOUBLE_EQ(r.emergency_distance_m, 9.4);
  // The same in a BK-only encounter (seen at 30 m, not yet reactive).
  Avoider b;
  b.update({obs(20, 30)}, tgt(0), 0.0, 0.0);
  EXPECT_TRUE(b.update({obs(20, 30), ship}, tgt(0), 0.0, 0.05).emergency_request);
  // After the reactive method acted in the encounter, the same detection is left to it.
  Avoider c;
  ASSERT_EQ(c.update({obs(-27.5, 15, 5)}, tgt(0), 0.0, 0.0).method, Method::kReactive);
  r = c.update({ship}, tgt(0), 0.0, 0.05);
  EXPECT_FALSE(r.emergency_request);
  EXPECT_EQ(r.method, Method::kReactive);
  // ... also after a short break of the encounter (campaign world 0: one ping without an
  // obstacle within 40 m, the gradual manoeuvre turns back, the hull corner shows at 9.6 m).
  EXPECT_EQ(c.update(kNone, tgt(25), 0.0, 0.5).method, Method::kGradual);
  EXPECT_FALSE(c.update({ship}, tgt(25), 0.0, 1.0).emergency_request);
  // ... until the memory of 30 s without the reactive method ran out: an obstacle emerging
  // then counts again.
  c.update(kNone, tgt(0), 0.0, 10.0);
  c.update({obs(20, 30)}, tgt(0), 0.0, 30.9);                                        // BK only
  EXPECT_FALSE(c.update({obs(20, 30), ship}, tgt(0), 0.0, 31.0).emergency_request);  // 30 s after
  Avoider d;
  d.update({obs(-27.5, 15, 5)}, tgt(0), 0.0, 0.0);
  d.update(kNone, tgt(0), 0.0, 10.0);
  d.update({obs(20, 30)}, tgt(0), 0.0, 30.0);
  EXPECT_TRUE(d.update({obs(20, 30), ship}, tgt(0), 0.0, 30.1).emergency_request);
  // A mode change clears the memory.
  Avoider e;
  e.update({obs(-27.5, 15, 5)}, tgt(0), 0.0, 0.0);
  e.setAutonomous(false);
  e.setAutonomous(true);
  EXPECT_TRUE(e.update({ship}, tgt(0), 0.0, 0.1).emergency_request);
}

TEST(Avoider, CorridorRearmUsesObstaclesInTheCorridor) {
  Avoider a;  // re-arm: nothing in the corridor within 12 m for 5 s
  ASSERT_TRUE(a.update({obs(0, 9)}, tgt(0), 0.0, 0.0).emergency_request);
  a.declineEmergency(0.5);
  double t = 0.5;
  // The obstacle is now abeam at 6 m (out of the corridor): the corridor is clear, re-armed
  // after 5 s, and abeam it does not fire.
  for (; t < 6.0; t += 0.1) EXPECT_FALSE(a.update({obs(60, 6)}, tgt(0), 0.0, t).emergency_request);
  EXPECT_TRUE(a.emergencyArmed());
  EXPECT_TRUE(a.update({obs(2, 9)}, tgt(0), 0.0, t).emergency_request);  // back in the path
}

TEST(Avoider, CorridorParamsFromYamlAndBadBounds) {
  const AvoidanceParams p =
      paramsFromYamlString("emergency_corridor: false\nemergency_corridor_half_width_m: 4");
  EXPECT_FALSE(p.emergency_corridor);
  EXPECT_DOUBLE_EQ(p.emergency_corridor_half_width_m, 4.0);
  EXPECT_THROW(paramsFromYamlString("emergency_corridor_half_width_m: -1"), std::invalid_argument);
  EXPECT_THROW(paramsFromYamlString("emergency_corridor: maybe"), std::invalid_argument);
  EXPECT_DOUBLE_EQ(
      paramsFromYamlString("emergency_reactive_memory_s: 12").emergency_reactive_memory_s, 12.0);
  EXPECT_THROW(paramsFromYamlString("emergency_reactive_memory_s: -1"), std::invalid_argument);
  Avoider a;
  Obstacle o = obs(0, 9);
  o.bearing_min_rad = 0.1;  // only one bound
  EXPECT_THROW(a.update({o}, tgt(0), 0.0, 0.0), std::invalid_argument);
  o.bearing_max_rad = 0.0;  // min > max
  EXPECT_THROW(a.update({o}, tgt(0), 0.0, 0.0), std::invalid_argument);
  o.bearing_max_rad = INFINITY;
  EXPECT_THROW(a.update({o}, tgt(0), 0.0, 0.0), std::invalid_argument);
}
