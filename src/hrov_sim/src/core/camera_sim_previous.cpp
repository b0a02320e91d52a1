// The camera simulator after the first exact speed-up of issue 18 (77 -> 55 ms per 768x492
// frame on a fresh 2-core machine) and before the second one (tile frustum culling of split
// prism walls and caps, both lamps in SSE2 lanes, the finishing stage on the render threads):
// kept as CameraSimulator::render was, so that camera_bench times it side by side with
// today's render and checks that their images are the same.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "camera_sim_detail.h"
#include "hrov_common/angles.h"
#include "hrov_common/frames.h"
#include "hrov_sim/camera_sim.h"
#include "hrov_sim/raycast.h"
#include "hrov_sim/sonar_util.h"

namespace hrov_sim {
using camera_detail::expNeg4;
using camera_detail::seabedAlbedo;
using camera_detail::TextureCache;

namespace {
constexpr int kTile = 16;
}  // namespace

// The first speed-up of issue 18, kept unchanged but for the local radiance buffer: the same
// image formation as renderCameraReference with exact shortcuts only:
//  - prism caps test point-in-polygon through a cell grid (Scene::accelerateCaps);
//  - the tile culling compares cosines instead of calling acos per primitive, with a margin
//    that keeps every primitive the acos test kept;
//  - the texture's lattice values are reused while consecutive pixels stay in one noise cell;
//  - the image-plane coordinates of each column and row are computed once;
//  - the float radiance buffer is kept between frames (no 4.5 MB allocation and page faults);
//  - the three colour channels' fastExp run in one SSE2 register (expNeg4, same bits);
//  - CameraConfig::threads threads render interleaved rows of tiles.
cv::Mat renderCameraPrevious(const CameraConfig& cfg_, const World& world, const VehiclePose& pose,
                             double t, std::uint64_t seed) {
  cfg_.validate();
  if (!pose.position_ned.allFinite() || !std::isfinite(pose.roll) || !std::isfinite(pose.pitch) ||
      !std::isfinite(pose.yaw) || !std::isfinite(t))
    throw std::invalid_argument("renderCameraPrevious: non-finite pose or time");
  const int W = cfg_.width, H = cfg_.height;
  const Eigen::Matrix3d Rb = hrov::rotationNedFrd(pose.roll, pose.pitch, pose.yaw);
  const Eigen::Matrix3d Rc = Rb * hrov::rotationNedFrd(0, -cfg_.tilt_deg * hrov::kDegToRad, 0);
  const Eigen::Vector3d o = pose.position_ned + Rb * cfg_.mount_frd;
  const Eigen::Vector3d axis = Rc.col(0);
  const Eigen::Vector3d lamps[2] = {o + Rc.col(1) * (0.5 * cfg_.lamp_separation_m),
                                    o - Rc.col(1) * (0.5 * cfg_.lamp_separation_m)};
  const double f =
      0.5 * W / std::tan(0.5 * cfg_.hfov_deg * hrov::kDegToRad);  // pinhole focal length, px
  Scene scene(world, t);
  scene.accelerateCaps();
  const int M = scene.primitiveCount();
  const Eigen::Vector3d& c = cfg_.attenuation_per_m;
  const Eigen::Vector3d& kd = cfg_.diffuse_attenuation_per_m;
  const Eigen::Array3d E0 = cfg_.surface_irradiance.array();
  const double camDepth = std::max(0.0, o.z());
  const Eigen::Array3d Binf = cfg_.backscatter_coeff.array() * E0 * expNeg4(kd, camDepth) +
                              cfg_.lamp_backscatter * cfg_.lamp_power;

  auto pixelDir = [&](double u, double v) {
    return (Rc * Eigen::Vector3d(1.0, (u - 0.5 * W) / f, (v - 0.5 * H) / f).normalized()).eval();
  };
  // Pixel-centre image-plane coordinates, the same expressions as pixelDir(x + 0.5, y + 0.5).
  std::vector<double> ax(W), by(H);
  for (int x = 0; x < W; ++x) ax[x] = (x + 0.5 - 0.5 * W) / f;
  for (int y = 0; y < H; ++y) by[y] = (y + 0.5 - 0.5 * H) / f;
  std::vector<float> img(static_cast<size_t>(W) * H * 3);
  // Rows of tiles are dealt out to the threads (row k to thread k mod threads); every pixel
  // is computed the same way whichever thread renders it, so the image does not depend on
  // the thread count.
  const int rows_of_tiles = (H + kTile - 1) / kTile;
  const int nthreads = std::min(cfg_.threads, rows_of_tiles);
  auto renderRows = [&](int first) {
    std::vector<int> cand;
    TextureCache tc;
    for (int ty = first * kTile; ty < H; ty += nthreads * kTile)
      for (int tx = 0; tx < W; tx += kTile) {
        // Tile cone: centre ray and half angle; obstacles whose bounding sphere meets it.
        const int tw = std::min(kTile, W - tx), th = std::min(kTile, H - ty);
        const Eigen::Vector3d dc = pixelDir(tx + 0.5 * tw, ty + 0.5 * th);
        double half = 0;
        for (int q = 0; q < 4; ++q) {
          const Eigen::Vector3d dq = pixelDir(tx + (q & 1) * tw, ty + (q >> 1) * th);
          half = std::max(half, std::acos(std::clamp(dc.dot(dq), -1.0, 1.0)));
        }
        const double ch = std::cos(half), sh = std::sin(half);
        cand.clear();
        for (int j = 0; j < M; ++j) {
          const Eigen::Vector3d v = scene.boundCenter(j) - o;
          const double dist = v.norm(), r = scene.boundRadius(j);
          if (dist - r > cfg_.max_range_m) continue;
          if (dist > r) {
            // Skip when angle(dc, v) > half + asin(r / dist), compared as cosines (the sum stays
            // below pi here: half < pi / 2 and asin < pi / 2); 1e-9 keeps borderline spheres.
            const double sr = r / dist, cr = std::sqrt(std::max(0.0, 1.0 - sr * sr));
            if (dc.dot(v) / dist < ch * cr - sh * sr - 1e-9) continue;
          }
          cand.push_back(j);
        }
        for (int y = ty; y < ty + th; ++y)
          for (int x = tx; x < tx + tw; ++x) {
            // (Rc * Vector3d(1, ax, by).normalized()), written out in Eigen's order of operations
            // (same bits; avoids a store-forwarding stall of the temporary).
            const double q = std::sqrt((1.0 + ax[x] * ax[x]) + by[y] * by[y]);
            const double v0 = 1.0 / q, v1 = ax[x] / q, v2 = by[y] / q;
            const Eigen::Vector3d d((Rc(0, 0) * v0 + Rc(0, 1) * v1) + Rc(0, 2) * v2,
                                    (Rc(1, 0) * v0 + Rc(1, 1) * v1) + Rc(1, 2) * v2,
                                    (Rc(2, 0) * v0 + Rc(2, 1) * v1) + Rc(2, 2) * v2);
            RayHit hit;
            Eigen::Array3d L;
            if (scene.intersect(o, d, cfg_.max_range_m, &hit, &cand)) {
              const Eigen::Vector3d p = o + hit.t * d;
              Eigen::Array3d albedo;
              if (hit.object == RayHit::kSeabed) {
                albedo = seabedAlbedo(p, cfg_.texture_seed, &tc);
              } else {
                const double nz = valueNoise(1.7 * p.x() + 1.1 * p.z(), 1.7 * p.y() - 0.9 * p.z(),
                                             cfg_.texture_seed + 11, &tc.obj1);
                const double nf = valueNoise(7.0 * p.x() + 5.0 * p.z(), 7.0 * p.y() - 4.0 * p.z(),
                                             cfg_.texture_seed + 12, &tc.obj2);
                albedo = scene.color(hit.object).array() * (0.6 + 0.5 * nz + 0.3 * nf);
              }
              const Eigen::Vector3d& n = hit.normal;
              Eigen::Array3d E =
                  E0 * expNeg4(kd, std::max(0.0, p.z())) * (0.35 + 0.65 * std::max(0.0, -n.z()));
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
                     cosSurf / (dl * dl) * expNeg4(c, dl);
              }
              const Eigen::Array3d tr = expNeg4(c, hit.t);
              L = albedo * E * tr + Binf * (1 - tr);
            } else if (d.z() < -1e-6 && -o.z() / d.z() < cfg_.max_range_m) {
              // Looking up at the sea surface (Snell's window): bright, attenuated.
              const Eigen::Array3d tr = expNeg4(c, -o.z() / d.z());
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
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < nthreads; ++k) pool.emplace_back(renderRows, k);
  renderRows(0);
  for (auto& th : pool) th.join();
  return camera_detail::finishImage(img, cfg_, seed);
}

}  // namespace hrov_sim
