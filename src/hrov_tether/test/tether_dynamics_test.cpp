#include "hrov_tether/tether_cable.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace hrov_tether;

namespace {
VehicleState at(double y, double z) {
  VehicleState v;
  v.position_ned << 0.0, y, z;
  v.yaw_rad = M_PI / 2;
  return v;
}

// Static shape without current, then an out-of-plane velocity (0.2 m/s at mid-span, zero at the
// ends, shape sin(pi s / L)) so the cable swings.
TetherCable swinging(TetherParams p, const VehicleState& veh) {
  TetherParams ps = p;
  ps.inflow_m_s.setZero();
  TetherCable s(ps);
  s.initialize(Eigen::Vector3d::Zero(), veh);
  TetherCable c(p);
  c.initialize(Eigen::Vector3d::Zero(), veh);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(c.numCoordinates());
  // Nodal values and slopes of the same smooth field at each node's arc length s_j (on a graded
  // mesh s_j != j L / n_e; sampling the sine by node index gave slopes that disagree with the
  // nodal values, i.e. wiggles in the cubic interpolation that excite the highest modes).
  const std::vector<double> lengths = p.elementLengths();
  double s_j = 0.0;
  for (int j = 0; j <= p.elements; ++j) {
    if (j > 0) s_j += lengths[j - 1];
    v(6 * j) = 0.2 * std::sin(M_PI * s_j / p.length_m);
    v(6 * j + 3) = 0.2 * M_PI / p.length_m * std::cos(M_PI * s_j / p.length_m);
  }
  c.setState(s.coordinates(), v);
  return c;
}
}  // namespace

TEST(Dynamics, EnergyConservedWithoutDragAndDamping) {
  TetherParams p;
  p.enable_drag = false;
  p.axial_damping_s = 0.0;
  p.added_mass_coefficient = 0.0;  // (5.16) is configuration dependent: not a conservative term
  p.inflow_m_s.setZero();
  // Pinned ends (default) leave the end slopes free: a 2 m end element then has a 705 rad/s
  // mode that only the Kelvin-Voigt damping keeps stable under RK2 at 1 ms (the constructor
  // refuses it undamped), and 7.1 m ends (grading 4) grow undamped by e^0.32 per second (drift
  // 2.8e-2 over 60 s, measured). So the undamped cable here has the equal elements (growth
  // e^0.045 per second): drift 2.6e-10 (clamped, thesis (5.22), default mesh: 3.2e-7).
  p.element_grading = 1.0;
  p.sag_refinement = 1.0;
  const VehicleState veh = at(80.0, 20.0);
  TetherCable c = swinging(p, veh);
  const CableEnergy e0 = c.energy();
  double worst = 0.0, kmin = 1e9;
  for (int k = 0; k < 3000; ++k) {  // 60 s in 20 ms vehicle steps
    c.step(veh, 0.02);
    const CableEnergy e = c.energy();
    worst = std::max(worst, std::abs(e.total() - e0.total()));
    kmin = std::min(kmin, e.kinetic_J);
  }
  std::printf(
      "initial kinetic %.5f J (min over 60 s %.5f J), max |E(t) - E(0)|: %.3e J (%.2e of the "
      "kinetic)\n",
      e0.kinetic_J, kmin, worst, worst / e0.kinetic_J);
  ASSERT_TRUE(c.isFinite());
  EXPECT_GT(e0.kinetic_J, 1e-3);
  EXPECT_LT(kmin, 0.5 * e0.kinetic_J);    // it really swings: kinetic <-> potential + elastic
  EXPECT_LT(worst, 1e-5 * e0.kinetic_J);  // measured 2.6e-10
}

TEST(Dynamics, DragDissipatesEnergy) {
  TetherParams p;
  p.inflow_m_s.setZero();  // still water: drag only damps
  const VehicleState veh = at(80.0, 20.0);
  TetherCable c = swinging(p, veh);
  const double e0 = c.energy().total();
  double prev = e0;
  int rises = 0;
  for (int k = 0; k < 3000; ++k) {
    c.step(veh, 0.02);
    const double e = c.energy().total();
    if (e > prev + 1e-9) ++rises;
    prev = e;
  }
  const double kin0 = 0.5 * 0.2 * 0.2;  // scale only
  std::printf("energy E(60 s) - E(0) with drag: %.4e J\n", prev - e0);
  EXPECT_LT(prev, e0 - 0.1 * kin0 * 0.01);
  EXPECT_EQ(rises, 0);
}

