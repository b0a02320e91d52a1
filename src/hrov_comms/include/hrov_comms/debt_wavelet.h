// CDF 9/7 lifting wavelet (Daubechies & Sweldens factorisation, as in JPEG 2000's irreversible
// transform) with whole-sample symmetric extension, for any signal length, used by the
// DEBT-style camera codec (thesis section 4.2.1: "applies a Discrete Wavelet Transform").
#pragma once

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace hrov_comms {
namespace debt {

// Lifting coefficients of CDF 9/7.
constexpr double kAlpha = -1.586134342059924;
constexpr double kBeta = -0.052980118572961;
constexpr double kGamma = 0.882911075530934;
constexpr double kDelta = 0.443506852043971;
// Band scaling after lifting. JPEG 2000 divides the low band by K = 1.230174104914001 (DC gain
// 1); we instead scale both bands so that their synthesis basis functions have unit L2 norm
// (measured on the unscaled lifting: 1.139764007654642 low, 0.8872770756359072 high), so that
// an error in any coefficient costs the same in the image and plain bit-plane order is
// (nearly) MSE optimal across subbands.
constexpr double kLowScale = 1.139764007654642;
constexpr double kHighScale = 0.8872770756359072;

namespace detail {
// One lifting step on the interleaved signal x[0..n): x[i] += c (x[i-1] + x[i+1]) for
// i = parity, parity+2, ..., with x[-1] = x[1] and x[n] = x[n-2] (whole-sample symmetry).
template <typename T>
inline void liftStep(T* x, int n, int parity, T c) {
  if (n < 2) return;
  for (int i = parity; i < n; i += 2) {
    const T l = i > 0 ? x[i - 1] : x[i + 1];
    const T r = i + 1 < n ? x[i + 1] : x[i - 1];
    x[i] += c * (l + r);
  }
}
// The same step on rows: row i (of `cols` values, `stride` apart) += c (row i-1 + row i+1).
template <typename T>
inline void liftRows(T* x, int n, int cols, size_t stride, int parity, T c) {
  if (n < 2) return;
  for (int i = parity; i < n; i += 2) {
    const T* l = x + (i > 0 ? i - 1 : i + 1) * stride;
    const T* r = x + (i + 1 < n ? i + 1 : i - 1) * stride;
    T* d = x + i * stride;
    for (int j = 0; j < cols; ++j) d[j] += c * (l[j] + r[j]);
  }
}
}  // namespace detail

// Forward 1-D transform of x[0..n) in place; output: ceil(n/2) low then floor(n/2) high.
template <typename T>
void forward97(T* x, int n, std::vector<T>* tmp) {
  if (n < 2) return;
  tmp->assign(x, x + n);
  T* t = tmp->data();
  detail::liftStep(t, n, 1, T(kAlpha));
  detail::liftStep(t, n, 0, T(kBeta));
  detail::liftStep(t, n, 1, T(kGamma));
  detail::liftStep(t, n, 0, T(kDelta));
  const int nl = (n + 1) / 2;
  for (int i = 0; i < nl; ++i) x[i] = t[2 * i] * T(kLowScale);
  for (int i = 0; 2 * i + 1 < n; ++i) x[nl + i] = t[2 * i + 1] * T(kHighScale);
}

template <typename T>
void inverse97(T* x, int n, std::vector<T>* tmp) {
  if (n < 2) return;
  tmp->resize(n);
  T* t = tmp->data();
  const int nl = (n + 1) / 2;
  for (int i = 0; i < nl; ++i) t[2 * i] = x[i] / T(kLowScale);
  for (int i = 0; 2 * i + 1 < n; ++i) t[2 * i + 1] = x[nl + i] / T(kHighScale);
  detail::liftStep(t, n, 0, T(-kDelta));
  detail::liftStep(t, n, 1, T(-kGamma));
  detail::liftStep(t, n, 0, T(-kBeta));
  detail::liftStep(t, n, 1, T(-kAlpha));
  std::copy(t, t + n, x);
}

// Number of levels possible for a w x h image: every level's input must be >= 2 x 2.
inline int maxLevels(int w, int h) {
  int l = 0;
  while (w >= 2 && h >= 2 && l < 15) {
    w = (w + 1) / 2;
    h = (h + 1) / 2;
    ++l;
  }
  return l;
}

// 2-D Mallat decomposition in place of a w x h image (row stride `stride`), `levels` levels:
// after it, the LL band of the last level is the top-left ceil(w/2^L) x ceil(h/2^L) block.
template <typename T>
void forward97_2d(T* img, int w, int h, size_t stride, int levels) {
  if (levels < 0 || levels > maxLevels(w, h))
    throw std::invalid_argument("forward97_2d: levels outside 0..maxLevels(w, h)");
  std::vector<T> tmp, block;
  int cw = w, ch = h;
  for (int l = 0; l < levels; ++l) {
    for (int r = 0; r < ch; ++r) forward97(img + r * stride, cw, &tmp);
    // Columns: lift whole rows at once (vectorises, cache friendly), then de-interleave.
    block.resize(static_cast<size_t>(cw) * ch);
    for (int r = 0; r < ch; ++r)
      std::copy(img + r * stride, img + r * stride + cw, &block[r * size_t(cw)]);
    detail::liftRows(block.data(), ch, cw, cw, 1, T(kAlpha));
    detail::liftRows(block.data(), ch, cw, cw, 0, T(kBeta));
    detail::liftRows(block.data(), ch, cw, cw, 1, T(kGamma));
    detail::liftRows(block.data(), ch, cw, cw, 0, T(kDelta));
    const int nl = (ch + 1) / 2;
    for (int r = 0; r < ch; ++r) {
      const bool low = r % 2 == 0;
      T* dst = img + static_cast<size_t>(low ? r / 2 : nl + r / 2) * stride;
      const T* src = &block[r * size_t(cw)];
      const T s = low ? T(kLowScale) : T(kHighScale);
      for (int j = 0; j < cw; ++j) dst[j] = src[j] * s;
    }
    cw = (cw + 1) / 2;
    ch = (ch + 1) / 2;
  }
}

template <typename T>
void inverse97_2d(T* img, int w, int h, size_t stride, int levels) {
  if (levels < 0 || levels > maxLevels(w, h))
    throw std::invalid_argument("inverse97_2d: levels outside 0..maxLevels(w, h)");
  std::vector<int> ws(levels + 1), hs(levels + 1);
  ws[0] = w;
  hs[0] = h;
  for (int l = 1; l <= levels; ++l) {
    ws[l] = (ws[l - 1] + 1) / 2;
    hs[l] = (hs[l - 1] + 1) / 2;
  }
  std::vector<T> tmp, block;
  for (int l = levels - 1; l >= 0; --l) {
    const int cw = ws[l], ch = hs[l], nl = (ch + 1) / 2;
    block.resize(static_cast<size_t>(cw) * ch);
    for (int r = 0; r < ch; ++r) {
      const bool low = r % 2 == 0;
      const T* src = img + static_cast<size_t>(low ? r / 2 : nl + r / 2) * stride;
      T* dst = &block[r * size_t(cw)];
      const T s = low ? T(kLowScale) : T(kHighScale);
      for (int j = 0; j < cw; ++j) dst[j] = src[j] / s;
    }
    detail::liftRows(block.data(), ch, cw, cw, 0, T(-kDelta));
    detail::liftRows(block.data(), ch, cw, cw, 1, T(-kGamma));
    detail::liftRows(block.data(), ch, cw, cw, 0, T(-kBeta));
    detail::liftRows(block.data(), ch, cw, cw, 1, T(-kAlpha));
    for (int r = 0; r < ch; ++r)
      std::copy(&block[r * size_t(cw)], &block[r * size_t(cw)] + cw, img + r * stride);
    for (int r = 0; r < ch; ++r) inverse97(img + r * stride, cw, &tmp);
  }
}

}  // namespace debt
}  // namespace hrov_comms
