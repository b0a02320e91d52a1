// Kinematic scenario showing that the occupancy veto matters (issue: "use the OctoMap of
// obstacles so that the gradual manoeuvre does not turn the vehicle back into an obstacle that
// has just left the field of view; show in a scenario that it matters").
//
// A unicycle (surge u, yaw rate r, dt = 0.1 s) runs toward a target that lies beyond a long
// ship hull (a line of points 1 m apart). A simple sonar model detects the hull points within
// 60 m and +-30 deg as one obstacle (bearing of the visible points' centroid, distance of the
// nearest visible point, angular extent of the visible points). The "OctoMap" is the set of
// all hull points ever detected. Without the veto the gradual manoeuvre turns back toward the
// hull as soon as it left the image and the hull re-enters the field of view; with the veto
// the vehicle keeps its heading until the turning sector is free. Measured (Release):
// without veto min distance 4.0 m (the hull unseen, outside the FOV), with veto 7.9 m.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <set>
#include <vector>

#include "hrov_avoidance/avoider.h"

using namespace hrov_avoidance;

namespace {
constexpr double kDeg = M_PI / 180.0;

struct P2 {
  double n, e;
};

struct Metrics {
  bool goal_reached = false;
  double time_s = 0.0;
  double min_dist_m = 1e9;
  int reencounters = 0;  // gradual -> bk/reactive/unbounded transitions
  int emergencies = 0;
  int vetoed_steps = 0;
};

double bearingTo(const P2& from, double psi, const P2& to) {
  return wrapPi(std::atan2(to.e - from.e, to.n - from.n) - psi);
}

Metrics simulate(bool use_veto, const std::vector<P2>& hull, const P2& target, double psi0) {
  Avoider av;
  std::set<std::size_t> seen;  // indices of detected hull points (the occupancy map)
  P2 p{0.0, 0.0};
  double psi = psi0;
  if (use_veto) {
    av.setOccupancyQuery([&](double range, double lo, double hi) {
      for (std::size_t i : seen) {
        const double d = std::hypot(hull[i].n - p.n, hull[i].e - p.e);
        const double b = bearingTo(p, psi, hull[i]);
        if (d <= range && b >= lo && b <= hi) return true;
      }
      return false;
    });
  }
  Metrics m;
  Method prev = Method::kNone;
  const double dt = 0.1;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * dt;
    // Sonar model.
    std::vector<double> bs, ds;
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const double d = std::hypot(hull[i].n - p.n, hull[i].e - p.e);
      m.min_dist_m = std::min(m.min_dist_m, d);
      const double b = bearingTo(p, psi, hull[i]);
      if (d <= 60.0 && std::fabs(b) <= 30.0 * kDeg) {
        bs.push_back(b);
        ds.push_back(d);
        seen.insert(i);
      }
    }
    std::vector<Obstacle> obs;
    if (!bs.empty()) {
      Obstacle o;
      double sum = 0.0;
      for (double b : bs) sum += b;
      o.bearing_rad = sum / bs.size();
      o.distance_m = *std::min_element(ds.begin(), ds.end());
      o.extent_rad =
          *std::max_element(bs.begin(), bs.end()) - *std::min_element(bs.begin(), bs.end());
      obs.push_back(o);
    }
    const double tb = bearingTo(p, psi, target);
    const AvoidanceOutput out = av.update(obs, Target{tb, -1}, psi, t);
    if (out.emergency_request) {
      ++m.emergencies;
      av.declineEmergency(t);  // scripted operator: resume the task
    }
    if (prev == Method::kGradual &&
        (out.method == Method::kBkFuzzy || out.method == Method::kReactive ||
         out.method == Method::kUnbounded))
      ++m.reencounters;
    prev = out.method;
    m.vetoed_steps += out.vetoed;
    double u = 0.3, r = 0.0;
    if (out.active) {
      u = out.surge_ref_m_s;
      r = out.has_yaw_ref ? std::clamp(0.5 * wrapPi(out.yaw_ref_rad - psi), -0.1, 0.1)
                          : out.yaw_rate_ref_rad_s;
    } else {
      r = std::clamp(0.5 * tb, -5.0 * kDeg, 5.0 * kDeg);  // mission heading guidance
    }
    psi = wrapPi(psi + r * dt);
    p.n += u * std::cos(psi) * dt;
    p.e += u * std::sin(psi) * dt;
    if (std::hypot(target.n - p.n, target.e - p.e) < 2.0) {
      m.goal_reached = true;
      m.time_s = t;
      break;
    }
  }
  return m;
}
}  // namespace

TEST(VetoScenario, VetoKeepsTheVehicleFromTurningBackIntoTheHull) {
  // Hull along north, 6 m to starboard of the start line, from 15 m to 75 m north; the target
  // lies behind its far end, to starboard.
  std::vector<P2> hull;
  for (double n = 15.0; n <= 75.0; n += 1.0) hull.push_back({n, 6.0});
  const P2 target{95.0, 25.0};
  const Metrics off = simulate(false, hull, target, 0.0);
  const Metrics on = simulate(true, hull, target, 0.0);
  std::cout << "without veto: goal " << off.goal_reached << " t " << off.time_s << " s, min "
            << off.min_dist_m << " m, re-encounters " << off.reencounters << ", emergencies "
            << off.emergencies << "\n"
            << "with veto:    goal " << on.goal_reached << " t " << on.time_s << " s, min "
            << on.min_dist_m << " m, re-encounters " << on.reencounters << ", emergencies "
            << on.emergencies << ", vetoed steps " << on.vetoed_steps << "\n";
  EXPECT_TRUE(on.goal_reached);
  EXPECT_GT(on.vetoed_steps, 0);
  EXPECT_TRUE(off.goal_reached);
  // Without the veto the gradual turn cuts back across the hull's end, out of the sonar's
  // view: the closest approach drops well below the emergency range without any detection.
  EXPECT_LT(off.min_dist_m, 5.0);
  EXPECT_EQ(off.emergencies, 0);
  // With the veto the vehicle passes the hull's end first: >= 2 m more clearance.
  EXPECT_GT(on.min_dist_m, off.min_dist_m + 2.0);
  EXPECT_LE(on.reencounters, off.reencounters);
}
