// The camera simulator as it was before the per-frame optimisation of issue 18 (77 ms per
// 768x492 frame on a fresh 2-core machine): kept unchanged as the reference that
// camera_bench times side by side with CameraSimulator::render and that the tests compare
// against (the images must agree within the stated tolerance, camera_sim.h).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "camera_sim_detail.h"
#include "hrov_common/angles.h"
#include "hrov_common/frames.h"
#include "hrov_sim/camera_sim.h"
#include "hrov_sim/raycast.h"
#include "hrov_sim/sonar_util.h"

namespace hrov_sim {
using camera_detail::expNeg;
using camera_detail::seabedAlbedo;

namespace {
constexpr int kTile = 16;
}  // namespace

cv::Mat renderCameraReference(const CameraConfig& cfg_, const World& world, const VehiclePose& pose,
                              double t, std::uint64_t seed) {
  cfg_.validate();
  if (!pose.position_ned.allFinite() || !std::isfinite(pose.roll) || !std::isfinite(pose.pitch) ||
      !std::isfinite(pose.yaw) || !std::isfinite(t))
    throw std::invalid_argument("renderCameraReference: non-finite pose or time");
  const int W = cfg_.width, H = cfg_.height;
  const Eigen::Matrix3d Rb = hrov::rotationNedFrd(pose.roll, pose.pitch, pose.yaw);
  const Eigen::Matrix3d Rc = Rb * hrov::rotationNedFrd(0, -cfg_.tilt_deg * hrov::kDegToRad, 0);
  const Eigen::Vector3d o = pose.position_ned + Rb * cfg_.mount_frd;
  const Eigen::Vector3d axis = Rc.col(0);
  const Eigen::Vector3d lamps[2] = {o + Rc.col(1) * (0.5 * cfg_.lamp_separation_m),
                                    o - Rc.col(1) * (0.5 * cfg_.lamp_separation_m)};
  const double f =
      0.5 * W / std::tan(0.5 * cfg_.hfov_deg * hrov::kDegToRad);  // pinhole focal length, px
  const Scene scene(world, t);
  const int M = scene.primitiveCount();
  const Eigen::Vector3d& c = cfg_.attenuation_per_m;
  const Eigen::Vector3d& kd = cfg_.diffuse_attenuation_per_m;
  const Eigen::Array3d E0 = cfg_.surface_irradiance.array();
  const double camDepth = std::max(0.0, o.z());
  const Eigen::Array3d Binf = cfg_.backscatter_coeff.array() * E0 * expNeg(kd, camDepth) +
                              cfg_.lamp_backscatter * cfg_.lamp_power;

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
        if (dist > r &&
            std::acos(std::clamp(dc.dot(v / dist), -1.0, 1.0)) > half + std::asin(r / dist))
          continue;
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
              const double nz = valueNoise(1.7 * p.x() + 1.1 * p.z(), 1.7 * p.y() - 0.9 * p.z(),
                                           cfg_.texture_seed + 11);
              const double nf = valueNoise(7.0 * p.x() + 5.0 * p.z(), 7.0 * p.y() - 4.0 * p.z(),
                                           cfg_.texture_seed + 12);
              albedo = scene.color(hit.object).array() * (0.6 + 0.5 * nz + 0.3 * nf);
            }
            const Eigen::Vector3d& n = hit.normal;
            Eigen::Array3d E =
                E0 * expNeg(kd, std::max(0.0, p.z())) * (0.35 + 0.65 * std::max(0.0, -n.z()));
            for (const Eigen::Vector3d& lp : lamps) {
              const Eigen::Vector3d l = p - lp;
              const double dl = std::max(l.norm(), 0.05);
              const Eigen::Vector3d lh = l / dl;
              const double cosAxis = std::max(0.0, lh.dot(axis)),
                           cosSurf = std::max(0.0, -n.dot(lh));
              if (cosAxis <= 0 || cosSurf <= 0) continue;
              E += cfg_.lamp_power *
                   fastExp(static_cast<float>(cfg_.lamp_cos_exponent) *
                           fastLn(static_cast<float>(cosAxis))) *
                   cosSurf / (dl * dl) * expNeg(c, dl);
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
  return camera_detail::finishImage(img, cfg_, seed);
}

}  // namespace hrov_sim
