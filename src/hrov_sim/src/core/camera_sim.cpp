#include "hrov_sim/camera_sim.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <emmintrin.h>
#include <immintrin.h>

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

// The per-point terms of the surface shading that need no table (issue 18, fifth step): for
// a tile row's surface points, structure of arrays with a point per index, each lamp's
//   w = P cos_axis^k cos_surf / dl^2 (0 where unlit), its distance dl and whether it lights the
//   point (cos_axis > 0 and cos_surf > 0),
// and the downwelling exp(-K_d z) per colour channel. The same IEEE single operations on each
// value as the fourth step's shade4 (renderCameraPrevious), lane by lane, so the same bits:
// four points per SSE2 register (lampTermsSse2) or eight per AVX2 register (lampTermsAvx2,
// only where the CPU has AVX2; compiled without FMA, so no operation is fused and each rounds
// as in SSE2).
constexpr int kRow = kTile;  // points per row buffer: a tile row, a multiple of 8
struct ShadeConsts {
  float axis[3];     // the camera's optical axis (NED)
  float lamp[2][3];  // the lamps' offsets from the camera (NED)
  float lobe_k;      // lamp_cos_exponent ln 2
  float power;       // lamp_power
  float neg_kd[3];   // -K_d per colour channel
};
struct ShadeInputs {  // t, unit ray d, normal n, depth max(0, p_z) per point
  alignas(32) float t[kRow], dx[kRow], dy[kRow], dz[kRow], nx[kRow], ny[kRow], nz[kRow], pz[kRow];
};
struct ShadeTerms {
  alignas(32) float w[2][kRow], dl[2][kRow], down[3][kRow];
  alignas(32) std::int32_t lit[2][kRow];  // all ones where the lamp lights the point
};
using LampTermsFn = void (*)(const ShadeConsts&, const ShadeInputs&, int, ShadeTerms*);

// Points [0, n), n a multiple of 4.
void lampTermsSse2(const ShadeConsts& k, const ShadeInputs& in, int n, ShadeTerms* out) {
  const __m128 zero = _mm_setzero_ps();
  const __m128 axx = _mm_set1_ps(k.axis[0]), axy = _mm_set1_ps(k.axis[1]),
               axz = _mm_set1_ps(k.axis[2]), lobe_k = _mm_set1_ps(k.lobe_k),
               power = _mm_set1_ps(k.power);
  for (int i = 0; i < n; i += 4) {
    const __m128 tf = _mm_load_ps(in.t + i), dx = _mm_load_ps(in.dx + i),
                 dy = _mm_load_ps(in.dy + i), dz = _mm_load_ps(in.dz + i),
                 nx = _mm_load_ps(in.nx + i), ny = _mm_load_ps(in.ny + i),
                 nz = _mm_load_ps(in.nz + i), pz = _mm_load_ps(in.pz + i);
    for (int L = 0; L < 2; ++L) {
      const __m128 l0 = _mm_sub_ps(_mm_mul_ps(tf, dx), _mm_set1_ps(k.lamp[L][0])),
                   l1 = _mm_sub_ps(_mm_mul_ps(tf, dy), _mm_set1_ps(k.lamp[L][1])),
                   l2 = _mm_sub_ps(_mm_mul_ps(tf, dz), _mm_set1_ps(k.lamp[L][2]));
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
      const __m128 lit = _mm_and_ps(_mm_cmpgt_ps(cos_axis, zero), _mm_cmpgt_ps(cos_surf, zero));
      const __m128 lobe = camera_detail::fastExp4(
          _mm_mul_ps(lobe_k, camera_detail::fastLog2x4(_mm_max_ps(cos_axis, _mm_set1_ps(1e-30f)))));
      _mm_store_ps(out->w[L] + i,
                   _mm_and_ps(lit, _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(power, lobe), cos_surf),
                                              _mm_mul_ps(inv, inv))));
      _mm_store_ps(out->dl[L] + i, dl);
      _mm_store_si128(reinterpret_cast<__m128i*>(out->lit[L] + i), _mm_castps_si128(lit));
    }
    for (int ch = 0; ch < 3; ++ch)
      _mm_store_ps(out->down[ch] + i,
                   camera_detail::fastExp4(_mm_mul_ps(_mm_set1_ps(k.neg_kd[ch]), pz)));
  }
}

