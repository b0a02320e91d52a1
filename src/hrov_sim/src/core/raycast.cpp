#include "hrov_sim/raycast.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hrov_sim/mesh.h"
#include "polygon_detail.h"

namespace hrov_sim {
namespace {

constexpr double kEps = 1e-9;

inline Eigen::Vector3d toLocal(const Eigen::Vector3d& v, double c, double s) {
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z()};
}
inline Eigen::Vector3d toWorld(const Eigen::Vector3d& v, double c, double s) {
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

// Ray against an axis-aligned box centred at the origin with half extents h.
bool rayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h,
            double tmax, double* t, Eigen::Vector3d* n) {
  double tn = -std::numeric_limits<double>::infinity(),
         tf = std::numeric_limits<double>::infinity();
  int an = -1, af = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < kEps) {
      if (std::abs(o[k]) > h[k]) return false;
      continue;
    }
    double t0 = (-h[k] - o[k]) / d[k], t1 = (h[k] - o[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > tn) {
      tn = t0;
      an = k;
    }
    if (t1 < tf) {
      tf = t1;
      af = k;
    }
    if (tn > tf) return false;
  }
  double th;
  int ax;
  if (tn > kEps) {
    th = tn;
    ax = an;
  } else if (tf > kEps) {  // origin inside: the exit face
    th = tf;
    ax = af;
  } else {
    return false;
  }
  if (th > tmax || ax < 0) return false;
  *t = th;
  Eigen::Vector3d nn = Eigen::Vector3d::Zero();
  nn[ax] = d[ax] > 0 ? -1.0 : 1.0;
  *n = nn;
  return true;
}

bool raySphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double tmax, double* t,
               Eigen::Vector3d* n) {
  const double b = o.dot(d), c = o.squaredNorm() - r * r;
  const double disc = b * b - c;
  if (disc < 0) return false;
  const double sq = std::sqrt(disc);
  double th = -b - sq;
  if (th <= kEps) th = -b + sq;
  if (th <= kEps || th > tmax) return false;
  *t = th;
  Eigen::Vector3d nn = (o + th * d) / r;
  if (nn.dot(d) > 0) nn = -nn;
  *n = nn;
  return true;
}

bool rayCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double hh,
                 double tmax, double* t, Eigen::Vector3d* n) {
  double best = tmax;
  bool hit = false;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > kEps) {
    const double b = o.x() * d.x() + o.y() * d.y(), c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      for (double th : {(-b - sq) / a, (-b + sq) / a}) {
        if (th <= kEps || th > best) continue;
        const double z = o.z() + th * d.z();
        if (std::abs(z) > hh) continue;
        best = th;
        hit = true;
        *n = Eigen::Vector3d(o.x() + th * d.x(), o.y() + th * d.y(), 0) / r;
        break;
      }
    }
  }
  if (std::abs(d.z()) > kEps) {
    for (double zc : {-hh, hh}) {
      const double th = (zc - o.z()) / d.z();
      if (th <= kEps || th > best) continue;
      const double x = o.x() + th * d.x(), y = o.y() + th * d.y();
      if (x * x + y * y > r * r) continue;
      best = th;
      hit = true;
      *n = Eigen::Vector3d(0, 0, zc > 0 ? 1 : -1);
    }
  }
  if (!hit) return false;
  if (n->dot(d) > 0) *n = -*n;
  *t = best;
  return true;
}

bool rayWall(const Obstacle& ob, size_t j, size_t i, const Eigen::Vector3d& o,
             const Eigen::Vector3d& d, double best, double* t, Eigen::Vector3d* n) {
  const Eigen::Vector2d a = ob.polygon_ne[j], e = ob.polygon_ne[i] - ob.polygon_ne[j];
  // o2 + t d2 = a + u e  ->  solve 2x2.
  const double den = d.x() * (-e.y()) - d.y() * (-e.x());
  if (std::abs(den) < kEps) return false;
  const double rx = a.x() - o.x(), ry = a.y() - o.y();
  const double th = (rx * (-e.y()) - ry * (-e.x())) / den;
  if (th <= kEps || th > best) return false;
  const double u = (d.x() * ry - d.y() * rx) / den;
  if (u < 0 || u > 1) return false;
  const double z = o.z() + th * d.z();
  if (z < ob.top_depth || z > ob.bottom_depth) return false;
  *t = th;
  *n = Eigen::Vector3d(e.y(), -e.x(), 0).normalized();
  if (n->dot(d) > 0) *n = -*n;
  return true;
}

