// VehicleForceObserver (issue 15): the observer as the nodelet runs it (vehicle model and thruster
// model of hrov_sim, commanded RPMs, velocity samples at the 50 ms control tick) against a plant
// made of the simulator's own pieces: hrov_sim::VehicleModel integrated by RK4 at 10 ms (as
// sim.yaml physics_dt_s) with a plant ThrusterBank, a known external wrench (the "tether") and
// seeded Gaussian velocity noise of 0.01 m/s (sim.yaml noise.dvl_sigma_m_s).
#include "hrov_tether/vehicle_force_observer.h"

#include <gtest/gtest.h>

#include <Eigen/QR>

#include <cmath>
#include <limits>
#include <random>

#include "shipped_tuning.h"

using namespace hrov_tether;

namespace {

struct Result {
  double rms_fx = 0, rms_fy = 0, max_before = 0, t_true_50 = -1, t_est_50 = -1, mean_err_fx = 0;
};

// Commanded thrust: surge 30 + 10 sin(0.3 t) N, yaw 0.5 sin(0.2 t) N m, allocated by the
// pseudo-inverse of the configuration matrix and the inverse thrust curve. External wrench: Fy
// 5 N from 10 s (its yaw moment at r_c = -0.228 m), Fx ramping from 0 at 40 s to -70 N at 60 s.
Result run(const Eigen::Vector3d& current_ned, unsigned seed = 7) {
  const hrov_sim::VehicleParams vp;
  const hrov::ThrusterLayout layout = hrov::ThrusterLayout::blueRovHeavy();
  const Eigen::MatrixXd Tpinv =
      layout.configurationMatrix().completeOrthogonalDecomposition().pseudoInverse();
  hrov_sim::VehicleModel plant(vp);
  hrov_sim::ThrusterBank plant_thrusters(layout);
  VehicleForceObserver obs(vp, layout, shippedTuning());
  std::mt19937 rng(seed);
  std::normal_distribution<double> dvl(0.0, 0.01), gyro(0.0, 0.002);
  hrov_sim::VehicleState s;
  auto ext = [](double t) {
    Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
    w[0] = t < 40.0 ? 0.0 : -70.0 * std::min(1.0, (t - 40.0) / 20.0);
    w[1] = t < 10.0 ? 0.0 : 5.0;
    w[5] = -0.228 * w[1];
    return w;
  };
  Result r;
  double se_x = 0, se_y = 0, sum_x = 0;
  int n = 0;
  const double tick = 0.05, h = 0.01;
  for (int k = 0; k <= 1600; ++k) {  // 80 s
    const double t = k * tick;
    const Eigen::Vector4d meas(s.u + dvl(rng), s.v + dvl(rng), s.w + dvl(rng), s.r + gyro(rng));
    obs.update(t, meas);
    if (k > 0) {  // the estimate at t is of the force over the tick that ended at t
      const Eigen::Matrix<double, 6, 1> w = ext(t - 0.5 * tick);
      const double ex = obs.disturbance()(0) - w[0], ey = obs.disturbance()(1) - w[1];
      if (t > 5.0) {
        se_x += ex * ex;
        se_y += ey * ey;
        sum_x += ex;
        ++n;
      }
      if (t > 5.0 && t < 40.0)
        r.max_before = std::max(r.max_before, std::abs(obs.disturbance()(0)));
      if (r.t_true_50 < 0 && std::abs(w[0]) > 50.0) r.t_true_50 = t;
      if (r.t_est_50 < 0 && t > 5.0 && std::abs(obs.disturbance()(0)) > 50.0) r.t_est_50 = t;
    }
    Eigen::Matrix<double, 6, 1> tau_des = Eigen::Matrix<double, 6, 1>::Zero();
    tau_des[0] = 30.0 + 10.0 * std::sin(0.3 * t);
    tau_des[5] = 0.5 * std::sin(0.2 * t);
    const Eigen::VectorXd f = Tpinv * tau_des;
    std::vector<double> rpm(f.size());
    for (int i = 0; i < f.size(); ++i) rpm[i] = layout.curve.rpmFor(f[i]);
    obs.command(rpm);
    plant_thrusters.command(rpm);
    for (int i = 0; i < 5; ++i) {
      plant_thrusters.step(h);
      hrov_sim::VehicleInput in;
      in.tau = plant_thrusters.wrench();
      in.tau_ext = ext(t + (i + 0.5) * h);
      in.current_ned = current_ned;
      s = plant.step(s, in, h);
    }
  }
  r.rms_fx = std::sqrt(se_x / n);
  r.rms_fy = std::sqrt(se_y / n);
  r.mean_err_fx = sum_x / n;
  return r;
}

}  // namespace