// camera_detail::fastExp4 and fastLog2x4 on eight lanes: the same operations lane by lane.
__attribute__((target("avx2"))) inline __m256 fastExp8(__m256 v) {
  v = _mm256_max_ps(_mm256_set1_ps(-80.f), _mm256_min_ps(v, _mm256_set1_ps(80.f)));
  const __m256 t = _mm256_mul_ps(v, _mm256_set1_ps(1.44269504f));
  __m256i ti = _mm256_cvttps_epi32(t);
  ti = _mm256_add_epi32(ti, _mm256_castps_si256(_mm256_cmp_ps(t, _mm256_cvtepi32_ps(ti),
                                                              _CMP_LT_OS)));  // floor
  const __m256 f = _mm256_sub_ps(t, _mm256_cvtepi32_ps(ti));
  __m256 p = _mm256_mul_ps(f, _mm256_set1_ps(0.00133336f));
  p = _mm256_mul_ps(f, _mm256_add_ps(_mm256_set1_ps(0.00961813f), p));
  p = _mm256_mul_ps(f, _mm256_add_ps(_mm256_set1_ps(0.05550411f), p));
  p = _mm256_mul_ps(f, _mm256_add_ps(_mm256_set1_ps(0.24022651f), p));
  p = _mm256_mul_ps(f, _mm256_add_ps(_mm256_set1_ps(0.69314718f), p));
  p = _mm256_add_ps(_mm256_set1_ps(1.0f), p);
  const __m256 scale =
      _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_add_epi32(ti, _mm256_set1_epi32(127)), 23));
  return _mm256_mul_ps(p, scale);
}

__attribute__((target("avx2"))) inline __m256 fastLog2x8(__m256 x) {
  const __m256i bits = _mm256_castps_si256(x);
  const __m256 e = _mm256_cvtepi32_ps(
      _mm256_sub_epi32(_mm256_and_si256(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(255)),
                       _mm256_set1_epi32(127)));
  const __m256 m = _mm256_castsi256_ps(_mm256_or_si256(
      _mm256_and_si256(bits, _mm256_set1_epi32(0x007FFFFF)), _mm256_set1_epi32(0x3F800000)));
  __m256 q =
      _mm256_sub_ps(_mm256_set1_ps(0.44717955f), _mm256_mul_ps(_mm256_set1_ps(0.056570851f), m));
  q = _mm256_add_ps(_mm256_set1_ps(-1.4699568f), _mm256_mul_ps(q, m));
  q = _mm256_add_ps(_mm256_set1_ps(2.8212026f), _mm256_mul_ps(q, m));
  q = _mm256_add_ps(_mm256_set1_ps(-1.7417939f), _mm256_mul_ps(q, m));
  return _mm256_add_ps(e, q);
}

// lampTermsSse2 with eight points per register; points [0, n), n a multiple of 8.
__attribute__((target("avx2"))) void lampTermsAvx2(const ShadeConsts& k, const ShadeInputs& in,
                                                   int n, ShadeTerms* out) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256 axx = _mm256_set1_ps(k.axis[0]), axy = _mm256_set1_ps(k.axis[1]),
               axz = _mm256_set1_ps(k.axis[2]), lobe_k = _mm256_set1_ps(k.lobe_k),
               power = _mm256_set1_ps(k.power);
  for (int i = 0; i < n; i += 8) {
    const __m256 tf = _mm256_load_ps(in.t + i), dx = _mm256_load_ps(in.dx + i),
                 dy = _mm256_load_ps(in.dy + i), dz = _mm256_load_ps(in.dz + i),
                 nx = _mm256_load_ps(in.nx + i), ny = _mm256_load_ps(in.ny + i),
                 nz = _mm256_load_ps(in.nz + i), pz = _mm256_load_ps(in.pz + i);
    for (int L = 0; L < 2; ++L) {
      const __m256 l0 = _mm256_sub_ps(_mm256_mul_ps(tf, dx), _mm256_set1_ps(k.lamp[L][0])),
                   l1 = _mm256_sub_ps(_mm256_mul_ps(tf, dy), _mm256_set1_ps(k.lamp[L][1])),
                   l2 = _mm256_sub_ps(_mm256_mul_ps(tf, dz), _mm256_set1_ps(k.lamp[L][2]));
      const __m256 dl = _mm256_max_ps(
          _mm256_sqrt_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(l0, l0), _mm256_mul_ps(l1, l1)),
                                       _mm256_mul_ps(l2, l2))),
          _mm256_set1_ps(0.05f));
      const __m256 inv = _mm256_div_ps(_mm256_set1_ps(1.0f), dl);
      const __m256 h0 = _mm256_mul_ps(l0, inv), h1 = _mm256_mul_ps(l1, inv),
                   h2 = _mm256_mul_ps(l2, inv);
      const __m256 cos_axis = _mm256_add_ps(
          _mm256_add_ps(_mm256_mul_ps(h0, axx), _mm256_mul_ps(h1, axy)), _mm256_mul_ps(h2, axz));
      const __m256 cos_surf = _mm256_sub_ps(
          zero, _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(h0, nx), _mm256_mul_ps(h1, ny)),
                              _mm256_mul_ps(h2, nz)));
      const __m256 lit = _mm256_and_ps(_mm256_cmp_ps(cos_axis, zero, _CMP_GT_OS),
                                       _mm256_cmp_ps(cos_surf, zero, _CMP_GT_OS));
      const __m256 lobe = fastExp8(
          _mm256_mul_ps(lobe_k, fastLog2x8(_mm256_max_ps(cos_axis, _mm256_set1_ps(1e-30f)))));
      _mm256_store_ps(
          out->w[L] + i,
          _mm256_and_ps(lit, _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(power, lobe), cos_surf),
                                           _mm256_mul_ps(inv, inv))));
      _mm256_store_ps(out->dl[L] + i, dl);
      _mm256_store_si256(reinterpret_cast<__m256i*>(out->lit[L] + i), _mm256_castps_si256(lit));
    }
    for (int ch = 0; ch < 3; ++ch)
      _mm256_store_ps(out->down[ch] + i, fastExp8(_mm256_mul_ps(_mm256_set1_ps(k.neg_kd[ch]), pz)));
  }
}

