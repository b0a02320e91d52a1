#include "hrov_sim/world.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "hrov_common/angles.h"
#include "hrov_common/limits.h"
#include "hrov_sim/mesh.h"

namespace hrov_sim {
namespace {
namespace L = hrov::limits;

std::string where(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : "";
}

void onlyKeys(const YAML::Node& n, const std::set<std::string>& allowed, const std::string& ctx) {
  if (!n.IsMap()) throw WorldError(ctx + ": expected a mapping" + where(n));
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (!allowed.count(k)) throw WorldError(ctx + ": unknown key '" + k + "'" + where(kv.first));
  }
}

double toNum(const YAML::Node& n, const std::string& what) {
  double v;
  if (!n.IsScalar()) throw WorldError(what + ": not a number" + where(n));
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw WorldError(what + ": not a number" + where(n));
  }
  if (!std::isfinite(v)) throw WorldError(what + ": not finite" + where(n));
  return v;
}

// Physical bounds of world numbers (hrov_common/limits.h). A world may hold things deeper
// than the vehicle's depth rating (the seabed, a wreck), within kWorldMaxDepthM.
struct Bound {
  double lo, hi;
  const char* unit;
  bool lo_open;
};
const Bound kHorizontal{-L::kAreaHalfWidthM, L::kAreaHalfWidthM, "m (operating area)", false};
const Bound kWorldDepth{L::kWorldMinDepthM, L::kWorldMaxDepthM, "m (world depths)", false};
const Bound kSize{0.0, L::kMaxObjectSizeM, "m", true};
const Bound kYawDeg{-360.0, 360.0, "deg", false};

// Throws "WHAT = V is outside [LO, HI] UNIT (line N)" unless lo <= v <= hi.
double bounded(double v, const Bound& b, const std::string& what, const YAML::Node& n) {
  const std::string e = L::rangeError(what, v, b.lo, b.hi, b.unit, b.lo_open);
  if (!e.empty()) throw WorldError(e + where(n));
  return v;
}

// yaml-cpp keeps both entries of a repeated key (and lookups see the first); refuse them.
void noDuplicateKeys(const YAML::Node& n, const std::string& ctx) {
  if (n.IsMap()) {
    std::map<std::string, int> seen;
    for (const auto& kv : n) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
      const auto it = seen.find(k);
      if (it != seen.end())
        throw WorldError(ctx + ": duplicate key '" + k + "'" + where(kv.first) +
                         ", first at line " + std::to_string(it->second));
      seen[k] = kv.first.Mark().line + 1;
      noDuplicateKeys(kv.second, ctx == "world" ? k : ctx + "." + k);
    }
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i)
      noDuplicateKeys(n[i], ctx + "[" + std::to_string(i) + "]");
  }
}

// A position [N, E, D] (or its horizontal part): north and east in the operating area, the
// depth within the world's depths.
Eigen::Vector3d boundedPosition(const Eigen::Vector3d& p, const std::string& what,
                                const YAML::Node& n) {
  bounded(p.x(), kHorizontal, what + "[0] (north)", n);
  bounded(p.y(), kHorizontal, what + "[1] (east)", n);
  bounded(p.z(), kWorldDepth, what + "[2] (depth)", n);
  return p;
}

double num(const YAML::Node& parent, const std::string& key, const std::string& ctx,
           bool required = true, double def = 0.0) {
  const YAML::Node n = parent[key];
  if (!n) {
    if (required) throw WorldError(ctx + ": missing key '" + key + "'" + where(parent));
    return def;
  }
  return toNum(n, ctx + "." + key);
}

double num(const YAML::Node& parent, const std::string& key, const std::string& ctx, const Bound& b,
           bool required = true, double def = 0.0) {
  return bounded(num(parent, key, ctx, required, def), b, ctx + "." + key,
                 parent[key] ? parent[key] : parent);
}