// inside: optional classification of the hit point (accelerateCaps): 0 outside, 1 inside,
// 2 (or no classifier) run the crossing test.
template <typename Classify>
bool rayCapWith(const Obstacle& ob, double zc, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                double best, double* t, Eigen::Vector3d* n, Classify inside) {
  if (std::abs(d.z()) <= kEps) return false;
  const double th = (zc - o.z()) / d.z();
  if (th <= kEps || th > best) return false;
  const double x = o.x() + th * d.x(), y = o.y() + th * d.y();
  const int cls = inside(x, y);
  if (cls == 0 || (cls == 2 && !detail::pointInPolygon(ob.polygon_ne, x, y))) return false;
  *t = th;
  *n = Eigen::Vector3d(0, 0, d.z() > 0 ? -1 : 1);
  return true;
}

bool rayCap(const Obstacle& ob, double zc, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
            double best, double* t, Eigen::Vector3d* n) {
  return rayCapWith(ob, zc, o, d, best, t, n, [](double, double) { return 2; });
}

bool rayPrism(const Obstacle& ob, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tmax,
              double* t, Eigen::Vector3d* n) {
  double best = tmax, th;
  Eigen::Vector3d nn;
  bool hit = false;
  const size_t m = ob.polygon_ne.size();
  for (size_t i = 0, j = m - 1; i < m; j = i++)
    if (rayWall(ob, j, i, o, d, best, &th, &nn)) {
      best = th;
      *n = nn;
      hit = true;
    }
  for (double zc : {ob.top_depth, ob.bottom_depth})
    if (rayCap(ob, zc, o, d, best, &th, &nn)) {
      best = th;
      *n = nn;
      hit = true;
    }
  if (hit) *t = best;
  return hit;
}

}  // namespace

Scene::Scene(const World& world, double t) : world_(world), obs_(world.obstaclesAt(t)) {
  // cos and sin of each obstacle's yaw once per scene, not per ray (issue 18: the camera
  // casts a ray per pixel; the same values as computing them per ray).
  yaw_cs_.reserve(obs_.size());
  for (const Obstacle& o : obs_) yaw_cs_.emplace_back(std::cos(o.yaw), std::sin(o.yaw));
  constexpr size_t kSplitEdges = 8;
  for (int k = 0; k < static_cast<int>(obs_.size()); ++k) {
    const Obstacle& o = obs_[k];
    if (o.type == Obstacle::Type::kPrism && o.polygon_ne.size() > kSplitEdges) {
      const double hh = 0.5 * (o.bottom_depth - o.top_depth),
                   zm = 0.5 * (o.bottom_depth + o.top_depth);
      const size_t m = o.polygon_ne.size();
      for (size_t i = 0, j = m - 1; i < m; j = i++) {
        Primitive p;
        p.kind = Primitive::Kind::kWall;
        p.owner = k;
        p.edge = static_cast<int>(i);
        const Eigen::Vector2d c = 0.5 * (o.polygon_ne[i] + o.polygon_ne[j]);
        p.bc = {c.x(), c.y(), zm};
        p.br = std::hypot(0.5 * (o.polygon_ne[i] - o.polygon_ne[j]).norm(), hh) + 1e-6;
        prims_.push_back(p);
      }
      double r2 = 0;
      for (const auto& q : o.polygon_ne)
        r2 = std::max(r2, (q - o.center_ned.head<2>()).squaredNorm());
      for (double zc : {o.top_depth, o.bottom_depth}) {
        Primitive p;
        p.kind = Primitive::Kind::kCap;
        p.owner = k;
        p.depth = zc;
        p.bc = {o.center_ned.x(), o.center_ned.y(), zc};
        p.br = std::sqrt(r2) + 1e-6;
        prims_.push_back(p);
      }
    } else {
      Primitive p;
      p.owner = k;
      p.bc = o.boundingCenter();
      p.br = o.boundingRadius();
      prims_.push_back(p);
    }
  }
}

