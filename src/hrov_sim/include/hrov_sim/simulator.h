// The headless BlueROV2 Heavy simulator (ROS-free): vehicle dynamics, thrusters, current,
// sensors and an external wrench input for the tether (thesis eq. 5.25).
#pragma once
#include <vector>

#include "hrov_sim/faults.h"
#include "hrov_sim/ocean_current.h"
#include "hrov_sim/sensors.h"
#include "hrov_sim/thrusters.h"
#include "hrov_sim/vehicle_model.h"
#include "hrov_sim/world.h"

namespace hrov_sim {

struct SimConfig {
  double physics_dt_s = 0.01;  // RK4 step (>= 100 Hz)
  double cmd_timeout_s =
      0.5;  // ESC failsafe: a thruster command older than this stops the thrusters
  VehicleParams vehicle;
  hrov::ThrusterLayout thrusters = hrov::ThrusterLayout::blueRovHeavy();
  CurrentParams current;
  SensorNoise noise;
  unsigned seed = 1;
  VehicleState initial;
  std::vector<Fault> faults;  // injected faults (hrov_sim/faults.h)
  void validate() const;
};

class Simulator {
 public:
  Simulator(const SimConfig& cfg, const World& world);

  // Commanded RPMs, stamped with the simulation time at which they were computed.
  void commandRpm(const std::vector<double>& rpm, double stamp);
  // Extra generalised force in {B} (eq. 5.25), held until changed.
  void setExternalWrench(const Eigen::Matrix<double, 6, 1>& tau) { tau_ext_ = tau; }
  void step();  // advances one physics step

  double time() const { return t_; }
  const VehicleState& state() const { return s_; }
  const ThrusterBank& thrusters() const { return bank_; }
  Eigen::Vector3d current() const { return current_.velocity(); }
  Eigen::Matrix<double, 6, 1> thrusterWrench() const { return bank_.wrench(); }
  const World& world() const { return world_; }
  SensorSuite& sensors() { return sensors_; }
  FaultInjector& faults() { return faults_; }
  // Names of the thrusters, the targets of thruster faults.
  static std::vector<std::string> thrusterNames(const hrov::ThrusterLayout& l);
  bool commandStale() const { return t_ - cmd_stamp_ > cfg_.cmd_timeout_s; }
  const SimConfig& config() const { return cfg_; }

 private:
  SimConfig cfg_;
  World world_;
  VehicleModel model_;
  ThrusterBank bank_;
  OceanCurrent current_;
  SensorSuite sensors_;
  FaultInjector faults_;
  VehicleState s_;
  Eigen::Matrix<double, 6, 1> tau_ext_ = Eigen::Matrix<double, 6, 1>::Zero();
  double t_ = 0.0;
  unsigned long long steps_ = 0;  // time = steps * dt, free of accumulated rounding
  double cmd_stamp_ = -1e9;
};

}  // namespace hrov_sim
