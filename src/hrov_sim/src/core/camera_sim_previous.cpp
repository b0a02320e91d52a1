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
#include "hrov_common/angles.h"
#include "hrov_common/frames.h"
#include "hrov_sim/raycast.h"
#include "hrov_sim/sonar_util.h"
#include "polygon_detail.h"

namespace hrov_sim {
using camera_detail::expNeg4;
using camera_detail::seabedAlbedo;
using camera_detail::TextureCache16;

namespace {
constexpr int kTile = 16;
constexpr float kAttenuationSteps = 64.0f;  // table nodes per metre (CameraSimulator)

// A hull point as seen from the camera: v = x - o and the frustum test's tolerance
// -1e-6 |v|, both independent of the tile, so computed once per frame (issue 18, fourth step).
struct HullPoint {
  Eigen::Vector3d v;
  double tol;
};

std::vector<HullPoint> hullFrom(const std::vector<Eigen::Vector3d>& hull,
                                const Eigen::Vector3d& o) {
  std::vector<HullPoint> out;
  out.reserve(hull.size());
  for (const Eigen::Vector3d& x : hull) {
    const Eigen::Vector3d v = x - o;
    out.push_back(HullPoint{v, -1e-6 * v.norm()});
  }
  return out;
}

// True when every point of the hull lies outside one side plane of a tile's frustum (apex o,
// inward unit normals): then no ray of the tile can hit inside the hull. The margin (1e-6 of
// the distance, an angle of 1e-6 rad, far above the rounding of a ray direction or of a hit
// test, far below a pixel's 1.8e-3 rad) keeps every primitive that a rounded hit test could
// still accept, so culling never changes a hit.
bool outsideFrustum(const Eigen::Vector3d (&planes)[4], const std::vector<HullPoint>& hull) {
  for (const Eigen::Vector3d& n : planes) {
    bool all_out = true;
    for (const HullPoint& x : hull) {
      if (n.dot(x.v) >= x.tol) {
        all_out = false;
        break;
      }
    }
    if (all_out) return true;
  }
  return false;
}

}  // namespace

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
  // exp(-c r) per channel at r = i / kAttenuationSteps (CameraSimulator's constructor).
  std::vector<float> attenuation_table_;
  {
    const double reach = std::min(cfg_.max_range_m + cfg_.lamp_separation_m + 1.0, 1000.0);
    const int nodes = static_cast<int>(std::ceil(reach * kAttenuationSteps)) + 2;
    attenuation_table_.resize(static_cast<size_t>(nodes) * 4);
    for (int i = 0; i < nodes; ++i)
      for (int k = 0; k < 4; ++k)
        attenuation_table_[static_cast<size_t>(i) * 4 + k] =
            k < 3 ? static_cast<float>(
                        std::exp(-cfg_.attenuation_per_m[k] * (i / double(kAttenuationSteps))))
                  : 0.0f;
  }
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