void Scene::accelerateCaps(int cells) {
  if (cells < 4 || cells > 4096)
    throw std::invalid_argument("Scene::accelerateCaps: cells must be in [4, 4096], got " +
                                std::to_string(cells));
  cap_grids_.assign(obs_.size(), CapGrid());
  for (const Primitive& p : prims_) {
    if (p.kind != Primitive::Kind::kCap || !cap_grids_[p.owner].state.empty()) continue;
    const std::vector<Eigen::Vector2d>& poly = obs_[p.owner].polygon_ne;
    Eigen::Vector2d lo = poly[0], hi = poly[0];
    for (const auto& q : poly) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    // Pad the box by two cells: every point outside it is outside the polygon (no edge
    // straddles its line, or the crossings pair up), so the crossing test says 0 there.
    const double size = std::max(hi.x() - lo.x(), hi.y() - lo.y()), cell = size / cells;
    if (!(cell > 0)) continue;
    CapGrid& g = cap_grids_[p.owner];
    g.x0 = lo.x() - 2 * cell;
    g.y0 = lo.y() - 2 * cell;
    g.inv_cell = 1.0 / cell;
    g.nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / cell)) + 4;
    g.ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / cell)) + 4;
    g.state.assign(static_cast<size_t>(g.nx) * g.ny, 0);
    // Cells whose box, grown by a margin far above rounding, meets an edge's box: near an edge.
    const double margin = 1e-3 * cell;
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
      const Eigen::Vector2d a = poly[j].cwiseMin(poly[i]), b = poly[j].cwiseMax(poly[i]);
      const int i0 =
          std::max(0, static_cast<int>(std::floor((a.x() - margin - g.x0) * g.inv_cell)));
      const int i1 =
          std::min(g.nx - 1, static_cast<int>(std::floor((b.x() + margin - g.x0) * g.inv_cell)));
      const int j0 =
          std::max(0, static_cast<int>(std::floor((a.y() - margin - g.y0) * g.inv_cell)));
      const int j1 =
          std::min(g.ny - 1, static_cast<int>(std::floor((b.y() + margin - g.y0) * g.inv_cell)));
      for (int cy = j0; cy <= j1; ++cy)
        for (int cx = i0; cx <= i1; ++cx) g.state[static_cast<size_t>(cy) * g.nx + cx] = 2;
    }
    // Cells no edge comes near: inside-ness is constant over the cell, read at its centre.
    for (int cy = 0; cy < g.ny; ++cy)
      for (int cx = 0; cx < g.nx; ++cx) {
        std::uint8_t& st = g.state[static_cast<size_t>(cy) * g.nx + cx];
        if (st != 2)
          st = detail::pointInPolygon(poly, g.x0 + (cx + 0.5) * cell, g.y0 + (cy + 0.5) * cell) ? 1
                                                                                                : 0;
      }
  }
}

bool Scene::primitiveHull(int primitive, std::vector<Eigen::Vector3d>* points) const {
  points->clear();
  const Primitive& pr = prims_[primitive];
  const Obstacle& ob = obs_[pr.owner];
  if (pr.kind == Primitive::Kind::kWall) {
    const size_t m = ob.polygon_ne.size(), i = static_cast<size_t>(pr.edge), j = (i + m - 1) % m;
    for (size_t k : {j, i})
      for (double z : {ob.top_depth, ob.bottom_depth})
        points->emplace_back(ob.polygon_ne[k].x(), ob.polygon_ne[k].y(), z);
    return true;
  }
  if (pr.kind == Primitive::Kind::kCap) {
    for (const Eigen::Vector2d& q : ob.polygon_ne) points->emplace_back(q.x(), q.y(), pr.depth);
    return true;
  }
  return false;
}

double Scene::reflectivity(int object) const {
  return object == RayHit::kSeabed ? world_.seabed_reflectivity : obs_[object].reflectivity;
}

Eigen::Vector3d Scene::color(int object) const {
  return object == RayHit::kSeabed ? Eigen::Vector3d(0.62, 0.56, 0.42) : obs_[object].color;
}

