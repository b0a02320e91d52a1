// Static tension of the ANCF cable against an independent elastic-catenary solver.
#include "elastic_catenary.h"
#include "hrov_tether/tether_cable.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace hrov_tether;
using hrov_tether_test::ElasticCatenary;
using hrov_tether_test::StrainLaw;

namespace {

struct Outcome {
  Eigen::Vector3d f_vehicle, f_ship;
  hrov_tether_test::CatenaryResult ref;
  double lowest_z;
};

// Ship at the origin, attachment point at (0, h, v) (east h, depth v), cable in the y-z plane,
// vehicle yaw 90 deg (slope [0 1 0], (5.22)), no current. `base` sets the end condition and the
// strain law; the reference catenary uses the same strain law.
Outcome solve(double h, double v, int elements,
              const Eigen::Vector3d& ship_slope = Eigen::Vector3d(0, 1, 0),
              double grading = TetherParams().element_grading, TetherParams p = TetherParams()) {
  p.inflow_m_s.setZero();
  p.elements = elements;
  p.element_grading = grading;
  p.ship_slope = ship_slope.normalized();
  TetherCable cable(p);
  VehicleState veh;
  veh.yaw_rad = M_PI / 2;
  veh.position_ned << 0.0, h + 0.228, v;  // CG ahead of the attachment r_c = [-0.228 0 0]
  EXPECT_NEAR((cable.attachmentPoint(veh) - Eigen::Vector3d(0, h, v)).norm(), 0.0, 1e-12);
  const StaticSolveReport rep = cable.initialize(Eigen::Vector3d::Zero(), veh);
  EXPECT_TRUE(rep.converged);
  const StrainLaw law =
      p.axial_strain == AxialStrain::kGreen ? StrainLaw::kGreen : StrainLaw::kLinear;
  ElasticCatenary cat(p.length_m, p.submergedWeightPerLength(), p.axialStiffness(), law);
  return Outcome{cable.vehicleForceNed(), cable.shipForceNed(), cat.solve(h, v), cable.lowestZ()};
}

// The thesis's model: ends clamped as (5.22), Green strain eps11 of (5.3).
TetherParams thesisModel() {
  TetherParams p;
  p.end_condition = EndCondition::kClamped;
  p.axial_strain = AxialStrain::kGreen;
  return p;
}

// Tension at the vehicle of the default model, no current, attachment point at horizontal
// distance h on the given bearing from the ship (vehicle heading along the bearing) and depth v.
double tensionOnBearing(double bearing_deg, double h, double v,
                        const TetherParams& base = TetherParams()) {
  TetherParams p = base;
  p.inflow_m_s.setZero();
  TetherCable cable(p);
  VehicleState veh;
  veh.yaw_rad = bearing_deg * M_PI / 180.0;
  const Eigen::Vector3d u(std::cos(veh.yaw_rad), std::sin(veh.yaw_rad), 0.0);
  veh.position_ned = (h + 0.228) * u + Eigen::Vector3d(0, 0, v);
  EXPECT_NEAR((cable.attachmentPoint(veh) - (h * u + Eigen::Vector3d(0, 0, v))).norm(), 0.0, 1e-9);
  EXPECT_TRUE(cable.initialize(Eigen::Vector3d::Zero(), veh).converged);
  // Pulls the vehicle back towards the ship, pinned in the vertical plane of the bearing (the
  // clamped ship end of (5.22) points east whatever the bearing, so that cable leaves it).
  const Eigen::Vector3d f = cable.vehicleForceNed();
  if (p.end_condition == EndCondition::kPinned) {
    EXPECT_LT(std::abs(f.x() * u.y() - f.y() * u.x()), 1e-6 * f.norm());
  }
  EXPECT_LT(f.dot(u), 0.0);
  return f.norm();
}

double catenaryTension(double h, double v, const TetherParams& p = TetherParams()) {
  const StrainLaw law =
      p.axial_strain == AxialStrain::kGreen ? StrainLaw::kGreen : StrainLaw::kLinear;
  const auto r = ElasticCatenary(p.length_m, p.submergedWeightPerLength(), p.axialStiffness(), law)
                     .solve(h, v);
  return std::hypot(r.H, r.V_end);
}

// Catenary whose lowest point is at the vehicle: horizontal tangent there (the vehicle slope of
// (5.22)), and the ship slope set to the catenary's tangent, so the clamped ends of the ANCF
// model agree with the perfectly flexible cable. a = catenary parameter H / w.
void vertexCase(double a, double* h, double* v, Eigen::Vector3d* slope) {
  const double L = 100.0;
  const double q = std::asinh(L / a);
  *h = a * q;
  *v = a * (std::cosh(q) - 1.0);
  *slope << 0.0, 1.0 / std::cosh(q), std::tanh(q);
}

double relErr(double a, double b) { return std::abs(a / b - 1.0); }

}  // namespace

