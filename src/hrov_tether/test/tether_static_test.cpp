// Static tension of the ANCF cable against an independent elastic-catenary solver.
#include "elastic_catenary.h"
#include "hrov_tether/tether_cable.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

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
  p.adaptive_mesh = false;  // the thesis's fixed mesh (its elements are placed by hand)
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

// ------------------------------------------------------------------ adaptive mesh (issue 15) --

namespace {

// Vehicle east of the ship (downstream of the 0.2 m/s current), yaw 90 deg, as tether_static
// takes "0,60.228,20": attachment point at (0, east, down).
VehicleState downstreamVehicle(double east, double down) {
  VehicleState veh;
  veh.yaw_rad = M_PI / 2;
  veh.position_ned << 0.0, east + 0.228, down;
  return veh;
}

double downstreamTension(TetherParams p, double east, double down,
                         std::unique_ptr<TetherCable>* keep = nullptr) {
  auto cable = std::make_unique<TetherCable>(p);
  const StaticSolveReport rep =
      cable->initialize(Eigen::Vector3d::Zero(), downstreamVehicle(east, down));
  EXPECT_TRUE(rep.converged) << rep.notes;
  EXPECT_EQ(rep.mesh_adapted, p.adaptive_mesh) << rep.notes;
  const double f = cable->vehicleForceNed().norm();
  if (keep) *keep = std::move(cable);
  return f;
}

TetherParams adaptive() {
  TetherParams p;
  p.adaptive_mesh = true;
  return p;
}

// The fixed graded mesh (2/32/16/16/32/2 m), the default before the adaptive mesh.
TetherParams gradedMesh() {
  TetherParams p;
  p.adaptive_mesh = false;
  return p;
}

}  // namespace

TEST(AdaptiveMesh, DownstreamSlackCableCloseToThirtySixEqualElements) {
  // The slack cable downstream of the ship in the current (README "Downstream of the ship"):
  // the default graded mesh (2/32/16/16/32/2 m) settles into a wide equilibrium, +76 % / +67 %
  // above 36 equal elements at chord / length 0.63 / 0.8; 6 adaptively placed nodes (reference
  // solve on 24 equal elements, then equidistribution of arc length and turning) measured
  // -0.61 % / +0.76 %.
  TetherParams fine;
  fine.adaptive_mesh = false;  // fixed equal elements: the reference
  fine.elements = 36;
  fine.element_grading = 1.0;
  fine.sag_refinement = 1.0;
  for (const auto& c : {std::pair<double, double>{60.0, 20.0}, {74.16, 30.0}}) {
    const double ref = downstreamTension(fine, c.first, c.second);
    const double graded = downstreamTension(gradedMesh(), c.first, c.second);
    const double adapted = downstreamTension(adaptive(), c.first, c.second);
    std::printf(
        "[downstream %.2f,%.0f] 36 equal %.4f N, graded %.4f N (%+.1f %%), adaptive %.4f N "
        "(%+.2f %%)\n",
        c.first, c.second, ref, graded, 100 * (graded / ref - 1), adapted,
        100 * (adapted / ref - 1));
    EXPECT_GT(graded / ref, 1.3);  // what the adaptive mesh fixes
    EXPECT_LT(relErr(adapted, ref), 0.02);
  }
}

TEST(AdaptiveMesh, AdaptedMeshKeepsTheOtherRows) {
  // Where the graded mesh was already close to the converged model (across / upstream of the
  // current, near taut, no current), the adapted one is as close or closer to 24 equal elements.
  auto tension = [](TetherParams p, const Eigen::Vector3d& att, const Eigen::Vector3d& u) {
    p.inflow_m_s = u;
    TetherCable cable(p);
    VehicleState veh;
    veh.yaw_rad = std::atan2(att.y(), att.x());
    veh.position_ned =
        att + 0.228 * Eigen::Vector3d(std::cos(veh.yaw_rad), std::sin(veh.yaw_rad), 0);
    EXPECT_TRUE(cable.initialize(Eigen::Vector3d::Zero(), veh).converged);
    return cable.vehicleForceNed().norm();
  };
  TetherParams fine;
  fine.adaptive_mesh = false;  // fixed equal elements: the reference
  fine.elements = 24;
  fine.element_grading = 1.0;
  fine.sag_refinement = 1.0;
  const Eigen::Vector3d current(0, 0.2, 0), still = Eigen::Vector3d::Zero();
  const std::pair<Eigen::Vector3d, Eigen::Vector3d> rows[] = {
      {Eigen::Vector3d(40, 0, 20), current},   {Eigen::Vector3d(90, 0, 10), current},
      {Eigen::Vector3d(0, 94.9, 30), current}, {Eigen::Vector3d(-72.1, 0, 30), current},
      {Eigen::Vector3d(0, 40, 30), still},     {Eigen::Vector3d(99, 0, 6), still}};
  for (const auto& row : rows) {
    const double ref = tension(fine, row.first, row.second);
    const double g = tension(TetherParams(), row.first, row.second);
    const double a = tension(adaptive(), row.first, row.second);
    std::printf("[%.1f,%.1f,%.0f U %.1f] 24 equal %.4f N, graded %+.2f %%, adaptive %+.2f %%\n",
                row.first.x(), row.first.y(), row.first.z(), row.second.norm(), ref,
                100 * (g / ref - 1), 100 * (a / ref - 1));
    EXPECT_LT(relErr(a, ref), std::max(0.01, relErr(g, ref) + 0.002));
  }
}