// A tile row's ray directions (issue 18): Rc * Vector3d(1, a, b).normalized() for the
// pixels' image-plane coordinates a = ax[k], k in [0, n), and the row's b, written out in
// Eigen's order of operations, so the same IEEE double operations on each value lane by lane:
// two pixels per SSE2 register (rowDirsSse2, the third step's) or, fifth step, four per AVX2
// register (rowDirsAvx2; ax readable up to the next multiple of 4). R: Rc row-major.
constexpr int kDirStride = kTile + 4;  // dir rows: a tile row, padded to a multiple of 4
using RowDirsFn = void (*)(const double*, double, const double (&)[9], int, double (*)[kDirStride]);
void rowDirsSse2(const double* ax, double b, const double (&R)[9], int n,
                 double (*dir)[kDirStride]) {
  const __m128d one = _mm_set1_pd(1.0), byv = _mm_set1_pd(b);
  for (int k = 0; k < n; k += 2) {
    const __m128d a = _mm_loadu_pd(ax + k);
    const __m128d q =
        _mm_sqrt_pd(_mm_add_pd(_mm_add_pd(one, _mm_mul_pd(a, a)), _mm_mul_pd(byv, byv)));
    const __m128d v0 = _mm_div_pd(one, q), v1 = _mm_div_pd(a, q), v2 = _mm_div_pd(byv, q);
    for (int r = 0; r < 3; ++r)
      _mm_store_pd(&dir[r][k], _mm_add_pd(_mm_add_pd(_mm_mul_pd(_mm_set1_pd(R[3 * r]), v0),
                                                     _mm_mul_pd(_mm_set1_pd(R[3 * r + 1]), v1)),
                                          _mm_mul_pd(_mm_set1_pd(R[3 * r + 2]), v2)));
  }
}
__attribute__((target("avx2"))) void rowDirsAvx2(const double* ax, double b, const double (&R)[9],
                                                 int n, double (*dir)[kDirStride]) {
  const __m256d one = _mm256_set1_pd(1.0), byv = _mm256_set1_pd(b);
  for (int k = 0; k < n; k += 4) {
    const __m256d a = _mm256_loadu_pd(ax + k);
    const __m256d q = _mm256_sqrt_pd(
        _mm256_add_pd(_mm256_add_pd(one, _mm256_mul_pd(a, a)), _mm256_mul_pd(byv, byv)));
    const __m256d v0 = _mm256_div_pd(one, q), v1 = _mm256_div_pd(a, q), v2 = _mm256_div_pd(byv, q);
    for (int r = 0; r < 3; ++r)
      _mm256_store_pd(&dir[r][k],
                      _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(R[3 * r]), v0),
                                                  _mm256_mul_pd(_mm256_set1_pd(R[3 * r + 1]), v1)),
                                    _mm256_mul_pd(_mm256_set1_pd(R[3 * r + 2]), v2)));
  }
}

