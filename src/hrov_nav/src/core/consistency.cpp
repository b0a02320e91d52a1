#include "hrov_nav/consistency.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hrov_common/angles.h"

namespace hrov_nav {

RateConsistency::RateConsistency(double window_s, double bound, double stuck_band, bool angle)
    : window_s_(window_s), bound_(bound), stuck_band_(stuck_band), angle_(angle) {
  if (!(window_s > 0 && bound > 0 && stuck_band >= 0))
    throw std::invalid_argument("consistency check: window and bound must be > 0, stuck band >= 0");
}

void RateConsistency::reset() {
  s_.clear();
  full_ = false;
  residual_ = constant_s_ = 0.0;
}

void RateConsistency::add(double t, double m, double rate, bool rate_valid) {
  if (!rate_valid || !std::isfinite(m) || !std::isfinite(rate)) {
    reset();
    return;
  }
  if (!s_.empty() && !(t > s_.back().t)) return;
  const double integral =
      s_.empty() ? 0.0 : s_.back().integral + 0.5 * (rate + last_rate_) * (t - s_.back().t);
  last_rate_ = rate;
  s_.push_back({t, m, integral});
  // Keep one sample at or before t - W.
  while (s_.size() > 2 && s_[1].t <= t - window_s_ + 1e-9) s_.pop_front();
  // How long the measurement has repeated its latest value (within the stuck band).
  if (s_.size() >= 2 && std::abs(angle_ ? hrov::wrapPi(m - s_[s_.size() - 2].m)
                                        : m - s_[s_.size() - 2].m) <= stuck_band_)
    constant_s_ += t - s_[s_.size() - 2].t;
  else
    constant_s_ = 0.0;
  full_ = s_.front().t <= t - window_s_ + 1e-9;
  if (!full_) return;
  const Sample& a = s_.front();
  const Sample& b = s_.back();
  const double dm = angle_ ? hrov::wrapPi(b.m - a.m) : b.m - a.m;
  residual_ = dm - (b.integral - a.integral);
}

RateConsistency::Verdict RateConsistency::verdict() const {
  if (!full_ || std::abs(residual_) <= bound_) return Verdict::kOk;
  return constant_s_ >= 0.25 * window_s_ ? Verdict::kStuck : Verdict::kInconsistent;
}

double RateConsistency::predicted() const {
  if (s_.empty()) return 0.0;
  const double p = s_.front().m + (s_.back().integral - s_.front().integral);
  return angle_ ? hrov::wrapPi(p) : p;
}

}  // namespace hrov_nav
