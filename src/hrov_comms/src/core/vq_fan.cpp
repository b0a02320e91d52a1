// Sonar fan mask, synthetic sonar display images and the codebook lookup (thesis 4.2.2, 6.1).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include "hrov_comms/bit_io.h"
#include "hrov_comms/shipped_file.h"
#include "hrov_comms/vq_codec.h"

namespace hrov_comms {
namespace vq {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

FanMask::FanMask(const FanGeometry& g) : g_(g) {
  if (g.width <= 0 || g.height <= 0 || g.width % kTilePx || g.height % kTilePx) {
    throw VqError("FanGeometry: image size " + std::to_string(g.width) + "x" +
                  std::to_string(g.height) + " must be positive multiples of the 4 px tile");
  }
  if (!(g.radius_px > 0) || !(g.half_angle_deg > 0 && g.half_angle_deg < 90) ||
      !(g.tile_inset_px >= 0)) {
    throw VqError("FanGeometry: need radius_px > 0, 0 < half_angle_deg < 90, tile_inset_px >= 0");
  }
  tiles_x_ = g.width / kTilePx;
  tiles_y_ = g.height / kTilePx;
  const double h = g.half_angle_deg * kPi / 180.0;
  const double sh = std::sin(h), ch = std::cos(h);
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      const double cx = tx * kTilePx + 0.5 * kTilePx, cy = ty * kTilePx + 0.5 * kTilePx;
      const double dx = std::abs(cx - g.apex_x), dy = g.apex_y - cy;
      if (dy <= 0) continue;
      const double r = std::hypot(dx, dy);
      const double edge = dy * sh - dx * ch;  // distance inside the nearer straight edge
      if (r <= g.radius_px - g.tile_inset_px && edge >= g.tile_inset_px)
        tiles_.push_back(ty * tiles_x_ + tx);
    }
  }
  if (tiles_.empty()) throw VqError("FanGeometry: no tile lies inside the fan");
  position_bits_ = bitsForValues(tiles_.size());
}

bool FanMask::pixelInFan(int c, int r) const {
  const double h = g_.half_angle_deg * kPi / 180.0;
  const double dx = std::abs(c + 0.5 - g_.apex_x), dy = g_.apex_y - (r + 0.5);
  if (dy <= 0) return false;
  return std::hypot(dx, dy) <= g_.radius_px && dy * std::sin(h) - dx * std::cos(h) >= 0;
}

cv::Vec3b sonarColour(double v) {
  auto c = [](double x) {
    return static_cast<uint8_t>(std::lround(255.0 * std::clamp(x, 0.0, 1.0)));
  };
  // BGR: red rises first (copper), then green (orange -> yellow), blue last (white).
  return cv::Vec3b(c(2.5 * v - 1.45), c(1.6 * v - 0.25), c(1.8 * v));
}

namespace {
struct Rng {
  std::mt19937_64 g;
  explicit Rng(uint64_t s) : g(s) {}
  double uni() { return static_cast<double>(g() >> 11) * (1.0 / 9007199254740992.0); }
  double uni(double a, double b) { return a + (b - a) * uni(); }
  double rayleigh(double sigma) { return sigma * std::sqrt(-2.0 * std::log(1.0 - uni())); }
};
}  // namespace

cv::Mat syntheticSonarImage(uint64_t seed, const FanGeometry& g) {
  const FanMask mask(g);
  Rng rng(seed * 0x9E3779B97F4A7C15ULL + 0x1234567ULL);
  const double range_m = 60.0, px_per_m = g.radius_px / range_m;
  const double half = g.half_angle_deg;
  struct Obj {
    double r, th, dr, dth, a;
    bool arc;
  };
  std::vector<Obj> objs;
  const int nobj = 1 + static_cast<int>(rng.uni() * 5);  // 1..5
  for (int i = 0; i < nobj; ++i) {
    Obj o;
    o.arc = rng.uni() < 0.35;
    o.r = rng.uni(6.0, 55.0);
    o.th = rng.uni(-half + 3, half - 3);
    o.dr = o.arc ? rng.uni(0.15, 0.5) : rng.uni(0.3, 2.0);
    o.dth = o.arc ? rng.uni(3.0, 12.0) : rng.uni(0.6, 4.0);
    o.a = rng.uni(0.45, 1.0);
    objs.push_back(o);
  }
  const bool seabed = rng.uni() < 0.65;
  const double bed_r = rng.uni(22.0, 52.0), bed_a = rng.uni(0.12, 0.4);
  double wave[4][4];  // seabed texture: random sinusoids in (range, bearing)
  for (auto& w : wave) {
    w[0] = rng.uni(0.2, 1.5);   // cycles per metre
    w[1] = rng.uni(0.05, 0.6);  // cycles per degree
    w[2] = rng.uni(0, 2 * kPi);
    w[3] = rng.uni(0.3, 1.0);
  }
  const double floor_level = 0.1, bg_sigma = rng.uni(0.012, 0.03);

  cv::Mat img(g.height, g.width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int r = 0; r < g.height; ++r) {
    auto* row = img.ptr<cv::Vec3b>(r);
    for (int c = 0; c < g.width; ++c) {
      if (!mask.pixelInFan(c, r)) continue;
      const double dx = c + 0.5 - g.apex_x, dy = g.apex_y - (r + 0.5);
      const double rm = std::hypot(dx, dy) / px_per_m;
      const double th = std::atan2(dx, dy) * 180.0 / kPi;
      double e = 0.0;
      if (seabed && rm > bed_r) {
        double tex = 0;
        for (const auto& w : wave) tex += w[3] * std::sin(2 * kPi * (w[0] * rm + w[1] * th) + w[2]);
        const double ramp = std::min(1.0, (rm - bed_r) / 4.0);
        e += bed_a * ramp * std::max(0.0, 1.0 + 0.35 * tex);
      }
      double shadow = 1.0;
      for (const auto& o : objs) {
        const double ur = (rm - o.r) / o.dr, ut = (th - o.th) / o.dth;
        e += o.a * std::exp(-0.5 * (ur * ur + ut * ut));
        if (rm > o.r + o.dr && std::abs(ut) < 1.0) shadow = std::min(shadow, 0.1);
      }
      e *= shadow * rng.rayleigh(0.8);  // multiplicative speckle, mean ~1
      e += rng.rayleigh(bg_sigma);      // receiver noise
      const double v = std::pow(std::clamp((e - floor_level) / 0.9, 0.0, 1.0), 0.8);
      row[c] = sonarColour(v);
    }
  }
  return img;
}

std::string defaultCodebookPath() {
  try {
    return findShippedConfig("vq_codebook.bin", "HROV_COMMS_VQ_CODEBOOK", "--codebook");
  } catch (const std::runtime_error& e) {
    throw VqError(e.what());
  }
}

}  // namespace vq
}  // namespace hrov_comms
