#include "hrov_sim/ocean_current.h"

#include <cmath>
#include <stdexcept>

namespace hrov_sim {

void CurrentParams::validate() const {
  if (!mean_ned.allFinite()) throw std::invalid_argument("current: mean_ned is not finite");
  if (!(gm_sigma >= 0)) throw std::invalid_argument("current: gm_sigma must be >= 0");
  if (!(gm_time_constant_s > 0))
    throw std::invalid_argument("current: gm_time_constant_s must be > 0");
}

OceanCurrent::OceanCurrent(const CurrentParams& p, unsigned seed) : p_(p), rng_(seed) {
  p_.validate();
}

void OceanCurrent::step(double dt) {
  if (p_.gm_sigma <= 0) return;
  // Exact discretisation of db = -b/T dt + sqrt(2 sigma^2 / T) dW.
  const double a = std::exp(-dt / p_.gm_time_constant_s);
  const double s = p_.gm_sigma * std::sqrt(1.0 - a * a);
  for (int i = 0; i < 3; ++i) b_[i] = a * b_[i] + s * n_(rng_);
}

}  // namespace hrov_sim
