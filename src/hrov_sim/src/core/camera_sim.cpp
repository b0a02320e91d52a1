#include "hrov_sim/camera_sim.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "hrov_common/angles.h"
#include "hrov_sim/raycast.h"
#include "hrov_sim/sonar_util.h"

namespace hrov_sim {
namespace {

constexpr int kTile = 16;

inline Eigen::Array3d expNeg(const Eigen::Vector3d& k, double x) {
  return Eigen::Array3d(fastExp(static_cast<float>(-k.x() * x)), fastExp(static_cast<float>(-k.y() * x)),
                        fastExp(static_cast<float>(-k.z() * x)));
}

// Sand with ripples, mottling and pebbles; deterministic in the seabed position.
Eigen::Array3d seabedAlbedo(const Eigen::Vector3d& p, std::uint64_t seed) {
  const double n1 = valueNoise(p.x() / 2.5, p.y() / 2.5, seed);
  const double n2 = valueNoise(p.x() / 0.6, p.y() / 0.6, seed + 1);
  const double n3 = valueNoise(p.x() / 0.12, p.y() / 0.12, seed + 2);
  const double ripple = 0.5 + 0.5 * std::sin(5.0 * (p.x() + 0.35 * p.y()) + 3.0 * n1);
  double f = 0.45 + 0.35 * n1 + 0.2 * n2 + 0.15 * n3 + 0.12 * ripple;
  // Pebbles: some 0.3 m cells hold a darker or lighter stone.
  const auto ci = static_cast<std::int64_t>(std::floor(p.x() / 0.3)), cj = static_cast<std::int64_t>(std::floor(p.y() / 0.3));
  const std::uint64_t h = hashCell(ci, cj, seed + 3);
  if ((h & 0xFF) < 20) {
    const double cx = (ci + 0.5) * 0.3, cy = (cj + 0.5) * 0.3;
    const double rad = 0.05 + 0.08 * ((h >> 8) & 0xFF) / 255.0;
    if (std::hypot(p.x() - cx, p.y() - cy) < rad) f *= ((h >> 16) & 1) ? 0.45 : 1.3;
  }
  return Eigen::Array3d(0.62, 0.56, 0.42) * f;
}

}  // namespace

void CameraConfig::validate() const {
  auto bad = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("CameraConfig." + f + ": " + why);
  };
  if (width < 8 || width > 8192) bad("width", "must be in [8, 8192]");
  if (height < 8 || height > 8192) bad("height", "must be in [8, 8192]");
  if (!(hfov_deg > 1 && hfov_deg < 170)) bad("hfov_deg", "must be in (1, 170)");
  if (!mount_frd.allFinite()) bad("mount_frd", "must be finite");
  if (!std::isfinite(tilt_deg) || std::abs(tilt_deg) > 90) bad("tilt_deg", "must be in [-90, 90]");
  if (!(max_range_m > 0)) bad("max_range_m", "must be > 0");
  if (!attenuation_per_m.allFinite() || (attenuation_per_m.array() < 0).any()) bad("attenuation_per_m", "must be >= 0");
  if (!diffuse_attenuation_per_m.allFinite() || (diffuse_attenuation_per_m.array() < 0).any())
    bad("diffuse_attenuation_per_m", "must be >= 0");
  if (!surface_irradiance.allFinite() || (surface_irradiance.array() < 0).any()) bad("surface_irradiance", "must be >= 0");
  if (!backscatter_coeff.allFinite() || (backscatter_coeff.array() < 0).any()) bad("backscatter_coeff", "must be >= 0");
  if (!(lamp_power >= 0)) bad("lamp_power", "must be >= 0");
  if (!(lamp_cos_exponent >= 0)) bad("lamp_cos_exponent", "must be >= 0");
  if (!(lamp_separation_m >= 0)) bad("lamp_separation_m", "must be >= 0");
  if (!(lamp_backscatter >= 0)) bad("lamp_backscatter", "must be >= 0");
  if (!(exposure_target > 0 && exposure_target < 1)) bad("exposure_target", "must be in (0, 1)");
  if (!(exposure > 0)) bad("exposure", "must be > 0");
  if (!(noise_sigma >= 0 && noise_sigma < 1)) bad("noise_sigma", "must be in [0, 1)");
}

CameraSimulator::CameraSimulator(const CameraConfig& cfg) : cfg_(cfg) { cfg_.validate(); }

