#include "hrov_sim/sensors.h"

#include <cmath>
#include <stdexcept>

#include "hrov_common/angles.h"

namespace hrov_sim {

void SensorNoise::validate() const {
  const double v[] = {dvl_sigma_m_s,
                      ahrs_yaw_sigma_rad,
                      ahrs_rate_sigma_rad_s,
                      depth_sigma_m,
                      altimeter_sigma_m,
                      usbl_range_sigma_m,
                      usbl_range_sigma_rel,
                      usbl_bearing_sigma_rad,
                      usbl_elevation_sigma_rad,
                      usbl_processing_latency_s};
  for (double x : v)
    if (!(x >= 0))
      throw std::invalid_argument("sensor noise: every sigma and latency must be >= 0");
  if (!(usbl_period_s > 0)) throw std::invalid_argument("sensor noise: usbl_period_s must be > 0");
  if (!(sound_speed_m_s > 0))
    throw std::invalid_argument("sensor noise: sound_speed_m_s must be > 0");
}

SensorSuite::SensorSuite(const SensorNoise& n, unsigned seed) : n_cfg_(n), rng_(seed) {
  n_cfg_.validate();
}

DvlMeasurement SensorSuite::dvl(const VehicleState& s, double seabed_depth) {
  const double alt = seabed_depth - s.z;
  DvlMeasurement m{s.u + g(n_cfg_.dvl_sigma_m_s), s.v + g(n_cfg_.dvl_sigma_m_s),
                   s.w + g(n_cfg_.dvl_sigma_m_s), alt + g(n_cfg_.altimeter_sigma_m),
                   alt > 0.3 && alt < n_cfg_.dvl_max_altitude_m};
  if (!m.valid) m.altitude = std::nan("");
  return m;
}

AhrsMeasurement SensorSuite::ahrs(const VehicleState& s) {
  return {0.0, 0.0, hrov::wrapPi(s.psi + g(n_cfg_.ahrs_yaw_sigma_rad)),
          0.0, 0.0, s.r + g(n_cfg_.ahrs_rate_sigma_rad_s)};
}

double SensorSuite::depth(const VehicleState& s) { return s.z + g(n_cfg_.depth_sigma_m); }

double SensorSuite::altimeter(const VehicleState& s, double seabed_depth) {
  return seabed_depth - s.z + g(n_cfg_.altimeter_sigma_m);
}

std::vector<UsblMeasurement> SensorSuite::usbl(double t, const VehicleState& s,
                                               const Eigen::Vector3d& ship) {
  if (t + 1e-9 >= next_usbl_) {
    next_usbl_ += n_cfg_.usbl_period_s;
    if (next_usbl_ < t) next_usbl_ = t + n_cfg_.usbl_period_s;
    const Eigen::Vector3d d = Eigen::Vector3d(s.x, s.y, s.z) - ship;
    const double range_true = d.norm();
    const double horiz = std::hypot(d.x(), d.y());
    UsblMeasurement m;
    m.stamp = t;
    m.range = range_true + g(n_cfg_.usbl_range_sigma_m + n_cfg_.usbl_range_sigma_rel * range_true);
    m.bearing = hrov::wrapPi(std::atan2(d.y(), d.x()) + g(n_cfg_.usbl_bearing_sigma_rad));
    m.elevation = std::atan2(d.z(), horiz) + g(n_cfg_.usbl_elevation_sigma_rad);
    m.position_ned = ship + Eigen::Vector3d(m.range * std::cos(m.elevation) * std::cos(m.bearing),
                                            m.range * std::cos(m.elevation) * std::sin(m.bearing),
                                            m.range * std::sin(m.elevation));
    m.available = t + n_cfg_.usbl_processing_latency_s + 2.0 * range_true / n_cfg_.sound_speed_m_s;
    in_flight_.push_back(m);
  }
  std::vector<UsblMeasurement> out;
  while (!in_flight_.empty() && in_flight_.front().available <= t + 1e-9) {
    out.push_back(in_flight_.front());
    in_flight_.pop_front();
  }
  return out;
}

}  // namespace hrov_sim