TEST(Dynamics, TenMinutesOfCircleAtOneMillisecond) {
  TetherParams p;  // full thesis model: drag in the 0.2 m/s current, added mass
  TetherCable c(p);
  const Eigen::Vector3d centre(0.0, 60.0, 15.0);
  const double R = 8.0, speed = 0.5, w = speed / R;
  auto veh = [&](double t) {
    VehicleState v;
    v.position_ned = centre + R * Eigen::Vector3d(std::cos(w * t), std::sin(w * t), 0.0);
    v.velocity_ned = speed * Eigen::Vector3d(-std::sin(w * t), std::cos(w * t), 0.0);
    v.yaw_rad = w * t + M_PI / 2;
    v.yaw_rate_rad_s = w;
    return v;
  };
  const auto t0 = std::chrono::steady_clock::now();
  c.initialize(Eigen::Vector3d::Zero(), veh(0.0));
  const auto t1 = std::chrono::steady_clock::now();
  const Eigen::Vector3d f0 = c.vehicleForceNed();
  double fmax = 0.0;
  for (int k = 1; k <= 30000; ++k) {  // 600 s, 20 ms vehicle steps of 20 cable steps
    c.step(veh(0.02 * k), 0.02);
    ASSERT_TRUE(c.isFinite()) << "at t = " << c.time();
    fmax = std::max(fmax, c.vehicleForceNed().norm());
  }
  const auto t2 = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(t2 - t1).count();
  std::printf(
      "static init %.2f s; 600 s simulated in %.2f s wall (RTF %.0f); static |F| %.3f N, max |F| "
      "%.3f N\n",
      std::chrono::duration<double>(t1 - t0).count(), wall, 600.0 / wall, f0.norm(), fmax);
  EXPECT_NEAR(c.time(), 600.0, 1e-6);
  EXPECT_LT(fmax, 30.0);  // slack cable, 0.5 m/s: a few newtons, never a blow-up
  // The prescribed end is exactly at the attachment point.
  EXPECT_LT((c.coordinates().segment<3>(6 * p.elements) - c.attachmentPoint(veh(600.0))).norm(),
            1e-9);
}

TEST(Dynamics, WrenchIsRcCrossForceInBodyFrame) {
  TetherParams p;
  p.inflow_m_s.setZero();
  TetherCable c(p);
  VehicleState v = at(80.0, 20.0);
  v.yaw_rad = 1.2;  // not aligned with the cable: a yaw moment appears
  c.initialize(Eigen::Vector3d::Zero(), v);
  const Vector6d w = c.vehicleWrenchBody();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((w.head<3>() - R.transpose() * c.vehicleForceNed()).norm(), 1e-12);     // (5.23)
  EXPECT_LT((w.tail<3>() - p.attachment_body_m.cross(w.head<3>())).norm(), 1e-12);  // (5.24)
  EXPECT_NEAR(w(5), -0.228 * w(1), 1e-12);  // M_z = r_cx F_y = -0.228 F_y
  EXPECT_GT(std::abs(w(5)), 1e-3);
}

TEST(Dynamics, BadStepArguments) {
  TetherCable c{TetherParams()};
  EXPECT_THROW(c.step(at(80, 20), 0.02), std::logic_error);  // not initialised
  TetherParams p;
  p.inflow_m_s.setZero();
  TetherCable d(p);
  d.initialize(Eigen::Vector3d::Zero(), at(80, 20));
  EXPECT_THROW(d.step(at(80, 20), 0.0), std::invalid_argument);
  EXPECT_THROW(d.step(at(80, 20), -1.0), std::invalid_argument);
  VehicleState bad = at(80, 20);
  bad.position_ned.x() = std::nan("");
  EXPECT_THROW(d.step(bad, 0.02), std::invalid_argument);
}