TEST(StaticTension, SlackCatenaryWithinOneAndAHalfPercent) {
  double h, v;
  Eigen::Vector3d slope;
  vertexCase(30.0, &h, &v, &slope);  // chord 94 m of 100 m, deep sag
  const Outcome o = solve(h, v, 6, slope);
  const double eH = relErr(-o.f_vehicle.y(), o.ref.H), eV = relErr(o.f_ship.z(), o.ref.V0);
  std::printf("[slack a=30] H ANCF %.4f ref %.4f (%.2f %%); V_ship ANCF %.4f ref %.4f (%.2f %%)\n",
              -o.f_vehicle.y(), o.ref.H, 100 * eH, o.f_ship.z(), o.ref.V0, 100 * eV);
  EXPECT_LT(eH, 0.015);  // measured 0.51 % (slack) / 0.30 % (near-taut) with the default mesh
  EXPECT_LT(eV, 0.015);
  // Force at the vehicle end, relative to the tension there.
  const double T = std::hypot(o.ref.H, o.ref.V_end);
  EXPECT_LT(std::abs(o.f_vehicle.z() + o.ref.V_end) / T, 0.015);
  EXPECT_NEAR(o.lowest_z, o.ref.lowest_z, 0.5);
}

TEST(StaticTension, NearTautCatenaryWithinOneAndAHalfPercent) {
  double h, v;
  Eigen::Vector3d slope;
  vertexCase(200.0, &h, &v, &slope);  // chord 99.1 m of 100 m, H ~ 6 N, stretch 0.3 %
  const Outcome o = solve(h, v, 6, slope);
  const double eH = relErr(-o.f_vehicle.y(), o.ref.H), eV = relErr(o.f_ship.z(), o.ref.V0);
  std::printf(
      "[near-taut a=200] H ANCF %.4f ref %.4f (%.2f %%); V_ship ANCF %.4f ref %.4f (%.2f %%)\n",
      -o.f_vehicle.y(), o.ref.H, 100 * eH, o.f_ship.z(), o.ref.V0, 100 * eV);
  EXPECT_LT(eH, 0.015);  // measured 0.51 % (slack) / 0.30 % (near-taut) with the default mesh
  EXPECT_LT(eV, 0.015);
  // The elasticity matters here: the inextensible catenary's H is far off.
  ElasticCatenary stiff(100.0, TetherParams().submergedWeightPerLength(), 1e12, StrainLaw::kLinear);
  EXPECT_GT(relErr(stiff.solve(h, v).H, o.ref.H), 0.05);
}

TEST(StaticTension, ForceBalanceAndSymmetry) {
  const Outcome o = solve(90.0, 10.0, 6);
  const double W = TetherParams().submergedWeightPerLength() * 100.0;
  EXPECT_NEAR(o.f_vehicle.z() + o.f_ship.z(), W, 1e-6);    // the ends carry the weight
  EXPECT_NEAR(o.f_vehicle.y() + o.f_ship.y(), 0.0, 1e-6);  // no current: no net horizontal load
  EXPECT_NEAR(o.f_vehicle.x(), 0.0, 1e-9);                 // stays in its plane
}

TEST(StaticTension, ConvergenceWithThesisBoundaryConditions) {
  // (5.22) clamps both ends horizontally (ship [0 1 0], vehicle heading), which the catenary
  // does not have; with equal elements the bending boundary layer (sqrt(EI/T) ~ 0.6 m) is not
  // resolved by 16.7 m elements, so 6 elements give more sag than the flexible cable and the
  // error decreases like 1/N.
  const double cases[2][2] = {{90.0, 10.0}, {99.0, 5.0}};
  for (const auto& c : cases) {
    double err[3];
    const int ns[3] = {6, 12, 24};
    for (int k = 0; k < 3; ++k) {
      const Outcome o = solve(c[0], c[1], ns[k], Eigen::Vector3d(0, 1, 0), 1.0, thesisModel());
      err[k] = relErr(o.f_vehicle.norm(), std::hypot(o.ref.H, o.ref.V_end));
      std::printf(
          "[thesis BC h=%.0f v=%.0f] %2d equal elements: |F| %.4f N, catenary %.4f N, error %.2f "
          "%%\n",
          c[0], c[1], ns[k], o.f_vehicle.norm(), std::hypot(o.ref.H, o.ref.V_end), 100 * err[k]);
    }
    EXPECT_LT(err[1], err[0]);
    EXPECT_LT(err[2], err[1]);
    EXPECT_LT(err[0], 0.20);
    EXPECT_LT(err[2], 0.05);
  }
}

