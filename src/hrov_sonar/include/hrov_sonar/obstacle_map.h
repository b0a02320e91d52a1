// OctoMap of sonar obstacles (issue 4, "OctoMap of obstacles").
//
// Every obstacle pixel of a frame is projected on the sonar plane phi = 0 (thesis eq. (6.2),
// section 6.1) and transformed to the world (NED) with the sonar pose at the ping time. Per
// beam, the voxels from the sonar to the first hit are updated as misses (ray clearing) and
// the hit voxels as hits; beams without a hit are cleared up to the maximum range. Behind the
// first hit of a beam nothing is cleared (acoustic shadow). Each voxel is updated at most
// once per scan, occupied winning over free (as octomap::OccupancyOcTreeBase::insertPointCloud).
#ifndef HROV_SONAR_OBSTACLE_MAP_H
#define HROV_SONAR_OBSTACLE_MAP_H

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "hrov_sonar/detection.h"
#include "hrov_sonar/geometry.h"

namespace octomap {
class OcTree;
}

namespace hrov_sonar {

struct ObstacleMapConfig {
  double resolution_m = 0.5;         ///< voxel edge
  double prob_hit = 0.7;             ///< P(occupied | hit)
  double prob_miss = 0.4;            ///< P(occupied | miss)
  double clamping_min = 0.12;        ///< lower clamping probability
  double clamping_max = 0.97;        ///< upper clamping probability
  double occupancy_threshold = 0.5;  ///< occupied if P > this
  bool clear_empty_beams = true;     ///< clear beams without a hit up to max range
  int clear_beam_stride = 1;         ///< clear every n-th beam (1 = all)

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// One beam of a scan: its azimuth and the ranges of its obstacle pixels (empty = no hit).
struct SonarBeam {
  double bearing_rad = 0.0;
  std::vector<double> hit_ranges_m;
};

struct SonarScan {
  double max_range_m = 60.0;
  std::vector<SonarBeam> beams;
};

/// Builds the scan of a detection: one beam per image column, hits = obstacle pixels of that
/// column at range row R / h (eq. (6.5)). Requires DetectorConfig::keep_obstacle_pixels.
/// Throws std::invalid_argument if the geometry is invalid or does not match the result.
SonarScan scanFromDetection(const DetectionResult& result, const SonarImageGeometry& geometry);

struct ScanInsertStats {
  std::size_t hit_voxels = 0;   ///< voxels updated as hits
  std::size_t miss_voxels = 0;  ///< voxels updated as misses
  std::size_t beams_with_hits = 0;
};

/// A sector relative to a pose, in the horizontal plane of the world (NED): bearing measured
/// from the given heading (yaw), positive to starboard, range horizontal.
struct SectorQuery {
  double bearing_min_rad = -0.5236;
  double bearing_max_rad = 0.5236;
  double range_min_m = 0.0;
  double range_max_m = 60.0;
  double half_height_m = 1.0;  ///< |z_voxel - z_pose| <= this (plus half a voxel)
};

struct SectorResult {
  std::size_t occupied_voxels = 0;  ///< occupied leaves (at map resolution) in the sector
  bool has_closest = false;
  Eigen::Vector3d closest_ned = Eigen::Vector3d::Zero();  ///< centre of the closest one
  double closest_range_m = 0.0;                           ///< its horizontal range from the pose
  double closest_bearing_rad = 0.0;                       ///< its bearing relative to the heading
};

class ObstacleMap {
 public:
  /// Throws std::invalid_argument if the configuration is invalid.
  explicit ObstacleMap(const ObstacleMapConfig& config = ObstacleMapConfig());
  ~ObstacleMap();
  ObstacleMap(const ObstacleMap&) = delete;
  ObstacleMap& operator=(const ObstacleMap&) = delete;

  const ObstacleMapConfig& config() const { return config_; }

  /// Inserts one scan taken with the sonar at world_T_sonar (see sonarPoseInWorld()).
  ScanInsertStats insertScan(const SonarScan& scan, const Eigen::Isometry3d& world_T_sonar);

  /// Convenience: scanFromDetection + sonarPoseInWorld + insertScan.
  ScanInsertStats insertDetection(const DetectionResult& result, const SonarImageGeometry& geometry,
                                  const VehiclePose& vehicle, const SonarMount& mount);

  /// Centres of the occupied leaves (expanded to map resolution), in the order of OctoMap's
  /// leaf iterator. Kept up to date by insertScan (cost: the occupied voxels, not the tree).
  std::vector<Eigen::Vector3d> occupiedVoxelCentres() const;
  /// Occupancy probability of the voxel holding p; empty if never observed.
  std::optional<double> occupancy(const Eigen::Vector3d& p_ned) const;
  /// True if the voxel holding p is known and occupied.
  bool isOccupied(const Eigen::Vector3d& p_ned) const;
  /// Occupied voxels in a sector around (position, heading).
  SectorResult querySector(const Eigen::Vector3d& position_ned, double heading_rad,
                           const SectorQuery& query) const;

  /// Writes the map as an OctoMap binary .bt file in the ROS `map` frame (ENU: x east, y north,
  /// z up; the map itself is NED), the frame of the markers and the cloud. `path` must be
  /// absolute; throws std::runtime_error on a relative or empty path or a failed write.
  void saveBinary(const std::string& path) const;
  void clear();
  std::size_t numLeaves() const;
  /// The OctoMap itself, inner nodes up to date (their occupancy, the maximum of the
  /// children's, is refreshed here on demand: nothing in this class reads it).
  const octomap::OcTree& tree() const;

 private:
  ObstacleMapConfig config_;
  std::unique_ptr<octomap::OcTree> tree_;
  // Occupied leaves as 48-bit Morton codes of their keys (per level from the root: z, y, x bit),
  // so that ascending order is the depth-first order of octomap's leaf iterator (child 0 first).
  // The tree is never pruned (lazy updates, no prune()), so every leaf is at full depth and
  // only the keys a scan updates can change state.
  // Kept as a sorted vector with the leaves' centres alongside (issue 18): a scan's changes are
  // merged in one pass, and occupiedVoxelCentres() (every ping, the avoidance's cloud) is a copy
  // of contiguous memory instead of a walk over a std::set (8 % of the vehicle manager's CPU in
  // under_ice, perf 2026-12-25).
  std::vector<std::uint64_t> occupied_;
  std::vector<Eigen::Vector3d> centres_;  // centres_[i]: the centre of leaf occupied_[i]
  // Applies a scan: drops the codes of `gone`, adds those of `added` (disjoint sets).
  void mergeOccupied(std::vector<std::uint64_t>* gone, std::vector<std::uint64_t>* added);
  mutable bool inner_stale_ = false;
};

}  // namespace hrov_sonar

#endif  // HROV_SONAR_OBSTACLE_MAP_H
