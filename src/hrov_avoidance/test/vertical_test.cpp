// Vertical avoidance (vertical.h): the over / under / around decision, the heave probing and the
// pass, on a kinematic vehicle in front of a wall seen by a synthetic +-7.5 deg fan.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hrov_avoidance/avoider.h"
#include "hrov_avoidance/params.h"
#include "hrov_avoidance/vertical.h"

using hrov_avoidance::Obstacle;
using hrov_avoidance::VerticalAvoider;
using hrov_avoidance::VerticalDecision;
using hrov_avoidance::VerticalInput;
using hrov_avoidance::VerticalOutput;
using hrov_avoidance::VerticalParams;
using hrov_avoidance::VerticalPhase;

namespace {

// A wall across the path (north = wall_n .. wall_n + thickness, |east| <= half_width) between
// depths top and bottom, seen by a fan of +-7.5 deg at the vehicle's depth up to 60 m.
struct Wall {
  double wall_n = 40.0, thickness = 10.0, half_width = 200.0, top = 0.0, bottom = 20.0;
  bool seen(double n, double z, double* r) const {
    *r = wall_n - n;
    if (*r <= 0.0 || *r > 60.0) return false;
    const double h = *r * std::tan(7.5 * M_PI / 180.0);
    return z + h >= top && z - h <= bottom;
  }
  bool inside(double n, double z) const {
    return n >= wall_n && n <= wall_n + thickness && z >= top && z <= bottom;
  }
};

VerticalParams on() {
  VerticalParams p;
  p.enabled = true;
  return p;
}

// The wall as the sonar sees it: one obstacle filling the 60 deg fan.
std::vector<Obstacle> detections(const Wall& w, double n, double z) {
  double r;
  if (!w.seen(n, z, &r)) return {};
  Obstacle o;
  o.distance_m = r;
  o.bearing_rad = 0.0;
  o.bearing_min_rad = -30.0 * M_PI / 180.0;
  o.bearing_max_rad = 30.0 * M_PI / 180.0;
  return {o};
}

struct Flight {
  bool collided = false, reached = false;
  double min_clearance = 1e9, depth_at_wall = 0.0, time = 0.0;
  VerticalDecision first = VerticalDecision::kNone;
  double max_depth = 0.0, min_depth = 1e9;
  double reported_clearance = NAN;     // VerticalOutput::clearance_m while passing (smallest)
  bool clearance_before_free = false;  // a clearance reported while still probing
};

// Kinematic closed loop: depth follows the reference at <= 0.25 m/s, surge 0.5 m/s on the
// mission (0.3 m/s while passing), 0 while probing; goal 100 m north at the mission depth z0.
Flight fly(VerticalAvoider& v, const Wall& w, double z0, double seabed) {
  Flight run;
  double n = 0.0, z = z0, t = 0.0;
  const double dt = 0.1;
  for (int k = 0; k < 20000 && n < 100.0; ++k, t += dt) {
    const std::vector<Obstacle> obs = detections(w, n, z);
    VerticalInput in;
    in.time_s = t;
    in.north = n;
    in.depth = z;
    in.altitude = seabed - z;
    in.encounter = !obs.empty() && obs[0].distance_m <= 40.0;
    in.closest_m = obs.empty() ? INFINITY : obs[0].distance_m;
    in.horizontally_blocked = in.encounter;  // the wall fills every section
    in.obstacles = &obs;
    const VerticalOutput out = v.update(in);
    if (out.decided && run.first == VerticalDecision::kNone) run.first = out.decision;
    if (out.phase == VerticalPhase::kPass && std::isfinite(out.clearance_m))
      run.reported_clearance = std::isfinite(run.reported_clearance)
                                   ? std::min(run.reported_clearance, out.clearance_m)
                                   : out.clearance_m;
    if (out.phase == VerticalPhase::kHeave && std::isfinite(out.clearance_m))
      run.clearance_before_free = true;
    double zref = z0, u = 0.5;
    if (out.active) {
      zref = out.depth_ref_m;
      u = out.surge_ref_m_s;
    } else if (in.encounter) {
      u = 0.0;  // around is not modelled here: the horizontal methods would turn
      if (out.decision == VerticalDecision::kAround) break;
    }
    z += std::max(-0.25 * dt, std::min(0.25 * dt, zref - z));
    n += u * dt;
    run.collided = run.collided || w.inside(n, z) || z >= seabed;
    if (n >= w.wall_n && n <= w.wall_n + w.thickness) {
      const double c = z > w.bottom ? z - w.bottom : w.top - z;
      run.min_clearance = std::min(run.min_clearance, c);
      run.depth_at_wall = z;
    }
    run.max_depth = std::max(run.max_depth, z);
    run.min_depth = std::min(run.min_depth, z);
  }
  run.reached = n >= 100.0;
  run.time = t;
  return run;
}

}  // namespace

