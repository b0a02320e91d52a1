// Sensorless tether-force estimate (ForceObserver, issue 15) on a synthetic vehicle: the 4-DOF
// model of thesis eq. (2.18) + heave (2.16) with the coefficients of Table 2.2 (values as in
// hrov_sim::VehicleParams), integrated exactly here by RK4 at 1 ms, velocity measured with
// seeded Gaussian noise at 50 Hz; the observer gets the same model and the applied thrust.
#include "hrov_tether/force_observer.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <cstdio>
#include <random>

using namespace hrov_tether;

namespace {
// Table 2.2: m 11.5 kg, Iz 0.245, X_udot -27.08, Y_vdot -25.95, Z_wdot -29.91, N_rdot -1.00
// (sign read as in hrov_sim), linear and quadratic damping; nu = [u, v, w, r].
const double mu = 11.5 + 27.08, mv = 11.5 + 25.95, mw = 11.5 + 29.91, mr = 0.245 + 1.00;
Eigen::VectorXd model(const Eigen::VectorXd& x) {
  const double u = x(0), v = x(1), w = x(2), r = x(3);
  Eigen::VectorXd n(4);
  n << -mv * v * r + (1.17 + 46.27 * std::abs(u)) * u,  // (2.18): Coriolis + damping
      mu * u * r + (1.17 + 46.27 * std::abs(v)) * v,
      (1.11 + 50.28 * std::abs(w)) * w + 0.5,  // (2.16), net weight -0.5 N (rises)
      -(mu - mv) * u * v + (0.5 + 1.0 * std::abs(r)) * r;
  return n;
}
Eigen::MatrixXd mass() { return Eigen::Vector4d(mu, mv, mw, mr).asDiagonal(); }

ForceObserverParams params() {
  ForceObserverParams p;
  p.mass = mass();
  p.velocity_process_noise = Eigen::VectorXd::Constant(4, 1e-6);
  p.disturbance_process_noise = Eigen::Vector4d(200.0, 200.0, 200.0, 20.0);
  p.velocity_measurement_sigma = Eigen::Vector4d(0.01, 0.01, 0.01, 0.01);
  p.initial_disturbance_sigma = Eigen::Vector4d(50.0, 50.0, 50.0, 10.0);
  return p;
}

struct PullRun {
  double rms_err = 0, max_abs_before = 0, t_true_50 = -1, t_est_50 = -1, sigma = 0, err_std = 0;
};

// Thrust: surge 30 N + 10 sin(0.3 t), yaw 0.5 sin(0.2 t). Disturbance (tether) on surge: zero until
// 60 s, then -70 N reached linearly in 20 s (the cable tightening as the vehicle pulls).
PullRun simulate(double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  ForceObserver obs(params(), model);
  Eigen::VectorXd nu = Eigen::VectorXd::Zero(4);
  obs.reset(nu);
  auto dist = [](double t) { return t < 60.0 ? 0.0 : -70.0 * std::min(1.0, (t - 60.0) / 20.0); };
  auto f = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& tau, double d) {
    Eigen::VectorXd dd = Eigen::VectorXd::Zero(4);
    dd(0) = d;
    return Eigen::VectorXd(mass().inverse() * (tau - model(x) + dd));
  };
  PullRun r;
  double se = 0, s1 = 0, s2 = 0;
  int ne = 0;
  const double h = 1e-3, T = 0.02;
  for (int k = 0; k < 6000; ++k) {  // 120 s
    const double t0 = k * T;
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(4);
    tau(0) = 30.0 + 10.0 * std::sin(0.3 * t0);
    tau(3) = 0.5 * std::sin(0.2 * t0);
    for (int i = 0; i < 20; ++i) {  // RK4 at 1 ms, disturbance at the sub-step times
      const double t = t0 + i * h;
      const Eigen::VectorXd k1 = f(nu, tau, dist(t)),
                            k2 = f(nu + 0.5 * h * k1, tau, dist(t + 0.5 * h));
      const Eigen::VectorXd k3 = f(nu + 0.5 * h * k2, tau, dist(t + 0.5 * h)),
                            k4 = f(nu + h * k3, tau, dist(t + h));
      nu += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    Eigen::VectorXd meas = nu;
    for (int j = 0; j < 4; ++j) meas(j) += gauss(rng);
    obs.update(T, tau, meas);
    const double t1 = t0 + T, est = obs.disturbance()(0), truth = dist(t1);
    if (t1 < 60.0 && t1 > 5.0)
      r.max_abs_before = std::max(r.max_abs_before, obs.disturbance().cwiseAbs().maxCoeff());
    if (r.t_true_50 < 0 && truth < -50.0) r.t_true_50 = t1;
    if (r.t_est_50 < 0 && est < -50.0 && t1 > 5.0) r.t_est_50 = t1;
    if (t1 >= 90.0) {
      se += (est - truth) * (est - truth);
      s1 += est - truth;
      s2 += (est - truth) * (est - truth);
      ++ne;
    }
  }
  r.rms_err = std::sqrt(se / ne);
  r.err_std = std::sqrt(s2 / ne - (s1 / ne) * (s1 / ne));
  r.sigma = std::sqrt(obs.disturbanceCovariance()(0, 0));
  return r;
}
}  // namespace

