// Ocean current in {I}: a constant part plus a seeded first-order Gauss-Markov process per axis.
#pragma once
#include <Eigen/Dense>
#include <random>

namespace hrov_sim {

struct CurrentParams {
  Eigen::Vector3d mean_ned = Eigen::Vector3d::Zero();  // m/s
  double gm_sigma = 0.0;  // stationary standard deviation of the random part, m/s
  double gm_time_constant_s = 60.0;
  void validate() const;
};

class OceanCurrent {
 public:
  OceanCurrent(const CurrentParams& p, unsigned seed);
  void step(double dt);
  Eigen::Vector3d velocity() const { return p_.mean_ned + b_; }

 private:
  CurrentParams p_;
  Eigen::Vector3d b_ = Eigen::Vector3d::Zero();
  std::mt19937_64 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
};

}  // namespace hrov_sim
