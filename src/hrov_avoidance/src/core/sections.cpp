#include "hrov_avoidance/sections.h"

#include "hrov_common/angles.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hrov_avoidance {

double wrapPi(double a) {
  if (!std::isfinite(a)) throw std::invalid_argument("wrapPi: angle is not finite");
  return hrov::wrapPi(a);
}

SectionGeometry::SectionGeometry(double fov_rad, int count) : fov_(fov_rad), count_(count) {
  if (!std::isfinite(fov_rad) || fov_rad <= 0.0 || fov_rad >= 2.0 * M_PI) {
    std::ostringstream os;
    os << "SectionGeometry: field of view must be in (0, 2*pi) rad, got " << fov_rad;
    throw std::invalid_argument(os.str());
  }
  if (count < 1 || count % 2 == 0) {
    std::ostringstream os;
    os << "SectionGeometry: section count must be a positive odd number (one section "
          "centred on the heading), got "
       << count;
    throw std::invalid_argument(os.str());
  }
}

void SectionGeometry::checkSection(int s) const {
  if (s < 1 || s > count_) {
    std::ostringstream os;
    os << "SectionGeometry: section " << s << " outside 1.." << count_;
    throw std::out_of_range(os.str());
  }
}

double SectionGeometry::lowerBound(int s) const {
  checkSection(s);
  return -0.5 * fov_ + (s - 1) * widthRad();
}

double SectionGeometry::upperBound(int s) const {
  checkSection(s);
  return -0.5 * fov_ + s * widthRad();
}

double SectionGeometry::centre(int s) const {
  checkSection(s);
  return -0.5 * fov_ + (s - 0.5) * widthRad();
}

bool SectionGeometry::inFov(double b) const {
  if (!std::isfinite(b)) throw std::invalid_argument("SectionGeometry: bearing is not finite");
  return std::fabs(b) <= 0.5 * fov_;
}

int SectionGeometry::sectionOf(double b) const {
  if (!inFov(b)) return 0;
  const int s = static_cast<int>(std::floor((b + 0.5 * fov_) / widthRad())) + 1;
  return std::clamp(s, 1, count_);
}

int SectionGeometry::targetSection(double b) const {
  const double w = wrapPi(b);
  if (inFov(w)) return sectionOf(w);
  return w < 0.0 ? 1 : count_;  // Thesis eq. (6.16)
}

double SectionGeometry::sectionPosition(double b) const {
  const double w = wrapPi(b);
  const double pos = (w + 0.5 * fov_) / widthRad() + 0.5;
  return std::clamp(pos, 0.5, count_ + 0.5);
}

std::vector<int> SectionGeometry::sectionsCovered(double b, double extent) const {
  if (!std::isfinite(b) || !std::isfinite(extent) || extent < 0.0)
    throw std::invalid_argument(
        "SectionGeometry::sectionsCovered: bearing must be finite and extent finite and >= 0");
  std::vector<int> out;
  if (extent == 0.0) {
    const int s = sectionOf(b);
    if (s > 0) out.push_back(s);
    return out;
  }
  const double lo = b - 0.5 * extent, hi = b + 0.5 * extent;
  constexpr double kTouch = 1e-9;  // rad; a mere touch (within rounding) is no overlap
  for (int s = 1; s <= count_; ++s) {
    if (hi > lowerBound(s) + kTouch && lo < upperBound(s) - kTouch) out.push_back(s);
  }
  return out;
}

}  // namespace hrov_avoidance