cv::Mat CameraSimulator::render(const World& world, const VehiclePose& pose, double t, std::uint64_t seed) const {
  if (!pose.position_ned.allFinite() || !std::isfinite(pose.roll) || !std::isfinite(pose.pitch) ||
      !std::isfinite(pose.yaw) || !std::isfinite(t))
    throw std::invalid_argument("CameraSimulator::render: non-finite pose or time");
  const int W = cfg_.width, H = cfg_.height;
  const Eigen::Matrix3d Rb = rotationNedFromBody(pose.roll, pose.pitch, pose.yaw);
  const Eigen::Matrix3d Rc = Rb * rotationNedFromBody(0, -cfg_.tilt_deg * hrov::kDegToRad, 0);
  const Eigen::Vector3d o = pose.position_ned + Rb * cfg_.mount_frd;
  const Eigen::Vector3d axis = Rc.col(0);
  const Eigen::Vector3d lamps[2] = {o + Rc.col(1) * (0.5 * cfg_.lamp_separation_m),
                                    o - Rc.col(1) * (0.5 * cfg_.lamp_separation_m)};
  const double f = 0.5 * W / std::tan(0.5 * cfg_.hfov_deg * hrov::kDegToRad);  // pinhole focal length, px
  const Scene scene(world, t);
  const int M = scene.primitiveCount();
  const Eigen::Vector3d& c = cfg_.attenuation_per_m;
  const Eigen::Vector3d& kd = cfg_.diffuse_attenuation_per_m;
  const Eigen::Array3d E0 = cfg_.surface_irradiance.array();
  const double camDepth = std::max(0.0, o.z());
  const Eigen::Array3d Binf =
      cfg_.backscatter_coeff.array() * E0 * expNeg(kd, camDepth) + cfg_.lamp_backscatter * cfg_.lamp_power;

  auto pixelDir = [&](double u, double v) {
    return (Rc * Eigen::Vector3d(1.0, (u - 0.5 * W) / f, (v - 0.5 * H) / f).normalized()).eval();
  };
  std::vector<float> img(static_cast<size_t>(W) * H * 3);
  std::vector<int> cand;
  for (int ty = 0; ty < H; ty += kTile)
    for (int tx = 0; tx < W; tx += kTile) {
      // Tile cone: centre ray and half angle; obstacles whose bounding sphere meets it.
      const int tw = std::min(kTile, W - tx), th = std::min(kTile, H - ty);
      const Eigen::Vector3d dc = pixelDir(tx + 0.5 * tw, ty + 0.5 * th);
      double half = 0;
      for (int q = 0; q < 4; ++q) {
        const Eigen::Vector3d dq = pixelDir(tx + (q & 1) * tw, ty + (q >> 1) * th);
        half = std::max(half, std::acos(std::clamp(dc.dot(dq), -1.0, 1.0)));
      }
      cand.clear();
      for (int j = 0; j < M; ++j) {
        const Eigen::Vector3d v = scene.boundCenter(j) - o;
        const double dist = v.norm(), r = scene.boundRadius(j);
        if (dist - r > cfg_.max_range_m) continue;
        if (dist > r && std::acos(std::clamp(dc.dot(v / dist), -1.0, 1.0)) > half + std::asin(r / dist)) continue;
        cand.push_back(j);
      }
      for (int y = ty; y < ty + th; ++y)
        for (int x = tx; x < tx + tw; ++x) {
          const Eigen::Vector3d d = pixelDir(x + 0.5, y + 0.5);
          RayHit hit;
          Eigen::Array3d L;
          if (scene.intersect(o, d, cfg_.max_range_m, &hit, &cand)) {
            const Eigen::Vector3d p = o + hit.t * d;
            Eigen::Array3d albedo;
            if (hit.object == RayHit::kSeabed) {
              albedo = seabedAlbedo(p, cfg_.texture_seed);
            } else {
              const double nz = valueNoise(1.7 * p.x() + 1.1 * p.z(), 1.7 * p.y() - 0.9 * p.z(), cfg_.texture_seed + 11);
              const double nf = valueNoise(7.0 * p.x() + 5.0 * p.z(), 7.0 * p.y() - 4.0 * p.z(), cfg_.texture_seed + 12);
              albedo = scene.color(hit.object).array() * (0.6 + 0.5 * nz + 0.3 * nf);
            }
            const Eigen::Vector3d& n = hit.normal;
            Eigen::Array3d E = E0 * expNeg(kd, std::max(0.0, p.z())) * (0.35 + 0.65 * std::max(0.0, -n.z()));
            for (const Eigen::Vector3d& lp : lamps) {
              const Eigen::Vector3d l = p - lp;
              const double dl = std::max(l.norm(), 0.05);
              const Eigen::Vector3d lh = l / dl;
              const double cosAxis = std::max(0.0, lh.dot(axis)), cosSurf = std::max(0.0, -n.dot(lh));
              if (cosAxis <= 0 || cosSurf <= 0) continue;
              E += cfg_.lamp_power * fastExp(static_cast<float>(cfg_.lamp_cos_exponent) * fastLn(static_cast<float>(cosAxis))) * cosSurf / (dl * dl) * expNeg(c, dl);
            }
            const Eigen::Array3d tr = expNeg(c, hit.t);
            L = albedo * E * tr + Binf * (1 - tr);
          } else if (d.z() < -1e-6 && -o.z() / d.z() < cfg_.max_range_m) {
            // Looking up at the sea surface (Snell's window): bright, attenuated.
            const Eigen::Array3d tr = expNeg(c, -o.z() / d.z());
            L = 0.8 * E0 * tr + Binf * (1 - tr);
          } else {
            L = Binf * (1.0 + 1.2 * std::max(0.0, -d.z()));  // open water, brighter upwards
          }
          float* px = &img[(static_cast<size_t>(y) * W + x) * 3];
          px[0] = static_cast<float>(L[2]);  // BGR
          px[1] = static_cast<float>(L[1]);
          px[2] = static_cast<float>(L[0]);
        }
    }
  double gain = cfg_.exposure;
  if (cfg_.auto_exposure) {
    double sum = 0;
    for (size_t i = 0; i < img.size(); i += 3) sum += 0.114 * img[i] + 0.587 * img[i + 1] + 0.299 * img[i + 2];
    const double mean = sum / (static_cast<double>(W) * H);
    gain = mean > 1e-12 ? std::clamp(cfg_.exposure_target / mean, 0.05, 1000.0) : 1.0;
  }
  // Gamma 2.2 through a table; Gaussian sensor noise from a quantile table (deterministic).
  constexpr int kLevels = 4096;
  static const std::vector<float> gammaLut = [] {
    std::vector<float> g(kLevels + 1);
    for (int i = 0; i <= kLevels; ++i) g[i] = static_cast<float>(std::pow(double(i) / kLevels, 1.0 / 2.2));
    return g;
  }();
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

}  // namespace hrov_sim