TEST(Vertical, DisabledDoesNothing) {
  VerticalAvoider v;  // default: off
  Wall w;
  const Flight r = fly(v, w, 8.0, 80.0);
  EXPECT_EQ(r.first, VerticalDecision::kNone);
  EXPECT_FALSE(r.reached);
}

TEST(Vertical, IceWallWithFreeWaterUnderItsKeelIsPassedUnder) {
  VerticalAvoider v(on());
  Wall w;  // surface to 20 m, 400 m wide
  const Flight r = fly(v, w, 8.0, 80.0);
  EXPECT_EQ(r.first, VerticalDecision::kUnder);
  EXPECT_TRUE(r.reached);
  EXPECT_FALSE(r.collided);
  EXPECT_GE(r.min_clearance, 3.0 - 1e-6);  // keel_margin_m
  EXPECT_LT(r.max_depth, 30.0);            // no deeper than needed (probing in 1 m steps)
}

// The clearance the avoidance reports (console, issue 21) is what the fan proved: at least the
// keel margin, never more than the true clearance under the keel / over the deck, and none is
// claimed while the vehicle is still probing.
TEST(Vertical, ReportedClearanceIsAProvenLowerBound) {
  for (const bool under : {true, false}) {
    VerticalAvoider v(on());
    Wall w;
    double z0 = 8.0, seabed = 80.0;
    if (!under) {
      w.top = 35.0;
      w.bottom = 50.0;
      z0 = 40.0;
      seabed = 50.0;
    }
    const Flight r = fly(v, w, z0, seabed);
    ASSERT_TRUE(r.reached) << (under ? "under" : "over");
    ASSERT_TRUE(std::isfinite(r.reported_clearance)) << (under ? "under" : "over");
    EXPECT_FALSE(r.clearance_before_free);
    EXPECT_GE(r.reported_clearance, 3.0 - 1e-6);             // keel_margin_m
    EXPECT_LE(r.reported_clearance, r.min_clearance + 0.5);  // + depth_tolerance_m
  }
}

TEST(Vertical, LowWreckWithWaterAboveIsPassedOver) {
  VerticalAvoider v(on());
  Wall w;
  w.top = 35.0;
  w.bottom = 50.0;  // on the seabed at 50 m: no way under
  const Flight r = fly(v, w, 40.0, 50.0);
  EXPECT_EQ(r.first, VerticalDecision::kOver);
  EXPECT_TRUE(r.reached);
  EXPECT_FALSE(r.collided);
  EXPECT_GE(r.min_clearance, 3.0 - 1e-6);
  EXPECT_GE(r.min_depth, 1.0);
}

TEST(Vertical, NoVerticalWayGoesAround) {
  VerticalAvoider v(on());
  Wall w;
  w.top = 0.0;
  w.bottom = 50.0;  // from the surface to the seabed
  const Flight r = fly(v, w, 20.0, 50.0);
  EXPECT_FALSE(r.collided);
  EXPECT_FALSE(r.reached);
  // Under looked feasible (altitude 30 m) and was probed, then given up at the seabed margin.
  EXPECT_EQ(r.first, VerticalDecision::kUnder);
  EXPECT_LE(r.max_depth, 47.0 + 0.5);
}

TEST(Vertical, HorizontalWayFreeKeepsTheThesisMethods) {
  VerticalAvoider v(on());
  Wall w;
  std::vector<Obstacle> obs = detections(w, 5.0, 8.0);
  VerticalInput in;
  in.depth = 8.0;
  in.altitude = 70.0;
  in.encounter = true;
  in.closest_m = 35.0;
  in.horizontally_blocked = false;  // BK has a free section
  in.obstacles = &obs;
  for (int k = 0; k < 50; ++k) {
    in.time_s = 0.1 * k;
    const VerticalOutput out = v.update(in);
    EXPECT_FALSE(out.active);
    EXPECT_EQ(out.decision, VerticalDecision::kNone);
  }
}

