#include "hrov_sim/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "hrov_common/limits.h"

namespace hrov_sim {
namespace {

constexpr int kLeafSize = 4;

double pointTriangleDistanceSq(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Closest point on a triangle (Ericson, Real-Time Collision Detection, 5.1.5), written anew.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).squaredNorm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).squaredNorm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).squaredNorm();
}

double boxDistanceSq(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi) {
  const Eigen::Vector3d q = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return q.squaredNorm();
}

bool slab(const Eigen::Vector3d& o, const Eigen::Vector3d& inv, const Eigen::Vector3d& lo,
          const Eigen::Vector3d& hi, double tmin, double tmax, double* tenter) {
  for (int k = 0; k < 3; ++k) {
    double t0 = (lo[k] - o[k]) * inv[k], t1 = (hi[k] - o[k]) * inv[k];
    if (t0 > t1) std::swap(t0, t1);
    if (std::isnan(t0) || std::isnan(t1)) {  // ray parallel and on the slab plane
      if (o[k] < lo[k] || o[k] > hi[k]) return false;
      continue;
    }
    tmin = std::max(tmin, t0);
    tmax = std::min(tmax, t1);
    if (tmin > tmax) return false;
  }
  *tenter = tmin;
  return true;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

TriangleMesh::TriangleMesh(std::vector<Eigen::Vector3d> vertices,
                           std::vector<Eigen::Vector3i> triangles)
    : v_(std::move(vertices)), f_(std::move(triangles)) {
  if (f_.empty()) throw MeshError("mesh has no triangles");
  for (const auto& v : v_)
    if (!v.allFinite()) throw MeshError("mesh has a non-finite vertex");
  const int n = static_cast<int>(v_.size());
  for (const auto& f : f_)
    for (int k = 0; k < 3; ++k)
      if (f[k] < 0 || f[k] >= n)
        throw MeshError("mesh triangle index " + std::to_string(f[k]) + " out of range");
  order_.resize(f_.size());
  for (size_t i = 0; i < f_.size(); ++i) order_[i] = static_cast<int>(i);
  nodes_.reserve(2 * f_.size() / kLeafSize + 2);
  build(0, static_cast<int>(f_.size()));
}

int TriangleMesh::build(int first, int count) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Eigen::Vector3d clo = lo, chi = hi;  // centroid bounds
  for (int i = first; i < first + count; ++i) {
    const auto& f = f_[order_[i]];
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(v_[f[k]]);
      hi = hi.cwiseMax(v_[f[k]]);
      c += v_[f[k]] / 3.0;
    }
    clo = clo.cwiseMin(c);
    chi = chi.cwiseMax(c);
  }
  nodes_[id].lo = lo;
  nodes_[id].hi = hi;
  int axis;
  const double extent = (chi - clo).maxCoeff(&axis);
  if (count <= kLeafSize || extent <= 0) {
    nodes_[id].first = first;
    nodes_[id].count = count;
    return id;
  }
  // Median split along the widest centroid axis.
  const int mid = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                   [&](int a, int b) {
                     const auto &fa = f_[a], &fb = f_[b];
                     return v_[fa[0]][axis] + v_[fa[1]][axis] + v_[fa[2]][axis] <
                            v_[fb[0]][axis] + v_[fb[1]][axis] + v_[fb[2]][axis];
                   });
  const int l = build(first, mid - first);
  const int r = build(mid, first + count - mid);
  nodes_[id].left = l;
  nodes_[id].right = r;
  return id;
}

bool TriangleMesh::intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tmin,
                             double tmax, double* t, Eigen::Vector3d* normal) const {
  const Eigen::Vector3d inv(1.0 / d.x(), 1.0 / d.y(), 1.0 / d.z());
  int stack[64];
  int sp = 0;
  stack[sp++] = 0;
  double best = tmax;
  int best_tri = -1;
  while (sp > 0) {
    const Node& nd = nodes_[stack[--sp]];
    double te;
    if (!slab(o, inv, nd.lo, nd.hi, tmin, best, &te)) continue;
    if (nd.count > 0) {
      for (int i = nd.first; i < nd.first + nd.count; ++i) {
        // Moller-Trumbore ray-triangle test.
        const auto& f = f_[order_[i]];
        const Eigen::Vector3d e1 = v_[f[1]] - v_[f[0]], e2 = v_[f[2]] - v_[f[0]];
        const Eigen::Vector3d pv = d.cross(e2);
        const double det = e1.dot(pv);
        if (std::abs(det) < 1e-14) continue;
        const double id = 1.0 / det;
        const Eigen::Vector3d tv = o - v_[f[0]];
        const double u = tv.dot(pv) * id;
        if (u < 0 || u > 1) continue;
        const Eigen::Vector3d qv = tv.cross(e1);
        const double v = d.dot(qv) * id;
        if (v < 0 || u + v > 1) continue;
        const double tt = e2.dot(qv) * id;
        if (tt > tmin && tt < best) {
          best = tt;
          best_tri = order_[i];
        }
      }
    } else if (sp < 62) {
      stack[sp++] = nd.left;
      stack[sp++] = nd.right;
    }
  }
  if (best_tri < 0) return false;
  *t = best;
  if (normal) {
    const auto& f = f_[best_tri];
    Eigen::Vector3d n = (v_[f[1]] - v_[f[0]]).cross(v_[f[2]] - v_[f[0]]).normalized();
    if (n.dot(d) > 0) n = -n;
    *normal = n;
  }
  return true;
}

