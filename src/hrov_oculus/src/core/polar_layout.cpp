// Oculus ping -> detector polar layout (see polar_layout.h).
#include "hrov_oculus/polar_layout.h"

#include "hrov_common/angles.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hrov_oculus {
namespace {
void bound(const char* f, double v, double lo, double hi, bool open_lo) {
  if (!(open_lo ? v > lo : v >= lo) || !(v <= hi)) {
    std::ostringstream s;
    s << "layout " << f << " = " << v << " outside " << (open_lo ? "(" : "[") << lo << ", " << hi
      << "]";
    throw std::invalid_argument(s.str());
  }
}
}  // namespace

void DetectorLayout::validate() const {
  bound("width", width, 16, 4096, false);
  bound("height", height, 16, 8192, false);
  bound("max_range_m", max_range_m, 0, 200, true);
  bound("fov_rad", fov_rad, 0, hrov::kPi, true);
}

PolarResampler::PolarResampler(const DetectorLayout& layout) : layout_(layout) {
  layout_.validate();
}

void PolarResampler::rebuild(const Ping& p) {
  bearings_ = p.bearings_rad;
  n_ranges_ = p.n_ranges;
  res_ = p.range_resolution_m;
  cols_.assign(layout_.width, Tap{});
  for (int c = 0; c < layout_.width; ++c) {
    const double b = layout_.bearingOfColumn(c);
    if (b < bearings_.front() || b > bearings_.back()) continue;  // outside the aperture
    const auto it = std::upper_bound(bearings_.begin(), bearings_.end(), b);
    const int j = std::min(static_cast<int>(it - bearings_.begin()) - 1, p.n_beams - 2);
    if (p.n_beams == 1) {
      cols_[c] = {0, 0.0f};
      continue;
    }
    const double w = (b - bearings_[j]) / (bearings_[j + 1] - bearings_[j]);
    cols_[c] = {j, static_cast<float>(std::clamp(w, 0.0, 1.0))};
  }
  rows_.assign(layout_.height, Tap{});
  for (int d = 0; d < layout_.height; ++d) {
    const double x = d * layout_.rangeResolution() / res_;  // fractional Oculus row
    if (x > p.n_ranges - 1) continue;                       // beyond the sonar's range
    const int i = std::min(static_cast<int>(x), std::max(p.n_ranges - 2, 0));
    rows_[d] = {i, p.n_ranges == 1 ? 0.0f : static_cast<float>(x - i)};
  }
}

void PolarResampler::resample(const Ping& p, std::vector<uint8_t>& out) {
  if (p.n_ranges != n_ranges_ || p.range_resolution_m != res_ || p.bearings_rad != bearings_)
    rebuild(p);
  const int W = layout_.width, H = layout_.height;
  out.assign(static_cast<size_t>(W) * H, 0);
  const float scale = p.bytes_per_pixel == 2 ? 1.0f / 256.0f : 1.0f;
  const int nb = p.n_beams;
  for (int d = 0; d < H; ++d) {
    const Tap rt = rows_[d];
    if (rt.i0 < 0) continue;
    const uint16_t* r0 = &p.image[static_cast<size_t>(rt.i0) * nb];
    const uint16_t* r1 = p.n_ranges > 1 ? r0 + nb : r0;
    uint8_t* o = &out[static_cast<size_t>(d) * W];
    for (int c = 0; c < W; ++c) {
      const Tap ct = cols_[c];
      if (ct.i0 < 0) continue;
      const int j1 = nb > 1 ? ct.i0 + 1 : ct.i0;
      const float a = (1 - ct.w1) * r0[ct.i0] + ct.w1 * r0[j1];
      const float b = (1 - ct.w1) * r1[ct.i0] + ct.w1 * r1[j1];
      const float v = ((1 - rt.w1) * a + rt.w1 * b) * scale;
      o[c] = static_cast<uint8_t>(std::min(255.0f, v + 0.5f));
    }
  }
}

}  // namespace hrov_oculus