TEST(AdaptiveMesh, RemeshKeepsTheShapeAndTheEnergy) {
  // A drag-bent cable on 12 equal elements, moving (the state after 2 s of a pull); its nodes
  // moved by 0.3-0.5 m: r and r_x (and their rates) at the new nodes are those of the old cubic
  // field, so the shape changes only by the re-interpolation inside the elements (measured:
  // 3.6 cm at most, potential + elastic energy by 0.037 J of 65 J, kinetic by 0.1 %).
  TetherParams p;
  p.elements = 12;
  p.element_grading = 1.0;
  p.sag_refinement = 1.0;
  TetherCable cable(p);
  VehicleState veh;
  veh.position_ned << 40.228, 0, 20;
  cable.initialize(Eigen::Vector3d::Zero(), veh);
  for (int i = 0; i < 100; ++i) {
    veh.position_ned.x() += 0.01;
    veh.velocity_ned << 0.5, 0, 0;
    cable.step(veh, 0.02);
  }
  const CableEnergy before = cable.energy();
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k <= 200; ++k) pts.push_back(cable.positionAt(k * 0.5));
  const Eigen::VectorXd e0 = cable.coordinates(), v0 = cable.velocities();
  // The same nodes: nothing changes.
  ASSERT_TRUE(cable.remesh(cable.nodeArcLengths()));
  EXPECT_LT((cable.coordinates() - e0).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_LT((cable.velocities() - v0).lpNorm<Eigen::Infinity>(), 1e-12);
  // Moved nodes.
  std::vector<double> s = cable.nodeArcLengths();
  for (int j = 1; j < 12; ++j) s[j] += (j % 2 ? 0.5 : -0.3);
  ASSERT_TRUE(cable.remesh(s));
  EXPECT_EQ(cable.nodeArcLengths(), s);
  double worst = 0.0;
  for (int k = 0; k <= 200; ++k)
    worst = std::max(worst, (cable.positionAt(k * 0.5) - pts[k]).norm());
  const CableEnergy after = cable.energy();
  std::printf("[remesh] shape moved by %.2e m; energy %.6f -> %.6f J (kinetic %.3e -> %.3e J)\n",
              worst, before.total(), after.total(), before.kinetic_J, after.kinetic_J);
  EXPECT_LT(worst, 0.06);
  EXPECT_LT(std::abs(after.potential_J + after.elastic_J - before.potential_J - before.elastic_J),
            1e-3 * std::abs(before.potential_J));
  EXPECT_NEAR(after.kinetic_J, before.kinetic_J, 0.02 * before.kinetic_J);
  EXPECT_GT(before.kinetic_J, 1e-4);  // it was moving
  // The remeshed cable steps on.
  cable.step(veh, 0.02);
  EXPECT_TRUE(cable.isFinite());
  // A mesh the explicit step cannot integrate is refused, nothing changed; bad nodes throw.
  const Eigen::VectorXd e1 = cable.coordinates();
  std::vector<double> tiny = s;
  tiny[1] = 0.05;
  EXPECT_FALSE(cable.remesh(tiny));
  EXPECT_EQ(cable.coordinates(), e1);
  EXPECT_EQ(cable.nodeArcLengths(), s);
  std::vector<double> bad = s;
  std::swap(bad[3], bad[4]);
  EXPECT_THROW(cable.remesh(bad), std::invalid_argument);
  EXPECT_THROW(cable.remesh(std::vector<double>(5, 0.0)), std::invalid_argument);
}