template <int N>
Eigen::Matrix<double, N, 1> vecN(const YAML::Node& n, const std::string& what) {
  if (!n.IsSequence() || n.size() != N)
    throw WorldError(what + ": expected a list of " + std::to_string(N) + " numbers" + where(n));
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = toNum(n[i], what + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::Vector3d vec3(const YAML::Node& parent, const std::string& key, const std::string& ctx) {
  const YAML::Node n = parent[key];
  if (!n) throw WorldError(ctx + ": missing key '" + key + "'" + where(parent));
  return vecN<3>(n, ctx + "." + key);
}

std::string str(const YAML::Node& parent, const std::string& key, const std::string& ctx) {
  const YAML::Node n = parent[key];
  if (!n || !n.IsScalar())
    throw WorldError(ctx + ": missing or non-scalar key '" + key + "'" + where(parent));
  return n.as<std::string>();
}

double unitInterval(const YAML::Node& parent, const std::string& key, const std::string& ctx,
                    double def) {
  const double v = num(parent, key, ctx, false, def);
  if (v < 0 || v > 1)
    throw WorldError(ctx + "." + key + ": must be in [0, 1]" + where(parent[key]));
  return v;
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

bool segmentsCross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                   const Eigen::Vector2d& d) {
  const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
  const double d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
         d4 != 0;
}

void finishPrism(Obstacle* ob) {
  Eigen::Vector2d lo = ob->polygon_ne[0], hi = lo;
  for (const auto& p : ob->polygon_ne) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector2d c = 0.5 * (lo + hi);
  ob->center_ned = {c.x(), c.y(), 0.5 * (ob->top_depth + ob->bottom_depth)};
}

const std::map<std::string, std::set<std::string>>& typeKeys() {
  static const std::map<std::string, std::set<std::string>> k = {
      {"box", {"center", "size", "yaw_deg"}},
      {"cylinder", {"center", "radius", "height"}},
      {"sphere", {"center", "radius"}},
      {"prism", {"points", "top_depth", "bottom_depth"}},
      {"mesh", {"file", "position", "yaw_deg", "scale"}},
  };
  return k;
}

// One obstacle geometry. For moving shapes (`relative`), name and centre are optional and
// coordinates are relative to the track point.
Obstacle parseShape(const YAML::Node& n, const std::string& ctx, const std::string& base_dir,
                    bool relative) {
  if (!n.IsMap()) throw WorldError(ctx + ": expected a mapping" + where(n));
  const std::string type = str(n, "type", ctx);
  const auto it = typeKeys().find(type);
  if (it == typeKeys().end())
    throw WorldError(ctx + ".type: unknown type '" + type +
                     "' (box, cylinder, sphere, prism, mesh)" + where(n));
  std::set<std::string> allowed = it->second;
  allowed.insert({"type", "reflectivity", "color"});
  if (!relative) allowed.insert("name");
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (!allowed.count(k))
      throw WorldError(ctx + ": key '" + k + "' does not apply to type " + type + where(kv.first));
  }
  Obstacle ob;
  if (!relative) ob.name = str(n, "name", ctx);
  ob.reflectivity = unitInterval(n, "reflectivity", ctx, 0.8);
  if (n["color"]) {
    ob.color = vecN<3>(n["color"], ctx + ".color");
    if ((ob.color.array() < 0).any() || (ob.color.array() > 1).any())
      throw WorldError(ctx + ".color: components must be in [0, 1]" + where(n["color"]));
  }
  ob.yaw = num(n, "yaw_deg", ctx, kYawDeg, false, 0.0) * hrov::kDegToRad;
  auto center = [&]() {
    if (relative && !n["center"]) return Eigen::Vector3d::Zero().eval();
    return boundedPosition(vec3(n, "center", ctx), ctx + ".center", n["center"]);
  };
  if (type == "box") {
    ob.type = Obstacle::Type::kBox;
    ob.center_ned = center();
    ob.size = vec3(n, "size", ctx);
    for (int i = 0; i < 3; ++i)
      bounded(ob.size[i], kSize, ctx + ".size[" + std::to_string(i) + "]", n["size"]);
  } else if (type == "cylinder") {
    ob.type = Obstacle::Type::kCylinder;
    ob.center_ned = center();
    ob.radius = num(n, "radius", ctx, kSize);
    ob.height = num(n, "height", ctx, kSize);
  } else if (type == "sphere") {
    ob.type = Obstacle::Type::kSphere;
    ob.center_ned = center();
    ob.radius = num(n, "radius", ctx, kSize);
  } else if (type == "prism") {
    ob.type = Obstacle::Type::kPrism;
    const YAML::Node pts = n["points"];
    if (!pts) throw WorldError(ctx + ": missing key 'points'" + where(n));
    if (!pts.IsSequence() || pts.size() < 3)
      throw WorldError(ctx + ".points: expected a list of >= 3 [north, east] pairs" + where(pts));
    for (size_t i = 0; i < pts.size(); ++i) {
      const std::string pc = ctx + ".points[" + std::to_string(i) + "]";
      const Eigen::Vector2d p = vecN<2>(pts[i], pc);
      bounded(p.x(), kHorizontal, pc + "[0] (north)", pts[i]);
      bounded(p.y(), kHorizontal, pc + "[1] (east)", pts[i]);
      ob.polygon_ne.push_back(p);
    }
    double area2 = 0;
    const size_t m = ob.polygon_ne.size();
    for (size_t i = 0; i < m; ++i) area2 += cross2(ob.polygon_ne[i], ob.polygon_ne[(i + 1) % m]);
    if (std::abs(area2) < 1e-9)
      throw WorldError(ctx + ".points: the polygon has no area" + where(pts));
    for (size_t i = 0; i < m; ++i)
      for (size_t j = i + 2; j < m; ++j) {
        if (i == 0 && j == m - 1) continue;  // adjacent through the closing edge
        if (segmentsCross(ob.polygon_ne[i], ob.polygon_ne[(i + 1) % m], ob.polygon_ne[j],
                          ob.polygon_ne[(j + 1) % m]))
          throw WorldError(ctx + ".points: the polygon intersects itself (edges " +
                           std::to_string(i) + " and " + std::to_string(j) + ")" + where(pts));
      }
    ob.top_depth = num(n, "top_depth", ctx, kWorldDepth);
    ob.bottom_depth = num(n, "bottom_depth", ctx, kWorldDepth);
    if (ob.bottom_depth <= ob.top_depth)
      throw WorldError(ctx + ".bottom_depth: must be greater than top_depth" +
                       where(n["bottom_depth"]));
    finishPrism(&ob);
  } else {  // mesh
    ob.type = Obstacle::Type::kMesh;
    const std::string file = str(n, "file", ctx);
    ob.center_ned = relative && !n["position"] ? Eigen::Vector3d::Zero().eval()
                                               : boundedPosition(vec3(n, "position", ctx),
                                                                 ctx + ".position", n["position"]);
    Eigen::Vector3d scale = Eigen::Vector3d::Ones();
    if (const YAML::Node s = n["scale"]) {
      if (s.IsSequence())
        scale = vecN<3>(s, ctx + ".scale");
      else
        scale.setConstant(toNum(s, ctx + ".scale"));
      for (int i = 0; i < 3; ++i)
        bounded(scale[i], kSize, ctx + ".scale[" + std::to_string(i) + "]", s);
    }
    const std::string path = !file.empty() && file[0] == '/' ? file : base_dir + "/" + file;
    try {
      ob.mesh = std::make_shared<const TriangleMesh>(TriangleMesh::load(path, scale));
    } catch (const MeshError& e) {
      throw WorldError(ctx + ".file: " + e.what() + where(n["file"]));
    }
    const Eigen::Vector3d ext = ob.mesh->boundsMax() - ob.mesh->boundsMin();
    bounded(ext.maxCoeff(), {0.0, L::kMaxObjectSizeM, "m", false}, ctx + " extent (scaled mesh)",
            n["file"]);
  }
  return ob;
}

MovingObstacle parseMoving(const YAML::Node& n, const std::string& ctx,
                           const std::string& base_dir) {
  onlyKeys(
      n,
      {"name", "shape", "waypoints", "speed_m_s", "start_time_s", "at_end", "yaw_mode", "yaw_deg"},
      ctx);
  MovingObstacle m;
  m.name = str(n, "name", ctx);
  if (!n["shape"]) throw WorldError(ctx + ": missing key 'shape'" + where(n));
  m.shape = parseShape(n["shape"], ctx + ".shape", base_dir, true);
  m.shape.name = m.name;
  const YAML::Node wp = n["waypoints"];
  if (!wp) throw WorldError(ctx + ": missing key 'waypoints'" + where(n));
  if (!wp.IsSequence() || wp.size() < 1)
    throw WorldError(ctx + ".waypoints: expected a list of >= 1 [north, east, depth]" + where(wp));
  for (size_t i = 0; i < wp.size(); ++i) {
    const std::string wc = ctx + ".waypoints[" + std::to_string(i) + "]";
    m.waypoints_ned.push_back(boundedPosition(vecN<3>(wp[i], wc), wc, wp[i]));
  }
  m.speed_m_s = num(n, "speed_m_s", ctx, {0.0, L::kMovingObstacleMaxSpeedMS, "m/s", true});
  m.start_time_s = num(n, "start_time_s", ctx, {0.0, L::kMaxDurationS, "s", false}, false, 0.0);
  if (n["at_end"]) {
    const std::string e = str(n, "at_end", ctx);
    if (e == "stop")
      m.at_end = MovingObstacle::AtEnd::kStop;
    else if (e == "loop")
      m.at_end = MovingObstacle::AtEnd::kLoop;
    else if (e == "reverse")
      m.at_end = MovingObstacle::AtEnd::kReverse;
    else
      throw WorldError(ctx + ".at_end: unknown value '" + e + "' (stop, loop, reverse)" +
                       where(n["at_end"]));
  }
  if (n["yaw_mode"]) {
    const std::string y = str(n, "yaw_mode", ctx);
    if (y == "heading")
      m.yaw_follows_heading = true;
    else if (y == "fixed")
      m.yaw_follows_heading = false;
    else
      throw WorldError(ctx + ".yaw_mode: unknown value '" + y + "' (heading, fixed)" +
                       where(n["yaw_mode"]));
  }
  m.yaw_offset = num(n, "yaw_deg", ctx, kYawDeg, false, 0.0) * hrov::kDegToRad;
  return m;
}

SeabedGrid parseGrid(const YAML::Node& g) {
  const std::string ctx = "seabed.grid";
  onlyKeys(g, {"origin", "cell_m", "depths"}, ctx);
  SeabedGrid grid;
  if (!g["origin"]) throw WorldError(ctx + ": missing key 'origin'" + where(g));
  const Eigen::Vector2d o = vecN<2>(g["origin"], ctx + ".origin");
  grid.origin_n = bounded(o.x(), kHorizontal, ctx + ".origin[0] (north)", g["origin"]);
  grid.origin_e = bounded(o.y(), kHorizontal, ctx + ".origin[1] (east)", g["origin"]);
  grid.cell_m = num(g, "cell_m", ctx, kSize);
  const YAML::Node d = g["depths"];
  if (!d) throw WorldError(ctx + ": missing key 'depths'" + where(g));
  if (!d.IsSequence() || d.size() < 2)
    throw WorldError(ctx + ".depths: expected a list of >= 2 rows (north)" + where(d));
  grid.rows = static_cast<int>(d.size());
  for (size_t r = 0; r < d.size(); ++r) {
    const std::string rc = ctx + ".depths[" + std::to_string(r) + "]";
    if (!d[r].IsSequence() || d[r].size() < 2)
      throw WorldError(rc + ": expected a list of >= 2 depths" + where(d[r]));
    if (r == 0) grid.cols = static_cast<int>(d[r].size());
    if (static_cast<int>(d[r].size()) != grid.cols)
      throw WorldError(rc + ": has " + std::to_string(d[r].size()) + " depths, row 0 has " +
                       std::to_string(grid.cols) + where(d[r]));
    for (size_t c = 0; c < d[r].size(); ++c) {
      const double v = bounded(toNum(d[r][c], rc + "[" + std::to_string(c) + "]"),
                               {0.0, L::kWorldMaxDepthM, "m (world depths)", true},
                               rc + "[" + std::to_string(c) + "]", d[r][c]);
      grid.depths.push_back(v);
    }
  }
  // The far corner stays in the operating area.
  bounded(grid.origin_n + (grid.rows - 1) * grid.cell_m, kHorizontal,
          ctx + " north end (origin + rows x cell_m)", g);
  bounded(grid.origin_e + (grid.cols - 1) * grid.cell_m, kHorizontal,
          ctx + " east end (origin + columns x cell_m)", g);
  grid.min_depth = *std::min_element(grid.depths.begin(), grid.depths.end());
  grid.max_depth = *std::max_element(grid.depths.begin(), grid.depths.end());
  return grid;
}

World parse(const YAML::Node& root, const std::string& base_dir) {
  World w;
  if (!root.IsMap()) throw WorldError("world: expected a mapping at the top level" + where(root));
  onlyKeys(root, {"name", "seabed", "support_ship", "targets", "obstacles", "moving_obstacles"},
           "world");
  w.name = str(root, "name", "world");
  if (const YAML::Node sb = root["seabed"]) {
    onlyKeys(sb, {"depth_m", "reflectivity", "scatterer_density", "scatterer_reflectivity", "grid"},
             "seabed");
    if (sb["grid"]) w.seabed_grid = parseGrid(sb["grid"]);
    w.seabed_depth =
        num(sb, "depth_m", "seabed", {0.0, L::kWorldMaxDepthM, "m (world depths)", true},
            w.seabed_grid.empty(), w.seabed_grid.max_depth);
    w.seabed_reflectivity = unitInterval(sb, "reflectivity", "seabed", w.seabed_reflectivity);
    w.seabed_scatterer_density =
        unitInterval(sb, "scatterer_density", "seabed", w.seabed_scatterer_density);
    w.seabed_scatterer_reflectivity =
        unitInterval(sb, "scatterer_reflectivity", "seabed", w.seabed_scatterer_reflectivity);
  }
  if (root["support_ship"]) {
    onlyKeys(root["support_ship"], {"north", "east"}, "support_ship");
    w.ship_ned = {num(root["support_ship"], "north", "support_ship", kHorizontal),
                  num(root["support_ship"], "east", "support_ship", kHorizontal), 0.0};
  }
  std::set<std::string> names;
  if (const YAML::Node t = root["targets"]) {
    if (!t.IsSequence()) throw WorldError("targets: expected a list" + where(t));
    std::set<std::string> tnames;
    for (size_t i = 0; i < t.size(); ++i) {
      const std::string ctx = "targets[" + std::to_string(i) + "]";
      onlyKeys(t[i], {"name", "north", "east", "depth"}, ctx);
      Target tg{str(t[i], "name", ctx),
                {num(t[i], "north", ctx, kHorizontal), num(t[i], "east", ctx, kHorizontal),
                 num(t[i], "depth", ctx, kWorldDepth)}};
      if (!tnames.insert(tg.name).second)
        throw WorldError(ctx + ": duplicate name '" + tg.name + "'" + where(t[i]));
      w.targets.push_back(tg);
    }
  }
  if (const YAML::Node o = root["obstacles"]) {
    if (!o.IsSequence()) throw WorldError("obstacles: expected a list" + where(o));
    for (size_t i = 0; i < o.size(); ++i) {
      const std::string ctx = "obstacles[" + std::to_string(i) + "]";
      Obstacle ob = parseShape(o[i], ctx, base_dir, false);
      if (!names.insert(ob.name).second)
        throw WorldError(ctx + ": duplicate name '" + ob.name + "'" + where(o[i]));
      w.obstacles.push_back(std::move(ob));
    }
  }
  if (const YAML::Node mo = root["moving_obstacles"]) {
    if (!mo.IsSequence()) throw WorldError("moving_obstacles: expected a list" + where(mo));
    for (size_t i = 0; i < mo.size(); ++i) {
      const std::string ctx = "moving_obstacles[" + std::to_string(i) + "]";
      MovingObstacle m = parseMoving(mo[i], ctx, base_dir);
      if (!names.insert(m.name).second)
        throw WorldError(ctx + ": duplicate name '" + m.name + "'" + where(mo[i]));
      w.moving_obstacles.push_back(std::move(m));
    }
  }
  return w;
}

double polygonSignedDistance(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  bool inside = false;
  const size_t m = poly.size();
  for (size_t i = 0, j = m - 1; i < m; j = i++) {
    const Eigen::Vector2d& a = poly[j];
    const Eigen::Vector2d& b = poly[i];
    const Eigen::Vector2d ab = b - a;
    const double u = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (a + u * ab)).norm());
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      inside = !inside;
  }
  return inside ? -best : best;
}

