// Navigation sensors with configurable, seeded noise (thesis section 7.1.5): DVL, AHRS,
// depth, altimeter and USBL fixes of the vehicle from the support ship.
#pragma once
#include <Eigen/Dense>
#include <deque>
#include <random>

#include "hrov_sim/vehicle_model.h"

namespace hrov_sim {

struct SensorNoise {
  double dvl_sigma_m_s = 0.01;
  double dvl_max_altitude_m = 80.0;  // no bottom lock above this altitude
  double ahrs_yaw_sigma_rad = 0.005;
  double ahrs_rate_sigma_rad_s = 0.002;
  double depth_sigma_m = 0.02;
  double altimeter_sigma_m = 0.05;
  double usbl_period_s = 1.0;
  double usbl_range_sigma_m = 0.1;
  double usbl_range_sigma_rel = 0.003;  // fraction of range
  double usbl_bearing_sigma_rad = 0.005;
  double usbl_elevation_sigma_rad = 0.005;
  double usbl_processing_latency_s = 0.3;  // plus the two-way travel time range/750 s
  double sound_speed_m_s = 1500.0;
  void validate() const;
};

struct DvlMeasurement {
  double u, v, w, altitude;
  bool valid;
};
struct AhrsMeasurement {
  double roll, pitch, yaw, p, q, r;
};
struct UsblMeasurement {
  double stamp;      // time of the measurement, s
  double available;  // time at which it reaches the vehicle, s
  double range, bearing, elevation;
  Eigen::Vector3d position_ned;  // ship position + range/bearing/elevation
};

class SensorSuite {
 public:
  SensorSuite(const SensorNoise& n, unsigned seed);
  DvlMeasurement dvl(const VehicleState& s, double seabed_depth);
  AhrsMeasurement ahrs(const VehicleState& s);
  double depth(const VehicleState& s);
  double altimeter(const VehicleState& s, double seabed_depth);
  // Schedules USBL fixes at the configured period; returns the fixes whose latency elapsed.
  std::vector<UsblMeasurement> usbl(double t, const VehicleState& s,
                                    const Eigen::Vector3d& ship_ned);

 private:
  double g(double sigma) { return sigma > 0 ? sigma * n_(rng_) : 0.0; }
  SensorNoise n_cfg_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
  double next_usbl_ = 0.0;
  std::deque<UsblMeasurement> in_flight_;
};

}  // namespace hrov_sim