// The geometry of one frame as CameraSimulator::render tests it per ray (see there): walls of
// split and whole prisms, caps of whole prisms, whole prisms with their parts, and a tile's
// candidate list.
constexpr double kEps = 1e-9;  // raycast.cpp's
struct Wall {
  Eigen::Vector3d oc;  // bounding-sphere centre - o (split walls)
  double oc2, br2, br, ex, ey, rx, ry, num, top, bottom;
  Eigen::Vector3d normal;  // unnormalised side, as rayWall builds it
  int owner;
};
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
// A tile's candidate list: what castRay tests, in Scene's primitive order.
enum class Kind : std::uint8_t { kPrimitive, kSplitWall, kPrism, kPrismWall, kPrismCap };

struct Item {
  Kind kind;
  int index;  // primitive, wall, prism or cap
  int parts;  // kPrism: how many of its parts follow
};

// What castRay4 needs of the frame.
struct RayScene {
  const Scene* scene;
  Eigen::Vector3d o;  // the camera
  double max_range;
  const std::vector<Wall>* walls;
  const std::vector<Cap>* caps;
  const std::vector<WholePrism>* prisms;
  bool flat_seabed;
  double seabed_depth;
};

// castRay2's wall test and bounding-sphere rejection (CameraSimulator::render) for four rays,
// a ray per AVX2 double lane: the same IEEE double operations per lane (each SSE2 comparison
// as the AVX predicate of the same truth table: cmpnlt = NLT_US, cmpngt = NGT_US, cmpnle =
// NLE_US, cmpgt = GT_OS, cmplt = LT_OS).
struct Rays4 {
  const Eigen::Vector3d* d;  // the four unit directions
  __m256d dx, dy, dz, oz;
  alignas(32) double best[4];
  RayHit* hit;
  bool* found;
};
__attribute__((target("avx2"))) inline void wallTest4(const Wall& wl, __m256d keep, Rays4& r) {
  const __m256d eps = _mm256_set1_pd(kEps), zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0),
                sign = _mm256_set1_pd(-0.0);
  const __m256d bestv = _mm256_load_pd(r.best);
  const __m256d den = _mm256_sub_pd(_mm256_mul_pd(r.dx, _mm256_set1_pd(-wl.ey)),
                                    _mm256_mul_pd(r.dy, _mm256_set1_pd(-wl.ex)));
  keep = _mm256_and_pd(keep, _mm256_cmp_pd(_mm256_andnot_pd(sign, den), eps, _CMP_NLT_US));
  const __m256d th = _mm256_div_pd(_mm256_set1_pd(wl.num), den);
  keep = _mm256_and_pd(keep, _mm256_and_pd(_mm256_cmp_pd(th, eps, _CMP_NLE_US),
                                           _mm256_cmp_pd(th, bestv, _CMP_NGT_US)));
  if (!_mm256_movemask_pd(keep)) return;
  const __m256d u = _mm256_div_pd(_mm256_sub_pd(_mm256_mul_pd(r.dx, _mm256_set1_pd(wl.ry)),
                                                _mm256_mul_pd(r.dy, _mm256_set1_pd(wl.rx))),
                                  den);
  keep = _mm256_and_pd(
      keep, _mm256_and_pd(_mm256_cmp_pd(u, zero, _CMP_NLT_US), _mm256_cmp_pd(u, one, _CMP_NGT_US)));
  const __m256d z = _mm256_add_pd(r.oz, _mm256_mul_pd(th, r.dz));
  keep =
      _mm256_and_pd(keep, _mm256_and_pd(_mm256_cmp_pd(z, _mm256_set1_pd(wl.top), _CMP_NLT_US),
                                        _mm256_cmp_pd(z, _mm256_set1_pd(wl.bottom), _CMP_NGT_US)));
  const int lanes = _mm256_movemask_pd(keep);
  if (!lanes) return;
  alignas(32) double tk[4];
  _mm256_store_pd(tk, th);
  for (int l = 0; l < 4; ++l) {
    if (!(lanes >> l & 1)) continue;
    r.best[l] = tk[l];
    r.hit[l].t = tk[l];
    r.hit[l].normal = wl.normal.dot(r.d[l]) > 0 ? Eigen::Vector3d(-wl.normal) : wl.normal;
    r.hit[l].object = wl.owner;
    r.found[l] = true;
  }
}
// All ones where the ray misses the bounding sphere (centre - o = oc, radius br).
__attribute__((target("avx2"))) inline __m256d sphereOut4(const Eigen::Vector3d& oc, double oc2,
                                                          double br, double br2, const Rays4& r) {
  const __m256d along = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(oc.x()), r.dx),
                                                    _mm256_mul_pd(_mm256_set1_pd(oc.y()), r.dy)),
                                      _mm256_mul_pd(_mm256_set1_pd(oc.z()), r.dz));
  const __m256d perp2 = _mm256_sub_pd(_mm256_set1_pd(oc2), _mm256_mul_pd(along, along));
  return _mm256_or_pd(
      _mm256_or_pd(_mm256_cmp_pd(perp2, _mm256_set1_pd(br2), _CMP_GT_OS),
                   _mm256_cmp_pd(along, _mm256_set1_pd(-br), _CMP_LT_OS)),
      _mm256_cmp_pd(_mm256_sub_pd(along, _mm256_set1_pd(br)), _mm256_load_pd(r.best), _CMP_GT_OS));
}

