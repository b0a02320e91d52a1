// Ray casting of a World at one instant: analytic ray-primitive intersection (box, vertical
// cylinder, sphere, vertical prism), BVH for meshes, flat or gridded seabed. The sea surface
// (depth 0) is not a reflector. ROS-free. The Scene keeps a reference to the World: keep
// the World alive while the Scene is used.
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "hrov_sim/world.h"

namespace hrov_sim {

struct RayHit {
  double t = 0.0;                                    // range along the unit direction, m
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, facing the ray origin
  int object = -1;                                   // index in Scene::obstacles(), or kSeabed
  static constexpr int kSeabed = -1;
};

class Scene {
 public:
  // Snapshot of the world at time t: static obstacles plus moving obstacles placed at t.
  Scene(const World& world, double t);

  // Closest hit of o + s d (d unit) for s in (0, tmax]. candidates: indices of primitives
  // to test (nullptr: all); the seabed is always tested. hit->object is the obstacle index.
  bool intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tmax, RayHit* hit,
                 const std::vector<int>* candidates = nullptr) const;
  bool intersectPrimitive(int index, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                          double tmax, double* t, Eigen::Vector3d* normal) const;
  bool intersectSeabed(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tmax, double* t,
                       Eigen::Vector3d* normal) const;

  // Primitives: one per obstacle, except prisms with many edges, split into one wall per
  // edge plus the two caps so that bounding-sphere culling stays tight on long curved walls.
  int primitiveCount() const { return static_cast<int>(prims_.size()); }
  int owner(int primitive) const { return prims_[primitive].owner; }
  const Eigen::Vector3d& boundCenter(int primitive) const { return prims_[primitive].bc; }
  double boundRadius(int primitive) const { return prims_[primitive].br; }
  // Corners whose convex hull holds every point where intersectPrimitive can hit a split
  // prism's primitive: the four corners of a wall, the polygon of a cap at its depth. Returns
  // false (points cleared) for whole obstacles, whose bounding sphere is the hull to use.
  bool primitiveHull(int primitive, std::vector<Eigen::Vector3d>* points) const;
  // True for one wall of a split prism: its hull's points 0, 1 are the edge's first vertex
  // at top_depth and bottom_depth, points 2, 3 the second vertex (the wall test of
  // intersectPrimitive reads the same coordinates).
  bool primitiveIsWall(int primitive) const {
    return prims_[primitive].kind == Primitive::Kind::kWall;
  }
  // Opt-in speed-up of the point-in-polygon test of prism caps (kCap primitives): a grid over
  // each capped polygon whose cells are classified once as inside, outside, or near an edge;
  // only near-edge cells run the full crossing test, so every hit is the same as without.
  // The camera simulator calls it (issue 18); the sonar and renderCameraReference do not.
  // cells: grid cells along the polygon's longer side, in [4, 4096].
  void accelerateCaps(int cells = 128);
  const World& world() const { return world_; }
  const std::vector<Obstacle>& obstacles() const { return obs_; }
  double reflectivity(int object) const;
  Eigen::Vector3d color(int object) const;  // seabed: sand

 private:
  struct Primitive {
    enum class Kind { kWhole, kWall, kCap } kind = Kind::kWhole;
    int owner = 0;
    int edge = 0;        // kWall: edge from vertex edge-1 (cyclic) to vertex edge
    double depth = 0.0;  // kCap
    Eigen::Vector3d bc = Eigen::Vector3d::Zero();
    double br = 0.0;
  };
  struct CapGrid {  // see accelerateCaps()
    double x0 = 0, y0 = 0, inv_cell = 0;
    int nx = 0, ny = 0;
    std::vector<std::uint8_t> state;  // per cell: 0 outside, 1 inside, 2 near an edge
  };
  const World& world_;
  std::vector<Obstacle> obs_;
  std::vector<CapGrid> cap_grids_;       // per obstacle (empty: not accelerated)
  std::vector<Eigen::Vector2d> yaw_cs_;  // per obstacle: cos and sin of its yaw (boxes, meshes)
  std::vector<Primitive> prims_;
};

}  // namespace hrov_sim