double combine(double radial, double axial) {
  const double out = std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
  return out > 0 ? out : std::max(radial, axial);
}

}  // namespace

double Obstacle::distance(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - center_ned;
  switch (type) {
    case Type::kSphere:
      return d.norm() - radius;
    case Type::kCylinder:
      return combine(std::hypot(d.x(), d.y()) - radius, std::abs(d.z()) - 0.5 * height);
    case Type::kPrism:
      return combine(
          polygonSignedDistance(polygon_ne, p.head<2>()),
          std::abs(p.z() - 0.5 * (top_depth + bottom_depth)) - 0.5 * (bottom_depth - top_depth));
    case Type::kMesh: {
      if (!mesh) return std::numeric_limits<double>::infinity();
      const double c = std::cos(yaw), s = std::sin(yaw);
      return mesh->distance({c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()});
    }
    case Type::kBox:
    default: {
      const double c = std::cos(yaw), s = std::sin(yaw);
      const Eigen::Vector3d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
      const Eigen::Vector3d q = local.cwiseAbs() - 0.5 * size;
      const double out = q.cwiseMax(0.0).norm();
      return out > 0 ? out : q.maxCoeff();
    }
  }
}

Eigen::Vector3d Obstacle::boundingCenter() const {
  if (type == Type::kMesh && mesh) {
    const Eigen::Vector3d lc = 0.5 * (mesh->boundsMin() + mesh->boundsMax());
    const double c = std::cos(yaw), s = std::sin(yaw);
    return center_ned + Eigen::Vector3d(c * lc.x() - s * lc.y(), s * lc.x() + c * lc.y(), lc.z());
  }
  return center_ned;
}

