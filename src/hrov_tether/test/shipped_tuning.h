// The force observer's tuning as config/force_observer.yaml ships it, for the gtests that run
// the observer the way the stack does (vehicle_force_observer_test, thruster_residual_test).
#pragma once

#include <Eigen/Core>

#include "hrov_tether/vehicle_force_observer.h"

namespace hrov_tether {

inline ForceObserverParams shippedTuning() {
  ForceObserverParams p;
  p.velocity_process_noise = Eigen::VectorXd::Constant(4, 1e-6);
  p.disturbance_process_noise = Eigen::Vector4d(20.0, 20.0, 20.0, 2.0);
  p.velocity_measurement_sigma = Eigen::Vector4d(0.01, 0.01, 0.01, 0.002);
  p.initial_disturbance_sigma = Eigen::Vector4d(50.0, 50.0, 50.0, 10.0);
  return p;
}

}  // namespace hrov_tether
