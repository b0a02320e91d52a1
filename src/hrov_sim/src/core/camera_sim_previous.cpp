// The camera simulator after the second exact speed-up of issue 18 (tile frustum culling of
// split prism walls and caps, walls inline, both lamps in SSE2 lanes, the finishing stage on the
// render threads) and before the third (whole prisms tested part by part inline, float
// shading): kept as CameraSimulator::render was, but for a local radiance buffer, so that
// camera_bench times it side by side with today's render. Its image is the reference's, bit
// for bit (the tests and camera_bench check it).
#include <emmintrin.h>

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

struct LampLanes {
  __m128d x, y, z;
};

// True when every point of the hull lies outside one side plane of a tile's frustum (apex o,
// inward unit normals): then no ray of the tile can hit inside the hull. The margin (1e-6 of
// the distance, an angle of 1e-6 rad, far above the rounding of a ray direction or of a hit
// test, far below a pixel's 1.8e-3 rad) keeps every primitive that a rounded hit test could
// still accept, so culling never changes a hit.
bool outsideFrustum(const Eigen::Vector3d (&planes)[4], const Eigen::Vector3d& o,
                    const std::vector<Eigen::Vector3d>& hull) {
  for (const Eigen::Vector3d& n : planes) {
    bool all_out = true;
    for (const Eigen::Vector3d& x : hull) {
      const Eigen::Vector3d v = x - o;
      if (n.dot(v) >= -1e-6 * v.norm()) {
        all_out = false;
        break;
      }
    }
    if (all_out) return true;
  }
  return false;
}
}  // namespace