// castRay2 (CameraSimulator::render) for four rays at once (issue 18, fifth step: a ray per
// AVX2 double lane, only where the CPU has AVX2): the walls and bounding spheres in the lanes,
// the other candidates and the seabed with castRay2's scalar code lane by lane, in the same
// candidate order against each lane's own best range, so each ray gets castRay's hit bit for
// bit.
__attribute__((target("avx2"))) void castRay4(const RayScene& rs, const Eigen::Vector3d (&d)[4],
                                              const std::vector<Item>& cand, RayHit* hit,
                                              bool* found) {
  Rays4 r;
  r.d = d;
  r.hit = hit;
  r.found = found;
  for (int l = 0; l < 4; ++l) {
    r.best[l] = rs.max_range;
    found[l] = false;
  }
  const Eigen::Vector3d& o = rs.o;
  r.dx = _mm256_set_pd(d[3].x(), d[2].x(), d[1].x(), d[0].x());
  r.dy = _mm256_set_pd(d[3].y(), d[2].y(), d[1].y(), d[0].y());
  r.dz = _mm256_set_pd(d[3].z(), d[2].z(), d[1].z(), d[0].z());
  r.oz = _mm256_set1_pd(o.z());
  const std::vector<Wall>& walls = *rs.walls;
  size_t skip_to[4] = {0, 0, 0, 0};  // lane l ignores the candidates before skip_to[l]
  const size_t n = cand.size();
  for (size_t k = 0; k < n; ++k) {
    const Item& it = cand[k];
    bool on[4];
    for (int l = 0; l < 4; ++l) on[l] = k >= skip_to[l];
    const __m256d active = _mm256_castsi256_pd(
        _mm256_set_epi64x(on[3] ? -1 : 0, on[2] ? -1 : 0, on[1] ? -1 : 0, on[0] ? -1 : 0));
    switch (it.kind) {
      case Kind::kSplitWall: {
        const Wall& wl = walls[it.index];
        const __m256d keep = _mm256_andnot_pd(sphereOut4(wl.oc, wl.oc2, wl.br, wl.br2, r), active);
        if (_mm256_movemask_pd(keep)) wallTest4(wl, keep, r);
        break;
      }
      case Kind::kPrism: {
        const WholePrism& wp = (*rs.prisms)[it.index];
        const int out =
            _mm256_movemask_pd(_mm256_and_pd(sphereOut4(wp.oc, wp.oc2, wp.br, wp.br2, r), active));
        for (int l = 0; l < 4; ++l)
          if (out >> l & 1) skip_to[l] = k + 1 + static_cast<size_t>(it.parts);
        if (out == 15) k += it.parts;
        break;
      }
      case Kind::kPrismWall:
        wallTest4(walls[it.index], active, r);
        break;
      case Kind::kPrismCap:
      case Kind::kPrimitive:
      default: {  // castRay's scalar tests, lane by lane
        double t;
        Eigen::Vector3d nn;
        for (int l = 0; l < 4; ++l) {
          if (!on[l]) continue;
          const Eigen::Vector3d& dl = d[l];
          if (it.kind == Kind::kPrismCap) {
            const Cap& cp = (*rs.caps)[it.index];
            if (std::abs(dl.z()) <= kEps) continue;
            const double th = (cp.zc - o.z()) / dl.z();
            if (th <= kEps || th > r.best[l]) continue;
            const double x = o.x() + th * dl.x(), y = o.y() + th * dl.y();
            if (!detail::pointInPolygon(*cp.poly, x, y)) continue;
            r.best[l] = th;
            hit[l].t = th;
            hit[l].normal = Eigen::Vector3d(0, 0, dl.z() > 0 ? -1 : 1);
            hit[l].object = cp.owner;
            found[l] = true;
          } else if (rs.scene->intersectPrimitive(it.index, o, dl, r.best[l], &t, &nn)) {
            r.best[l] = t;
            hit[l].t = t;
            hit[l].normal = nn;
            hit[l].object = rs.scene->owner(it.index);
            found[l] = true;
          }
        }
        break;
      }
    }
  }
  for (int l = 0; l < 4; ++l) {  // the seabed, as castRay
    const Eigen::Vector3d& dl = d[l];
    double t;
    Eigen::Vector3d nn;
    if (rs.flat_seabed) {
      if (dl.z() > kEps) {
        const double th = (rs.seabed_depth - o.z()) / dl.z();
        if (th > kEps && th <= r.best[l]) {
          hit[l].t = th;
          hit[l].normal = Eigen::Vector3d(0, 0, -1);
          hit[l].object = RayHit::kSeabed;
          found[l] = true;
        }
      }
    } else if (rs.scene->intersectSeabed(o, dl, r.best[l], &t, &nn)) {
      hit[l].t = t;
      hit[l].normal = nn;
      hit[l].object = RayHit::kSeabed;
      found[l] = true;
    }
  }
}