double Obstacle::boundingRadius() const {
  switch (type) {
    case Type::kSphere:
      return radius;
    case Type::kCylinder:
      return std::hypot(radius, 0.5 * height);
    case Type::kPrism: {
      double r2 = 0;
      for (const auto& q : polygon_ne) r2 = std::max(r2, (q - center_ned.head<2>()).squaredNorm());
      return std::hypot(std::sqrt(r2), 0.5 * (bottom_depth - top_depth));
    }
    case Type::kMesh:
      return mesh ? 0.5 * (mesh->boundsMax() - mesh->boundsMin()).norm() : 0.0;
    case Type::kBox:
    default:
      return 0.5 * size.norm();
  }
}

Obstacle Obstacle::transformed(const Eigen::Vector3d& t, double dyaw) const {
  Obstacle o = *this;
  const double c = std::cos(dyaw), s = std::sin(dyaw);
  auto rot = [&](const Eigen::Vector2d& q) {
    return Eigen::Vector2d(c * q.x() - s * q.y(), s * q.x() + c * q.y());
  };
  if (type == Type::kPrism) {
    for (auto& q : o.polygon_ne) q = rot(q) + t.head<2>();
    o.top_depth += t.z();
    o.bottom_depth += t.z();
    finishPrism(&o);
  } else {
    o.center_ned.head<2>() = rot(center_ned.head<2>()) + t.head<2>();
    o.center_ned.z() += t.z();
    o.yaw = hrov::wrapPi(yaw + dyaw);
  }
  return o;
}

