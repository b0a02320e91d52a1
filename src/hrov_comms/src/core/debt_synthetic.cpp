// Synthetic underwater camera images for the DEBT codec tests and benchmarks.
#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "hrov_comms/debt_codec.h"

namespace hrov_comms {
namespace debt {

namespace {
struct Rng {
  std::mt19937_64 g;
  explicit Rng(uint64_t s) : g(s) {}
  double uni() { return static_cast<double>(g() >> 11) * (1.0 / 9007199254740992.0); }
  double uni(double a, double b) { return a + (b - a) * uni(); }
  double gauss() {
    const double u = 1.0 - uni(), v = uni();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }
};

// Value noise: sum of octaves of bilinearly interpolated random grids, roughly in [-1, 1].
cv::Mat fractalNoise(int w, int h, Rng& rng, int octaves, double base_cells) {
  cv::Mat acc(h, w, CV_32F, cv::Scalar(0));
  double amp = 1.0, cells = base_cells, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    const int gw = std::max(2, static_cast<int>(cells)),
              gh = std::max(2, static_cast<int>(cells * h / w));
    cv::Mat grid(gh, gw, CV_32F);
    for (int i = 0; i < gh; ++i)
      for (int j = 0; j < gw; ++j) grid.at<float>(i, j) = static_cast<float>(rng.uni(-1, 1));
    cv::Mat up;
    cv::resize(grid, up, cv::Size(w, h), 0, 0, cv::INTER_CUBIC);
    acc += up * amp;
    norm += amp;
    amp *= 0.55;
    cells *= 2.0;
  }
  return acc / norm;
}
}  // namespace

cv::Mat syntheticCameraImage(int w, int h, uint64_t seed) {
  if (w < 16 || h < 16) throw DebtError("syntheticCameraImage: size must be at least 16x16");
  Rng rng(seed * 0xD1B54A32D192ED03ULL + 77);
  cv::Mat img(h, w, CV_32F);
  // Water column: brighter towards the surface, lamp vignetting around a random centre.
  const double cx = rng.uni(0.35, 0.65) * w, cy = rng.uni(0.3, 0.6) * h;
  const double top = rng.uni(70, 110), bottom = rng.uni(25, 50);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double t = static_cast<double>(y) / (h - 1);
      const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (0.5 * w * w);
      img.at<float>(y, x) =
          static_cast<float>((top + (bottom - top) * t) * (0.55 + 0.45 * std::exp(-r2)));
    }
  // Seabed below a wavy horizon: fractal texture and sand ripples.
  const cv::Mat tex = fractalNoise(w, h, rng, 5, 6.0);
  const double horizon = rng.uni(0.5, 0.7) * h, rip_f = rng.uni(0.05, 0.12), rip_a = rng.uni(4, 10);
  const double bed = rng.uni(80, 120);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double hy = horizon + 0.04 * h * std::sin(x * 6.0 / w + seed);
      if (y < hy) continue;
      const double depth = std::min(1.0, (y - hy) / (0.15 * h));
      const double v = bed + 45 * tex.at<float>(y, x) +
                       rip_a * std::sin(rip_f * (x + 0.3 * y) + 3 * tex.at<float>(y, x));
      float& p = img.at<float>(y, x);
      p = static_cast<float>(p + (v - p) * depth);
    }
  // Wreck: a hull polygon with plates, a dark opening, rivets and a mast line.
  const double wx = rng.uni(0.15, 0.45) * w, wy = rng.uni(0.35, 0.55) * h;
  const double ww = rng.uni(0.35, 0.55) * w, wh = rng.uni(0.18, 0.3) * h;
  std::vector<cv::Point> hull = {{int(wx), int(wy)},
                                 {int(wx + ww), int(wy - 0.1 * wh)},
                                 {int(wx + 0.92 * ww), int(wy + wh)},
                                 {int(wx + 0.1 * ww), int(wy + 0.9 * wh)}};
  cv::fillConvexPoly(img, hull, cv::Scalar(rng.uni(120, 170)), cv::LINE_AA);
  for (int k = 1; k < 6; ++k) {
    const double f = k / 6.0;
    cv::line(img, cv::Point(int(wx + f * ww), int(wy - 0.1 * wh * f)),
             cv::Point(int(wx + 0.1 * ww + f * 0.82 * ww), int(wy + 0.9 * wh + 0.1 * wh * f)),
             cv::Scalar(rng.uni(60, 100)), 2, cv::LINE_AA);
  }
  cv::ellipse(img, cv::Point(int(wx + 0.5 * ww), int(wy + 0.45 * wh)),
              cv::Size(int(0.08 * ww), int(0.12 * wh)), 0, 0, 360, cv::Scalar(20), -1, cv::LINE_AA);
  for (int k = 0; k < 30; ++k)
    cv::circle(img,
               cv::Point(int(wx + rng.uni(0.05, 0.9) * ww), int(wy + rng.uni(0.05, 0.85) * wh)), 2,
               cv::Scalar(rng.uni(170, 230)), -1, cv::LINE_AA);
  cv::line(img, cv::Point(int(wx + 0.3 * ww), int(wy)),
           cv::Point(int(wx + 0.35 * ww), int(wy - rng.uni(0.2, 0.35) * h)),
           cv::Scalar(rng.uni(140, 200)), 4, cv::LINE_AA);
  // Rope (catenary) and marine snow.
  std::vector<cv::Point> rope;
  const double sag = rng.uni(0.05, 0.2) * h, ry = rng.uni(0.1, 0.3) * h;
  for (int x = 0; x <= w; x += 8) {
    const double u = 2.0 * x / w - 1.0;
    rope.emplace_back(x, int(ry + sag * (std::cosh(1.5 * u) - 1.0)));
  }
  cv::polylines(img, rope, false, cv::Scalar(rng.uni(30, 60)), 2, cv::LINE_AA);
  const int snow = 80 + static_cast<int>(rng.uni() * 120);
  for (int k = 0; k < snow; ++k)
    cv::circle(img, cv::Point(int(rng.uni() * w), int(rng.uni() * h)), rng.uni() < 0.8 ? 1 : 2,
               cv::Scalar(rng.uni(150, 255)), -1, cv::LINE_AA);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 0.8);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at<float>(y, x) += static_cast<float>(2.0 * rng.gauss());
  cv::Mat out;
  img.convertTo(out, CV_8U);  // saturating
  return out;
}

}  // namespace debt
}  // namespace hrov_comms