TEST(ForceObserver, EstimatesATighteningTetherForce) {
  const PullRun r = simulate(0.01, 7);
  std::printf(
      "RMS error %.3f N over 90-120 s (70 N applied), est. sigma %.3f N, error std %.3f N; 50 N "
      "crossing: "
      "true %.2f s, estimate %.2f s (delay %.2f s); max |d| before the pull %.2f N\n",
      r.rms_err, r.sigma, r.err_std, r.t_true_50, r.t_est_50, r.t_est_50 - r.t_true_50,
      r.max_abs_before);
  // Measured (seed 7, 0.01 m/s noise): RMS 2.12 N, sigma 4.21 N, 50 N crossing 0.58 s early,
  // at most 7.4 N estimated before the pull.
  EXPECT_LT(r.rms_err, 0.05 * 70.0);
  ASSERT_GT(r.t_est_50, 0.0);
  EXPECT_LT(std::abs(r.t_est_50 - r.t_true_50), 1.0);
  EXPECT_LT(r.max_abs_before, 0.3 * 50.0);  // no false alarm without a tether force
  // The covariance is a usable error bar: the empirical error spread is within 3x of it.
  EXPECT_GT(r.err_std, r.sigma / 3.0);
  EXPECT_LT(r.err_std, 3.0 * r.sigma);
}

TEST(ForceObserver, NoiseFreeMeasurementsGiveTheExactForce) {
  const PullRun r = simulate(1e-9, 1);
  EXPECT_LT(r.rms_err, 0.2);  // only the model's time discretisation (50 Hz) remains
}

TEST(ForceObserver, BadInputIsRefusedAndTheStateKept) {
  ForceObserverParams p = params();
  p.mass(0, 0) = -1.0;
  EXPECT_THROW(ForceObserver(p, model), ObserverError);
  p = params();
  p.velocity_measurement_sigma(2) = 0.0;
  try {
    ForceObserver o(p, model);
    FAIL();
  } catch (const ObserverError& e) {
    EXPECT_NE(std::string(e.what()).find("velocity_measurement_sigma[2] = 0 is outside (0, 10]"),
              std::string::npos)
        << e.what();
  }
  p = params();
  p.disturbance_process_noise.resize(3);
  EXPECT_THROW(ForceObserver(p, model), ObserverError);
  EXPECT_THROW(ForceObserver(params(), ForceObserver::Model()), ObserverError);
  ForceObserver o(params(), model);
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(4);
  EXPECT_THROW(o.update(0.02, z, z), ObserverError);  // not reset
  o.reset(z);
  o.update(0.02, z, z);
  const Eigen::VectorXd d = o.disturbance();
  const Eigen::MatrixXd P = o.disturbanceCovariance();
  Eigen::VectorXd bad = z;
  bad(1) = std::nan("");
  EXPECT_THROW(o.update(0.02, bad, z), ObserverError);
  EXPECT_THROW(o.update(0.02, z, bad), ObserverError);
  EXPECT_THROW(o.update(0.0, z, z), ObserverError);
  EXPECT_THROW(o.update(5.0, z, z), ObserverError);
  EXPECT_THROW(o.update(0.02, Eigen::VectorXd::Zero(3), z), ObserverError);
  EXPECT_EQ(o.disturbance(), d);
  EXPECT_EQ(o.disturbanceCovariance(), P);
}