TEST(StaticTension, GradedElementsResolveTheClampsOfTheThesisModel) {
  // With the thesis's clamped ends (EndCondition::kClamped, Green strain), graded elements
  // (2 m at the ends, 32 m legs, 16 m at mid-span: element_grading 16, sag_refinement 2) against
  // the same cases: the clamp error of the equal elements is cut by more than half (measured
  // 11.5 -> 2.3 % and 18.1 -> 2.1 %), and refining the graded mesh converges further.
  const double cases[2][2] = {{90.0, 10.0}, {99.0, 5.0}};
  const TetherParams t = thesisModel();
  for (const auto& c : cases) {
    const double ref = catenaryTension(c[0], c[1], t);
    const double e_uniform =
        relErr(solve(c[0], c[1], 6, Eigen::Vector3d(0, 1, 0), 1.0, t).f_vehicle.norm(), ref);
    const double e6 =
        relErr(solve(c[0], c[1], 6, Eigen::Vector3d(0, 1, 0), 16.0, t).f_vehicle.norm(), ref);
    const double e12 =
        relErr(solve(c[0], c[1], 12, Eigen::Vector3d(0, 1, 0), 16.0, t).f_vehicle.norm(), ref);
    std::printf(
        "[thesis BC h=%.0f v=%.0f] error: 6 equal %.2f %%, 6 graded %.2f %%, 12 graded %.2f %%\n",
        c[0], c[1], 100 * e_uniform, 100 * e6, 100 * e12);
    EXPECT_LT(e6, 0.5 * e_uniform);
    EXPECT_LT(e6, 0.06);
    EXPECT_LT(e12, e6);
  }
}

TEST(StaticTension, NearTautInEveryDirectionMatchesTheElasticCatenary) {
  // Issue 15: chord / length 0.5 .. 1.03, the regime of the 50 N emergency, on eight bearings
  // from the ship, default model (pinned ends, engineering strain) against Irvine's elastic
  // catenary (linear law, EA = 2010.6 N), no current. Before the fix (ends clamped as (5.22):
  // ship end eastward, Green strain) this test failed with a worst error of +156 % (against the
  // Green-strain catenary; west at chord 1.03: +54 %, east +0.6 %), only the east bearing close.
  // Measured now: worst 0.46 % (chord 0.5), 0.00-0.03 % from chord 0.97 on, on every bearing.
  const double depth = 6.0;
  double worst = 0.0;
  auto check = [&](double bearing, double ratio) {
    const double chord = ratio * 100.0, h = std::sqrt(chord * chord - depth * depth);
    const double ref = catenaryTension(h, depth), ours = tensionOnBearing(bearing, h, depth);
    const double e = ours / ref - 1.0;
    std::printf("[bearing %3.0f chord/L %.2f] ANCF %8.4f N, catenary %8.4f N: %+.2f %%\n", bearing,
                ratio, ours, ref, 100 * e);
    worst = std::max(worst, std::abs(e));
  };
  for (const double ratio : {0.5, 0.8, 0.9, 0.95, 0.97, 0.99, 1.0, 1.01, 1.02, 1.03})
    check(0.0, ratio);
  for (double bearing = 45.0; bearing < 360.0; bearing += 45.0)
    for (const double ratio : {0.97, 1.01, 1.03}) check(bearing, ratio);
  std::printf("worst |error| %.2f %%\n", 100 * worst);
  EXPECT_LT(worst, 0.03);
}