bool Scene::intersectPrimitive(int i, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                               double tmax, double* t, Eigen::Vector3d* n) const {
  // Bounding-sphere rejection first.
  const Primitive& pr = prims_[i];
  const Eigen::Vector3d oc = pr.bc - o;
  const double along = oc.dot(d);
  const double r = pr.br;
  const double perp2 = oc.squaredNorm() - along * along;
  if (perp2 > r * r || along < -r || along - r > tmax) return false;
  const Obstacle& ob = obs_[pr.owner];
  if (pr.kind == Primitive::Kind::kWall) {
    const size_t m = ob.polygon_ne.size();
    return rayWall(ob, (pr.edge + m - 1) % m, pr.edge, o, d, tmax, t, n);
  }
  if (pr.kind == Primitive::Kind::kCap) {
    if (cap_grids_.empty() || cap_grids_[pr.owner].state.empty())
      return rayCap(ob, pr.depth, o, d, tmax, t, n);
    const CapGrid& g = cap_grids_[pr.owner];
    return rayCapWith(ob, pr.depth, o, d, tmax, t, n, [&g](double x, double y) {
      const double fx = (x - g.x0) * g.inv_cell, fy = (y - g.y0) * g.inv_cell;
      if (!(fx >= 0 && fy >= 0 && fx < g.nx && fy < g.ny)) return 0;  // outside the padded box
      return static_cast<int>(g.state[static_cast<size_t>(fy) * g.nx + static_cast<size_t>(fx)]);
    });
  }
  const Eigen::Vector3d lo = o - ob.center_ned;
  switch (ob.type) {
    case Obstacle::Type::kSphere:
      return raySphere(lo, d, ob.radius, tmax, t, n);
    case Obstacle::Type::kCylinder:
      return rayCylinder(lo, d, ob.radius, 0.5 * ob.height, tmax, t, n);
    case Obstacle::Type::kPrism:
      return rayPrism(ob, o, d, tmax, t, n);
    case Obstacle::Type::kMesh: {
      if (!ob.mesh) return false;
      const double c = yaw_cs_[pr.owner].x(), s = yaw_cs_[pr.owner].y();
      Eigen::Vector3d nl;
      if (!ob.mesh->intersect(toLocal(lo, c, s), toLocal(d, c, s), kEps, tmax, t, &nl))
        return false;
      *n = toWorld(nl, c, s);
      return true;
    }
    case Obstacle::Type::kBox:
    default: {
      const double c = yaw_cs_[pr.owner].x(), s = yaw_cs_[pr.owner].y();
      Eigen::Vector3d nl;
      if (!rayBox(toLocal(lo, c, s), toLocal(d, c, s), 0.5 * ob.size, tmax, t, &nl)) return false;
      *n = toWorld(nl, c, s);
      return true;
    }
  }
}

bool Scene::intersectSeabed(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tmax,
                            double* t, Eigen::Vector3d* n) const {
  const SeabedGrid& g = world_.seabed_grid;
  if (g.empty()) {
    if (d.z() <= kEps) return false;
    const double th = (world_.seabed_depth - o.z()) / d.z();
    if (th <= kEps || th > tmax) return false;
    *t = th;
    *n = Eigen::Vector3d(0, 0, -1);
    return true;
  }
  // Height grid: march through the depth band [min, max] of the grid, then bisect.
  double t0 = 0, t1 = tmax;
  if (std::abs(d.z()) > kEps) {
    double a = (g.min_depth - o.z()) / d.z(), b = (g.max_depth - o.z()) / d.z();
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  } else if (o.z() < g.min_depth) {
    return false;
  }
  if (t0 > t1) return false;
  auto f = [&](double s) {
    const Eigen::Vector3d p = o + s * d;
    return p.z() - g.depthAt(p.x(), p.y());
  };
  const double step = std::min(0.5 * g.cell_m, 0.5);
  double sa = t0, fa = f(sa);
  if (fa >= 0 && sa <= kEps) return false;  // starting below the seabed
  for (double sb = t0 + step;; sb += step) {
    sb = std::min(sb, t1);
    const double fb = f(sb);
    if (fa < 0 && fb >= 0) {
      double lo = sa, hi = sb;
      for (int k = 0; k < 12; ++k) {
        const double mid = 0.5 * (lo + hi);
        (f(mid) >= 0 ? hi : lo) = mid;
      }
      *t = hi;
      const Eigen::Vector3d p = o + hi * d;
      const double h = 0.25 * g.cell_m;
      const double dn = (g.depthAt(p.x() + h, p.y()) - g.depthAt(p.x() - h, p.y())) / (2 * h);
      const double de = (g.depthAt(p.x(), p.y() + h) - g.depthAt(p.x(), p.y() - h)) / (2 * h);
      *n = Eigen::Vector3d(dn, de, -1).normalized();
      return true;
    }
    if (sb >= t1) return false;
    sa = sb;
    fa = fb;
  }
}

bool Scene::intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tmax, RayHit* hit,
                      const std::vector<int>* candidates) const {
  double best = tmax, t;
  Eigen::Vector3d n;
  bool found = false;
  auto test = [&](int i) {
    if (intersectPrimitive(i, o, d, best, &t, &n)) {
      best = t;
      hit->t = t;
      hit->normal = n;
      hit->object = prims_[i].owner;
      found = true;
    }
  };
  if (candidates) {
    for (int i : *candidates) test(i);
  } else {
    for (int i = 0; i < static_cast<int>(prims_.size()); ++i) test(i);
  }
  if (intersectSeabed(o, d, best, &t, &n)) {
    hit->t = t;
    hit->normal = n;
    hit->object = RayHit::kSeabed;
    found = true;
  }
  return found;
}

}  // namespace hrov_sim
