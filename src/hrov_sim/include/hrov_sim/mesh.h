// Triangle meshes (OBJ / STL) with a bounding-volume hierarchy for ray casting and
// point-distance queries. ROS-free.
#pragma once
#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <vector>

namespace hrov_sim {

struct MeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class TriangleMesh {
 public:
  // Builds the BVH. Throws MeshError on an empty mesh, bad indices or non-finite vertices.
  TriangleMesh(std::vector<Eigen::Vector3d> vertices, std::vector<Eigen::Vector3i> triangles);

  // Wavefront OBJ (v / f lines; polygons fan-triangulated; v/vt/vn and negative indices
  // accepted) or STL (ASCII or binary), chosen by the file extension (.obj / .stl).
  // Every vertex is multiplied component-wise by scale.
  static TriangleMesh load(const std::string& path,
                           const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());
  static TriangleMesh parseObj(const std::string& text, const Eigen::Vector3d& scale,
                               const std::string& what);
  static TriangleMesh parseStl(const std::string& bytes, const Eigen::Vector3d& scale,
                               const std::string& what);

  // Closest intersection of o + t d with t in (tmin, tmax). Returns false if none; else
  // sets *t and the unit geometric normal facing the ray origin.
  bool intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tmin, double tmax,
                 double* t, Eigen::Vector3d* normal) const;
  double distance(const Eigen::Vector3d& p) const;  // unsigned, to the closest triangle

  const std::vector<Eigen::Vector3d>& vertices() const { return v_; }
  const std::vector<Eigen::Vector3i>& triangles() const { return f_; }
  Eigen::Vector3d boundsMin() const { return nodes_[0].lo; }
  Eigen::Vector3d boundsMax() const { return nodes_[0].hi; }

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int left = -1, right = -1;  // children (inner node)
    int first = 0, count = 0;   // triangle range in order_ (leaf when count > 0)
  };
  int build(int first, int count);
  std::vector<Eigen::Vector3d> v_;
  std::vector<Eigen::Vector3i> f_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace hrov_sim