double MovingObstacle::pathLength() const {
  double L = 0;
  for (size_t i = 1; i < waypoints_ned.size(); ++i)
    L += (waypoints_ned[i] - waypoints_ned[i - 1]).norm();
  if (at_end == AtEnd::kLoop && waypoints_ned.size() > 1)
    L += (waypoints_ned.front() - waypoints_ned.back()).norm();
  return L;
}

MovingPose MovingObstacle::poseAt(double t) const {
  MovingPose pose;
  std::vector<Eigen::Vector3d> pts = waypoints_ned;
  if (pts.empty()) return pose;
  if (at_end == AtEnd::kLoop && pts.size() > 1) pts.push_back(pts.front());
  const double L = pathLength();
  auto heading = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return (b - a).head<2>().squaredNorm() > 1e-18 ? std::atan2(b.y() - a.y(), b.x() - a.x()) : 0.0;
  };
  if (L <= 0) {
    pose.position_ned = pts.front();
    pose.yaw = hrov::wrapPi(yaw_offset);
    return pose;
  }
  double s = speed_m_s * std::max(0.0, t - start_time_s);
  bool backwards = false;
  pose.moving = t > start_time_s;
  switch (at_end) {
    case AtEnd::kStop:
      if (s >= L) {
        s = L;
        pose.moving = false;
      }
      break;
    case AtEnd::kLoop:
      s = std::fmod(s, L);
      break;
    case AtEnd::kReverse:
      s = std::fmod(s, 2 * L);
      if (s > L) {
        s = 2 * L - s;
        backwards = true;
      }
      break;
  }
  size_t i = 1;
  double acc = 0;
  for (; i < pts.size(); ++i) {
    const double len = (pts[i] - pts[i - 1]).norm();
    if (acc + len >= s || i + 1 == pts.size()) break;
    acc += len;
  }
  const Eigen::Vector3d a = pts[i - 1], b = pts[i];
  const double len = (b - a).norm();
  const double u = len > 0 ? std::clamp((s - acc) / len, 0.0, 1.0) : 1.0;
  pose.position_ned = a + u * (b - a);
  Eigen::Vector3d dir = len > 0 ? ((b - a) / len).eval() : Eigen::Vector3d::Zero().eval();
  double hdg = heading(a, b);
  if (backwards) {
    dir = -dir;
    hdg += hrov::kPi;
  }
  if (pose.moving) pose.velocity_ned = dir * speed_m_s;
  pose.yaw = hrov::wrapPi(yaw_follows_heading ? hdg + yaw_offset : yaw_offset);
  return pose;
}

