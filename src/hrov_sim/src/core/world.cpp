#include "hrov_sim/world.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "hrov_common/angles.h"

namespace hrov_sim {
namespace {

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

double num(const YAML::Node& parent, const std::string& key, const std::string& ctx, bool required = true,
           double def = 0.0) {
  const YAML::Node n = parent[key];
  if (!n) {
    if (required) throw WorldError(ctx + ": missing key '" + key + "'" + where(parent));
    return def;
  }
  double v;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw WorldError(ctx + "." + key + ": not a number" + where(n));
  }
  if (!std::isfinite(v)) throw WorldError(ctx + "." + key + ": not finite" + where(n));
  return v;
}

Eigen::Vector3d vec3(const YAML::Node& parent, const std::string& key, const std::string& ctx) {
  const YAML::Node n = parent[key];
  if (!n) throw WorldError(ctx + ": missing key '" + key + "'" + where(parent));
  if (!n.IsSequence() || n.size() != 3) throw WorldError(ctx + "." + key + ": expected a list of 3 numbers" + where(n));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      throw WorldError(ctx + "." + key + "[" + std::to_string(i) + "]: not a number" + where(n));
    }
    if (!std::isfinite(v[i])) throw WorldError(ctx + "." + key + ": not finite" + where(n));
  }
  return v;
}

std::string str(const YAML::Node& parent, const std::string& key, const std::string& ctx) {
  const YAML::Node n = parent[key];
  if (!n || !n.IsScalar()) throw WorldError(ctx + ": missing or non-scalar key '" + key + "'" + where(parent));
  return n.as<std::string>();
}

World parse(const YAML::Node& root) {
  World w;
  onlyKeys(root, {"name", "seabed", "support_ship", "targets", "obstacles"}, "world");
  w.name = str(root, "name", "world");
  if (root["seabed"]) {
    onlyKeys(root["seabed"], {"depth_m"}, "seabed");
    w.seabed_depth = num(root["seabed"], "depth_m", "seabed");
    if (w.seabed_depth <= 0) throw WorldError("seabed.depth_m: must be > 0" + where(root["seabed"]));
  }
  if (root["support_ship"]) {
    onlyKeys(root["support_ship"], {"north", "east"}, "support_ship");
    w.ship_ned = {num(root["support_ship"], "north", "support_ship"), num(root["support_ship"], "east", "support_ship"), 0.0};
  }
  std::set<std::string> names;
  if (const YAML::Node t = root["targets"]) {
    if (!t.IsSequence()) throw WorldError("targets: expected a list" + where(t));
    for (size_t i = 0; i < t.size(); ++i) {
      const std::string ctx = "targets[" + std::to_string(i) + "]";
      onlyKeys(t[i], {"name", "north", "east", "depth"}, ctx);
      Target tg{str(t[i], "name", ctx), {num(t[i], "north", ctx), num(t[i], "east", ctx), num(t[i], "depth", ctx)}};
      if (!names.insert(tg.name).second) throw WorldError(ctx + ": duplicate name '" + tg.name + "'" + where(t[i]));
      w.targets.push_back(tg);
    }
  }
  if (const YAML::Node o = root["obstacles"]) {
    if (!o.IsSequence()) throw WorldError("obstacles: expected a list" + where(o));
    for (size_t i = 0; i < o.size(); ++i) {
      const std::string ctx = "obstacles[" + std::to_string(i) + "]";
      onlyKeys(o[i], {"name", "type", "center", "size", "radius", "height", "yaw_deg", "reflectivity"}, ctx);
      Obstacle ob;
      ob.name = str(o[i], "name", ctx);
      const std::string type = str(o[i], "type", ctx);
      ob.center_ned = vec3(o[i], "center", ctx);
      ob.reflectivity = num(o[i], "reflectivity", ctx, false, 0.8);
      if (ob.reflectivity < 0 || ob.reflectivity > 1) throw WorldError(ctx + ".reflectivity: must be in [0, 1]" + where(o[i]));
      ob.yaw = num(o[i], "yaw_deg", ctx, false, 0.0) * hrov::kDegToRad;
      if (type == "box") {
        ob.type = Obstacle::Type::kBox;
        ob.size = vec3(o[i], "size", ctx);
        if ((ob.size.array() <= 0).any()) throw WorldError(ctx + ".size: every dimension must be > 0" + where(o[i]));
      } else if (type == "cylinder") {
        ob.type = Obstacle::Type::kCylinder;
        ob.radius = num(o[i], "radius", ctx);
        ob.height = num(o[i], "height", ctx);
        if (ob.radius <= 0 || ob.height <= 0) throw WorldError(ctx + ": radius and height must be > 0" + where(o[i]));
      } else if (type == "sphere") {
        ob.type = Obstacle::Type::kSphere;
        ob.radius = num(o[i], "radius", ctx);
        if (ob.radius <= 0) throw WorldError(ctx + ".radius: must be > 0" + where(o[i]));
      } else {
        throw WorldError(ctx + ".type: unknown type '" + type + "' (box, cylinder, sphere)" + where(o[i]));
      }
      if (!names.insert(ob.name).second) throw WorldError(ctx + ": duplicate name '" + ob.name + "'" + where(o[i]));
      w.obstacles.push_back(ob);
    }
  }
  return w;
}

}  // namespace

double Obstacle::distance(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - center_ned;
  switch (type) {
    case Type::kSphere:
      return d.norm() - radius;
    case Type::kCylinder: {
      const double radial = std::hypot(d.x(), d.y()) - radius;
      const double axial = std::abs(d.z()) - 0.5 * height;
      const double out = std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
      return out > 0 ? out : std::max(radial, axial);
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

World World::loadString(const std::string& yaml) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw WorldError(std::string("world: YAML syntax error: ") + e.what());
  }
  return parse(root);
}

World World::loadFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw WorldError("world file '" + path + "' cannot be read");
  std::stringstream ss;
  ss << f.rdbuf();
  try {
    return loadString(ss.str());
  } catch (const WorldError& e) {
    throw WorldError(path + ": " + e.what());
  }
}

}  // namespace hrov_sim