  // exp(-c r) per channel as (R, G, B, 0): the table of the constructor, linearly
  // interpolated, or fastExp4 beyond it.
  const float* atab = attenuation_table_.data();
  const float atab_last = static_cast<float>(attenuation_table_.size() / 4 - 1);
  const __m128 neg_c = _mm_set_ps(0.f, static_cast<float>(-c.z()), static_cast<float>(-c.y()),
                                  static_cast<float>(-c.x()));
  auto attenuationAt = [&](float r) {
    const float u = r * kAttenuationSteps;
    if (!(u >= 0.f && u < atab_last))
      return camera_detail::fastExp4(_mm_mul_ps(neg_c, _mm_set1_ps(r)));
    const int i = static_cast<int>(u);
    const __m128 lo = _mm_loadu_ps(atab + 4 * i), hi = _mm_loadu_ps(atab + 4 * i + 4);
    return _mm_add_ps(lo, _mm_mul_ps(_mm_set1_ps(u - static_cast<float>(i)), _mm_sub_ps(hi, lo)));
  };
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
  const __m128 axx = _mm_set1_ps(static_cast<float>(axis.x())),
               axy = _mm_set1_ps(static_cast<float>(axis.y())),
               axz = _mm_set1_ps(static_cast<float>(axis.z()));
  const __m128 e0 = _mm_set_ps(0.f, static_cast<float>(E0[2]), static_cast<float>(E0[1]),
                               static_cast<float>(E0[0]));
  const __m128 binf = _mm_set_ps(0.f, static_cast<float>(Binf[2]), static_cast<float>(Binf[1]),
                                 static_cast<float>(Binf[0]));
  const __m128 lobe_k =
      _mm_set1_ps(static_cast<float>(cfg_.lamp_cos_exponent) * 0.69314718f);  // k ln 2
  const __m128 power = _mm_set1_ps(static_cast<float>(cfg_.lamp_power));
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
    const __m128 tf = lanes(&Surface::t), dx = lanes(&Surface::dx), dy = lanes(&Surface::dy),
                 dz = lanes(&Surface::dz), nx = lanes(&Surface::nx), ny = lanes(&Surface::ny),
                 nz = lanes(&Surface::nz), pz = lanes(&Surface::pz);
    // Per lamp: P cos_axis^k cos_surf / dl^2 (0 where unlit) and the lamp distance dl.
    alignas(16) float wk[2][4], dk[2][4];
    int lit_mask[2];
    for (int L = 0; L < 2; ++L) {
      const __m128 l0 = _mm_sub_ps(_mm_mul_ps(tf, dx), lamp_x[L]),
                   l1 = _mm_sub_ps(_mm_mul_ps(tf, dy), lamp_y[L]),
                   l2 = _mm_sub_ps(_mm_mul_ps(tf, dz), lamp_z[L]);
      const __m128 dl =
          _mm_max_ps(_mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(l0, l0), _mm_mul_ps(l1, l1)),
                                            _mm_mul_ps(l2, l2))),
                     _mm_set1_ps(0.05f));
      const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), dl);
      const __m128 h0 = _mm_mul_ps(l0, inv), h1 = _mm_mul_ps(l1, inv), h2 = _mm_mul_ps(l2, inv);
      const __m128 cos_axis =
          _mm_add_ps(_mm_add_ps(_mm_mul_ps(h0, axx), _mm_mul_ps(h1, axy)), _mm_mul_ps(h2, axz));
      const __m128 cos_surf = _mm_sub_ps(
          zero, _mm_add_ps(_mm_add_ps(_mm_mul_ps(h0, nx), _mm_mul_ps(h1, ny)), _mm_mul_ps(h2, nz)));
      // A lamp lights the point when both cosines are > 0.
      const __m128 lit = _mm_and_ps(_mm_cmpgt_ps(cos_axis, zero), _mm_cmpgt_ps(cos_surf, zero));
      lit_mask[L] = _mm_movemask_ps(lit);
      const __m128 lobe = camera_detail::fastExp4(
          _mm_mul_ps(lobe_k, camera_detail::fastLog2x4(_mm_max_ps(cos_axis, _mm_set1_ps(1e-30f)))));
      _mm_store_ps(wk[L], _mm_and_ps(lit, _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(power, lobe), cos_surf),
                                                     _mm_mul_ps(inv, inv))));
      _mm_store_ps(dk[L], dl);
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
  auto pixelDir = [&](double u, double v) {
    return (Rc * Eigen::Vector3d(1.0, (u - 0.5 * W) / f, (v - 0.5 * H) / f).normalized()).eval();
  };
  // Pixel-centre image-plane coordinates, the same expressions as pixelDir(x + 0.5, y + 0.5).
  std::vector<double> ax(W + 1, 0.0), by(H);  // + 1: the pairs below may read one past
  for (int x = 0; x < W; ++x) ax[x] = (x + 0.5 - 0.5 * W) / f;
  for (int y = 0; y < H; ++y) by[y] = (y + 0.5 - 0.5 * H) / f;
  // Convex hulls of the split prisms' walls and caps (Scene::primitiveHull), for the tile
  // frustum test below.
  std::vector<std::vector<Eigen::Vector3d>> hulls(M);
  std::vector<std::vector<HullPoint>> hull_views(M);  // the same seen from o (hullFrom)
  std::vector<char> has_hull(M);
  for (int j = 0; j < M; ++j) {
    has_hull[j] = scene.primitiveHull(j, &hulls[j]);
    hull_views[j] = hullFrom(hulls[j], o);
  }
  // Walls of split prisms, tested inline per pixel (castRay) with what does not depend on the
  // ray computed once per frame: the same expressions as Scene::intersectPrimitive's
  // bounding-sphere rejection and wall test (raycast.cpp), so the same hits.
  struct Wall {
    Eigen::Vector3d oc;  // bounding-sphere centre - o (split walls)
    double oc2, br2, br, ex, ey, rx, ry, num, top, bottom;
    Eigen::Vector3d normal;  // unnormalised side, as rayWall builds it
    int owner;
  };
  // The wall from polygon vertex a to vertex b of obstacle `owner` (rayWall's expressions).
  auto makeWall = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, double top, double bottom,
                      int owner) {
    Wall wl{};
    const Eigen::Vector2d e = b - a;
    wl.ex = e.x();
    wl.ey = e.y();
    wl.rx = a.x() - o.x();
    wl.ry = a.y() - o.y();
    wl.num = wl.rx * (-e.y()) - wl.ry * (-e.x());
    wl.top = top;
    wl.bottom = bottom;
    wl.normal = Eigen::Vector3d(e.y(), -e.x(), 0).normalized();
    wl.owner = owner;
    return wl;
  };
  std::vector<Wall> walls;
  std::vector<int> wall_of(M, -1);
  for (int j = 0; j < M; ++j) {
    if (!has_hull[j] || !scene.primitiveIsWall(j)) continue;
    const std::vector<Eigen::Vector3d>& hp = hulls[j];
    Wall wl = makeWall(Eigen::Vector2d(hp[0].x(), hp[0].y()), Eigen::Vector2d(hp[2].x(), hp[2].y()),
                       hp[0].z(), hp[1].z(), scene.owner(j));
    wl.oc = scene.boundCenter(j) - o;
    wl.oc2 = wl.oc.squaredNorm();
    wl.br = scene.boundRadius(j);
    wl.br2 = wl.br * wl.br;
    wall_of[j] = static_cast<int>(walls.size());
    walls.push_back(wl);
  }
  // Prisms that Scene keeps whole (few edges; one primitive each, tested by rayPrism: every
  // wall in polygon order, then the top and the bottom cap, against a running best range):
  // tested here part by part in that order after the prism's bounding-sphere rejection, so
  // the same hits, and each part culled per tile against the tile's frustum like the split
  // prisms' walls and caps (a camera next to the wreck's hull has it in every tile).
  struct Cap {
    double zc;
    const std::vector<Eigen::Vector2d>* poly;
    int owner;
  };
  struct Part {
    bool cap;
    int index;                    // in walls or caps
    std::vector<HullPoint> hull;  // where a hit of the part can lie, seen from o (hullFrom)
  };
  struct WholePrism {
    Eigen::Vector3d oc;
    double oc2, br, br2;
    std::vector<Part> parts;
  };
  std::vector<Cap> caps;
  std::vector<WholePrism> prisms;
  std::vector<int> prism_of(M, -1);
  for (int j = 0; j < M; ++j) {
    const Obstacle& ob = scene.obstacles()[scene.owner(j)];
    if (has_hull[j] || ob.type != Obstacle::Type::kPrism || ob.polygon_ne.size() < 3) continue;
    WholePrism wp;
    wp.oc = scene.boundCenter(j) - o;
    wp.oc2 = wp.oc.squaredNorm();
    wp.br = scene.boundRadius(j);
    wp.br2 = wp.br * wp.br;
    const std::vector<Eigen::Vector2d>& poly = ob.polygon_ne;
    const size_t m = poly.size();
    for (size_t i = 0, k = m - 1; i < m; k = i++) {
      std::vector<Eigen::Vector3d> hull;
      for (size_t v : {k, i})
        for (double z : {ob.top_depth, ob.bottom_depth})
          hull.emplace_back(poly[v].x(), poly[v].y(), z);
      Part part{false, static_cast<int>(walls.size()), hullFrom(hull, o)};
      walls.push_back(makeWall(poly[k], poly[i], ob.top_depth, ob.bottom_depth, scene.owner(j)));
      wp.parts.push_back(std::move(part));
    }
    for (double zc : {ob.top_depth, ob.bottom_depth}) {
      std::vector<Eigen::Vector3d> hull;
      for (const Eigen::Vector2d& q : poly) hull.emplace_back(q.x(), q.y(), zc);
      Part part{true, static_cast<int>(caps.size()), hullFrom(hull, o)};
      caps.push_back(Cap{zc, &poly, scene.owner(j)});
      wp.parts.push_back(std::move(part));
    }
    prism_of[j] = static_cast<int>(prisms.size());
    prisms.push_back(std::move(wp));
  }
  // A tile's candidate list: what castRay tests, in Scene's primitive order.
  enum class Kind : std::uint8_t { kPrimitive, kSplitWall, kPrism, kPrismWall, kPrismCap };
  struct Item {
    Kind kind;
    int index;  // primitive, wall, prism or cap
    int parts;  // kPrism: how many of its parts follow
  };
  // Scene::intersect over the candidates (same order, same updates of the best range), with the
  // walls and whole prisms inline.
  constexpr double kEps = 1e-9;  // raycast.cpp's
  const bool flat_seabed = world.seabed_grid.empty();
  const double seabed_depth = world.seabed_depth;
  // Obstacle colours (Scene::color), once per frame.
  std::vector<Eigen::Array3d> colors(scene.obstacles().size());
  for (size_t k = 0; k < colors.size(); ++k) colors[k] = scene.color(static_cast<int>(k)).array();
  auto castRay = [&](const Eigen::Vector3d& d, const std::vector<Item>& cand, RayHit* hit) {
    double best = cfg_.max_range_m, t;
    Eigen::Vector3d nn;
    bool found = false;
    // rayWall against the running best range.
    auto wallTest = [&](const Wall& wl) {
      const double den = d.x() * (-wl.ey) - d.y() * (-wl.ex);
      if (std::abs(den) < kEps) return;
      const double th = wl.num / den;
      if (th <= kEps || th > best) return;
      const double u = (d.x() * wl.ry - d.y() * wl.rx) / den;
      if (u < 0 || u > 1) return;
      const double z = o.z() + th * d.z();
      if (z < wl.top || z > wl.bottom) return;
      best = th;
      hit->t = th;
      hit->normal = wl.normal.dot(d) > 0 ? Eigen::Vector3d(-wl.normal) : wl.normal;
      hit->object = wl.owner;
      found = true;
    };
    // Bounding-sphere rejection of intersectPrimitive.
    auto sphereOut = [&](const Eigen::Vector3d& oc, double oc2, double br, double br2) {
      const double along = oc.dot(d);
      const double perp2 = oc2 - along * along;
      return perp2 > br2 || along < -br || along - br > best;
    };
    const size_t n = cand.size();
    for (size_t k = 0; k < n; ++k) {
      const Item& it = cand[k];
      switch (it.kind) {
        case Kind::kSplitWall: {
          const Wall& wl = walls[it.index];
          if (!sphereOut(wl.oc, wl.oc2, wl.br, wl.br2)) wallTest(wl);
          break;
        }
        case Kind::kPrism: {
          const WholePrism& wp = prisms[it.index];
          if (sphereOut(wp.oc, wp.oc2, wp.br, wp.br2)) k += it.parts;
          break;
        }
        case Kind::kPrismWall:
          wallTest(walls[it.index]);
          break;
        case Kind::kPrismCap: {  // rayCap with the crossing test (pointInPolygon)
          const Cap& cp = caps[it.index];
          if (std::abs(d.z()) <= kEps) break;
          const double th = (cp.zc - o.z()) / d.z();
          if (th <= kEps || th > best) break;
          const double x = o.x() + th * d.x(), y = o.y() + th * d.y();
          if (!detail::pointInPolygon(*cp.poly, x, y)) break;
          best = th;
          hit->t = th;
          hit->normal = Eigen::Vector3d(0, 0, d.z() > 0 ? -1 : 1);
          hit->object = cp.owner;
          found = true;
          break;
        }
        case Kind::kPrimitive:
        default:
          if (scene.intersectPrimitive(it.index, o, d, best, &t, &nn)) {
            best = t;
            hit->t = t;
            hit->normal = nn;
            hit->object = scene.owner(it.index);
            found = true;
          }
          break;
      }
    }
    if (flat_seabed) {  // Scene::intersectSeabed's flat case, inline
      if (d.z() > kEps) {
        const double th = (seabed_depth - o.z()) / d.z();
        if (th > kEps && th <= best) {
          hit->t = th;
          hit->normal = Eigen::Vector3d(0, 0, -1);
          hit->object = RayHit::kSeabed;
          found = true;
        }
      }
    } else if (scene.intersectSeabed(o, d, best, &t, &nn)) {
      hit->t = t;
      hit->normal = nn;
      hit->object = RayHit::kSeabed;
      found = true;
    }
    return found;
  };
  // castRay for two rays at once (issue 18, fourth step: a packet of two pixels of a tile row,
  // one per lane of the SSE2 registers): the walls of split and whole prisms, the most frequent
  // candidates, and their bounding-sphere rejection are tested for both rays together, each
  // lane with castRay's IEEE double operations against its own running best range, in the
  // same candidate order, so each ray gets castRay's hit bit for bit; the other candidates
  // (boxes, spheres, meshes, caps, the seabed) run castRay's scalar code lane by lane. A lane
  // whose ray misses a whole prism's bounding sphere skips that prism's parts (skip_to).
  auto castRay2 = [&](const Eigen::Vector3d(&d)[2], const std::vector<Item>& cand, RayHit* hit,
                      bool* found) {
    alignas(16) double best[2] = {cfg_.max_range_m, cfg_.max_range_m};
    found[0] = found[1] = false;
    const __m128d dx = _mm_set_pd(d[1].x(), d[0].x()), dy = _mm_set_pd(d[1].y(), d[0].y()),
                  dz = _mm_set_pd(d[1].z(), d[0].z()), oz = _mm_set1_pd(o.z()),
                  eps = _mm_set1_pd(kEps), zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0),
                  sign = _mm_set1_pd(-0.0);
    // Lanes where the ray meets the wall before its best range (rayWall's tests, each written
    // as "keep unless castRay returns"; `keep` holds the lanes still testing); updates them.
    auto wallTest2 = [&](const Wall& wl, __m128d keep) {
      const __m128d bestv = _mm_load_pd(best);
      const __m128d den =
          _mm_sub_pd(_mm_mul_pd(dx, _mm_set1_pd(-wl.ey)), _mm_mul_pd(dy, _mm_set1_pd(-wl.ex)));
      keep = _mm_and_pd(keep, _mm_cmpnlt_pd(_mm_andnot_pd(sign, den), eps));
      const __m128d th = _mm_div_pd(_mm_set1_pd(wl.num), den);
      keep = _mm_and_pd(keep, _mm_and_pd(_mm_cmpnle_pd(th, eps), _mm_cmpngt_pd(th, bestv)));
      if (!_mm_movemask_pd(keep)) return;
      const __m128d u = _mm_div_pd(
          _mm_sub_pd(_mm_mul_pd(dx, _mm_set1_pd(wl.ry)), _mm_mul_pd(dy, _mm_set1_pd(wl.rx))), den);
      keep = _mm_and_pd(keep, _mm_and_pd(_mm_cmpnlt_pd(u, zero), _mm_cmpngt_pd(u, one)));
      const __m128d z = _mm_add_pd(oz, _mm_mul_pd(th, dz));
      keep = _mm_and_pd(keep, _mm_and_pd(_mm_cmpnlt_pd(z, _mm_set1_pd(wl.top)),
                                         _mm_cmpngt_pd(z, _mm_set1_pd(wl.bottom))));
      const int lanes = _mm_movemask_pd(keep);
      if (!lanes) return;
      alignas(16) double tk[2];
      _mm_store_pd(tk, th);
      for (int l = 0; l < 2; ++l) {
        if (!(lanes >> l & 1)) continue;
        best[l] = tk[l];
        hit[l].t = tk[l];
        hit[l].normal = wl.normal.dot(d[l]) > 0 ? Eigen::Vector3d(-wl.normal) : wl.normal;
        hit[l].object = wl.owner;
        found[l] = true;
      }
    };
    // sphereOut for both lanes: all-ones where the ray misses the bounding sphere.
    auto sphereOut2 = [&](const Eigen::Vector3d& oc, double oc2, double br, double br2) {
      const __m128d along = _mm_add_pd(
          _mm_add_pd(_mm_mul_pd(_mm_set1_pd(oc.x()), dx), _mm_mul_pd(_mm_set1_pd(oc.y()), dy)),
          _mm_mul_pd(_mm_set1_pd(oc.z()), dz));
      const __m128d perp2 = _mm_sub_pd(_mm_set1_pd(oc2), _mm_mul_pd(along, along));
      return _mm_or_pd(
          _mm_or_pd(_mm_cmpgt_pd(perp2, _mm_set1_pd(br2)), _mm_cmplt_pd(along, _mm_set1_pd(-br))),
          _mm_cmpgt_pd(_mm_sub_pd(along, _mm_set1_pd(br)), _mm_load_pd(best)));
    };
    size_t skip_to[2] = {0, 0};  // lane l ignores the candidates before skip_to[l]
    const size_t n = cand.size();
    for (size_t k = 0; k < n; ++k) {
      const Item& it = cand[k];
      const bool on[2] = {k >= skip_to[0], k >= skip_to[1]};
      const __m128d active = _mm_castsi128_pd(_mm_set_epi64x(on[1] ? -1 : 0, on[0] ? -1 : 0));
      switch (it.kind) {
        case Kind::kSplitWall: {
          const Wall& wl = walls[it.index];
          const __m128d keep = _mm_andnot_pd(sphereOut2(wl.oc, wl.oc2, wl.br, wl.br2), active);
          if (_mm_movemask_pd(keep)) wallTest2(wl, keep);
          break;
        }
        case Kind::kPrism: {
          const WholePrism& wp = prisms[it.index];
          const int out =
              _mm_movemask_pd(_mm_and_pd(sphereOut2(wp.oc, wp.oc2, wp.br, wp.br2), active));
          for (int l = 0; l < 2; ++l)
            if (out >> l & 1) skip_to[l] = k + 1 + static_cast<size_t>(it.parts);
          if (out == 3) k += it.parts;
          break;
        }
        case Kind::kPrismWall:
          wallTest2(walls[it.index], active);
          break;
        case Kind::kPrismCap:
        case Kind::kPrimitive:
        default: {  // castRay's scalar tests, lane by lane
          double t;
          Eigen::Vector3d nn;
          for (int l = 0; l < 2; ++l) {
            if (!on[l]) continue;
            const Eigen::Vector3d& dl = d[l];
            if (it.kind == Kind::kPrismCap) {
              const Cap& cp = caps[it.index];
              if (std::abs(dl.z()) <= kEps) continue;
              const double th = (cp.zc - o.z()) / dl.z();
              if (th <= kEps || th > best[l]) continue;
              const double x = o.x() + th * dl.x(), y = o.y() + th * dl.y();
              if (!detail::pointInPolygon(*cp.poly, x, y)) continue;
              best[l] = th;
              hit[l].t = th;
              hit[l].normal = Eigen::Vector3d(0, 0, dl.z() > 0 ? -1 : 1);
              hit[l].object = cp.owner;
              found[l] = true;
            } else if (scene.intersectPrimitive(it.index, o, dl, best[l], &t, &nn)) {
              best[l] = t;
              hit[l].t = t;
              hit[l].normal = nn;
              hit[l].object = scene.owner(it.index);
              found[l] = true;
            }
          }
          break;
        }
      }
    }
    for (int l = 0; l < 2; ++l) {  // the seabed, as castRay
      const Eigen::Vector3d& dl = d[l];
      double t;
      Eigen::Vector3d nn;
      if (flat_seabed) {
        if (dl.z() > kEps) {
          const double th = (seabed_depth - o.z()) / dl.z();
          if (th > kEps && th <= best[l]) {
            hit[l].t = th;
            hit[l].normal = Eigen::Vector3d(0, 0, -1);
            hit[l].object = RayHit::kSeabed;
            found[l] = true;
          }
        }
      } else if (scene.intersectSeabed(o, dl, best[l], &t, &nn)) {
        hit[l].t = t;
        hit[l].normal = nn;
        hit[l].object = RayHit::kSeabed;
        found[l] = true;
      }
    }
  };
  // The primitives' bounding spheres as seen from o, for the tile cone test below: what does
  // not depend on the tile, once per frame (issue 18, fourth step; the same expressions as
  // before, so the same candidates), spheres beyond the maximum range left out.
  struct Bound {
    int j;
    bool outside;  // o outside the sphere: the cone test applies
    Eigen::Vector3d v;
    double dist, sr, cr;
  };
  std::vector<Bound> bounds;
  for (int j = 0; j < M; ++j) {
    Bound b{j, false, scene.boundCenter(j) - o, 0, 0, 0};
    b.dist = b.v.norm();
    const double r = scene.boundRadius(j);
    if (b.dist - r > cfg_.max_range_m) continue;
    b.outside = b.dist > r;
    if (b.outside) {
      b.sr = r / b.dist;
      b.cr = std::sqrt(std::max(0.0, 1.0 - b.sr * b.sr));
    }
    bounds.push_back(b);
  }
  std::vector<float> img;
  img.resize(static_cast<size_t>(W) * H * 3);  // every pixel is written below
  // Rows of tiles are dealt out to the threads (row k to thread k mod threads); every pixel
  // is computed the same way whichever thread renders it, so the image does not depend on
  // the thread count.
  const int rows_of_tiles = (H + kTile - 1) / kTile;
  const int nthreads = std::min(cfg_.threads, rows_of_tiles);
  auto renderRows = [&](int first) {
    std::vector<Item> cand;
    TextureCache16 tc;  // 16 noise cells per texture layer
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
        for (const Bound& b : bounds) {
          const int j = b.j;
          // Skip when angle(dc, v) > half + asin(r / dist), compared as cosines (the sum stays
          // below pi here: half < pi / 2 and asin < pi / 2); 1e-9 keeps borderline spheres.
          if (b.outside && dc.dot(b.v) / b.dist < ch * b.cr - sh * b.sr - 1e-9) continue;
          if (has_hull[j] && outsideFrustum(planes, hull_views[j])) continue;
          if (wall_of[j] >= 0) {
            cand.push_back(Item{Kind::kSplitWall, wall_of[j], 0});
          } else if (prism_of[j] >= 0) {
            const size_t head = cand.size();
            cand.push_back(Item{Kind::kPrism, prism_of[j], 0});
            for (const Part& part : prisms[prism_of[j]].parts) {
              if (outsideFrustum(planes, part.hull)) continue;
              cand.push_back(Item{part.cap ? Kind::kPrismCap : Kind::kPrismWall, part.index, 0});
            }
            cand[head].parts = static_cast<int>(cand.size() - head - 1);
            if (cand[head].parts == 0) cand.pop_back();  // no part can be hit in this tile
          } else {
            cand.push_back(Item{Kind::kPrimitive, j, 0});
          }
        }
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
          int x = tx;
          for (; x + 1 < tx + tw; x += 2) {
            const Eigen::Vector3d d2[2] = {
                Eigen::Vector3d(dir[0][x - tx], dir[1][x - tx], dir[2][x - tx]),
                Eigen::Vector3d(dir[0][x - tx + 1], dir[1][x - tx + 1], dir[2][x - tx + 1])};
            castRay2(d2, cand, &hits[x - tx], &found[x - tx]);
          }
          if (x < tx + tw)
            found[x - tx] = castRay(Eigen::Vector3d(dir[0][x - tx], dir[1][x - tx], dir[2][x - tx]),
                                    cand, &hits[x - tx]);
          // Texture per pixel in pixel order (the lattice caches), the water behind pixels
          // that hit nothing, then the surface points' shading four by four (shade4; a last
          // group is padded with its first point, whose extra results are dropped).
          Surface surf[kTile];
          int hit_x[kTile], hits_n = 0;
          for (x = tx; x < tx + tw; ++x) {
            const Eigen::Vector3d d(dir[0][x - tx], dir[1][x - tx], dir[2][x - tx]);
            const RayHit& hit = hits[x - tx];
            Eigen::Array3d L;
            if (found[x - tx]) {
              const Eigen::Vector3d p = o + hit.t * d;
              Eigen::Array3d albedo;
              if (hit.object == RayHit::kSeabed) {
                albedo = seabedAlbedo(p, cfg_.texture_seed, &tc);
              } else {
                const double nz =
                    camera_detail::valueNoise(1.7 * p.x() + 1.1 * p.z(), 1.7 * p.y() - 0.9 * p.z(),
                                              cfg_.texture_seed + 11, &tc.obj1);
                const double nf =
                    camera_detail::valueNoise(7.0 * p.x() + 5.0 * p.z(), 7.0 * p.y() - 4.0 * p.z(),
                                              cfg_.texture_seed + 12, &tc.obj2);
                albedo = colors[hit.object] * (0.6 + 0.5 * nz + 0.3 * nf);
              }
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