Obstacle MovingObstacle::obstacleAt(double t) const {
  const MovingPose p = poseAt(t);
  Obstacle o = shape.transformed(p.position_ned, p.yaw);
  o.name = name;
  return o;
}

double SeabedGrid::depthAt(double north, double east) const {
  if (empty()) return std::numeric_limits<double>::quiet_NaN();
  const double fr = std::clamp((north - origin_n) / cell_m, 0.0, rows - 1.0);
  const double fc = std::clamp((east - origin_e) / cell_m, 0.0, cols - 1.0);
  const int r0 = std::min(static_cast<int>(fr), rows - 2),
            c0 = std::min(static_cast<int>(fc), cols - 2);
  const double ur = fr - r0, uc = fc - c0;
  const double* d = depths.data();
  const double a = d[r0 * cols + c0], b = d[r0 * cols + c0 + 1];
  const double c = d[(r0 + 1) * cols + c0], e = d[(r0 + 1) * cols + c0 + 1];
  return (1 - ur) * ((1 - uc) * a + uc * b) + ur * ((1 - uc) * c + uc * e);
}

double World::seabedDepthAt(double north, double east) const {
  return seabed_grid.empty() ? seabed_depth : seabed_grid.depthAt(north, east);
}

const Target* World::target(const std::string& name) const {
  for (const Target& t : targets)
    if (t.name == name) return &t;
  return nullptr;
}

