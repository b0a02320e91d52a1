// The camera simulator after the fourth speed-up of issue 18 (tile culling per frame, prism
// walls two rays per SSE2 register, shading four points per SSE2 register, a 16-cell noise
// cache) and before the fifth: kept as CameraSimulator::render was, but for a local radiance
// buffer and a local attenuation table (built per call, about 2000 nodes: well below 1 % of a
// frame), so that camera_bench times it side by side with today's render. Its image is
// today's render's, bit for bit (the tests and camera_bench check it), and within a grey level
// of the reference's.
#include "hrov_sim/camera_sim.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <emmintrin.h>

#include "camera_sim_detail.h"
#include "camera_sim_rays.h"
#include "hrov_common/angles.h"
#include "hrov_common/frames.h"
#include "hrov_sim/raycast.h"
#include "hrov_sim/sonar_util.h"
#include "polygon_detail.h"

namespace hrov_sim {
using camera_detail::expNeg4;
using camera_detail::kTile;
using camera_detail::seabedAlbedo;
using camera_detail::TextureCache16;

// CameraSimulator::render as of the fourth step. Same image formation as renderCameraReference (the
// previous implementation), with exact shortcuts in its first two steps (issue 18; camera_bench
// measures both and the difference of their images):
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
// and, third step (renderCameraPrevious is the renderer before it), exact in the geometry:
//  - prisms that Scene keeps whole (a few edges, e.g. the wreck's hull) are tested part by part
//    inline, each wall and cap culled per tile against the tile's frustum;
//  - the flat seabed's intersection inline, the obstacles' colours once per frame, each tile
//    row's ray directions two per SSE2 register;
//  - valueNoise's floor through a truncating conversion (floorExact, the same value);
// and, not bit for bit: the surface shading in single precision (shade: both lamps in two
// lanes, the colour channels in the lanes of one register) with exp(-c r) from a table. The
// image may then differ from the reference's by one grey level in rare channel values
// (camera_bench and sonar_camera_test measure and bound it); it still does not depend on the
// thread count.
// and, fourth step (then renderCameraPrevious was the third step's renderer), bit for bit the
// third step's image (camera_bench and sonar_camera_test check it): the same operations on each
// value, arranged so that independent pixels' work overlaps (the cost per pixel was spread
// over dependency chains: the lobe's log / exp, the divisions of the wall tests):
//  - the tile culling's per-primitive quantities (bounding sphere and hull points seen from
//    the camera) once per frame, not per tile;
//  - the walls of split and whole prisms and their bounding spheres tested for two rays at
//    once (castRay2, a ray per SSE2 double lane), the other candidates ray by ray;
//  - the shading four surface points at once (shade4, a point per SSE2 float lane for the
//    lamps' terms and the downwelling exponential);
//  - the texture noise through a 16-cell lattice cache per layer (camera_detail::NoiseCells16).
// The camera model itself (pinhole, two lamps, attenuation and backscatter, section 7.1.5)
// is renderCameraReference's.
cv::Mat renderCameraPrevious(const CameraConfig& cfg_, const World& world, const VehiclePose& pose,
                             double t, std::uint64_t seed) {
  cfg_.validate();
  // exp(-c r) per channel (CameraSimulator's constructor's table).
  const std::vector<float> attenuation_table_ = camera_detail::attenuationTable(cfg_);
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
  const Eigen::Vector3d& c = cfg_.attenuation_per_m;
  const Eigen::Vector3d& kd = cfg_.diffuse_attenuation_per_m;
  const Eigen::Array3d E0 = cfg_.surface_irradiance.array();
  const double camDepth = std::max(0.0, o.z());
  const Eigen::Array3d Binf = cfg_.backscatter_coeff.array() * E0 * expNeg4(kd, camDepth) +
                              cfg_.lamp_backscatter * cfg_.lamp_power;

  // exp(-c r) per channel as (R, G, B, 0): the table of the constructor, linearly
  // interpolated, or fastExp4 beyond it.
  const camera_detail::AttenuationAt attenuationAt(attenuation_table_, c);
  // Shading of a surface point at range t along the unit ray d (normal n) in single precision
  // (issue 18, third step; renderCameraReference shades in double): returns
  // L = albedo E tr + B_inf (1 - tr) as (R, G, B, 0) with the irradiance
  //   E = E0 exp(-K_d max(0, z)) (0.35 + 0.65 max(0, -n_z))
  //       + sum over both lamps (in two lanes) of P cos_axis^k cos_surf / dl^2 exp(-c dl)
  // and the path's transmittance tr = exp(-c t). The lamp vectors are taken from the camera
  // (t d - lamp offset) so that single precision keeps millimetres; exp(-c r) comes from the
  // per-channel table attenuationAt (linear interpolation, relative error below 1e-5), the
  // downwelling exponential and the lobe cos^k = exp(k ln cos) from fastExp4 / fastLog2x4.
  const Eigen::Vector3d lamp_off[2] = {lamps[0] - o, lamps[1] - o};
  const __m128 e0 = _mm_set_ps(0.f, static_cast<float>(E0[2]), static_cast<float>(E0[1]),
                               static_cast<float>(E0[0]));
  const __m128 binf = _mm_set_ps(0.f, static_cast<float>(Binf[2]), static_cast<float>(Binf[1]),
                                 static_cast<float>(Binf[0]));
  const camera_detail::LampConsts4 lamp_consts{
      _mm_set1_ps(static_cast<float>(axis.x())), _mm_set1_ps(static_cast<float>(axis.y())),
      _mm_set1_ps(static_cast<float>(axis.z())),
      _mm_set1_ps(static_cast<float>(cfg_.lamp_cos_exponent) * 0.69314718f),  // k ln 2
      _mm_set1_ps(static_cast<float>(cfg_.lamp_power))};
  // shade for four surface points at once (issue 18, fourth step), each lane of the result
  // bit for bit shade's (the third step's, renderCameraPrevious): the lamp terms that shade
  // ran in two lanes of one register per point run here one register per lamp with a point
  // per lane (the same float operations on each value, four points' dependency chains of the
  // lobe's fastLog2x4 / fastExp4 side by side instead of one after the other), the downwelling
  // exponential one register per colour channel with a point per lane, transposed back to
  // (R, G, B, 0) per point for the per-channel sums, which stay shade's.
  struct Surface {
    float t, dx, dy, dz, nx, ny, nz, pz, ambient;  // ambient: 0.35 + 0.65 max(0, -n_z)
    __m128 albedo;                                 // (R, G, B, 0)
  };
  const __m128 lamp_x[2] = {_mm_set1_ps(static_cast<float>(lamp_off[0].x())),
                            _mm_set1_ps(static_cast<float>(lamp_off[1].x()))},
               lamp_y[2] = {_mm_set1_ps(static_cast<float>(lamp_off[0].y())),
                            _mm_set1_ps(static_cast<float>(lamp_off[1].y()))},
               lamp_z[2] = {_mm_set1_ps(static_cast<float>(lamp_off[0].z())),
                            _mm_set1_ps(static_cast<float>(lamp_off[1].z()))};
  const __m128 neg_kd_ch[3] = {_mm_set1_ps(static_cast<float>(-kd.x())),
                               _mm_set1_ps(static_cast<float>(-kd.y())),
                               _mm_set1_ps(static_cast<float>(-kd.z()))};
  auto shade4 = [&](const Surface* const(&sf)[4], __m128(&out)[4]) {
    const __m128 zero = _mm_setzero_ps();
    auto lanes = [&](float Surface::*m) {
      return _mm_set_ps(sf[3]->*m, sf[2]->*m, sf[1]->*m, sf[0]->*m);
    };
    const camera_detail::LampPoints4 pts{
        lanes(&Surface::t),  lanes(&Surface::dx), lanes(&Surface::dy), lanes(&Surface::dz),
        lanes(&Surface::nx), lanes(&Surface::ny), lanes(&Surface::nz)};
    const __m128 pz = lanes(&Surface::pz);
    // Per lamp: P cos_axis^k cos_surf / dl^2 (0 where unlit) and the lamp distance dl.
    alignas(16) float wk[2][4], dk[2][4];
    int lit_mask[2];
    for (int L = 0; L < 2; ++L) {
      const camera_detail::LampTerm4 lt =
          camera_detail::lampTerm4(pts, lamp_consts, lamp_x[L], lamp_y[L], lamp_z[L]);
      lit_mask[L] = _mm_movemask_ps(lt.lit);
      _mm_store_ps(wk[L], lt.w);
      _mm_store_ps(dk[L], lt.dl);
    }
    // exp(-K_d z) per channel, a point per lane, then (R, G, B, 0) per point.
    __m128 down[4] = {camera_detail::fastExp4(_mm_mul_ps(neg_kd_ch[0], pz)),
                      camera_detail::fastExp4(_mm_mul_ps(neg_kd_ch[1], pz)),
                      camera_detail::fastExp4(_mm_mul_ps(neg_kd_ch[2], pz)), zero};
    _MM_TRANSPOSE4_PS(down[0], down[1], down[2], down[3]);
    for (int i = 0; i < 4; ++i) {
      __m128 E = _mm_mul_ps(_mm_mul_ps(e0, down[i]), _mm_set1_ps(sf[i]->ambient));
      for (int L = 0; L < 2; ++L)
        if (lit_mask[L] >> i & 1)
          E = _mm_add_ps(E, _mm_mul_ps(_mm_set1_ps(wk[L][i]), attenuationAt(dk[L][i])));
      const __m128 tr = attenuationAt(sf[i]->t);
      out[i] = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(sf[i]->albedo, E), tr),
                          _mm_mul_ps(binf, _mm_sub_ps(_mm_set1_ps(1.0f), tr)));
    }
  };
  const camera_detail::PinholeView view{Rc, W, H, f};
  // Pixel-centre image-plane coordinates, the same expressions as view.pixelDir(x + 0.5,
  // y + 0.5).
  std::vector<double> ax(W + 1, 0.0), by(H);  // + 1: the pairs below may read one past
  for (int x = 0; x < W; ++x) ax[x] = (x + 0.5 - 0.5 * W) / f;
  for (int y = 0; y < H; ++y) by[y] = (y + 0.5 - 0.5 * H) / f;
  // The frame's walls, caps, whole prisms, hulls seen from o and bounding spheres.
  camera_detail::FrameGeometry geo;
  camera_detail::buildFrameGeometry(scene, o, cfg_.max_range_m, &geo);
  // Obstacle colours (Scene::color), once per frame.
  std::vector<Eigen::Array3d> colors(scene.obstacles().size());
  for (size_t k = 0; k < colors.size(); ++k) colors[k] = scene.color(static_cast<int>(k)).array();
  // What the ray casts (castRay, castRay2) need of the frame.
  const camera_detail::RayScene ray_scene =
      camera_detail::makeRayScene(scene, world, o, cfg_.max_range_m, geo);
  std::vector<float> img;
  img.resize(static_cast<size_t>(W) * H * 3);  // every pixel is written below
  // Rows of tiles are dealt out to the threads (row k to thread k mod threads); every pixel
  // is computed the same way whichever thread renders it, so the image does not depend on
  // the thread count.
  const int rows_of_tiles = (H + kTile - 1) / kTile;
  const int nthreads = std::min(cfg_.threads, rows_of_tiles);
  auto renderRows = [&](int first) {
    std::vector<camera_detail::Item> cand;
    TextureCache16 tc;  // 16 noise cells per texture layer
    for (int ty = first * kTile; ty < H; ty += nthreads * kTile)
      for (int tx = 0; tx < W; tx += kTile) {
        const int tw = std::min(kTile, W - tx), th = std::min(kTile, H - ty);
        camera_detail::tileCandidates(geo, view, tx, ty, tw, th, &cand);
        for (int y = ty; y < ty + th; ++y) {
          // The row's ray directions, (Rc * Vector3d(1, ax, by).normalized()) written out in
          // Eigen's order of operations, two pixels per SSE2 register (the same IEEE double
          // operations lane by lane, so the same bits).
          alignas(16) double dir[3][kTile + 1];
          const __m128d one = _mm_set1_pd(1.0), byv = _mm_set1_pd(by[y]);
          for (int x = tx, k = 0; x < tx + tw; x += 2, k += 2) {
            const __m128d a = _mm_loadu_pd(&ax[x]);
            const __m128d q =
                _mm_sqrt_pd(_mm_add_pd(_mm_add_pd(one, _mm_mul_pd(a, a)), _mm_mul_pd(byv, byv)));
            const __m128d v0 = _mm_div_pd(one, q), v1 = _mm_div_pd(a, q), v2 = _mm_div_pd(byv, q);
            for (int r = 0; r < 3; ++r)
              _mm_store_pd(&dir[r][k], _mm_add_pd(_mm_add_pd(_mm_mul_pd(_mm_set1_pd(Rc(r, 0)), v0),
                                                             _mm_mul_pd(_mm_set1_pd(Rc(r, 1)), v1)),
                                                  _mm_mul_pd(_mm_set1_pd(Rc(r, 2)), v2)));
          }
          // The row's rays two by two (castRay2), an odd last one alone (castRay).
          RayHit hits[kTile];
          bool found[kTile];
          camera_detail::castRowPairs(ray_scene, dir[0], dir[1], dir[2], 0, tw, cand, hits, found);
          // Texture per pixel in pixel order (the lattice caches), the water behind pixels
          // that hit nothing, then the surface points' shading four by four (shade4; a last
          // group is padded with its first point, whose extra results are dropped).
          Surface surf[kTile];
          int hit_x[kTile], hits_n = 0;
          for (int x = tx; x < tx + tw; ++x) {
            const Eigen::Vector3d d(dir[0][x - tx], dir[1][x - tx], dir[2][x - tx]);
            const RayHit& hit = hits[x - tx];
            if (found[x - tx]) {
              const Eigen::Vector3d p = o + hit.t * d;
              const Eigen::Array3d albedo =
                  camera_detail::surfaceAlbedo(hit, p, cfg_.texture_seed, colors, &tc);
              const Eigen::Vector3d& n = hit.normal;
              Surface& sf = surf[hits_n];
              sf.t = static_cast<float>(hit.t);
              sf.dx = static_cast<float>(d.x());
              sf.dy = static_cast<float>(d.y());
              sf.dz = static_cast<float>(d.z());
              sf.nx = static_cast<float>(n.x());
              sf.ny = static_cast<float>(n.y());
              sf.nz = static_cast<float>(n.z());
              sf.pz = static_cast<float>(std::max(0.0, p.z()));
              sf.ambient = static_cast<float>(0.35 + 0.65 * std::max(0.0, -n.z()));
              sf.albedo = _mm_set_ps(0.f, static_cast<float>(albedo[2]),
                                     static_cast<float>(albedo[1]), static_cast<float>(albedo[0]));
              hit_x[hits_n++] = x;
              continue;
            }
            const Eigen::Array3d L =
                camera_detail::waterRadiance(d, o, cfg_.max_range_m, c, E0, Binf);
            float* px = &img[(static_cast<size_t>(y) * W + x) * 3];
            px[0] = static_cast<float>(L[2]);  // BGR
            px[1] = static_cast<float>(L[1]);
            px[2] = static_cast<float>(L[0]);
          }
          for (int g = 0; g < hits_n; g += 4) {
            const Surface* const group[4] = {&surf[g], &surf[std::min(g + 1, hits_n - 1)],
                                             &surf[std::min(g + 2, hits_n - 1)],
                                             &surf[std::min(g + 3, hits_n - 1)]};
            __m128 rgb4[4];
            shade4(group, rgb4);
            for (int i = 0; i < 4 && g + i < hits_n; ++i) {
              alignas(16) float rgb[4];
              _mm_store_ps(rgb, rgb4[i]);
              float* px = &img[(static_cast<size_t>(y) * W + hit_x[g + i]) * 3];
              px[0] = rgb[2];  // BGR
              px[1] = rgb[1];
              px[2] = rgb[0];
            }
          }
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
