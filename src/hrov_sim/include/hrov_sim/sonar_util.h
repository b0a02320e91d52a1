// Small deterministic helpers shared by the sonar and camera simulators: a seeded RNG,
// cell hashing, fast logarithms and value noise. ROS-free, header-only.
#pragma once
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace hrov_sim {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

inline std::uint64_t hashCell(std::int64_t i, std::int64_t j, std::uint64_t seed) {
  return splitmix64(splitmix64(static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^ seed) ^
                    static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full);
}

// xoshiro256+ seeded through splitmix64: fast and deterministic for a given seed.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& v : s_) v = x = splitmix64(x);
  }
  std::uint64_t next() {
    const std::uint64_t r = s_[0] + s_[3], t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = (s_[3] << 45) | (s_[3] >> 19);
    return r;
  }
  double uniformOpen() { return ((next() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }  // (0, 1)
  double normal() {  // Box-Muller
    const double u = uniformOpen(), v = uniformOpen();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }

 private:
  std::uint64_t s_[4];
};

// log2 to about 1e-4 absolute (plenty for 8-bit dB images); x must be > 0.
inline float fastLog2(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, 4);
  const float e = static_cast<float>(static_cast<int>((bits >> 23) & 255) - 127);
  bits = (bits & 0x007FFFFFu) | 0x3F800000u;
  float m;
  std::memcpy(&m, &bits, 4);
  return e + (-1.7417939f +
              (2.8212026f + (-1.4699568f + (0.44717955f - 0.056570851f * m) * m) * m) * m);
}
inline float fastLn(float x) { return 0.69314718f * fastLog2(x); }

// exp to about 1e-6 relative for x in [-80, 80].
inline float fastExp(float x) {
  x = x < -80.f ? -80.f : (x > 80.f ? 80.f : x);
  const float t = x * 1.44269504f;
  // floor(t) through an int (|t| < 116 here): the same value as std::floor, which costs a
  // libm-style sequence without SSE4.1 (the x86-64 baseline has no roundss).
  const auto ti = static_cast<std::int32_t>(t);
  const float fi = static_cast<float>(t < static_cast<float>(ti) ? ti - 1 : ti), f = t - fi;
  const float p =
      1.0f + f * (0.69314718f +
                  f * (0.24022651f + f * (0.05550411f + f * (0.00961813f + f * 0.00133336f))));
  const std::int32_t bits = (static_cast<std::int32_t>(fi) + 127) << 23;
  float scale;
  std::memcpy(&scale, &bits, 4);
  return p * scale;
}

// The four lattice values of the last cell valueNoise() looked up, so that neighbouring
// samples in one cell (consecutive camera pixels) skip the hashing. Same result as without.
struct ValueNoiseCell {
  std::int64_t i = INT64_MIN, j = 0;
  std::uint64_t seed = 0;
  double a = 0, b = 0, c = 0, d = 0;
};

// Smooth value noise in [0, 1] on a unit lattice (bilinear with smoothstep), seeded.
// cell: optional cache of the last lattice cell (ValueNoiseCell).
// floor(x) through a truncating conversion (|x| < 2^52; std::floor beyond): the same value as
// std::floor, which costs a libm-style sequence without SSE4.1 (no roundsd in the x86-64
// baseline); the camera simulator calls it twice per noise sample (issue 18).
inline double floorExact(double x) {
  if (!(std::abs(x) < 4503599627370496.0)) return std::floor(x);
  const double t = static_cast<double>(static_cast<std::int64_t>(x));
  return t > x ? t - 1.0 : t;
}

inline double valueNoise(double x, double y, std::uint64_t seed, ValueNoiseCell* cell = nullptr) {
  const double fx = floorExact(x), fy = floorExact(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  double u = x - fx, v = y - fy;
  u = u * u * (3 - 2 * u);
  v = v * v * (3 - 2 * v);
  auto h = [&](std::int64_t a, std::int64_t b) {
    return (hashCell(a, b, seed) >> 11) * (1.0 / 9007199254740992.0);
  };
  double a, b, c, d;
  if (cell && cell->i == i && cell->j == j && cell->seed == seed) {
    a = cell->a, b = cell->b, c = cell->c, d = cell->d;
  } else {
    a = h(i, j), b = h(i + 1, j), c = h(i, j + 1), d = h(i + 1, j + 1);
    if (cell) *cell = ValueNoiseCell{i, j, seed, a, b, c, d};
  }
  return (1 - v) * ((1 - u) * a + u * b) + v * ((1 - u) * c + u * d);
}

}  // namespace hrov_sim
