// ThrusterResidualMonitor (issue 19): a weakened thruster without RPM feedback, on the
// disturbance estimate of VehicleForceObserver as the nodelet runs it, against a closed-loop plant
// made of the simulator's pieces (hrov_sim::VehicleModel by RK4 at 10 ms, a plant ThrusterBank
// with the injected fault, seeded velocity noise of 0.01 m/s / 0.002 rad/s), driven by PI speed
// loops through the pseudo-inverse allocation: the loops' integrators make up the lost thrust,
// as hrov_control's do, so the residual is all the monitor has.
#include "hrov_tether/thruster_residual.h"

#include <gtest/gtest.h>

#include <Eigen/QR>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "hrov_tether/vehicle_force_observer.h"

#include "shipped_tuning.h"

using namespace hrov_tether;

namespace {

struct Case {
  double duration_s = 200.0;
  int weak = -1;      // thruster index, -1: healthy
  double gain = 0.4;  // its thrust fraction
  double fault_s = 60.0;
  Eigen::Vector3d current{0, 0, 0};  // NED, m/s
  double pull_per_n = 0.0;           // a pull against the surge thrust (N per N): common mode
  unsigned seed = 7;
  double leg_s = 30.0;  // a turn (yaw rate pulse) and a speed change every leg
};

struct Outcome {
  int flagged = -1;
  double at = -1;
  int flags = 0;
};

Outcome simulate(const Case& c) {
  const hrov_sim::VehicleParams vp;
  const hrov::ThrusterLayout layout = hrov::ThrusterLayout::blueRovHeavy();
  const Eigen::MatrixXd T = layout.configurationMatrix();
  const Eigen::MatrixXd Tpinv = T.completeOrthogonalDecomposition().pseudoInverse();
  hrov_sim::VehicleModel plant(vp);
  hrov_sim::ThrusterBank plant_thrusters(layout);
  VehicleForceObserver obs(vp, layout, shippedTuning());
  ThrusterResidualMonitor mon(T, ThrusterResidualParams());
  std::mt19937 rng(c.seed);
  std::normal_distribution<double> dvl(0.0, 0.01), gyro(0.0, 0.002);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  hrov_sim::VehicleState s;
  Outcome out;
  const double tick = 0.05, h = 0.01;
  Eigen::Vector4d integ = Eigen::Vector4d::Zero();
  double u_ref = 0.4, r_sign = 1.0;
  const int steps = static_cast<int>(c.duration_s / tick);
  for (int k = 0; k <= steps; ++k) {
    const double t = k * tick;
    const Eigen::Vector4d meas(s.u + dvl(rng), s.v + dvl(rng), s.w + dvl(rng), s.r + gyro(rng));
    obs.update(t, meas);
    if (k > 0 && std::getenv("RESIDUAL_TRACE") && k % 40 == 0)
      std::printf(
          "t %6.1f best %d loss %.2f %.2f %.2f %.2f exc %.1f %.1f %.1f %.1f explained %.2f z %.1f "
          "d %.1f %.1f %.2f\n",
          t, mon.best(), mon.loss(0), mon.loss(1), mon.loss(2), mon.loss(3), mon.excitation(0),
          mon.excitation(1), mon.excitation(2), mon.excitation(3), mon.explained(), mon.zScore(),
          obs.disturbance()(0), obs.disturbance()(1), obs.disturbance()(3));
    if (k > 0)
      for (size_t i : mon.update(t, obs.disturbance(), obs.thrusterForces())) {
        if (out.flagged < 0) {
          out.flagged = static_cast<int>(i);
          out.at = t;
        }
        ++out.flags;
      }
    // The profile: a leg at u_ref, then an 8 s turn at 0.25 rad/s (alternating), a new speed.
    const double in_leg = std::fmod(t, c.leg_s);
    if (k > 0 && in_leg < tick * 0.5) {
      u_ref = 0.25 + 0.35 * uni(rng);
      r_sign = -r_sign;
    }
    const double r_ref = in_leg > c.leg_s - 8.0 ? 0.25 * r_sign : 0.0;
    const Eigen::Vector4d err(u_ref - meas(0), 0.0 - meas(1), 0.0 - meas(2), r_ref - meas(3));
    const Eigen::Vector4d kp(80.0, 80.0, 80.0, 4.0), ki(20.0, 20.0, 20.0, 1.0);
    integ += err * tick;
    Eigen::Matrix<double, 6, 1> tau_des = Eigen::Matrix<double, 6, 1>::Zero();
    tau_des[0] = kp(0) * err(0) + ki(0) * integ(0);
    tau_des[1] = kp(1) * err(1) + ki(1) * integ(1);
    tau_des[2] = kp(2) * err(2) + ki(2) * integ(2);
    tau_des[5] = kp(3) * err(3) + ki(3) * integ(3);
    const Eigen::VectorXd f = Tpinv * tau_des;
    std::vector<double> rpm(f.size());
    for (int i = 0; i < f.size(); ++i) rpm[i] = layout.curve.rpmFor(f[i]);
    obs.command(rpm);
    plant_thrusters.command(rpm);
    std::vector<hrov_sim::ThrusterFaultState> fs(layout.thrusters.size());
    if (c.weak >= 0 && t >= c.fault_s) fs[static_cast<size_t>(c.weak)].thrust_gain = c.gain;
    plant_thrusters.setFaults(fs);
    for (int i = 0; i < 5; ++i) {
      plant_thrusters.step(h);
      hrov_sim::VehicleInput in;
      in.tau = plant_thrusters.wrench();
      in.tau_ext = Eigen::Matrix<double, 6, 1>::Zero();
      in.tau_ext[0] = -c.pull_per_n * std::max(0.0, in.tau[0]);
      in.current_ned = c.current;
      s = plant.step(s, in, h);
    }
  }
  return out;
}

}  // namespace

