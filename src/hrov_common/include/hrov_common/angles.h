// Angle helpers shared by every package (ROS-free).
#pragma once
#include <cmath>

namespace hrov {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

// Wraps an angle to (-pi, pi].
// fmod(a, 2 pi) is exact, so an angle already in (-pi, pi] comes back unchanged, bit for bit
// (the form fmod(a + pi, 2 pi) - pi rounds twice: wrapPi(0.1) != 0.1).
inline double wrapPi(double a) {
  if (!std::isfinite(a)) return a;
  const double two_pi = 2.0 * kPi;
  double w = std::fmod(a, two_pi);  // (-2 pi, 2 pi), exact
  if (w > kPi) w -= two_pi;
  if (w <= -kPi) w += two_pi;
  return w;
}

// Smallest signed difference a - b, in (-pi, pi].
inline double angleDiff(double a, double b) { return wrapPi(a - b); }

inline double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

}  // namespace hrov