// Same image formation as renderCameraReference (the previous implementation), with exact
// shortcuts only (issue 18; camera_bench measures both and the difference of their images):
//  - prism caps test point-in-polygon through a cell grid (Scene::accelerateCaps);
//  - the tile culling compares cosines instead of calling acos per primitive, with a margin
//    that keeps every primitive the acos test kept;
//  - the texture's lattice values are reused while consecutive pixels stay in one noise cell;
//  - the image-plane coordinates of each column and row are computed once;
//  - the float radiance buffer is kept between frames (no 4.5 MB allocation and page faults);
//  - the three colour channels' fastExp run in one SSE2 register (expNeg4, same bits);
//  - CameraConfig::threads threads render interleaved rows of tiles.
// and, second step (renderCameraPrevious is the renderer before it):
//  - split prism walls and caps are culled per tile against the tile's frustum (four side
//    planes through the camera; outsideFrustum), not only against its bounding cone;
//  - both lamps' illumination terms run in the two lanes of SSE2 registers (shade);
//  - the finishing stage (exposure, gamma, noise) runs in row bands on the render threads,
//    each band's noise generator advanced to its first draw.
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

  // Shading of a surface point p (unit normal n) at range `range`: the irradiance E (downwelling
  // light plus both lamps) and the transmittance tr of the path back to the camera. The two
  // lamps run in the two lanes of SSE2 registers, and the five single-precision exponentials
  // of a point (downwelling, path, the lamps' lobes and their paths) in four registers
  // evaluated together; each lane runs the operations of renderCameraReference's scalar code
  // in its order, so the result has the same bits.
  const LampLanes lampx{_mm_set_pd(lamps[1].x(), lamps[0].x()),
                        _mm_set_pd(lamps[1].y(), lamps[0].y()),
                        _mm_set_pd(lamps[1].z(), lamps[0].z())};
  auto shade = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n, double range,
                   Eigen::Array3d* E, Eigen::Array3d* tr) {
    const LampLanes& lx = lampx;
    const __m128d zero = _mm_setzero_pd();
    const __m128d l0 = _mm_sub_pd(_mm_set1_pd(p.x()), lx.x),
                  l1 = _mm_sub_pd(_mm_set1_pd(p.y()), lx.y),
                  l2 = _mm_sub_pd(_mm_set1_pd(p.z()), lx.z);
    // dl = max(|l|, 0.05), |l| = sqrt((l0^2 + l1^2) + l2^2) as Eigen's norm sums it.
    const __m128d dl =
        _mm_max_pd(_mm_sqrt_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(l0, l0), _mm_mul_pd(l1, l1)),
                                          _mm_mul_pd(l2, l2))),
                   _mm_set1_pd(0.05));
    const __m128d h0 = _mm_div_pd(l0, dl), h1 = _mm_div_pd(l1, dl), h2 = _mm_div_pd(l2, dl);
    const __m128d cos_axis =
        _mm_max_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(h0, _mm_set1_pd(axis.x())),
                                         _mm_mul_pd(h1, _mm_set1_pd(axis.y()))),
                              _mm_mul_pd(h2, _mm_set1_pd(axis.z()))),
                   zero);
    const __m128d ndot = _mm_add_pd(
        _mm_add_pd(_mm_mul_pd(_mm_set1_pd(n.x()), h0), _mm_mul_pd(_mm_set1_pd(n.y()), h1)),
        _mm_mul_pd(_mm_set1_pd(n.z()), h2));
    const __m128d cos_surf = _mm_max_pd(_mm_xor_pd(ndot, _mm_set1_pd(-0.0)), zero);
    // A lamp lights p when both cosines are > 0 (the reference's `continue` otherwise).
    const int lit =
        _mm_movemask_pd(_mm_and_pd(_mm_cmpgt_pd(cos_axis, zero), _mm_cmpgt_pd(cos_surf, zero)));
    // Lobe cos^k = fastExp(k * fastLn(cos)): its argument in single precision, lanes 0 and 1.
    alignas(16) float lobe_arg[4];
    _mm_store_ps(lobe_arg,
                 _mm_mul_ps(_mm_set1_ps(static_cast<float>(cfg_.lamp_cos_exponent)),
                            _mm_mul_ps(_mm_set1_ps(0.69314718f),
                                       camera_detail::fastLog2x4(_mm_cvtpd_ps(cos_axis)))));
    alignas(16) double dk[2];
    _mm_store_pd(dk, dl);
    const double pz = std::max(0.0, p.z());
    auto args = [](const Eigen::Vector3d& k, double x, float last) {
      return _mm_set_ps(last, static_cast<float>(-k.z() * x), static_cast<float>(-k.y() * x),
                        static_cast<float>(-k.x() * x));
    };
    alignas(16) float down[4], path[4], lamp0[4], lamp1[4];
    _mm_store_ps(down, camera_detail::fastExp4(args(kd, pz, lobe_arg[0])));
    _mm_store_ps(path, camera_detail::fastExp4(args(c, range, lobe_arg[1])));
    _mm_store_ps(lamp0, camera_detail::fastExp4(args(c, dk[0], 0.0f)));
    _mm_store_ps(lamp1, camera_detail::fastExp4(args(c, dk[1], 0.0f)));
    *E = E0 * Eigen::Array3d(down[0], down[1], down[2]) * (0.35 + 0.65 * std::max(0.0, -n.z()));
    if (lit) {
      // ((P * cos^k) * cosSurf) / (dl * dl), per lamp.
      const __m128d w = _mm_div_pd(_mm_mul_pd(_mm_mul_pd(_mm_set1_pd(cfg_.lamp_power),
                                                         _mm_set_pd(static_cast<double>(path[3]),
                                                                    static_cast<double>(down[3]))),
                                              cos_surf),
                                   _mm_mul_pd(dl, dl));
      alignas(16) double wk[2];
      _mm_store_pd(wk, w);
      if (lit & 1) *E += wk[0] * Eigen::Array3d(lamp0[0], lamp0[1], lamp0[2]);
      if (lit & 2) *E += wk[1] * Eigen::Array3d(lamp1[0], lamp1[1], lamp1[2]);
    }
    *tr = Eigen::Array3d(path[0], path[1], path[2]);
  };
  auto pixelDir = [&](double u, double v) {
    return (Rc * Eigen::Vector3d(1.0, (u - 0.5 * W) / f, (v - 0.5 * H) / f).normalized()).eval();
  };
  // Pixel-centre image-plane coordinates, the same expressions as pixelDir(x + 0.5, y + 0.5).
  std::vector<double> ax(W), by(H);
  for (int x = 0; x < W; ++x) ax[x] = (x + 0.5 - 0.5 * W) / f;
  for (int y = 0; y < H; ++y) by[y] = (y + 0.5 - 0.5 * H) / f;
  // Convex hulls of the split prisms' walls and caps (Scene::primitiveHull), for the tile
  // frustum test below.
  std::vector<std::vector<Eigen::Vector3d>> hulls(M);
  std::vector<char> has_hull(M);
  for (int j = 0; j < M; ++j) has_hull[j] = scene.primitiveHull(j, &hulls[j]);
  // Walls of split prisms, tested inline per pixel (castRay) with what does not depend on the
  // ray computed once per frame: the same expressions as Scene::intersectPrimitive's
  // bounding-sphere rejection and wall test (raycast.cpp), so the same hits.
  struct Wall {
    Eigen::Vector3d oc;  // bounding-sphere centre - o
    double oc2, br2, br, ex, ey, rx, ry, num, top, bottom;
    Eigen::Vector3d normal;  // unnormalised side, as rayWall builds it
    int owner;
  };
  std::vector<Wall> walls;
  std::vector<int> wall_of(M, -1);
  for (int j = 0; j < M; ++j) {
    if (!has_hull[j] || !scene.primitiveIsWall(j)) continue;
    const std::vector<Eigen::Vector3d>& hp = hulls[j];
    Wall wl;
    wl.oc = scene.boundCenter(j) - o;
    wl.oc2 = wl.oc.squaredNorm();
    wl.br = scene.boundRadius(j);
    wl.br2 = wl.br * wl.br;
    const Eigen::Vector2d a(hp[0].x(), hp[0].y()), e = Eigen::Vector2d(hp[2].x(), hp[2].y()) - a;
    wl.ex = e.x();
    wl.ey = e.y();
    wl.rx = a.x() - o.x();
    wl.ry = a.y() - o.y();
    wl.num = wl.rx * (-e.y()) - wl.ry * (-e.x());
    wl.top = hp[0].z();
    wl.bottom = hp[1].z();
    wl.normal = Eigen::Vector3d(e.y(), -e.x(), 0).normalized();
    wl.owner = scene.owner(j);
    wall_of[j] = static_cast<int>(walls.size());
    walls.push_back(wl);
  }
  // Scene::intersect over the candidates (same order, same updates of the best range), with the
  // walls inline.
  constexpr double kEps = 1e-9;  // raycast.cpp's
  auto castRay = [&](const Eigen::Vector3d& d, const std::vector<int>& cand, RayHit* hit) {
    double best = cfg_.max_range_m, t;
    Eigen::Vector3d nn;
    bool found = false;
    for (int i : cand) {
      const int wi = wall_of[i];
      if (wi >= 0) {
        const Wall& wl = walls[wi];
        const double along = wl.oc.dot(d);
        const double perp2 = wl.oc2 - along * along;
        if (perp2 > wl.br2 || along < -wl.br || along - wl.br > best) continue;
        const double den = d.x() * (-wl.ey) - d.y() * (-wl.ex);
        if (std::abs(den) < kEps) continue;
        const double th = wl.num / den;
        if (th <= kEps || th > best) continue;
        const double u = (d.x() * wl.ry - d.y() * wl.rx) / den;
        if (u < 0 || u > 1) continue;
        const double z = o.z() + th * d.z();
        if (z < wl.top || z > wl.bottom) continue;
        best = th;
        hit->t = th;
        hit->normal = wl.normal.dot(d) > 0 ? Eigen::Vector3d(-wl.normal) : wl.normal;
        hit->object = wl.owner;
        found = true;
      } else if (scene.intersectPrimitive(i, o, d, best, &t, &nn)) {
        best = t;
        hit->t = t;
        hit->normal = nn;
        hit->object = scene.owner(i);
        found = true;
      }
    }
    if (scene.intersectSeabed(o, d, best, &t, &nn)) {
      hit->t = t;
      hit->normal = nn;
      hit->object = RayHit::kSeabed;
      found = true;
    }
    return found;
  };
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
        // The tile's frustum: every pixel-centre ray of the tile is a positive combination of
        // the rays through its four corners; the four side planes through o, normals inward.
        Eigen::Vector3d corner[4], planes[4];
        for (int q = 0; q < 4; ++q) {
          const int cx = tx + ((q == 1 || q == 2) ? tw : 0), cy = ty + (q >= 2 ? th : 0);
          corner[q] = Rc * Eigen::Vector3d(1.0, (cx - 0.5 * W) / f, (cy - 0.5 * H) / f);
        }
        for (int q = 0; q < 4; ++q) {
          planes[q] = corner[q].cross(corner[(q + 1) % 4]).normalized();
          if (planes[q].dot(dc) < 0) planes[q] = -planes[q];
        }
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
          if (has_hull[j] && outsideFrustum(planes, o, hulls[j])) continue;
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
            if (castRay(d, cand, &hit)) {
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
              Eigen::Array3d E, tr;
              shade(p, n, hit.t, &E, &tr);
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
  return camera_detail::finishImageBands(img, cfg_, seed, nthreads);
}

}  // namespace hrov_sim