TEST(StaticTension, TheThesisEndConditionsOverTensionTheNearTautCableOffEast) {
  // Why the default is not (5.22): the clamped ship end points east whatever the bearing of the
  // vehicle, and both clamped slopes are unit vectors, i.e. zero axial strain at the ends. At
  // chord / length 1.02 the thesis model agrees with its own (Green-strain) catenary only on
  // the east bearing (measured +0.5 %), and is far above it on the others (north +28.9 %, west
  // +83.0 %).
  const TetherParams t = thesisModel();
  const double depth = 6.0, h = std::sqrt(102.0 * 102.0 - depth * depth);
  const double ref = catenaryTension(h, depth, t);
  const double east = tensionOnBearing(90.0, h, depth, t),
               west = tensionOnBearing(270.0, h, depth, t);
  const double north = tensionOnBearing(0.0, h, depth, t);
  std::printf("[thesis BC chord 102 m] catenary %.3f N: east %.3f, north %.3f, west %.3f N\n", ref,
              east, north, west);
  EXPECT_LT(relErr(east, ref), 0.10);
  EXPECT_GT(north / ref, 1.15);
  EXPECT_GT(west / ref, 1.5);
  // The strain laws differ by (1 + eps)(1 + eps / 2) in tension: Green is 3 % above the
  // engineering law at 2 % stretch, the catenaries of both laws show it.
  EXPECT_NEAR(catenaryTension(h, depth, t) / catenaryTension(h, depth), 1.03, 0.005);
}

TEST(StaticTension, DefaultMeshCloseToTheConvergedModelOnThePeerCases) {
  // The six geometries of the MoorDyn comparison (moordyn_compare.py: ship at the origin,
  // vehicle north of it, yaw 0, with the 0.2 m/s current east and without): the default 6
  // elements against the converged 24 equal ones (README "Accuracy").
  const double cases[3][2] = {{40.0, 20.0}, {70.0, 30.0}, {90.0, 10.0}};
  auto tension = [](double north, double down, const Eigen::Vector3d& u, int n, double grading,
                    double sag) {
    TetherParams p;
    p.inflow_m_s = u;
    p.elements = n;
    p.element_grading = grading;
    p.sag_refinement = sag;
    TetherCable cable(p);
    VehicleState veh;
    veh.position_ned << north, 0.0, down;
    veh.yaw_rad = 0.0;
    EXPECT_TRUE(cable.initialize(Eigen::Vector3d::Zero(), veh).converged);
    return cable.vehicleForceNed().norm();
  };
  const TetherParams d;
  double worst_default = 0.0;
  for (const double east : {0.2, 0.0}) {
    const Eigen::Vector3d u(0.0, east, 0.0);
    for (const auto& c : cases) {
      const double ref = tension(c[0], c[1], u, 24, 1.0, 1.0);
      const double e6 = tension(c[0], c[1], u, 6, d.element_grading, d.sag_refinement) / ref - 1.0;
      std::printf("[%g,0,%g U=%g] converged %.4f N: default %+.2f %%\n", c[0], c[1], u.y(), ref,
                  100 * e6);
      worst_default = std::max(worst_default, std::abs(e6));
    }
  }
  EXPECT_LT(worst_default, 0.03);
}

TEST(StaticTension, DisconnectGivesExactlyZeroForce) {
  TetherParams p;
  p.inflow_m_s.setZero();
  TetherCable cable(p);
  VehicleState veh;
  veh.position_ned << 0, 80, 20;
  veh.yaw_rad = M_PI / 2;
  cable.initialize(Eigen::Vector3d::Zero(), veh);
  EXPECT_GT(cable.vehicleForceNed().norm(), 0.5);
  cable.disconnect();
  EXPECT_FALSE(cable.connected());
  EXPECT_EQ(cable.vehicleForceNed(), Eigen::Vector3d::Zero());
  for (int i = 0; i < 250; ++i) {  // 5 s
    veh.position_ned.y() += 0.002;
    cable.step(veh, 0.02);
    EXPECT_EQ(cable.vehicleForceNed(), Eigen::Vector3d::Zero());
    EXPECT_EQ(cable.vehicleWrenchBody(), Vector6d::Zero());
  }
  // The free end sinks (the cable is still simulated) and the ship still carries it.
  EXPECT_GT(cable.coordinates()(6 * 6 + 2), 20.0);
  EXPECT_GT(cable.shipForceNed().norm(), 0.1);
  EXPECT_TRUE(cable.isFinite());
  // Reconnecting re-solves the static shape at the vehicle.
  const auto rep = cable.connect(veh);
  EXPECT_TRUE(rep.converged);
  EXPECT_NEAR((cable.coordinates().segment<3>(36) - cable.attachmentPoint(veh)).norm(), 0.0, 1e-12);
  EXPECT_GT(cable.vehicleForceNed().norm(), 0.5);
}
