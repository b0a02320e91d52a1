// Shading helpers shared by CameraSimulator::render and renderCameraReference (camera_sim.h):
// the texture, the per-channel attenuation and the finishing stage (auto exposure, gamma,
// seeded sensor noise). Internal to hrov_sim_core.
#pragma once
#include <emmintrin.h>
#include <Eigen/Dense>
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <thread>
#include <vector>

#include "hrov_sim/camera_sim.h"
#include "hrov_sim/sonar_util.h"

namespace hrov_sim {
namespace camera_detail {

inline Eigen::Array3d expNeg(const Eigen::Vector3d& k, double x) {
  return Eigen::Array3d(fastExp(static_cast<float>(-k.x() * x)),
                        fastExp(static_cast<float>(-k.y() * x)),
                        fastExp(static_cast<float>(-k.z() * x)));
}

// expNeg with the three fastExp evaluations in one SSE2 register: the same IEEE single
// operations in the same order per lane (truncating conversion, compare, multiply, add), so
// the same bits as expNeg (camera_bench checks the images). fastExp: sonar_util.h.
// fastExp of four lanes (sonar_util.h), lane by lane the same IEEE single operations.
inline __m128 fastExp4(__m128 v) {
  v = _mm_max_ps(_mm_set1_ps(-80.f), _mm_min_ps(v, _mm_set1_ps(80.f)));
  const __m128 t = _mm_mul_ps(v, _mm_set1_ps(1.44269504f));
  __m128i ti = _mm_cvttps_epi32(t);
  ti = _mm_add_epi32(
      ti, _mm_castps_si128(_mm_cmplt_ps(t, _mm_cvtepi32_ps(ti))));  // floor: -1 where t < trunc
  const __m128 f = _mm_sub_ps(t, _mm_cvtepi32_ps(ti));
  __m128 p = _mm_mul_ps(f, _mm_set1_ps(0.00133336f));
  p = _mm_mul_ps(f, _mm_add_ps(_mm_set1_ps(0.00961813f), p));
  p = _mm_mul_ps(f, _mm_add_ps(_mm_set1_ps(0.05550411f), p));
  p = _mm_mul_ps(f, _mm_add_ps(_mm_set1_ps(0.24022651f), p));
  p = _mm_mul_ps(f, _mm_add_ps(_mm_set1_ps(0.69314718f), p));
  p = _mm_add_ps(_mm_set1_ps(1.0f), p);
  const __m128 scale = _mm_castsi128_ps(_mm_slli_epi32(_mm_add_epi32(ti, _mm_set1_epi32(127)), 23));
  return _mm_mul_ps(p, scale);
}

// fastLog2 of four lanes (sonar_util.h; every lane > 0 for a meaningful result), lane by lane
// the same operations: the exponent through an int, the polynomial in the mantissa.
inline __m128 fastLog2x4(__m128 x) {
  const __m128i bits = _mm_castps_si128(x);
  const __m128 e = _mm_cvtepi32_ps(_mm_sub_epi32(
      _mm_and_si128(_mm_srli_epi32(bits, 23), _mm_set1_epi32(255)), _mm_set1_epi32(127)));
  const __m128 m = _mm_castsi128_ps(
      _mm_or_si128(_mm_and_si128(bits, _mm_set1_epi32(0x007FFFFF)), _mm_set1_epi32(0x3F800000)));
  __m128 q = _mm_sub_ps(_mm_set1_ps(0.44717955f), _mm_mul_ps(_mm_set1_ps(0.056570851f), m));
  q = _mm_add_ps(_mm_set1_ps(-1.4699568f), _mm_mul_ps(q, m));
  q = _mm_add_ps(_mm_set1_ps(2.8212026f), _mm_mul_ps(q, m));
  q = _mm_add_ps(_mm_set1_ps(-1.7417939f), _mm_mul_ps(q, m));
  return _mm_add_ps(e, q);
}

inline Eigen::Array3d expNeg4(const Eigen::Vector3d& k, double x) {
  const __m128 v = _mm_set_ps(0.0f, static_cast<float>(-k.z() * x), static_cast<float>(-k.y() * x),
                              static_cast<float>(-k.x() * x));
  alignas(16) float r[4];
  _mm_store_ps(r, fastExp4(v));
  return Eigen::Array3d(r[0], r[1], r[2]);
}

// The lattice values of the last 16 noise cells looked up, one per (i mod 4, j mod 4) (issue
// 18, fourth step): the pixels of a tile row and of the rows below it fall in a few
// neighbouring cells, which a single last cell (ValueNoiseCell) loses at every row start.
struct NoiseCells16 {
  ValueNoiseCell cell[16];
};

// valueNoise (sonar_util.h) through the 16-cell cache: the same expressions, so the same value
// bit for bit (gtest CameraSim.NoiseCacheSameValues); without a cache, valueNoise itself.
inline double valueNoise(double x, double y, std::uint64_t seed, NoiseCells16* cache) {
  if (!cache) return hrov_sim::valueNoise(x, y, seed);
  const double fx = floorExact(x), fy = floorExact(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  double u = x - fx, v = y - fy;
  u = u * u * (3 - 2 * u);
  v = v * v * (3 - 2 * v);
  ValueNoiseCell& e = cache->cell[(i & 3) | ((j & 3) << 2)];
  if (!(e.i == i && e.j == j && e.seed == seed)) {
    auto h = [&](std::int64_t a, std::int64_t b) {
      return (hashCell(a, b, seed) >> 11) * (1.0 / 9007199254740992.0);
    };
    e = ValueNoiseCell{i, j, seed, h(i, j), h(i + 1, j), h(i, j + 1), h(i + 1, j + 1)};
  }
  return (1 - v) * ((1 - u) * e.a + u * e.b) + v * ((1 - u) * e.c + u * e.d);
}
using hrov_sim::valueNoise;

// Lattice caches of one render (consecutive pixels mostly fall in the same noise cells):
// Cell = ValueNoiseCell (the last cell) or NoiseCells16.
template <typename Cell>
struct BasicTextureCache {
  Cell n1, n2, n3, obj1, obj2;
  std::int64_t pebble_i = INT64_MIN, pebble_j = 0;
  std::uint64_t pebble_h = 0;
};
using TextureCache = BasicTextureCache<ValueNoiseCell>;
using TextureCache16 = BasicTextureCache<NoiseCells16>;

// Sand with ripples, mottling and pebbles; deterministic in the seabed position (the same
// value whichever cache).
template <typename TC = TextureCache>
inline Eigen::Array3d seabedAlbedo(const Eigen::Vector3d& p, std::uint64_t seed, TC* tc = nullptr) {
  const double n1 = valueNoise(p.x() / 2.5, p.y() / 2.5, seed, tc ? &tc->n1 : nullptr);
  const double n2 = valueNoise(p.x() / 0.6, p.y() / 0.6, seed + 1, tc ? &tc->n2 : nullptr);
  const double n3 = valueNoise(p.x() / 0.12, p.y() / 0.12, seed + 2, tc ? &tc->n3 : nullptr);
  const double ripple = 0.5 + 0.5 * std::sin(5.0 * (p.x() + 0.35 * p.y()) + 3.0 * n1);
  double f = 0.45 + 0.35 * n1 + 0.2 * n2 + 0.15 * n3 + 0.12 * ripple;
  // Pebbles: some 0.3 m cells hold a darker or lighter stone.
  const auto ci = static_cast<std::int64_t>(std::floor(p.x() / 0.3)),
             cj = static_cast<std::int64_t>(std::floor(p.y() / 0.3));
  std::uint64_t h;
  if (tc && tc->pebble_i == ci && tc->pebble_j == cj) {
    h = tc->pebble_h;
  } else {
    h = hashCell(ci, cj, seed + 3);
    if (tc) tc->pebble_i = ci, tc->pebble_j = cj, tc->pebble_h = h;
  }
  if ((h & 0xFF) < 20) {
    const double cx = (ci + 0.5) * 0.3, cy = (cj + 0.5) * 0.3;
    const double rad = 0.05 + 0.08 * ((h >> 8) & 0xFF) / 255.0;
    if (std::hypot(p.x() - cx, p.y() - cy) < rad) f *= ((h >> 16) & 1) ? 0.45 : 1.3;
  }
  return Eigen::Array3d(0.62, 0.56, 0.42) * f;
}

// Auto exposure (mean linear luminance to exposure_target) or the fixed exposure; the
// luminance summed in pixel order in double.
inline double exposureGain(const std::vector<float>& img, const CameraConfig& cfg_) {
  const int W = cfg_.width, H = cfg_.height;
  double gain = cfg_.exposure;
  if (cfg_.auto_exposure) {
    double sum = 0;
    for (size_t i = 0; i < img.size(); i += 3)
      sum += 0.114 * img[i] + 0.587 * img[i + 1] + 0.299 * img[i + 2];
    const double mean = sum / (static_cast<double>(W) * H);
    gain = mean > 1e-12 ? std::clamp(cfg_.exposure_target / mean, 0.05, 1000.0) : 1.0;
  }
  return gain;
}

constexpr int kGammaLevels = 4096;

// Gamma 2.2 through a table of kGammaLevels + 1 entries.
inline const std::vector<float>& gammaTable() {
  static const std::vector<float> gammaLut = [] {
    std::vector<float> g(kGammaLevels + 1);
    for (int i = 0; i <= kGammaLevels; ++i)
      g[i] = static_cast<float>(std::pow(double(i) / kGammaLevels, 1.0 / 2.2));
    return g;
  }();
  return gammaLut;
}

// Gaussian sensor noise from a quantile table (deterministic): 4096 entries.
inline const std::vector<float>& normalTable() {
  static const std::vector<float> normalLut = [] {
    // Inverse normal CDF at (i + 0.5) / 4096 by bisection on erfc (once).
    std::vector<float> q(4096);
    for (int i = 0; i < 4096; ++i) {
      const double p = (i + 0.5) / 4096.0;
      double lo = -6, hi = 6;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      q[i] = static_cast<float>(0.5 * (lo + hi));
    }
    return q;
  }();
  return normalLut;
}

// Linear BGR radiance (H x W x 3 floats) -> 8-bit BGR: exposure (auto or fixed), gamma 2.2 and
// Gaussian sensor noise drawn from Rng(seed). The scalar form, used by renderCameraReference
// and renderCameraPrevious.
inline cv::Mat finishImage(const std::vector<float>& img, const CameraConfig& cfg_,
                           std::uint64_t seed) {
  const int W = cfg_.width, H = cfg_.height;
  const double gain = exposureGain(img, cfg_);
  constexpr int kLevels = kGammaLevels;
  const std::vector<float>& gammaLut = gammaTable();
  const std::vector<float>& normalLut = normalTable();
  Rng rng(seed);
  cv::Mat out(H, W, CV_8UC3);
  const float g = static_cast<float>(gain), sigma = static_cast<float>(cfg_.noise_sigma);
  for (int y = 0; y < H; ++y) {
    uchar* row = out.ptr<uchar>(y);
    std::uint64_t bits = 0;
    for (int x = 0; x < W * 3; ++x) {
      const float v = std::min(std::max(img[static_cast<size_t>(y) * W * 3 + x] * g, 0.0f), 1.0f);
      if (x % 5 == 0) bits = rng.next();  // five 12-bit draws per 64-bit number
      const float nz = sigma * normalLut[bits & 4095];
      bits >>= 12;
      const float o = gammaLut[static_cast<int>(v * kLevels + 0.5f)] + nz;
      row[x] = cv::saturate_cast<uchar>(255.0f * o);
    }
  }
  return out;
}

// finishImage with the same image, faster (CameraSimulator::render): rows split into
// `threads` consecutive bands, each band's noise generator the sequential one advanced to the
// band's first draw (the same draws), and the arithmetic in SSE2 (below).
inline cv::Mat finishImageBands(const std::vector<float>& img, const CameraConfig& cfg_,
                                std::uint64_t seed, int threads = 1) {
  const int W = cfg_.width, H = cfg_.height;
  const double gain = exposureGain(img, cfg_);
  constexpr int kLevels = kGammaLevels;
  const std::vector<float>& gammaLut = gammaTable();
  const std::vector<float>& normalLut = normalTable();
  cv::Mat out(H, W, CV_8UC3);
  const float g = static_cast<float>(gain), sigma = static_cast<float>(cfg_.noise_sigma);
  // Per channel value x of a row (the same float operations as the scalar form
  //   v = min(max(radiance * g, 0), 1); (x % 5 == 0: bits = rng.next(), five 12-bit draws)
  //   o = gammaLut[int(v * kLevels + 0.5)] + sigma * normalLut[bits & 4095]; bits >>= 12;
  //   out = saturate_cast<uchar>(255 o)),
  // four values at a time in SSE2 where no table is read: the gamma index, and the rounding
  // (cvtps2dq rounds to nearest even as cvRound does) with the packs saturating to [0, 255].
  std::vector<float> noise(4096);
  for (int i = 0; i < 4096; ++i) noise[i] = sigma * normalLut[i];
  const int n = W * 3;
  auto rows = [&](Rng rng, int y0, int y1) {
    std::vector<std::int32_t> gi(static_cast<size_t>(n) + 4);
    std::vector<float> o(static_cast<size_t>(n) + 4);
    const __m128 vg = _mm_set1_ps(g), zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f),
                 levels = _mm_set1_ps(static_cast<float>(kLevels)), half = _mm_set1_ps(0.5f),
                 full = _mm_set1_ps(255.0f);
    for (int y = y0; y < y1; ++y) {
      const float* src = &img[static_cast<size_t>(y) * n];
      int x = 0;
      for (; x + 4 <= n; x += 4) {
        const __m128 v = _mm_min_ps(_mm_max_ps(_mm_mul_ps(_mm_loadu_ps(src + x), vg), zero), one);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(&gi[x]),
                         _mm_cvttps_epi32(_mm_add_ps(_mm_mul_ps(v, levels), half)));
      }
      for (; x < n; ++x) {
        const float v = std::min(std::max(src[x] * g, 0.0f), 1.0f);
        gi[x] = static_cast<int>(v * kLevels + 0.5f);
      }
      // Five 12-bit draws per 64-bit number: whole groups of five unrolled (issue 18, fifth
      // step; the same draws and sums), then the rest.
      for (x = 0; x + 5 <= n; x += 5) {
        const std::uint64_t bits = rng.next();
        o[x] = gammaLut[gi[x]] + noise[bits & 4095];
        o[x + 1] = gammaLut[gi[x + 1]] + noise[(bits >> 12) & 4095];
        o[x + 2] = gammaLut[gi[x + 2]] + noise[(bits >> 24) & 4095];
        o[x + 3] = gammaLut[gi[x + 3]] + noise[(bits >> 36) & 4095];
        o[x + 4] = gammaLut[gi[x + 4]] + noise[(bits >> 48) & 4095];
      }
      if (x < n) {
        std::uint64_t bits = rng.next();
        for (int k = x; k < n; ++k, bits >>= 12) o[k] = gammaLut[gi[k]] + noise[bits & 4095];
      }
      uchar* row = out.ptr<uchar>(y);
      for (x = 0; x + 16 <= n; x += 16) {
        __m128i q[4];
        for (int k = 0; k < 4; ++k)
          q[k] = _mm_cvtps_epi32(_mm_mul_ps(full, _mm_loadu_ps(&o[x + 4 * k])));
        _mm_storeu_si128(
            reinterpret_cast<__m128i*>(row + x),
            _mm_packus_epi16(_mm_packs_epi32(q[0], q[1]), _mm_packs_epi32(q[2], q[3])));
      }
      for (; x < n; ++x) row[x] = cv::saturate_cast<uchar>(255.0f * o[x]);
    }
  };
  const int bands = std::max(1, std::min(threads, H));
  const int draws_per_row = (W * 3 + 4) / 5;  // x % 5 == 0 for x in [0, 3 W)
  Rng rng(seed);
  std::vector<std::thread> pool;
  int y0 = 0;
  for (int b = 0; b < bands; ++b) {
    const int y1 = static_cast<int>(static_cast<long long>(H) * (b + 1) / bands);
    if (b + 1 < bands) {
      pool.emplace_back(rows, rng, y0, y1);
      for (long long k = 0; k < static_cast<long long>(y1 - y0) * draws_per_row; ++k) rng.next();
    } else {
      rows(rng, y0, y1);
    }
    y0 = y1;
  }
  for (auto& th : pool) th.join();
  return out;
}

}  // namespace camera_detail
}  // namespace hrov_sim
