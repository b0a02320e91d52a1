// Scene description loaded from a YAML world file (src/hrov_sim/worlds/*.yaml).
// Format (every key documented in worlds/README.md):
//   name: wreck_site
//   seabed: {depth_m: 30.0}
//   support_ship: {north: 0, east: 0}
//   targets: [{name: wreck, north: 60, east: 40, depth: 27}]
//   obstacles:
//     - {name: wreck_hull, type: box, center: [N, E, D], size: [L, W, H], yaw_deg: 30, reflectivity: 0.8}
//     - {name: pillar, type: cylinder, center: [N, E, D], radius: 2, height: 10}
//     - {name: rock, type: sphere, center: [N, E, D], radius: 3}
// A malformed file is refused whole (WorldError names the key); nothing of it is used.
#pragma once
#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <vector>

namespace hrov_sim {

struct WorldError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Target {
  std::string name;
  Eigen::Vector3d position_ned;
};

struct Obstacle {
  enum class Type { kBox, kCylinder, kSphere };
  std::string name;
  Type type = Type::kBox;
  Eigen::Vector3d center_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: length (along yaw), width, height
  double radius = 0.0;                             // cylinder (vertical axis) / sphere
  double height = 0.0;                             // cylinder
  double yaw = 0.0;                                // rad, box heading in NED
  double reflectivity = 0.8;
  // Distance from p (NED) to the surface; negative inside.
  double distance(const Eigen::Vector3d& p) const;
};

struct World {
  std::string name;
  double seabed_depth = 50.0;  // m
  Eigen::Vector3d ship_ned = Eigen::Vector3d::Zero();
  std::vector<Target> targets;
  std::vector<Obstacle> obstacles;

  const Target* target(const std::string& name) const;
  double closestObstacleDistance(const Eigen::Vector3d& p, std::string* name = nullptr) const;

  static World loadFile(const std::string& path);    // throws WorldError
  static World loadString(const std::string& yaml);  // throws WorldError
};

}  // namespace hrov_sim