double TriangleMesh::distance(const Eigen::Vector3d& p) const {
  double best = std::numeric_limits<double>::infinity();
  int stack[64];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const Node& nd = nodes_[stack[--sp]];
    if (boxDistanceSq(p, nd.lo, nd.hi) >= best) continue;
    if (nd.count > 0) {
      for (int i = nd.first; i < nd.first + nd.count; ++i) {
        const auto& f = f_[order_[i]];
        best = std::min(best, pointTriangleDistanceSq(p, v_[f[0]], v_[f[1]], v_[f[2]]));
      }
    } else if (sp < 62) {
      stack[sp++] = nd.left;
      stack[sp++] = nd.right;
    }
  }
  return std::sqrt(best);
}

TriangleMesh TriangleMesh::parseObj(const std::string& text, const Eigen::Vector3d& scale,
                                    const std::string& what) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag) || tag[0] == '#') continue;
    const std::string at = what + " line " + std::to_string(lineno);
    if (tag == "v") {
      Eigen::Vector3d p;
      if (!(ls >> p.x() >> p.y() >> p.z())) throw MeshError(at + ": vertex needs 3 numbers");
      v.push_back(p.cwiseProduct(scale));
    } else if (tag == "f") {
      std::vector<int> idx;
      std::string tok;
      while (ls >> tok) {
        int i;
        try {
          size_t used;
          i = std::stoi(tok.substr(0, tok.find('/')), &used);
        } catch (const std::exception&) {
          throw MeshError(at + ": bad face index '" + tok + "'");
        }
        if (i < 0) i = static_cast<int>(v.size()) + i + 1;  // negative: relative to the end
        if (i < 1 || i > static_cast<int>(v.size()))
          throw MeshError(at + ": face index " + tok + " out of range");
        idx.push_back(i - 1);
      }
      if (idx.size() < 3) throw MeshError(at + ": face needs >= 3 vertices");
      for (size_t k = 1; k + 1 < idx.size(); ++k) f.emplace_back(idx[0], idx[k], idx[k + 1]);
    }
    // vt, vn, o, g, s, usemtl, mtllib: ignored.
  }
  if (f.empty()) throw MeshError(what + ": no faces");
  return TriangleMesh(std::move(v), std::move(f));
}

TriangleMesh TriangleMesh::parseStl(const std::string& bytes, const Eigen::Vector3d& scale,
                                    const std::string& what) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  // Binary STL: 80-byte header, uint32 count, 50 bytes per triangle. Prefer binary when the
  // size matches exactly (some binary files also start with "solid").
  bool binary = false;
  uint32_t n = 0;
  if (bytes.size() >= 84) {
    std::memcpy(&n, bytes.data() + 80, 4);
    binary = bytes.size() == 84 + 50ull * n;
  }
  if (binary) {
    for (uint32_t i = 0; i < n; ++i) {
      const char* rec = bytes.data() + 84 + 50ull * i;
      for (int k = 0; k < 3; ++k) {
        float xyz[3];
        std::memcpy(xyz, rec + 12 + 12 * k, 12);
        v.push_back(Eigen::Vector3d(xyz[0], xyz[1], xyz[2]).cwiseProduct(scale));
      }
      f.emplace_back(3 * i, 3 * i + 1, 3 * i + 2);
    }
  } else {
    if (bytes.compare(0, 5, "solid") != 0)
      throw MeshError(what + ": neither ASCII ('solid ...') nor binary STL");
    std::istringstream in(bytes);
    std::string tok;
    int in_facet = 0;
    while (in >> tok) {
      if (tok == "vertex") {
        Eigen::Vector3d p;
        if (!(in >> p.x() >> p.y() >> p.z())) throw MeshError(what + ": vertex needs 3 numbers");
        v.push_back(p.cwiseProduct(scale));
        ++in_facet;
      } else if (tok == "endfacet") {
        if (in_facet != 3) throw MeshError(what + ": facet without exactly 3 vertices");
        const int b = static_cast<int>(v.size()) - 3;
        f.emplace_back(b, b + 1, b + 2);
        in_facet = 0;
      }
    }
  }
  if (f.empty()) throw MeshError(what + ": no triangles");
  return TriangleMesh(std::move(v), std::move(f));
}

TriangleMesh TriangleMesh::load(const std::string& path, const Eigen::Vector3d& scale) {
  std::string bytes;
  const std::string e =
      hrov::limits::readFileBounded(path, hrov::limits::kMaxBulkFileBytes, &bytes);
  if (!e.empty()) throw MeshError("mesh file '" + path + "' " + e);
  const std::string ext = lower(path.size() >= 4 ? path.substr(path.size() - 4) : "");
  if (ext == ".obj") return parseObj(bytes, scale, path);
  if (ext == ".stl") return parseStl(bytes, scale, path);
  throw MeshError("mesh file '" + path + "': unknown extension (.obj or .stl)");
}

}  // namespace hrov_sim
