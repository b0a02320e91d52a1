// Angle helpers shared by every package (ROS-free).
#pragma once
#include <cmath>

namespace hrov {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

// Wraps an angle to (-pi, pi].
inline double wrapPi(double a) {
  if (!std::isfinite(a)) return a;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

// Smallest signed difference a - b, in (-pi, pi].
inline double angleDiff(double a, double b) { return wrapPi(a - b); }

inline double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

}  // namespace hrov
