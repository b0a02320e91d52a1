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
#include "camera_sim_rays.h"
#include "hrov_common/angles.h"
#include "hrov_common/frames.h"
#include "hrov_sim/raycast.h"
#include "hrov_sim/sonar_util.h"
#include "polygon_detail.h"

namespace hrov_sim {
using camera_detail::expNeg4;
using camera_detail::seabedAlbedo;
using camera_detail::TextureCache16;

using camera_detail::Cap;
using camera_detail::Item;
using camera_detail::kAttenuationSteps;
using camera_detail::kEps;
using camera_detail::Kind;
using camera_detail::kTile;
using camera_detail::RayScene;
using camera_detail::Wall;
using camera_detail::WholePrism;

namespace {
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
  const camera_detail::LampConsts4 kc{_mm_set1_ps(k.axis[0]), _mm_set1_ps(k.axis[1]),
                                      _mm_set1_ps(k.axis[2]), _mm_set1_ps(k.lobe_k),
                                      _mm_set1_ps(k.power)};
  for (int i = 0; i < n; i += 4) {
    const camera_detail::LampPoints4 p{_mm_load_ps(in.t + i),  _mm_load_ps(in.dx + i),
                                       _mm_load_ps(in.dy + i), _mm_load_ps(in.dz + i),
                                       _mm_load_ps(in.nx + i), _mm_load_ps(in.ny + i),
                                       _mm_load_ps(in.nz + i)};
    const __m128 pz = _mm_load_ps(in.pz + i);
    for (int L = 0; L < 2; ++L) {
      const camera_detail::LampTerm4 lt = camera_detail::lampTerm4(
          p, kc, _mm_set1_ps(k.lamp[L][0]), _mm_set1_ps(k.lamp[L][1]), _mm_set1_ps(k.lamp[L][2]));
      _mm_store_ps(out->w[L] + i, lt.w);
      _mm_store_ps(out->dl[L] + i, lt.dl);
      _mm_store_si128(reinterpret_cast<__m128i*>(out->lit[L] + i), _mm_castps_si128(lt.lit));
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
        // Written out here rather than through camera_detail::laneTest / seabedTest (castRay2's):
        // with those castRay4 ran 4.8 % more instructions (callgrind, camera_bench --repeat 1).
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
  // exp(-c r) per channel at r = i / kAttenuationSteps (camera_detail::attenuationTable).
  attenuation_table_ = camera_detail::attenuationTable(cfg_);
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
  const camera_detail::PinholeView view{Rc, W, H, f};
  // Pixel-centre image-plane coordinates, the same expressions as view.pixelDir(x + 0.5,
  // y + 0.5).
  std::vector<double> ax(W + 3, 0.0), by(H);  // + 3: rowDirs may read up to 3 past
  const RowDirsFn rowDirs = use_avx2 ? rowDirsAvx2 : rowDirsSse2;
  double Rm[9];  // Rc row-major, for rowDirs
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) Rm[3 * r + col] = Rc(r, col);
  for (int x = 0; x < W; ++x) ax[x] = (x + 0.5 - 0.5 * W) / f;
  for (int y = 0; y < H; ++y) by[y] = (y + 0.5 - 0.5 * H) / f;
  // The frame's walls, caps, whole prisms, hulls seen from o and bounding spheres.
  camera_detail::FrameGeometry geo;
  camera_detail::buildFrameGeometry(scene, o, cfg_.max_range_m, &geo);
  // Obstacle colours (Scene::color), once per frame.
  std::vector<Eigen::Array3d> colors(scene.obstacles().size());
  for (size_t k = 0; k < colors.size(); ++k) colors[k] = scene.color(static_cast<int>(k)).array();
  // The frame for castRay, castRay2 and castRay4.
  const camera_detail::RayScene ray_scene =
      camera_detail::makeRayScene(scene, world, o, cfg_.max_range_m, geo);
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
        const int tw = std::min(kTile, W - tx), th = std::min(kTile, H - ty);
        camera_detail::tileCandidates(geo, view, tx, ty, tw, th, &cand);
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
          camera_detail::castRowPairs(ray_scene, dir[0], dir[1], dir[2], x - tx, tw, cand, hits,
                                      found);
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
            if (found[x - tx]) {
              const Eigen::Vector3d p = o + hit.t * d;
              const Eigen::Array3d albedo =
                  camera_detail::surfaceAlbedo(hit, p, cfg_.texture_seed, colors, &tc);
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
            }
            const Eigen::Array3d L =
                camera_detail::waterRadiance(d, o, cfg_.max_range_m, c, E0, Binf);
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