// The CPU check, once per process; cameraForceSse2 overrides it (tests).
std::atomic<bool> g_force_sse2{false};
bool cpuHasAvx2() {
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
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
  if (!attenuation_per_m.allFinite() || (attenuation_per_m.array() < 0).any())
    bad("attenuation_per_m", "must be >= 0");
  if (!diffuse_attenuation_per_m.allFinite() || (diffuse_attenuation_per_m.array() < 0).any())
    bad("diffuse_attenuation_per_m", "must be >= 0");
  if (!surface_irradiance.allFinite() || (surface_irradiance.array() < 0).any())
    bad("surface_irradiance", "must be >= 0");
  if (!backscatter_coeff.allFinite() || (backscatter_coeff.array() < 0).any())
    bad("backscatter_coeff", "must be >= 0");
  if (!(lamp_power >= 0)) bad("lamp_power", "must be >= 0");
  if (!(lamp_cos_exponent >= 0)) bad("lamp_cos_exponent", "must be >= 0");
  if (!(lamp_separation_m >= 0)) bad("lamp_separation_m", "must be >= 0");
  if (!(lamp_backscatter >= 0)) bad("lamp_backscatter", "must be >= 0");
  if (!(exposure_target > 0 && exposure_target < 1)) bad("exposure_target", "must be in (0, 1)");
  if (!(exposure > 0)) bad("exposure", "must be > 0");
  if (!(noise_sigma >= 0 && noise_sigma < 1)) bad("noise_sigma", "must be in [0, 1)");
  if (threads < 1 || threads > 16)
    bad("threads", "must be in [1, 16], got " + std::to_string(threads));
}

bool cameraUsesAvx2() { return cpuHasAvx2() && !g_force_sse2.load(); }
void cameraForceSse2(bool force) { g_force_sse2.store(force); }