TEST(Vertical, ShortObstacleWithBothEdgesSeenIsCheaperAround) {
  VerticalAvoider v(on());
  Obstacle o;
  o.distance_m = 30.0;
  o.bearing_min_rad = -0.1;
  o.bearing_max_rad = 0.1;  // 6 m wide, both edges inside the fan
  std::vector<Obstacle> obs{o};
  VerticalInput in;
  in.depth = 10.0;
  in.altitude = 50.0;
  in.encounter = in.horizontally_blocked = true;
  in.closest_m = 30.0;
  in.obstacles = &obs;
  const VerticalOutput out = v.update(in);
  EXPECT_TRUE(out.decided);
  EXPECT_EQ(out.decision, VerticalDecision::kAround);
  EXPECT_FALSE(out.active);
  EXPECT_LT(out.cost_around, out.cost_under);
  // The same obstacle reaching both edges of the fan: around gets the unknown penalty.
  VerticalAvoider v2(on());
  obs[0].bearing_min_rad = -0.52;
  obs[0].bearing_max_rad = 0.52;
  const VerticalOutput o2 = v2.update(in);
  EXPECT_EQ(o2.decision, VerticalDecision::kUnder);
  EXPECT_GT(o2.cost_around, o2.cost_under);
  // Voxels of the OctoMap layer at the vehicle's depth widen the remembered extent.
  VerticalAvoider v3(on());
  obs[0].bearing_min_rad = -0.1;
  obs[0].bearing_max_rad = 0.1;
  std::vector<Eigen::Vector3d> vox{{30.0, 15.0, 10.0}, {30.0, -15.5, 10.5}, {30.0, -60.0, 30.0}};
  in.voxels = &vox;
  VerticalOutput o3;
  v3.costs(in, 30.0, o3);
  EXPECT_NEAR(o3.cost_around, 2.0 * (std::hypot(30.0, 15.0 + 2.5) - 30.0), 1e-9);
  // A remembered voxel beyond the fan's edge: the obstacle may go on (penalty on that side).
  vox.push_back({30.0, 40.0, 10.0});
  v3.costs(in, 30.0, o3);
  EXPECT_NEAR(o3.cost_around, 2.0 * (std::hypot(30.0, 15.5 + 2.5) - 30.0), 1e-9);
}

TEST(Vertical, DepthLimitsMakeAnOptionInfeasible) {
  VerticalAvoider v(on());
  VerticalInput in;
  in.depth = 5.0;
  in.altitude = NAN;  // unknown: only the depth rating bounds under
  VerticalOutput out;
  v.costs(in, 30.0, out);
  EXPECT_TRUE(std::isinf(out.cost_over));  // 5 - 30 tan 7.5 - 3 < 1 m
  const double dz = 30.0 * std::tan(7.5 * M_PI / 180.0) + 3.0;
  EXPECT_NEAR(out.cost_under, 2.0 * 2.0 * dz, 1e-9);
  in.depth = 95.0;
  v.costs(in, 30.0, out);
  EXPECT_TRUE(std::isinf(out.cost_under));  // beyond max_depth_m 100
  in.depth = 40.0;
  in.altitude = 8.0;
  v.costs(in, 30.0, out);
  EXPECT_TRUE(std::isinf(out.cost_under));  // seabed margin
  EXPECT_TRUE(std::isfinite(out.cost_over));
}

TEST(Vertical, ParamsAreValidatedAndReadFromYaml) {
  VerticalParams p = on();
  p.keel_margin_m = -1.0;
  try {
    VerticalAvoider v(p);
    FAIL() << "accepted a negative margin";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vertical.keel_margin_m = -1"), std::string::npos)
        << e.what();
  }
  p = on();
  p.max_depth_m = 150.0;
  EXPECT_THROW(VerticalAvoider{p}, std::invalid_argument);
  const hrov_avoidance::AvoidanceParams a = hrov_avoidance::paramsFromYamlString(
      "avoidance: {vertical: {enabled: true, keel_margin_m: 4.5}}");
  EXPECT_TRUE(a.vertical.enabled);
  EXPECT_EQ(a.vertical.keel_margin_m, 4.5);
  EXPECT_FALSE(hrov_avoidance::paramsFromYamlString("avoidance: {}").vertical.enabled);
  try {
    hrov_avoidance::paramsFromYamlString("avoidance: {vertical: {keel_margn_m: 4.5}}");
    FAIL() << "accepted a typo";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vertical.keel_margn_m"), std::string::npos) << e.what();
  }
}

// The operator's report (hrov/avoidance/vertical): decision, phase, costs with +inf as null,
// the clearance (null until proven) and the note with its quotes escaped.
TEST(Vertical, ReportJsonNamesTheDecisionCostsAndClearance) {
  VerticalOutput o;
  o.decision = VerticalDecision::kUnder;
  o.phase = VerticalPhase::kPass;
  o.active = true;
  o.cost_around = 82.9;
  o.cost_under = 33.1;
  o.depth_ref_m = 23.5;
  o.range_m = 20.0;
  o.clearance_m = 5.6;
  o.note = "say \"under\"";
  const std::string j = verticalReportJson(o, 358.1);
  EXPECT_NE(j.find("\"t\":358.1,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"decision\":\"under\",\"phase\":\"pass\",\"active\":true"), std::string::npos)
      << j;
  EXPECT_NE(j.find("\"cost_around\":82.9,\"cost_under\":33.1,\"cost_over\":null"),
            std::string::npos)
      << j;
  EXPECT_NE(j.find("\"range_m\":20,\"depth_ref_m\":23.5,\"clearance_m\":5.6"), std::string::npos)
      << j;
  EXPECT_NE(j.find("\"note\":\"say \\\"under\\\"\"}"), std::string::npos) << j;
  VerticalOutput idle;  // nothing decided: no depth reference, no clearance
  const std::string k = verticalReportJson(idle, 1.0);
  EXPECT_NE(k.find("\"depth_ref_m\":null,\"clearance_m\":null"), std::string::npos) << k;
}
