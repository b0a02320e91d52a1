// The sensorless tether-force estimate on the BlueROV2 Heavy (issue 15), ROS-free: ForceObserver
// (force_observer.h) wired to the vehicle's own models of thesis chapter 2, so that the nodelet
// (src/ros/force_observer_nodelet.cpp) and its tests run the same code.
//  - n(nu): hrov_sim::VehicleModel, eq. (2.18) + heave (2.16)-(2.17), Table 2.2, without current
//    (the vehicle does not measure it; the drag of a current ends up in d), in 4 DOF
//    nu = [u, v, w, r]: n(nu) = -M nu_dot(tau = 0), M = diag(m_u, m_v, m_w, m_r) (2.15), (2.17).
//  - tau: the commanded RPMs through the thrusters' first-order lag and thrust curve
//    (hrov_sim::ThrusterBank, section 2.7, eq. (2.22)), averaged over each interval.
// Header-only (inline): links against hrov_sim_core and hrov_common_core where it is used.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "hrov_common/thruster_layout.h"
#include "hrov_sim/thrusters.h"
#include "hrov_sim/vehicle_model.h"
#include "hrov_tether/force_observer.h"

namespace hrov_tether {

class VehicleForceObserver {
 public:
  static constexpr int kDof = 4;                                       // surge, sway, heave, yaw
  static constexpr std::array<int, kDof> kWrenchIndex = {0, 1, 2, 5};  // rows in the 6-DOF wrench

  /// `tuning`: the noise intensities (its dof and mass are set here). substep_s: sub-step of the
  /// thruster lag within an interval; max_gap_s: a longer gap restarts the estimate from 0.
  /// Throws ObserverError / std::invalid_argument naming a bad value.
  VehicleForceObserver(const hrov_sim::VehicleParams& vp, const hrov::ThrusterLayout& layout,
                       ForceObserverParams tuning, double substep_s = 0.01, double max_gap_s = 1.0)
      : model_(vp),
        bank_(layout),
        curve_(layout.curve),
        substep_s_(substep_s),
        max_gap_s_(max_gap_s) {
    forces_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(layout.thrusters.size()));
    if (!(substep_s > 0.0) || substep_s > 0.1)
      throw ObserverError("VehicleForceObserver: substep_s = " + std::to_string(substep_s) +
                          " is outside (0, 0.1] s");
    if (!(max_gap_s > 0.0) || max_gap_s > 1.0)
      throw ObserverError("VehicleForceObserver: max_gap_s = " + std::to_string(max_gap_s) +
                          " is outside (0, 1] s");
    tuning.dof = kDof;
    const Eigen::Vector4d m(vp.mu(), vp.mv(), vp.mw(), vp.mr());
    tuning.mass = m.asDiagonal();
    const hrov_sim::VehicleModel* model = &model_;
    observer_ = std::make_unique<ForceObserver>(tuning, [model, m](const Eigen::VectorXd& nu) {
      Eigen::Matrix<double, 8, 1> s = Eigen::Matrix<double, 8, 1>::Zero();
      s.tail<4>() = nu;
      const Eigen::Matrix<double, 8, 1> d = model->derivative(s, hrov_sim::VehicleInput());
      return Eigen::VectorXd(-m.cwiseProduct(d.tail<4>()));
    });
  }

  VehicleForceObserver(const VehicleForceObserver&) = delete;  // n(nu) points at model_
  VehicleForceObserver& operator=(const VehicleForceObserver&) = delete;

  size_t thrusters() const { return bank_.size(); }
  /// The RPMs commanded from now on (saturated as the ESCs do). Throws on a wrong size.
  void command(const std::vector<double>& rpm) { bank_.command(rpm); }

  /// A velocity sample nu = [u, v, w, r] at time t (the thrust since the previous sample is the
  /// one commanded before this call). Returns false when the estimate was restarted from 0 (first
  /// sample, time going back, a gap > max_gap_s, or a failed update); throws ObserverError on a
  /// non-finite sample without changing the state.
  bool update(double t, const Eigen::Vector4d& nu) {
    if (!nu.allFinite() || !std::isfinite(t))
      throw ObserverError("VehicleForceObserver: non-finite sample");
    bool ok = observer_->initialized() && t > last_t_ && t - last_t_ <= max_gap_s_;
    if (ok) {
      const double dt = t - last_t_;
      try {
        observer_->update(dt, meanThrust(dt), nu);
      } catch (const ObserverError&) {
        ok = false;
      }
    }
    if (!ok) observer_->reset(nu);
    last_t_ = t;
    return ok;
  }

  const Eigen::VectorXd& disturbance() const { return observer_->disturbance(); }  // [X, Y, Z, N]
  /// Row-major 6 x 6 covariance of (Fx, Fy, Fz, Mx, My, Mz); roll and pitch, not estimated, have
  /// -1 on the diagonal and 0 elsewhere.
  std::array<double, 36> covariance6() const {
    std::array<double, 36> c{};
    c[3 * 6 + 3] = c[4 * 6 + 4] = -1.0;
    const Eigen::MatrixXd P = observer_->disturbanceCovariance();
    for (int i = 0; i < kDof; ++i)
      for (int j = 0; j < kDof; ++j) c[kWrenchIndex[i] * 6 + kWrenchIndex[j]] = P(i, j);
    return c;
  }
  double lastTime() const { return last_t_; }
  /// Each thruster's modelled force over the last interval (N; the thrust curve of its lagged RPM,
  /// averaged as the wrench is): what the thruster residual monitor regresses on.
  const Eigen::VectorXd& thrusterForces() const { return forces_; }

 private:
  Eigen::VectorXd meanThrust(double dt) {
    const int n = std::max(1, static_cast<int>(std::ceil(dt / substep_s_ - 1e-9)));
    Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
    forces_.setZero();
    auto add_forces = [this](double wgt) {
      const std::vector<double>& rpm = bank_.rpm();
      for (size_t j = 0; j < rpm.size(); ++j)
        forces_(static_cast<Eigen::Index>(j)) += wgt * curve_.thrust(rpm[j]);
    };
    for (int i = 0; i < n; ++i) {
      const Eigen::Matrix<double, 6, 1> a = bank_.wrench();
      add_forces(0.5);
      bank_.step(dt / n);
      sum += 0.5 * (a + bank_.wrench());  // trapezoid over the sub-step
      add_forces(0.5);
    }
    forces_ /= n;
    Eigen::VectorXd tau(kDof);
    for (int i = 0; i < kDof; ++i) tau(i) = sum(kWrenchIndex[i]) / n;
    return tau;
  }

  hrov_sim::VehicleModel model_;
  hrov_sim::ThrusterBank bank_;
  hrov::ThrusterCurve curve_;
  Eigen::VectorXd forces_;
  std::unique_ptr<ForceObserver> observer_;
  double substep_s_, max_gap_s_, last_t_ = -1.0;
};

}  // namespace hrov_tether