TEST(AdaptiveMesh, SteadyCableIsNotRemeshedAndAMovedOneIs) {
  // Run-time checks (every 0.05 s, hysteresis 1.1 on the imbalance the mesh had when placed): at
  // rest the mesh placed at start-up stays, and the force does not move either.
  TetherParams p = adaptive();
  std::unique_ptr<TetherCable> cable;
  const double f0 = downstreamTension(p, 74.16, 30.0, &cable);
  const std::vector<double> nodes = cable->nodeArcLengths();
  const VehicleState veh = downstreamVehicle(74.16, 30.0);
  for (int i = 0; i < 500; ++i) cable->step(veh, 0.02);  // 10 s
  EXPECT_EQ(cable->runTimeRemeshes(), 0);
  EXPECT_EQ(cable->nodeArcLengths(), nodes);
  EXPECT_NEAR(cable->vehicleForceNed().norm(), f0, 1e-4);
  // A cable whose shape changes (vehicle driven at 0.5 m/s from 40 m downstream to 40 m upstream
  // of the ship, 30 m below it: the turn moves along the cable) gets its nodes moved (at most
  // 0.02 m per node and check) and follows 24 equal elements far better than the start-up mesh
  // kept or the graded mesh (measured RMS |F| differences 0.46 / 2.73 / 3.13 N, 1979 node moves;
  // largest |F| 4.61 N adaptive, 4.33 N for 24 elements).
  auto run = [](const TetherParams& q, std::vector<double>* f, int* remeshes) {
    TetherCable moving(q);
    VehicleState v = downstreamVehicle(40.0, 30.0);
    moving.initialize(Eigen::Vector3d::Zero(), v);
    for (int i = 0; i < 8000; ++i) {  // 160 s
      v.position_ned.y() -= 0.01;
      v.velocity_ned << 0, -0.5, 0;
      moving.step(v, 0.02);
      f->push_back(moving.vehicleForceNed().norm());
    }
    EXPECT_TRUE(moving.isFinite());
    *remeshes = moving.runTimeRemeshes();
  };
  TetherParams fine;
  fine.adaptive_mesh = false;  // fixed equal elements: the reference
  fine.elements = 24;
  fine.element_grading = 1.0;
  fine.sag_refinement = 1.0;
  TetherParams kept = adaptive();
  kept.adaptive_check_period_s = 0.0;
  std::vector<double> ref, ad, fixed, graded;
  int n_ref = 0, n_ad = 0, n_fixed = 0, n_graded = 0;
  run(fine, &ref, &n_ref);
  run(adaptive(), &ad, &n_ad);
  run(kept, &fixed, &n_fixed);
  run(gradedMesh(), &graded, &n_graded);
  auto rms = [&](const std::vector<double>& f) {
    double sum = 0.0;
    for (size_t i = 0; i < f.size(); ++i) sum += (f[i] - ref[i]) * (f[i] - ref[i]);
    return std::sqrt(sum / f.size());
  };
  const double peak = *std::max_element(ad.begin(), ad.end());
  std::printf(
      "[moving] RMS |F| difference to 24 equal elements: adaptive %.3f N (%d node moves), "
      "start-up mesh kept %.3f N, graded %.3f N; largest |F| adaptive %.3f N, 24 equal "
      "%.3f N\n",
      rms(ad), n_ad, rms(fixed), rms(graded), peak, *std::max_element(ref.begin(), ref.end()));
  EXPECT_GT(n_ad, 0);
  EXPECT_LE(n_ad, 3201);  // rate limit: at most one per check period (0.05 s)
  EXPECT_EQ(n_fixed, 0);
  EXPECT_LT(rms(ad), 0.5 * rms(fixed));
  EXPECT_LT(rms(ad), 0.5 * rms(graded));
  EXPECT_LT(peak, 1.3 * *std::max_element(ref.begin(), ref.end()));
}

namespace {
// Static |F| at the vehicle, 40 m north and 20 m below the ship in the 0.2 m/s current (east),
// fixed graded mesh, with the given drag settings.
Eigen::Vector3d peerForce(TetherParams p) {
  p.adaptive_mesh = false;
  TetherCable cable(p);
  VehicleState veh;
  veh.position_ned << 40.228, 0.0, 20.0;
  EXPECT_TRUE(cable.initialize(Eigen::Vector3d::Zero(), veh).converged);
  return cable.vehicleForceNed();
}
}  // namespace

TEST(DragLaw, ConstantCoefficientsReachTheCable) {
  // cable.drag_law constant_coefficients must change the cable's loads: with both constants 0
  // the cable carries no drag (same equilibrium as enable_drag = false), with the perpendicular
  // mapping it carries MoorDyn's drag, not the thesis's. Ignoring the option (the thesis's law
  // used instead) fails both.
  TetherParams thesis;
  TetherParams no_drag;
  no_drag.enable_drag = false;
  TetherParams zero;
  zero.drag_law = DragLaw::kConstantCoefficients;
  zero.cd_normal = 0.0;
  zero.cd_axial = 0.0;
  TetherParams perp;
  perp.drag_law = DragLaw::kConstantCoefficients;  // defaults: Cd 1.235, CdAx 0.01183
  const Eigen::Vector3d f_thesis = peerForce(thesis), f_none = peerForce(no_drag);
  const Eigen::Vector3d f_zero = peerForce(zero), f_perp = peerForce(perp);
  EXPECT_LT((f_zero - f_none).norm(), 1e-6 * f_none.norm())
      << f_zero.transpose() << " vs " << f_none.transpose();
  EXPECT_GT((f_thesis - f_none).norm(), 0.1 * f_none.norm());  // the current matters here
  EXPECT_NEAR(f_none.y(), 0.0, 1e-6);                          // still water: in the N-z plane
  EXPECT_GT(f_perp.y(), 0.05);  // pushed downstream (east) by the constant-coefficient drag
  EXPECT_GT((f_perp - f_thesis).norm(), 0.01 * f_thesis.norm())
      << f_perp.transpose() << " vs " << f_thesis.transpose();
}