TEST(ThrusterResidual, FindsAWeakenedHorizontalThrusterWithoutRpmFeedback) {
  const hrov::ThrusterLayout layout = hrov::ThrusterLayout::blueRovHeavy();
  for (int weak : {0, 1, 2, 3}) {
    Case c;
    c.weak = weak;
    const Outcome o = simulate(c);
    std::printf("%s at 40 %% from %.0f s: flagged %s at %.2f s (delay %.2f s), %d flags\n",
                layout.thrusters[weak].name.c_str(), c.fault_s,
                o.flagged >= 0 ? layout.thrusters[o.flagged].name.c_str() : "none", o.at,
                o.at - c.fault_s, o.flags);
    EXPECT_EQ(o.flagged, weak);
    EXPECT_GT(o.at, c.fault_s);
    // It needs turns and speed changes: measured 38.6-95.2 s (one to three 30 s legs).
    EXPECT_LT(o.at - c.fault_s, 120.0);
    EXPECT_EQ(o.flags, 1);
  }
}

TEST(ThrusterResidual, NoFalseAlarmOnHealthyManoeuvresInACurrentOrAgainstAPull) {
  // 3 x 30 min healthy: still water, a 0.2 m/s current (its drag is in the residual), a pull
  // growing with the surge thrust (common mode, as a tether the vehicle leans on).
  int flags = 0;
  for (int k = 0; k < 3; ++k) {
    Case c;
    c.duration_s = 1800.0;
    c.seed = 11 + k;
    if (k == 1) c.current = Eigen::Vector3d(0.14, 0.14, 0.0);
    if (k == 2) c.pull_per_n = 0.3;
    const Outcome o = simulate(c);
    std::printf("healthy run %d: %d flags (first %d at %.1f s)\n", k, o.flags, o.flagged, o.at);
    flags += o.flags;
  }
  EXPECT_EQ(flags, 0);
}

TEST(ThrusterResidual, RefusesBadParameters) {
  const Eigen::MatrixXd T = hrov::ThrusterLayout::blueRovHeavy().configurationMatrix();
  ThrusterResidualParams p;
  p.min_loss = 1.2;
  try {
    ThrusterResidualMonitor m(T, p);
    FAIL() << "accepted min_loss 1.2";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_loss = 1.2"), std::string::npos) << e.what();
  }
  p = ThrusterResidualParams();
  p.hold_s = 30.0;
  EXPECT_THROW(ThrusterResidualMonitor(T, p), std::invalid_argument);
  ThrusterResidualMonitor m(T, ThrusterResidualParams());
  EXPECT_THROW(m.update(0.0, Eigen::Vector4d::Zero(), Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
  // The vertical thrusters are not tested (no surge, sway or yaw component).
  for (size_t i = 0; i < m.size(); ++i) EXPECT_EQ(m.tested(i), i < 4) << i;
}