TEST(Dynamics, StaticStartHasNoTransient) {
  TetherParams p;  // with the 0.2 m/s current
  TetherCable c(p);
  const VehicleState v = at(68.0, 15.0);
  c.initialize(Eigen::Vector3d::Zero(), v);
  const Eigen::Vector3d f0 = c.vehicleForceNed();
  double worst = 0.0;
  for (int k = 0; k < 250; ++k) {  // 5 s at rest
    c.step(v, 0.02);
    worst = std::max(worst, (c.vehicleForceNed() - f0).norm());
  }
  std::printf("static |F| %.4f N, max deviation over 5 s at rest %.2e N\n", f0.norm(), worst);
  EXPECT_LT(worst, 1e-3 * f0.norm());
}

TEST(Robustness, RelaxStartupWith24ElementsAndCurrent) {
  // Used to give NaN: the relaxation dropped the Kelvin-Voigt damping together with the drag on
  // the cable's own motion, and the highest axial mode of 24 equal elements (~550 rad/s) grows
  // by e^11 per second under an undamped explicit RK2 at 1 ms. Now the internal damping stays
  // (it vanishes at rest: same equilibrium) and the start-up matches the continuation solve.
  TetherParams p;           // 0.2 m/s current
  p.adaptive_mesh = false;  // 24 fixed equal elements
  p.elements = 24;
  p.element_grading = 1.0;
  VehicleState v = at(68.0, 15.0);
  StaticSolveOptions relax, cont;
  relax.relax_current = true;
  cont.relax_current = false;
  TetherCable a(p), b(p);
  const StaticSolveReport ra = a.initialize(Eigen::Vector3d::Zero(), v, relax);
  b.initialize(Eigen::Vector3d::Zero(), v, cont);
  std::printf("24 elements: relax %.1f s pseudo-time, |F| %.4f N (continuation %.4f N)%s%s\n",
              ra.relaxation_time_s, a.vehicleForceNed().norm(), b.vehicleForceNed().norm(),
              ra.notes.empty() ? "" : ", notes: ", ra.notes.c_str());
  EXPECT_TRUE(ra.converged);
  EXPECT_TRUE(ra.notes.empty()) << ra.notes;  // no fallback was needed
  ASSERT_TRUE(a.isFinite());
  EXPECT_LT((a.vehicleForceNed() - b.vehicleForceNed()).norm(), 1e-3 * b.vehicleForceNed().norm());
  for (int k = 0; k < 50; ++k) a.step(v, 0.02);  // and it stays at rest
  EXPECT_TRUE(a.isFinite());
}

TEST(Robustness, UnstableStepIsRefusedUpFront) {
  // 24 elements without internal damping, or graded down to 1.5 m end elements: the explicit
  // step would blow up; the constructor says so instead of producing NaN later.
  TetherParams p;
  p.elements = 24;
  p.element_grading = 1.0;
  p.axial_damping_s = 0.0;
  try {
    TetherCable c(p);
    FAIL() << "accepted an unstable step";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("stability limit"), std::string::npos) << e.what();
  }
  p.axial_damping_s = 2e-4;
  p.element_grading = 6.0;
  p.sag_refinement = 1.0;  // geometric 6:1 from the ends
  EXPECT_THROW(TetherCable c(p), ParameterError);
  p.dt_s = 2.5e-4;  // a smaller step makes it valid
  TetherCable ok(p);
  EXPECT_LT(ok.stepGrowthRate(), 1.0);
  // The defaults (thesis 6 elements, graded, 2 m ends) are inside the limit connected at dt,
  // and disconnected (free end element, much higher modes) at the sub-step it is integrated with
  // (dt / 2; at dt itself it would grow).
  TetherCable d{TetherParams()};
  EXPECT_LT(d.stepGrowthRate(), 1e-3);  // measured 1.4e-4 per second (pinned ends, 705 rad/s)
  EXPECT_GT(d.highestFrequency(), 100.0);
  EXPECT_EQ(d.disconnectedSubsteps(), 2);
  EXPECT_GT(d.disconnectedStepGrowthRateAtDt(), 1.0);
  EXPECT_LT(d.disconnectedStepGrowthRate(), 1.0);
  // 12:1 (2.63 m end elements) is stable disconnected at dt; 14:1 (2.27 m) passes the connected
  // check but grows by e^48 per second disconnected at dt, so it takes two sub-steps.
  TetherParams g12;
  g12.element_grading = 12.0;
  TetherCable c12(g12);
  EXPECT_EQ(c12.disconnectedSubsteps(), 1);
  TetherParams shorter;
  shorter.element_grading = 14.0;
  TetherCable s14(shorter);
  EXPECT_LT(s14.stepGrowthRate(), 1.0);
  EXPECT_GT(s14.disconnectedStepGrowthRateAtDt(), 1.0);
  EXPECT_GE(s14.disconnectedSubsteps(), 2);
  EXPECT_LT(s14.disconnectedStepGrowthRate(), 1.0);
}