CameraSimulator::CameraSimulator(const CameraConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
  // exp(-c r) per channel at r = i / kAttenuationSteps, up to the farthest lamp-to-point
  // distance (max range plus the lamps' offset) and at most 1 km: linear interpolation
  // between nodes 1/64 m apart errs by at most (c / 64)^2 / 8, 5e-6 relative for c = 0.4 / m.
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

// Same image formation as renderCameraReference (the previous implementation), with exact
// shortcuts in its first two steps (issue 18; camera_bench measures both and the difference
// of their images):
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
// and, fourth step (renderCameraPrevious is the third step's renderer), bit for bit the third
// step's image (camera_bench and sonar_camera_test check it): the same operations on each
// value, arranged so that independent pixels' work overlaps (the cost per pixel was spread
// over dependency chains: the lobe's log / exp, the divisions of the wall tests):
//  - the tile culling's per-primitive quantities (bounding sphere and hull points seen from
//    the camera) once per frame, not per tile;
//  - the walls of split and whole prisms and their bounding spheres tested for two rays at
//    once (castRay2, a ray per SSE2 double lane), the other candidates ray by ray;
//  - the shading four surface points at once (shade4, a point per SSE2 float lane for the
//    lamps' terms and the downwelling exponential);
//  - the texture noise through a 16-cell lattice cache per layer (camera_detail::NoiseCells16).
// and, fifth step (renderCameraPrevious is the fourth step's renderer), bit for bit the fourth
// step's image:
//  - the shading's lamp and downwelling terms over a tile row's surface points at once,
//    structure of arrays (lampTermsSse2: four points per SSE2 register; lampTermsAvx2: eight
//    per AVX2 register where the CPU has AVX2, checked at run time, compiled without FMA so
//    that each operation rounds as in SSE2), the per-point table look-ups and sums as before;
//  - each tile row's ray directions four per AVX2 register where the CPU has AVX2 (rowDirsAvx2,
//    the same operations per lane as rowDirsSse2, the third step's two per SSE2 register);
//  - the rays of a tile row four by four where the CPU has AVX2 (castRay4: castRay2 with a ray
//    per AVX2 double lane for the walls and bounding spheres).
// The camera model itself (pinhole, two lamps, attenuation and backscatter, section 7.1.5)
// is renderCameraReference's.
cv::Mat CameraSimulator::render(const World& world, const VehiclePose& pose, double t,
                                std::uint64_t seed) const {
  if (!pose.position_ned.allFinite() || !std::isfinite(pose.roll) || !std::isfinite(pose.pitch) ||
      !std::isfinite(pose.yaw) || !std::isfinite(t))
    throw std::invalid_argument("CameraSimulator::render: non-finite pose or time");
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
  const __m128 e0 = _mm_set_ps(0.f, static_cast<float>(E0[2]), static_cast<float>(E0[1]),
                               static_cast<float>(E0[0]));
  const __m128 binf = _mm_set_ps(0.f, static_cast<float>(Binf[2]), static_cast<float>(Binf[1]),
                                 static_cast<float>(Binf[0]));
  // The shading four, then (fifth step) eight points at once: the lamp and downwelling terms
  // of a tile row's surface points in lampTermsSse2 / lampTermsAvx2 (a point per lane, the
  // points' dependency chains of the lobe's fastLog2 / fastExp side by side), then per point
  // the table look-ups and the per-channel sums in (R, G, B, 0), which stay the third step's
  // shade. The image is the same whichever kernel (CameraSim.Sse2FallbackSameImage).
  ShadeConsts sc{};
  for (int r = 0; r < 3; ++r) {
    sc.axis[r] = static_cast<float>(axis[r]);
    sc.lamp[0][r] = static_cast<float>(lamp_off[0][r]);
    sc.lamp[1][r] = static_cast<float>(lamp_off[1][r]);
    sc.neg_kd[r] = static_cast<float>(-kd[r]);
  }
  sc.lobe_k = static_cast<float>(cfg_.lamp_cos_exponent) * 0.69314718f;  // k ln 2
  sc.power = static_cast<float>(cfg_.lamp_power);
  const bool use_avx2 = cameraUsesAvx2();  // the runtime CPU check (or the tests' override)
  const LampTermsFn lampTerms = use_avx2 ? lampTermsAvx2 : lampTermsSse2;
  auto pixelDir = [&](double u, double v) {
    return (Rc * Eigen::Vector3d(1.0, (u - 0.5 * W) / f, (v - 0.5 * H) / f).normalized()).eval();
  };
  // Pixel-centre image-plane coordinates, the same expressions as pixelDir(x + 0.5, y + 0.5).
  std::vector<double> ax(W + 3, 0.0), by(H);  // + 3: rowDirs may read up to 3 past
  const RowDirsFn rowDirs = use_avx2 ? rowDirsAvx2 : rowDirsSse2;
  double Rm[9];  // Rc row-major, for rowDirs
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) Rm[3 * r + col] = Rc(r, col);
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
  // Scene::intersect over the candidates (same order, same updates of the best range), with the
  // walls and whole prisms inline.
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
  RayScene ray_scene;  // the frame for castRay4
  ray_scene.scene = &scene;
  ray_scene.o = o;
  ray_scene.max_range = cfg_.max_range_m;
  ray_scene.walls = &walls;
  ray_scene.caps = &caps;
  ray_scene.prisms = &prisms;
  ray_scene.flat_seabed = flat_seabed;
  ray_scene.seabed_depth = seabed_depth;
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
  std::vector<float>& img = radiance_;
  img.resize(static_cast<size_t>(W) * H * 3);  // every pixel is written below
  // Rows of tiles are dealt out to the threads (row k to thread k mod threads); every pixel
  // is computed the same way whichever thread renders it, so the image does not depend on
  // the thread count.
  const int rows_of_tiles = (H + kTile - 1) / kTile;
  const int nthreads = std::min(cfg_.threads, rows_of_tiles);
  auto renderRows = [&](int first) {
    std::vector<Item> cand;
    TextureCache16 tc;  // 16 noise cells per texture layer
    // A tile row's hits (read only where found), constructed once per thread rather than per
    // tile row.
    RayHit hits[kTile];
    bool found[kTile];
    ShadeInputs shade_in;  // a tile row's surface points
    ShadeTerms shade_terms;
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
          // The row's ray directions (rowDirs: the same bits as Rc * Vector3d(1, ax, by)
          // .normalized()).
          alignas(32) double dir[3][kDirStride];
          rowDirs(&ax[tx], by[y], Rm, tw, dir);
          // The row's rays four by four (castRay4) where the CPU has AVX2, then two by two
          // (castRay2), an odd last one alone (castRay).
          int x = tx;
          if (use_avx2)
            for (; x + 3 < tx + tw; x += 4) {
              Eigen::Vector3d d4[4];
              for (int l = 0; l < 4; ++l)
                d4[l] = Eigen::Vector3d(dir[0][x - tx + l], dir[1][x - tx + l], dir[2][x - tx + l]);
              castRay4(ray_scene, d4, cand, &hits[x - tx], &found[x - tx]);
            }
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
          // that hit nothing, then the surface points' shading (lampTerms on the row's points,
          // padded to a multiple of 8 with copies of the last point, whose extra results are
          // dropped; then per point).
          ShadeInputs& si = shade_in;
          __m128 albedo4[kRow];
          float ambient[kRow];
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
              const int i = hits_n;
              si.t[i] = static_cast<float>(hit.t);
              si.dx[i] = static_cast<float>(d.x());
              si.dy[i] = static_cast<float>(d.y());
              si.dz[i] = static_cast<float>(d.z());
              si.nx[i] = static_cast<float>(n.x());
              si.ny[i] = static_cast<float>(n.y());
              si.nz[i] = static_cast<float>(n.z());
              si.pz[i] = static_cast<float>(std::max(0.0, p.z()));
              ambient[i] = static_cast<float>(0.35 + 0.65 * std::max(0.0, -n.z()));
              albedo4[i] = _mm_set_ps(0.f, static_cast<float>(albedo[2]),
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
          if (hits_n == 0) continue;
          const int padded = (hits_n + 7) / 8 * 8;
          for (int i = hits_n; i < padded; ++i) {
            const int l = hits_n - 1;
            si.t[i] = si.t[l], si.dx[i] = si.dx[l], si.dy[i] = si.dy[l], si.dz[i] = si.dz[l];
            si.nx[i] = si.nx[l], si.ny[i] = si.ny[l], si.nz[i] = si.nz[l], si.pz[i] = si.pz[l];
          }
          ShadeTerms& st = shade_terms;
          lampTerms(sc, si, padded, &st);
          for (int i = 0; i < hits_n; ++i) {
            // E = E0 exp(-K_d z) ambient + the lit lamps' w exp(-c dl); L = albedo E tr +
            // B_inf (1 - tr) with tr = exp(-c t).
            __m128 E = _mm_mul_ps(
                _mm_mul_ps(e0, _mm_set_ps(0.f, st.down[2][i], st.down[1][i], st.down[0][i])),
                _mm_set1_ps(ambient[i]));
            for (int L = 0; L < 2; ++L)
              if (st.lit[L][i])
                E = _mm_add_ps(E, _mm_mul_ps(_mm_set1_ps(st.w[L][i]), attenuationAt(st.dl[L][i])));
            const __m128 tr = attenuationAt(si.t[i]);
            alignas(16) float rgb[4];
            _mm_store_ps(rgb, _mm_add_ps(_mm_mul_ps(_mm_mul_ps(albedo4[i], E), tr),
                                         _mm_mul_ps(binf, _mm_sub_ps(_mm_set1_ps(1.0f), tr))));
            float* px = &img[(static_cast<size_t>(y) * W + hit_x[i]) * 3];
            px[0] = rgb[2];  // BGR
            px[1] = rgb[1];
            px[2] = rgb[0];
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
