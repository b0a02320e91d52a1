// Sensorless estimate of the external (tether) force on the vehicle (issue 15; thesis section
// 8.1, second item: "detecting significant tether forces without requiring additional hardware").
// ROS-free core (Eigen only); the ROS layer and the emergency_source switch are not built yet.
//
// Choice: a Kalman filter with disturbance states (not a momentum-based observer). Both estimate
// d in  M nu_dot = tau - n(nu) + d  from the applied thrust tau and the measured body velocity
// nu; the Kalman filter also gives the covariance of d (to be published with the estimate and to
// set an alarm level in units of sigma), and it weighs the velocity noise against the expected
// rate of change of d explicitly (two physical tuning numbers instead of one observer gain).
// The model is extended by the state d (random walk), nu is measured:
//   x = [nu; d],  nu_k+1 = nu_k + dt M^-1 (tau_k - n(nu_k) + d_k) + w_nu,  d_k+1 = d_k + w_d,
//   y_k = nu_k + v_k,
// linearised about the estimate (extended Kalman filter; dn/dnu by central differences).
// n(nu) is the vehicle's own model (chapter 2: Coriolis, damping, restoring), given as a function
// so the same filter serves the 4-DOF model of eq. (2.18) + (2.16) or any other.
#pragma once

#include <Eigen/Core>

#include <functional>
#include <stdexcept>
#include <string>

namespace hrov_tether {

class ObserverError : public std::invalid_argument {
 public:
  explicit ObserverError(const std::string& what) : std::invalid_argument(what) {}
};

struct ForceObserverParams {
  int dof = 4;           // e.g. surge, sway, heave, yaw (thesis section 2.4)
  Eigen::MatrixXd mass;  // M (dof x dof): rigid body + added mass, symmetric positive definite
  // Process noise intensities (per second): velocity model error, (m/s)^2/s, and the random walk
  // of the disturbance, N^2/s (or (N m)^2/s for a moment): how fast a tether force may change.
  Eigen::VectorXd velocity_process_noise;     // dof
  Eigen::VectorXd disturbance_process_noise;  // dof
  Eigen::VectorXd
      velocity_measurement_sigma;  // dof, m/s (rad/s): navigation velocity noise (1 sigma)
  Eigen::VectorXd initial_disturbance_sigma;  // dof, N (N m)
  void validate() const;  // throws ObserverError naming the field, its value and the bound
};

class ForceObserver {
 public:
  using Model = std::function<Eigen::VectorXd(const Eigen::VectorXd& nu)>;  // n(nu), dof
  ForceObserver(const ForceObserverParams& p, Model n);

  /// Starts at the measured velocity with d = 0 and the initial covariances.
  void reset(const Eigen::VectorXd& nu_measured);
  /// One step of dt seconds: predict with the thrust tau applied over it, then correct with the
  /// velocity measured at its end. Non-finite or mis-sized input, or dt outside (0, 1] s, is
  /// refused (ObserverError) and the state is left as it was.
  void update(double dt, const Eigen::VectorXd& tau, const Eigen::VectorXd& nu_measured);

  const Eigen::VectorXd& disturbance() const { return d_; }  // the estimated external force/moment
  Eigen::MatrixXd disturbanceCovariance() const { return P_.bottomRightCorner(dof_, dof_); }
  const Eigen::VectorXd& velocity() const { return nu_; }
  bool initialized() const { return initialized_; }

 private:
  void check(const Eigen::VectorXd& v, const char* what) const;
  ForceObserverParams p_;
  Model n_;
  int dof_;
  Eigen::MatrixXd Minv_;
  Eigen::VectorXd nu_, d_;
  Eigen::MatrixXd P_;
  bool initialized_ = false;
};

}  // namespace hrov_tether