TEST(Robustness, DisconnectedCableStaysCalm) {
  // After a disconnect the free end swings down and comes to rest; integrated at dt, a 2.27 m
  // free end element (grading 14) whirled at ~100 m/s. 60 s with the current, 14:1 and the
  // default mesh (16:1, 2 m ends; both two sub-steps per dt once disconnected) and 12:1 (2.63 m
  // ends, stable at dt).
  for (const double grading : {14.0, TetherParams().element_grading, 12.0}) {
    TetherParams p;
    p.element_grading = grading;
    TetherCable c(p);
    VehicleState v = at(80.0, 20.0);
    c.initialize(Eigen::Vector3d::Zero(), v);
    c.disconnect();
    double vmax = 0.0, fmin = 1e9, fmax = 0.0;
    for (int i = 0; i < 1200; ++i) {  // 60 s of 50 ms ticks
      c.step(v, 0.05);
      ASSERT_TRUE(c.isFinite());
      if (i >= 600) {  // the last 30 s
        vmax = std::max(vmax, c.velocities().cwiseAbs().maxCoeff());
        fmin = std::min(fmin, c.shipForceNed().norm());
        fmax = std::max(fmax, c.shipForceNed().norm());
      }
    }
    EXPECT_LT(vmax, 2.0) << "nodal velocities (incl. slopes) of the hanging cable, grading "
                         << grading;
    EXPECT_LT(fmax - fmin, 0.5) << "ship-end tension " << fmin << " .. " << fmax << " N, grading "
                                << grading;
  }
}

TEST(Robustness, NonFiniteStateIsReportedAndTheLastGoodStateKept) {
  TetherParams p;
  p.inflow_m_s.setZero();
  TetherCable c(p);
  const VehicleState v = at(80.0, 20.0);
  c.initialize(Eigen::Vector3d::Zero(), v);
  c.step(v, 0.02);
  const Eigen::VectorXd e_good = c.coordinates();
  const Eigen::Vector3d f_good = c.vehicleForceNed();
  const double t_good = c.time();
  // A velocity state whose kinetic terms overflow: the next sub-step is NaN.
  Eigen::VectorXd vel = Eigen::VectorXd::Zero(c.numCoordinates());
  vel(6 * 3 + 1) = 1e200;
  c.setState(e_good, vel);
  const Eigen::VectorXd v_bad = c.velocities();
  try {
    c.step(v, 0.02);
    FAIL() << "no error on a non-finite state";
  } catch (const NonFiniteStateError& e) {
    std::printf("message: %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos);
  }
  EXPECT_EQ(c.time(), t_good);
  EXPECT_EQ(c.coordinates(), e_good);  // the state before the failed step
  EXPECT_EQ(c.velocities(), v_bad);
  // Back to a sane velocity: it goes on.
  c.setState(e_good, Eigen::VectorXd::Zero(c.numCoordinates()));
  c.step(v, 0.02);
  EXPECT_TRUE(c.isFinite());
  EXPECT_LT((c.vehicleForceNed() - f_good).norm(), 0.05 * f_good.norm());
}
