// Scene description loaded from a YAML world file (src/hrov_sim/worlds/*.yaml).
// Every key is documented in worlds/README.md. Short form:
//   name: wreck_site
//   seabed: {depth_m: 30.0, reflectivity: 0.3, grid: {origin: [N0, E0], cell_m: 5, depths: [[..],
//   ..]}} support_ship: {north: 0, east: 0} targets: [{name: wreck, north: 60, east: 40, depth:
//   27}] obstacles:
//     - {name: wreck_hull, type: box, center: [N, E, D], size: [L, W, H], yaw_deg: 30,
//     reflectivity: 0.8}
//     - {name: pillar, type: cylinder, center: [N, E, D], radius: 2, height: 10}
//     - {name: rock, type: sphere, center: [N, E, D], radius: 3}
//     - {name: berg, type: prism, points: [[N, E], ...], top_depth: 0, bottom_depth: 15}
//     - {name: anchor, type: mesh, file: meshes/rock.obj, position: [N, E, D], yaw_deg: 0, scale:
//     1}
//   moving_obstacles:
//     - {name: ship, shape: {type: box, size: [20, 5, 4]}, waypoints: [[N, E, D], ...],
//        speed_m_s: 1.5, start_time_s: 0, at_end: stop}
// Coordinates are NED (north, east, down) in metres. A malformed file is refused whole
// (WorldError names the key and line); nothing of it is used.
#pragma once
#include <Eigen/Dense>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace hrov_sim {

class TriangleMesh;  // hrov_sim/mesh.h

struct WorldError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Target {
  std::string name;
  Eigen::Vector3d position_ned;
};

struct Obstacle {
  enum class Type { kBox, kCylinder, kSphere, kPrism, kMesh };
  std::string name;
  Type type = Type::kBox;
  // Pose of box / cylinder / sphere / mesh. For a prism: the centroid of its polygon at
  // mid-height (informative only; the polygon below is the geometry).
  Eigen::Vector3d center_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          // box: length (along yaw), width, height
  double radius = 0.0;                                     // cylinder (vertical axis) / sphere
  double height = 0.0;                                     // cylinder
  double yaw = 0.0;                                        // rad, heading in NED (box, mesh)
  double reflectivity = 0.8;                               // acoustic, [0, 1]
  Eigen::Vector3d color = Eigen::Vector3d(0.5, 0.5, 0.5);  // camera albedo (R, G, B) in [0, 1]
  // Prism: vertical prism from a simple polygon (north, east) between two depths.
  std::vector<Eigen::Vector2d> polygon_ne;
  double top_depth = 0.0, bottom_depth = 0.0;  // top_depth < bottom_depth
  // Mesh: triangles in the obstacle's local frame (x north, y east, z down at yaw 0), scaled.
  std::shared_ptr<const TriangleMesh> mesh;

  // Distance from p (NED) to the surface; negative inside (mesh: unsigned, >= 0).
  double distance(const Eigen::Vector3d& p) const;
  // Radius of a sphere about boundingCenter() containing the whole obstacle.
  double boundingRadius() const;
  Eigen::Vector3d boundingCenter() const;
  // The same obstacle moved: rotated by yaw about the vertical axis through the origin,
  // then translated (used to place moving obstacles; pose of the track point).
  Obstacle transformed(const Eigen::Vector3d& translation_ned, double yaw) const;
};

// Pose of a moving obstacle's track point at a time.
struct MovingPose {
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
  double yaw = 0.0;                                        // rad
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();  // m/s
  bool moving = false;                                     // false before start and once stopped
};

struct MovingObstacle {
  enum class AtEnd { kStop, kLoop, kReverse };
  std::string name;
  Obstacle shape;  // geometry relative to the track point (x along heading when yaw follows)
  std::vector<Eigen::Vector3d> waypoints_ned;  // >= 1
  double speed_m_s = 1.0;                      // > 0
  double start_time_s = 0.0;                   // before: at waypoint 0
  AtEnd at_end = AtEnd::kStop;
  bool yaw_follows_heading = true;  // else the yaw is yaw_offset only
  double yaw_offset = 0.0;          // rad

  MovingPose poseAt(double t) const;
  Obstacle obstacleAt(double t) const;  // shape placed at poseAt(t), named `name`
  double pathLength() const;            // of one pass (loop: including the closing leg)
};

// Optional seabed height grid: depths[r * cols + c] at (origin_n + r * cell_m, origin_e + c *
// cell_m).
struct SeabedGrid {
  double origin_n = 0.0, origin_e = 0.0, cell_m = 1.0;
  int rows = 0, cols = 0;
  std::vector<double> depths;
  double min_depth = 0.0, max_depth = 0.0;
  bool empty() const { return rows == 0; }
  // Bilinear; outside the grid the nearest edge value holds.
  double depthAt(double north, double east) const;
};

struct World {
  std::string name;
  double seabed_depth = 50.0;  // m, flat seabed (used when seabed_grid is empty)
  double seabed_reflectivity = 0.3;
  // Bright seabed scatterers (stones, shells) that give the sonar its specks: fraction of
  // 0.25 m x 0.25 m seabed cells holding one, and their reflectivity.
  double seabed_scatterer_density = 0.005;
  double seabed_scatterer_reflectivity = 0.9;
  SeabedGrid seabed_grid;
  Eigen::Vector3d ship_ned = Eigen::Vector3d::Zero();
  std::vector<Target> targets;
  std::vector<Obstacle> obstacles;  // static
  std::vector<MovingObstacle> moving_obstacles;

  const Target* target(const std::string& name) const;
  // Static obstacles only (the original API).
  double closestObstacleDistance(const Eigen::Vector3d& p, std::string* name = nullptr) const;
  // Static and moving obstacles at time t, and the seabed is not counted.
  double closestObstacleDistanceAt(const Eigen::Vector3d& p, double t,
                                   std::string* name = nullptr) const;
  double seabedDepthAt(double north, double east) const;
  // Static obstacles followed by every moving obstacle placed at time t.
  std::vector<Obstacle> obstaclesAt(double t) const;

  static World loadFile(
      const std::string& path);  // throws WorldError; mesh paths relative to the file
  // Mesh paths relative to base_dir (default: the current directory).
  static World loadString(const std::string& yaml,
                          const std::string& base_dir = ".");  // throws WorldError
};

}  // namespace hrov_sim