double World::closestObstacleDistance(const Eigen::Vector3d& p, std::string* name) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Obstacle& o : obstacles) {
    const double d = o.distance(p);
    if (d < best) {
      best = d;
      if (name) *name = o.name;
    }
  }
  return best;
}

double World::closestObstacleDistanceAt(const Eigen::Vector3d& p, double t,
                                        std::string* name) const {
  double best = closestObstacleDistance(p, name);
  for (const MovingObstacle& m : moving_obstacles) {
    const double d = m.obstacleAt(t).distance(p);
    if (d < best) {
      best = d;
      if (name) *name = m.name;
    }
  }
  return best;
}

std::vector<Obstacle> World::obstaclesAt(double t) const {
  std::vector<Obstacle> out = obstacles;
  for (const MovingObstacle& m : moving_obstacles) out.push_back(m.obstacleAt(t));
  return out;
}

World World::loadString(const std::string& yaml, const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw WorldError(std::string("world: YAML syntax error: ") + e.what());
  }
  try {
    noDuplicateKeys(root, "world");
    return parse(root, base_dir);
  } catch (const YAML::Exception& e) {  // e.g. a key that is not a scalar
    throw WorldError(std::string("world: malformed content: ") + e.what());
  }
}

World World::loadFile(const std::string& path) {
  std::string text;
  const std::string e = L::readFileBounded(path, L::kMaxInputFileBytes, &text);
  if (!e.empty()) throw WorldError("world file '" + path + "' " + e);
  const size_t slash = path.find_last_of('/');
  const std::string dir =
      slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  try {
    return loadString(text, dir);
  } catch (const WorldError& e) {
    throw WorldError(path + ": " + e.what());
  }
}

}  // namespace hrov_sim
