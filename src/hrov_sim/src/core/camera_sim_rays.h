// The geometry side of the camera renderers shared by CameraSimulator::render (camera_sim.cpp)
// and the frozen fourth-step renderer renderCameraPrevious (camera_sim_previous.cpp), which
// camera_bench times side by side and whose images are bit for bit the same: the per-frame
// primitives (walls, caps and whole prisms with their hulls seen from the camera, bounding
// spheres), a tile's candidate list (cone and frustum culling), the ray casts castRay (one
// ray) and castRay2 (two rays, a ray per SSE2 double lane), the attenuation table, and of the
// shading what both do alike (a hit's albedo, the water behind a miss, one lamp's terms for
// four points in SSE2). One
// definition for both, so the two renderers cannot drift apart where they are meant to agree.
// Inline so that the hot loops keep them inlined. Internal to hrov_sim_core (issue 18).
#pragma once
#include <emmintrin.h>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "camera_sim_detail.h"
#include "hrov_sim/camera_sim.h"
#include "hrov_sim/raycast.h"
#include "polygon_detail.h"

namespace hrov_sim {
namespace camera_detail {

constexpr int kTile = 16;
constexpr float kAttenuationSteps = 64.0f;  // attenuation table nodes per metre

// exp(-c r) per channel at r = i / kAttenuationSteps as (R, G, B, 0) per node, up to the
// farthest lamp-to-point distance (max range plus the lamps' offset) and at most 1 km: linear
// interpolation between nodes 1/64 m apart errs by at most (c / 64)^2 / 8, 5e-6 relative for
// c = 0.4 / m.
inline std::vector<float> attenuationTable(const CameraConfig& cfg) {
  std::vector<float> table;
  const double reach = std::min(cfg.max_range_m + cfg.lamp_separation_m + 1.0, 1000.0);
  const int nodes = static_cast<int>(std::ceil(reach * kAttenuationSteps)) + 2;
  table.resize(static_cast<size_t>(nodes) * 4);
  for (int i = 0; i < nodes; ++i)
    for (int k = 0; k < 4; ++k)
      table[static_cast<size_t>(i) * 4 + k] =
          k < 3 ? static_cast<float>(
                      std::exp(-cfg.attenuation_per_m[k] * (i / double(kAttenuationSteps))))
                : 0.0f;
  return table;
}

// exp(-c r) per channel as (R, G, B, 0): the table of attenuationTable, linearly interpolated,
// or fastExp4 beyond it.
struct AttenuationAt {
  AttenuationAt(const std::vector<float>& table, const Eigen::Vector3d& c)
      : atab(table.data()),
        atab_last(static_cast<float>(table.size() / 4 - 1)),
        neg_c(_mm_set_ps(0.f, static_cast<float>(-c.z()), static_cast<float>(-c.y()),
                         static_cast<float>(-c.x()))) {}
  __m128 operator()(float r) const {
    const float u = r * kAttenuationSteps;
    if (!(u >= 0.f && u < atab_last)) return fastExp4(_mm_mul_ps(neg_c, _mm_set1_ps(r)));
    const int i = static_cast<int>(u);
    const __m128 lo = _mm_loadu_ps(atab + 4 * i), hi = _mm_loadu_ps(atab + 4 * i + 4);
    return _mm_add_ps(lo, _mm_mul_ps(_mm_set1_ps(u - static_cast<float>(i)), _mm_sub_ps(hi, lo)));
  }
  const float* atab;
  float atab_last;
  __m128 neg_c;
};

// A hull point as seen from the camera: v = x - o and the frustum test's tolerance
// -1e-6 |v|, both independent of the tile, so computed once per frame (issue 18, fourth step).
struct HullPoint {
  Eigen::Vector3d v;
  double tol;
};

inline std::vector<HullPoint> hullFrom(const std::vector<Eigen::Vector3d>& hull,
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
inline bool outsideFrustum(const Eigen::Vector3d (&planes)[4], const std::vector<HullPoint>& hull) {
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

// The geometry of one frame as the renderers test it per ray: walls of split and whole prisms,
// caps of whole prisms, whole prisms with their parts, and a tile's candidate list.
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
// A primitive's bounding sphere as seen from o, for the tile cone test (tileCandidates).
struct Bound {
  int j;
  bool outside;  // o outside the sphere: the cone test applies
  Eigen::Vector3d v;
  double dist, sr, cr;
};

// The wall from polygon vertex a to vertex b of obstacle `owner` seen from o (rayWall's
// expressions).
inline Wall makeWall(const Eigen::Vector3d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     double top, double bottom, int owner) {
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
}

// What does not depend on the ray or the tile, once per frame (camera at o).
struct FrameGeometry {
  std::vector<std::vector<HullPoint>> hull_views;  // split prisms' parts seen from o (hullFrom)
  std::vector<char> has_hull;
  std::vector<Wall> walls;
  std::vector<int> wall_of;  // primitive -> its split wall, or -1
  std::vector<Cap> caps;
  std::vector<WholePrism> prisms;
  std::vector<int> prism_of;  // primitive -> its whole prism, or -1
  std::vector<Bound> bounds;  // spheres within max_range
};

inline void buildFrameGeometry(const Scene& scene, const Eigen::Vector3d& o, double max_range,
                               FrameGeometry* g) {
  const int M = scene.primitiveCount();
  // Convex hulls of the split prisms' walls and caps (Scene::primitiveHull), for the tile
  // frustum test.
  std::vector<std::vector<Eigen::Vector3d>> hulls(M);
  g->hull_views.assign(M, {});
  g->has_hull.assign(M, 0);
  for (int j = 0; j < M; ++j) {
    g->has_hull[j] = scene.primitiveHull(j, &hulls[j]);
    g->hull_views[j] = hullFrom(hulls[j], o);
  }
  // Walls of split prisms, tested inline per pixel (castRay) with what does not depend on the
  // ray computed once per frame: the same expressions as Scene::intersectPrimitive's
  // bounding-sphere rejection and wall test (raycast.cpp), so the same hits.
  std::vector<Wall>& walls = g->walls;
  walls.clear();
  g->wall_of.assign(M, -1);
  for (int j = 0; j < M; ++j) {
    if (!g->has_hull[j] || !scene.primitiveIsWall(j)) continue;
    const std::vector<Eigen::Vector3d>& hp = hulls[j];
    Wall wl = makeWall(o, Eigen::Vector2d(hp[0].x(), hp[0].y()),
                       Eigen::Vector2d(hp[2].x(), hp[2].y()), hp[0].z(), hp[1].z(), scene.owner(j));
    wl.oc = scene.boundCenter(j) - o;
    wl.oc2 = wl.oc.squaredNorm();
    wl.br = scene.boundRadius(j);
    wl.br2 = wl.br * wl.br;
    g->wall_of[j] = static_cast<int>(walls.size());
    walls.push_back(wl);
  }
  // Prisms that Scene keeps whole (few edges; one primitive each, tested by rayPrism: every
  // wall in polygon order, then the top and the bottom cap, against a running best range):
  // tested here part by part in that order after the prism's bounding-sphere rejection, so
  // the same hits, and each part culled per tile against the tile's frustum like the split
  // prisms' walls and caps (a camera next to the wreck's hull has it in every tile).
  g->caps.clear();
  g->prisms.clear();
  g->prism_of.assign(M, -1);
  for (int j = 0; j < M; ++j) {
    const Obstacle& ob = scene.obstacles()[scene.owner(j)];
    if (g->has_hull[j] || ob.type != Obstacle::Type::kPrism || ob.polygon_ne.size() < 3) continue;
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
      walls.push_back(makeWall(o, poly[k], poly[i], ob.top_depth, ob.bottom_depth, scene.owner(j)));
      wp.parts.push_back(std::move(part));
    }
    for (double zc : {ob.top_depth, ob.bottom_depth}) {
      std::vector<Eigen::Vector3d> hull;
      for (const Eigen::Vector2d& q : poly) hull.emplace_back(q.x(), q.y(), zc);
      Part part{true, static_cast<int>(g->caps.size()), hullFrom(hull, o)};
      g->caps.push_back(Cap{zc, &poly, scene.owner(j)});
      wp.parts.push_back(std::move(part));
    }
    g->prism_of[j] = static_cast<int>(g->prisms.size());
    g->prisms.push_back(std::move(wp));
  }
  // The primitives' bounding spheres as seen from o, for the tile cone test: what does not
  // depend on the tile, once per frame (issue 18, fourth step; the same expressions as
  // before, so the same candidates), spheres beyond the maximum range left out.
  g->bounds.clear();
  for (int j = 0; j < M; ++j) {
    Bound b{j, false, scene.boundCenter(j) - o, 0, 0, 0};
    b.dist = b.v.norm();
    const double r = scene.boundRadius(j);
    if (b.dist - r > max_range) continue;
    b.outside = b.dist > r;
    if (b.outside) {
      b.sr = r / b.dist;
      b.cr = std::sqrt(std::max(0.0, 1.0 - b.sr * b.sr));
    }
    g->bounds.push_back(b);
  }
}

// The pinhole camera (rotation Rc, image W x H, focal length f px): the unit ray through
// image point (u, v).
struct PinholeView {
  Eigen::Matrix3d Rc;
  int W, H;
  double f;
  Eigen::Vector3d pixelDir(double u, double v) const {
    return (Rc * Eigen::Vector3d(1.0, (u - 0.5 * W) / f, (v - 0.5 * H) / f).normalized()).eval();
  }
};

// The candidate list of the tile [tx, tx + tw) x [ty, ty + th): the primitives whose bounding
// sphere meets the tile's cone and whose hull (split prisms' walls and caps, whole prisms'
// parts) is not outside the tile's frustum, in Scene's primitive order.
inline void tileCandidates(const FrameGeometry& g, const PinholeView& view, int tx, int ty, int tw,
                           int th, std::vector<Item>* out) {
  const Eigen::Matrix3d& Rc = view.Rc;
  const int W = view.W, H = view.H;
  const double f = view.f;
  // Tile cone: centre ray and half angle; obstacles whose bounding sphere meets it.
  const Eigen::Vector3d dc = view.pixelDir(tx + 0.5 * tw, ty + 0.5 * th);
  double half = 0;
  for (int q = 0; q < 4; ++q) {
    const Eigen::Vector3d dq = view.pixelDir(tx + (q & 1) * tw, ty + (q >> 1) * th);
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
  std::vector<Item>& cand = *out;
  cand.clear();
  for (const Bound& b : g.bounds) {
    const int j = b.j;
    // Skip when angle(dc, v) > half + asin(r / dist), compared as cosines (the sum stays
    // below pi here: half < pi / 2 and asin < pi / 2); 1e-9 keeps borderline spheres.
    if (b.outside && dc.dot(b.v) / b.dist < ch * b.cr - sh * b.sr - 1e-9) continue;
    if (g.has_hull[j] && outsideFrustum(planes, g.hull_views[j])) continue;
    if (g.wall_of[j] >= 0) {
      cand.push_back(Item{Kind::kSplitWall, g.wall_of[j], 0});
    } else if (g.prism_of[j] >= 0) {
      const size_t head = cand.size();
      cand.push_back(Item{Kind::kPrism, g.prism_of[j], 0});
      for (const Part& part : g.prisms[g.prism_of[j]].parts) {
        if (outsideFrustum(planes, part.hull)) continue;
        cand.push_back(Item{part.cap ? Kind::kPrismCap : Kind::kPrismWall, part.index, 0});
      }
      cand[head].parts = static_cast<int>(cand.size() - head - 1);
      if (cand[head].parts == 0) cand.pop_back();  // no part can be hit in this tile
    } else {
      cand.push_back(Item{Kind::kPrimitive, j, 0});
    }
  }
}

// What the ray casts need of the frame.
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
// The frame's RayScene: camera at o, the walls, caps and whole prisms of g (which must outlive
// it), the world's seabed.
inline RayScene makeRayScene(const Scene& scene, const World& world, const Eigen::Vector3d& o,
                             double max_range, const FrameGeometry& g) {
  RayScene rs;
  rs.scene = &scene;
  rs.o = o;
  rs.max_range = max_range;
  rs.walls = &g.walls;
  rs.caps = &g.caps;
  rs.prisms = &g.prisms;
  rs.flat_seabed = world.seabed_grid.empty();
  rs.seabed_depth = world.seabed_depth;
  return rs;
}

// Scene::intersect over the candidates (same order, same updates of the best range), with the
// walls and whole prisms inline; true on a hit (then *hit is set).
inline bool castRay(const RayScene& rs, const Eigen::Vector3d& d, const std::vector<Item>& cand,
                    RayHit* hit) {
  const Scene& scene = *rs.scene;
  const Eigen::Vector3d& o = rs.o;
  double best = rs.max_range, t;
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
        const Wall& wl = (*rs.walls)[it.index];
        if (!sphereOut(wl.oc, wl.oc2, wl.br, wl.br2)) wallTest(wl);
        break;
      }
      case Kind::kPrism: {
        const WholePrism& wp = (*rs.prisms)[it.index];
        if (sphereOut(wp.oc, wp.oc2, wp.br, wp.br2)) k += it.parts;
        break;
      }
      case Kind::kPrismWall:
        wallTest((*rs.walls)[it.index]);
        break;
      case Kind::kPrismCap: {  // rayCap with the crossing test (pointInPolygon)
        const Cap& cp = (*rs.caps)[it.index];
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
  if (rs.flat_seabed) {  // Scene::intersectSeabed's flat case, inline
    if (d.z() > kEps) {
      const double th = (rs.seabed_depth - o.z()) / d.z();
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
}

// castRay's test of a cap or another primitive (not a wall) for one ray of castRay2's packet
// against its running best range *best; updates *best, *hit and *found.
inline void laneTest(const RayScene& rs, const Item& it, const Eigen::Vector3d& dl, double* best,
                     RayHit* hit, bool* found) {
  const Eigen::Vector3d& o = rs.o;
  if (it.kind == Kind::kPrismCap) {
    const Cap& cp = (*rs.caps)[it.index];
    if (std::abs(dl.z()) <= kEps) return;
    const double th = (cp.zc - o.z()) / dl.z();
    if (th <= kEps || th > *best) return;
    const double x = o.x() + th * dl.x(), y = o.y() + th * dl.y();
    if (!detail::pointInPolygon(*cp.poly, x, y)) return;
    *best = th;
    hit->t = th;
    hit->normal = Eigen::Vector3d(0, 0, dl.z() > 0 ? -1 : 1);
    hit->object = cp.owner;
    *found = true;
    return;
  }
  double t;
  Eigen::Vector3d nn;
  if (rs.scene->intersectPrimitive(it.index, o, dl, *best, &t, &nn)) {
    *best = t;
    hit->t = t;
    hit->normal = nn;
    hit->object = rs.scene->owner(it.index);
    *found = true;
  }
}

// The seabed for one ray of a packet, as castRay (after the candidates, best range best).
inline void seabedTest(const RayScene& rs, const Eigen::Vector3d& dl, double best, RayHit* hit,
                       bool* found) {
  const Eigen::Vector3d& o = rs.o;
  double t;
  Eigen::Vector3d nn;
  if (rs.flat_seabed) {
    if (dl.z() > kEps) {
      const double th = (rs.seabed_depth - o.z()) / dl.z();
      if (th > kEps && th <= best) {
        hit->t = th;
        hit->normal = Eigen::Vector3d(0, 0, -1);
        hit->object = RayHit::kSeabed;
        *found = true;
      }
    }
  } else if (rs.scene->intersectSeabed(o, dl, best, &t, &nn)) {
    hit->t = t;
    hit->normal = nn;
    hit->object = RayHit::kSeabed;
    *found = true;
  }
}

// Two rays of castRay2, a ray per SSE2 double lane, with their running best ranges.
struct Rays2 {
  const Eigen::Vector3d* d;  // the two unit directions
  __m128d dx, dy, dz, oz;
  alignas(16) double best[2];
  RayHit* hit;
  bool* found;
};
// Lanes where the ray meets the wall before its best range (rayWall's tests, each written
// as "keep unless castRay returns"; `keep` holds the lanes still testing); updates them.
inline void wallTest2(const Wall& wl, __m128d keep, Rays2& r) {
  const __m128d eps = _mm_set1_pd(kEps), zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0),
                sign = _mm_set1_pd(-0.0);
  const __m128d bestv = _mm_load_pd(r.best);
  const __m128d den =
      _mm_sub_pd(_mm_mul_pd(r.dx, _mm_set1_pd(-wl.ey)), _mm_mul_pd(r.dy, _mm_set1_pd(-wl.ex)));
  keep = _mm_and_pd(keep, _mm_cmpnlt_pd(_mm_andnot_pd(sign, den), eps));
  const __m128d th = _mm_div_pd(_mm_set1_pd(wl.num), den);
  keep = _mm_and_pd(keep, _mm_and_pd(_mm_cmpnle_pd(th, eps), _mm_cmpngt_pd(th, bestv)));
  if (!_mm_movemask_pd(keep)) return;
  const __m128d u = _mm_div_pd(
      _mm_sub_pd(_mm_mul_pd(r.dx, _mm_set1_pd(wl.ry)), _mm_mul_pd(r.dy, _mm_set1_pd(wl.rx))), den);
  keep = _mm_and_pd(keep, _mm_and_pd(_mm_cmpnlt_pd(u, zero), _mm_cmpngt_pd(u, one)));
  const __m128d z = _mm_add_pd(r.oz, _mm_mul_pd(th, r.dz));
  keep = _mm_and_pd(keep, _mm_and_pd(_mm_cmpnlt_pd(z, _mm_set1_pd(wl.top)),
                                     _mm_cmpngt_pd(z, _mm_set1_pd(wl.bottom))));
  const int lanes = _mm_movemask_pd(keep);
  if (!lanes) return;
  alignas(16) double tk[2];
  _mm_store_pd(tk, th);
  for (int l = 0; l < 2; ++l) {
    if (!(lanes >> l & 1)) continue;
    r.best[l] = tk[l];
    r.hit[l].t = tk[l];
    r.hit[l].normal = wl.normal.dot(r.d[l]) > 0 ? Eigen::Vector3d(-wl.normal) : wl.normal;
    r.hit[l].object = wl.owner;
    r.found[l] = true;
  }
}
// castRay's sphereOut for both lanes: all-ones where the ray misses the bounding sphere.
inline __m128d sphereOut2(const Eigen::Vector3d& oc, double oc2, double br, double br2,
                          const Rays2& r) {
  const __m128d along = _mm_add_pd(
      _mm_add_pd(_mm_mul_pd(_mm_set1_pd(oc.x()), r.dx), _mm_mul_pd(_mm_set1_pd(oc.y()), r.dy)),
      _mm_mul_pd(_mm_set1_pd(oc.z()), r.dz));
  const __m128d perp2 = _mm_sub_pd(_mm_set1_pd(oc2), _mm_mul_pd(along, along));
  return _mm_or_pd(
      _mm_or_pd(_mm_cmpgt_pd(perp2, _mm_set1_pd(br2)), _mm_cmplt_pd(along, _mm_set1_pd(-br))),
      _mm_cmpgt_pd(_mm_sub_pd(along, _mm_set1_pd(br)), _mm_load_pd(r.best)));
}

// castRay for two rays at once (issue 18, fourth step: a packet of two pixels of a tile row,
// one per lane of the SSE2 registers): the walls of split and whole prisms, the most frequent
// candidates, and their bounding-sphere rejection are tested for both rays together, each
// lane with castRay's IEEE double operations against its own running best range, in the
// same candidate order, so each ray gets castRay's hit bit for bit; the other candidates
// (boxes, spheres, meshes, caps, the seabed) run castRay's scalar code lane by lane. A lane
// whose ray misses a whole prism's bounding sphere skips that prism's parts (skip_to).
inline void castRay2(const RayScene& rs, const Eigen::Vector3d (&d)[2],
                     const std::vector<Item>& cand, RayHit* hit, bool* found) {
  const std::vector<Wall>& walls = *rs.walls;
  Rays2 r;
  r.d = d;
  r.hit = hit;
  r.found = found;
  r.best[0] = r.best[1] = rs.max_range;
  found[0] = found[1] = false;
  r.dx = _mm_set_pd(d[1].x(), d[0].x());
  r.dy = _mm_set_pd(d[1].y(), d[0].y());
  r.dz = _mm_set_pd(d[1].z(), d[0].z());
  r.oz = _mm_set1_pd(rs.o.z());
  size_t skip_to[2] = {0, 0};  // lane l ignores the candidates before skip_to[l]
  const size_t n = cand.size();
  for (size_t k = 0; k < n; ++k) {
    const Item& it = cand[k];
    const bool on[2] = {k >= skip_to[0], k >= skip_to[1]};
    const __m128d active = _mm_castsi128_pd(_mm_set_epi64x(on[1] ? -1 : 0, on[0] ? -1 : 0));
    switch (it.kind) {
      case Kind::kSplitWall: {
        const Wall& wl = walls[it.index];
        const __m128d keep = _mm_andnot_pd(sphereOut2(wl.oc, wl.oc2, wl.br, wl.br2, r), active);
        if (_mm_movemask_pd(keep)) wallTest2(wl, keep, r);
        break;
      }
      case Kind::kPrism: {
        const WholePrism& wp = (*rs.prisms)[it.index];
        const int out =
            _mm_movemask_pd(_mm_and_pd(sphereOut2(wp.oc, wp.oc2, wp.br, wp.br2, r), active));
        for (int l = 0; l < 2; ++l)
          if (out >> l & 1) skip_to[l] = k + 1 + static_cast<size_t>(it.parts);
        if (out == 3) k += it.parts;
        break;
      }
      case Kind::kPrismWall:
        wallTest2(walls[it.index], active, r);
        break;
      case Kind::kPrismCap:
      case Kind::kPrimitive:
      default:  // castRay's scalar tests, lane by lane
        for (int l = 0; l < 2; ++l)
          if (on[l]) laneTest(rs, it, d[l], &r.best[l], &hit[l], &found[l]);
        break;
    }
  }
  for (int l = 0; l < 2; ++l) seabedTest(rs, d[l], r.best[l], &hit[l], &found[l]);
}

// The rays k in [k0, n) of a tile row, directions (rx[k], ry[k], rz[k]), two by two
// (castRay2), an odd last one alone (castRay): hits[k], found[k].
inline void castRowPairs(const RayScene& rs, const double* rx, const double* ry, const double* rz,
                         int k0, int n, const std::vector<Item>& cand, RayHit* hits, bool* found) {
  int k = k0;
  for (; k + 1 < n; k += 2) {
    const Eigen::Vector3d d2[2] = {Eigen::Vector3d(rx[k], ry[k], rz[k]),
                                   Eigen::Vector3d(rx[k + 1], ry[k + 1], rz[k + 1])};
    castRay2(rs, d2, cand, &hits[k], &found[k]);
  }
  if (k < n) found[k] = castRay(rs, Eigen::Vector3d(rx[k], ry[k], rz[k]), cand, &hits[k]);
}

// The albedo of a hit at p: the seabed's texture, or the obstacle's colour (colors, per
// obstacle) with its two noise layers (seed: CameraConfig::texture_seed; tc: the lattice
// caches, used in pixel order).
inline Eigen::Array3d surfaceAlbedo(const RayHit& hit, const Eigen::Vector3d& p, std::uint64_t seed,
                                    const std::vector<Eigen::Array3d>& colors, TextureCache16* tc) {
  if (hit.object == RayHit::kSeabed) return seabedAlbedo(p, seed, tc);
  const double nz =
      valueNoise(1.7 * p.x() + 1.1 * p.z(), 1.7 * p.y() - 0.9 * p.z(), seed + 11, &tc->obj1);
  const double nf =
      valueNoise(7.0 * p.x() + 5.0 * p.z(), 7.0 * p.y() - 4.0 * p.z(), seed + 12, &tc->obj2);
  return colors[hit.object] * (0.6 + 0.5 * nz + 0.3 * nf);
}

// The radiance behind a ray d from o that hits nothing within max_range (attenuation c,
// surface irradiance E0, backscatter at infinity Binf).
inline Eigen::Array3d waterRadiance(const Eigen::Vector3d& d, const Eigen::Vector3d& o,
                                    double max_range, const Eigen::Vector3d& c,
                                    const Eigen::Array3d& E0, const Eigen::Array3d& Binf) {
  if (d.z() < -1e-6 && -o.z() / d.z() < max_range) {
    // Looking up at the sea surface (Snell's window): bright, attenuated.
    const Eigen::Array3d tr = expNeg4(c, -o.z() / d.z());
    return 0.8 * E0 * tr + Binf * (1 - tr);
  }
  return Binf * (1.0 + 1.2 * std::max(0.0, -d.z()));  // open water, brighter upwards
}

// One lamp's terms of the surface shading for four points, a point per SSE2 float lane (the
// fourth step's shade4, the fifth step's lampTermsSse2): with the lamp vector l = t d - lamp
// (from the camera, so that single precision keeps millimetres), dl = max(|l|, 0.05),
// cos_axis = axis . l / dl and cos_surf = -n . l / dl, the lamp lights the point where both
// are > 0 (lit: all ones), and there w = P cos_axis^k cos_surf / dl^2 (else 0), the lobe
// cos^k = exp(k ln cos) from fastExp4 / fastLog2x4.
struct LampPoints4 {  // the four points: range t, unit ray d, normal n
  __m128 t, dx, dy, dz, nx, ny, nz;
};
struct LampConsts4 {  // the camera's optical axis, lamp_cos_exponent ln 2, lamp_power
  __m128 axx, axy, axz, lobe_k, power;
};
struct LampTerm4 {
  __m128 w, dl, lit;
};
inline LampTerm4 lampTerm4(const LampPoints4& p, const LampConsts4& k, __m128 lamp_x, __m128 lamp_y,
                           __m128 lamp_z) {
  const __m128 zero = _mm_setzero_ps();
  const __m128 l0 = _mm_sub_ps(_mm_mul_ps(p.t, p.dx), lamp_x),
               l1 = _mm_sub_ps(_mm_mul_ps(p.t, p.dy), lamp_y),
               l2 = _mm_sub_ps(_mm_mul_ps(p.t, p.dz), lamp_z);
  const __m128 dl =
      _mm_max_ps(_mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(l0, l0), _mm_mul_ps(l1, l1)),
                                        _mm_mul_ps(l2, l2))),
                 _mm_set1_ps(0.05f));
  const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), dl);
  const __m128 h0 = _mm_mul_ps(l0, inv), h1 = _mm_mul_ps(l1, inv), h2 = _mm_mul_ps(l2, inv);
  const __m128 cos_axis =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(h0, k.axx), _mm_mul_ps(h1, k.axy)), _mm_mul_ps(h2, k.axz));
  const __m128 cos_surf = _mm_sub_ps(
      zero,
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(h0, p.nx), _mm_mul_ps(h1, p.ny)), _mm_mul_ps(h2, p.nz)));
  const __m128 lit = _mm_and_ps(_mm_cmpgt_ps(cos_axis, zero), _mm_cmpgt_ps(cos_surf, zero));
  const __m128 lobe =
      fastExp4(_mm_mul_ps(k.lobe_k, fastLog2x4(_mm_max_ps(cos_axis, _mm_set1_ps(1e-30f)))));
  const __m128 w = _mm_and_ps(
      lit, _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(k.power, lobe), cos_surf), _mm_mul_ps(inv, inv)));
  return LampTerm4{w, dl, lit};
}

}  // namespace camera_detail
}  // namespace hrov_sim