TEST(VehicleForceObserver, FollowsTheTetherForceOnTheSimulatorsModel) {
  const Result r = run(Eigen::Vector3d::Zero());
  std::printf(
      "Fx RMS %.3f N, Fy RMS %.3f N, max |Fx| before the pull %.2f N, 50 N at %.2f s (true %.2f "
      "s)\n",
      r.rms_fx, r.rms_fy, r.max_before, r.t_est_50, r.t_true_50);
  EXPECT_LT(r.rms_fx, 1.5);
  EXPECT_LT(r.rms_fy, 1.5);
  EXPECT_LT(r.max_before, 8.0);  // no false alarm at 50 N, far from it
  ASSERT_GT(r.t_est_50, 0.0);
  EXPECT_LT(std::abs(r.t_est_50 - r.t_true_50), 1.0);
}

TEST(VehicleForceObserver, AnUnmeasuredCurrentBiasesTheEstimateByItsDrag) {
  // A 0.2 m/s current the vehicle does not measure: the model damps the velocity over ground, the
  // plant the velocity through the water; the estimate carries the drag difference, about
  // 2 |X_uu| |u| U_c + |X_uu| U_c^2 along the motion (11 N at 0.5 m/s into the current). The
  // documented limitation, measured: RMS 8.7 N against 1.0 N in still water (the vehicle here
  // turns, up to ~0.8 m/s, so the current's direction in {B} changes).
  const Result still = run(Eigen::Vector3d::Zero());
  const Result cur = run(Eigen::Vector3d(-0.2, 0.0, 0.0));
  std::printf("Fx RMS error: still water %.3f N, 0.2 m/s current %.3f N (mean %.3f N)\n",
              still.rms_fx, cur.rms_fx, cur.mean_err_fx);
  EXPECT_LT(still.rms_fx, 1.5);
  EXPECT_GT(cur.rms_fx, 4.0 * still.rms_fx);
  EXPECT_LT(cur.rms_fx, 15.0);
}

TEST(VehicleForceObserver, RestartsOnGapsAndRefusesBadInput) {
  const hrov_sim::VehicleParams vp;
  const hrov::ThrusterLayout layout = hrov::ThrusterLayout::blueRovHeavy();
  VehicleForceObserver obs(vp, layout, shippedTuning());
  EXPECT_FALSE(obs.update(0.0, Eigen::Vector4d::Zero()));  // first sample: starts
  EXPECT_TRUE(obs.update(0.05, Eigen::Vector4d::Zero()));
  EXPECT_FALSE(obs.update(0.02, Eigen::Vector4d::Zero()));  // time went back
  EXPECT_FALSE(obs.update(2.0, Eigen::Vector4d::Zero()));   // 1.98 s gap > max_gap_s (1 s)
  EXPECT_TRUE(obs.update(2.05, Eigen::Vector4d::Zero()));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(obs.update(2.1, Eigen::Vector4d(nan, 0, 0, 0)), ObserverError);
  EXPECT_DOUBLE_EQ(obs.lastTime(), 2.05);  // state unchanged
  EXPECT_THROW(obs.command(std::vector<double>(3, 0.0)), std::invalid_argument);
  EXPECT_THROW(VehicleForceObserver(vp, layout, shippedTuning(), 0.0), ObserverError);
  EXPECT_THROW(VehicleForceObserver(vp, layout, shippedTuning(), 0.01, 5.0), ObserverError);
  ForceObserverParams bad = shippedTuning();
  bad.disturbance_process_noise(1) = -1.0;
  try {
    VehicleForceObserver o(vp, layout, bad);
    FAIL() << "negative noise accepted";
  } catch (const ObserverError& e) {
    EXPECT_NE(std::string(e.what()).find("disturbance_process_noise[1] = -1"), std::string::npos)
        << e.what();
  }
  const std::array<double, 36> c = obs.covariance6();
  EXPECT_EQ(c[3 * 6 + 3], -1.0);
  EXPECT_EQ(c[4 * 6 + 4], -1.0);
  EXPECT_GT(c[0], 0.0);
  EXPECT_GT(c[5 * 6 + 5], 0.0);
  EXPECT_EQ(c[0 * 6 + 3], 0.0);
}
