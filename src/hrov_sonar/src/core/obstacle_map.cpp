#include "hrov_sonar/obstacle_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <octomap/OcTree.h>

#include "hrov_common/angles.h"

namespace hrov_sonar {

namespace {

// Morton code of a key: one 3-bit digit (z, y, x) per tree level, the root's first. Ascending
// codes are the order in which octomap's leaf iterator visits full-depth leaves (it pushes the
// children 7..0 on a stack, so child 0 = lower x, y, z comes first; child index bit 0 = x,
// bit 1 = y, bit 2 = z, octomap::computeChildIdx).
std::uint64_t mortonCode(const octomap::OcTreeKey& k) {
  std::uint64_t code = 0;
  for (int b = 15; b >= 0; --b)
    code = (code << 3) | (static_cast<std::uint64_t>((k.k[2] >> b) & 1u) << 2) |
           (static_cast<std::uint64_t>((k.k[1] >> b) & 1u) << 1) | ((k.k[0] >> b) & 1u);
  return code;
}

octomap::OcTreeKey keyOfMorton(std::uint64_t code) {
  octomap::OcTreeKey k(0, 0, 0);
  for (int b = 0; b < 16; ++b) {
    const unsigned digit = static_cast<unsigned>((code >> (3 * b)) & 7u);
    k.k[0] = static_cast<octomap::key_type>(k.k[0] | ((digit & 1u) << b));
    k.k[1] = static_cast<octomap::key_type>(k.k[1] | (((digit >> 1) & 1u) << b));
    k.k[2] = static_cast<octomap::key_type>(k.k[2] | (((digit >> 2) & 1u) << b));
  }
  return k;
}

octomap::point3d toOcto(const Eigen::Vector3d& p) {
  return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                          static_cast<float>(p.z()));
}

// Calls f(centre) for every resolution-sized cell of a (possibly pruned) leaf.
template <typename F>
void forEachCell(const octomap::point3d& centre, double leaf_size, double res, F&& f) {
  const int n = std::max(1, static_cast<int>(std::lround(leaf_size / res)));
  if (n == 1) {
    f(Eigen::Vector3d(centre.x(), centre.y(), centre.z()));
    return;
  }
  const double start = -0.5 * leaf_size + 0.5 * res;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        f(Eigen::Vector3d(centre.x() + start + i * res, centre.y() + start + j * res,
                          centre.z() + start + k * res));
}

}  // namespace

void ObstacleMapConfig::validate() const {
  auto prob = [](double v, const char* name) {
    if (!(v > 0.0 && v < 1.0))
      throw std::invalid_argument(std::string("ObstacleMapConfig.") + name +
                                  " must be in (0, 1), got " + std::to_string(v));
  };
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m))
    throw std::invalid_argument("ObstacleMapConfig.resolution_m must be finite and > 0, got " +
                                std::to_string(resolution_m));
  prob(prob_hit, "prob_hit");
  prob(prob_miss, "prob_miss");
  prob(clamping_min, "clamping_min");
  prob(clamping_max, "clamping_max");
  prob(occupancy_threshold, "occupancy_threshold");
  if (prob_hit <= 0.5)
    throw std::invalid_argument(
        "ObstacleMapConfig.prob_hit must be > 0.5 (a hit must raise "
        "the occupancy), got " +
        std::to_string(prob_hit));
  if (prob_miss >= 0.5)
    throw std::invalid_argument(
        "ObstacleMapConfig.prob_miss must be < 0.5 (a miss must lower "
        "the occupancy), got " +
        std::to_string(prob_miss));
  if (clamping_min >= clamping_max)
    throw std::invalid_argument("ObstacleMapConfig.clamping_min must be < clamping_max");
  if (occupancy_threshold <= clamping_min || occupancy_threshold >= clamping_max)
    throw std::invalid_argument(
        "ObstacleMapConfig.occupancy_threshold must lie between clamping_min and clamping_max");
  if (clear_beam_stride < 1)
    throw std::invalid_argument("ObstacleMapConfig.clear_beam_stride must be >= 1, got " +
                                std::to_string(clear_beam_stride));
}

SonarScan scanFromDetection(const DetectionResult& result, const SonarImageGeometry& g) {
  g.validate();
  if (result.rows != 0 && (result.rows != g.height || result.cols != g.width))
    throw std::invalid_argument("scanFromDetection: geometry " + std::to_string(g.height) + "x" +
                                std::to_string(g.width) + " does not match the detection's " +
                                std::to_string(result.rows) + "x" + std::to_string(result.cols) +
                                " image");
  SonarScan scan;
  scan.max_range_m = g.max_range_m;
  scan.beams.resize(static_cast<std::size_t>(g.width));
  for (int c = 0; c < g.width; ++c)
    scan.beams[static_cast<std::size_t>(c)].bearing_rad = g.colToBearing(c);
  for (const auto& o : result.obstacles) {
    if (o.area_px > 0 && o.pixels.empty())
      throw std::invalid_argument(
          "scanFromDetection: obstacles carry no pixels; enable "
          "DetectorConfig::keep_obstacle_pixels");
    for (const auto& px : o.pixels) {
      if (px.col < 0 || px.col >= g.width || px.row < 0 || px.row >= g.height)
        throw std::invalid_argument("scanFromDetection: obstacle pixel outside the image");
      scan.beams[static_cast<std::size_t>(px.col)].hit_ranges_m.push_back(g.rowToRange(px.row));
    }
  }
  return scan;
}

ObstacleMap::ObstacleMap(const ObstacleMapConfig& config) : config_(config) {
  config_.validate();
  tree_ = std::make_unique<octomap::OcTree>(config_.resolution_m);
  tree_->setProbHit(config_.prob_hit);
  tree_->setProbMiss(config_.prob_miss);
  tree_->setClampingThresMin(config_.clamping_min);
  tree_->setClampingThresMax(config_.clamping_max);
  tree_->setOccupancyThres(config_.occupancy_threshold);
}

ObstacleMap::~ObstacleMap() = default;

ScanInsertStats ObstacleMap::insertScan(const SonarScan& scan,
                                        const Eigen::Isometry3d& world_T_sonar) {
  if (!(scan.max_range_m > 0.0) || !std::isfinite(scan.max_range_m))
    throw std::invalid_argument("ObstacleMap::insertScan: max_range_m must be finite and > 0");
  if (!world_T_sonar.matrix().allFinite())
    throw std::invalid_argument("ObstacleMap::insertScan: sonar pose is not finite");
  const octomap::point3d origin = toOcto(world_T_sonar.translation());
  octomap::KeySet free_cells, occupied_cells;
  octomap::KeyRay ray;
  ScanInsertStats stats;
  for (std::size_t b = 0; b < scan.beams.size(); ++b) {
    const SonarBeam& beam = scan.beams[b];
    if (!std::isfinite(beam.bearing_rad))
      throw std::invalid_argument("ObstacleMap::insertScan: beam bearing is not finite");
    double first = std::numeric_limits<double>::infinity();
    bool any = false;
    for (double r : beam.hit_ranges_m) {
      if (!std::isfinite(r) || r < 0.0 || r > scan.max_range_m) continue;
      any = true;
      first = std::min(first, r);
      // Eq. (6.2): the pixel lies on the sonar plane phi = 0.
      octomap::OcTreeKey key;
      if (tree_->coordToKeyChecked(toOcto(world_T_sonar * sonarPlanePoint(r, beam.bearing_rad)),
                                   key))
        occupied_cells.insert(key);
    }
    if (any) ++stats.beams_with_hits;
    const bool clear = any || (config_.clear_empty_beams &&
                               b % static_cast<std::size_t>(config_.clear_beam_stride) == 0);
    if (!clear) continue;
    const double clear_to = any ? first : scan.max_range_m;
    const octomap::point3d end =
        toOcto(world_T_sonar * sonarPlanePoint(clear_to, beam.bearing_rad));
    if (tree_->computeRayKeys(origin, end, ray))  // end voxel excluded
      free_cells.insert(ray.begin(), ray.end());
  }
  for (const auto& k : occupied_cells) free_cells.erase(k);  // occupied wins
  // Lazy updates (no pruning, inner nodes refreshed only when tree() is asked for). A miss can
  // only turn an occupied leaf free, a hit only a free or new leaf occupied.
  std::vector<std::uint64_t> gone, added;
  for (const auto& k : free_cells) {
    const octomap::OcTreeNode* n = tree_->updateNode(k, false, true);
    if (!occupied_.empty() && !tree_->isNodeOccupied(n)) gone.push_back(mortonCode(k));
  }
  for (const auto& k : occupied_cells) {
    const octomap::OcTreeNode* n = tree_->updateNode(k, true, true);
    if (tree_->isNodeOccupied(n)) added.push_back(mortonCode(k));
  }
  mergeOccupied(&gone, &added);
  inner_stale_ = true;
  stats.hit_voxels = occupied_cells.size();
  stats.miss_voxels = free_cells.size();
  return stats;
}

ScanInsertStats ObstacleMap::insertDetection(const DetectionResult& result,
                                             const SonarImageGeometry& geometry,
                                             const VehiclePose& vehicle, const SonarMount& mount) {
  return insertScan(scanFromDetection(result, geometry), sonarPoseInWorld(vehicle, mount));
}

void ObstacleMap::mergeOccupied(std::vector<std::uint64_t>* gone,
                                std::vector<std::uint64_t>* added) {
  // Only leaves that were occupied can go; a leaf counts once.
  if (added->empty() && (gone->empty() || occupied_.empty())) return;
  std::sort(gone->begin(), gone->end());
  std::sort(added->begin(), added->end());
  const unsigned depth = tree_->getTreeDepth();
  const auto centre = [&](std::uint64_t code) {
    // The same float centre as the leaf iterator's getCoordinate() (keyToCoord at full depth).
    const octomap::point3d c = tree_->keyToCoord(keyOfMorton(code), depth);
    return Eigen::Vector3d(c.x(), c.y(), c.z());
  };
  std::vector<std::uint64_t> codes;
  std::vector<Eigen::Vector3d> centres;
  codes.reserve(occupied_.size() + added->size());
  centres.reserve(occupied_.size() + added->size());
  std::size_t i = 0, j = 0, g = 0;
  const std::size_t n = occupied_.size(), m = added->size();
  while (i < n || j < m) {
    if (j == m || (i < n && occupied_[i] < (*added)[j])) {
      while (g < gone->size() && (*gone)[g] < occupied_[i]) ++g;
      if (g == gone->size() || (*gone)[g] != occupied_[i]) {
        codes.push_back(occupied_[i]);
        centres.push_back(centres_[i]);
      }
      ++i;
    } else if (i == n || (*added)[j] < occupied_[i]) {
      if (codes.empty() || codes.back() != (*added)[j]) {
        codes.push_back((*added)[j]);
        centres.push_back(centre((*added)[j]));
      }
      ++j;
    } else {  // occupied already and hit again (not in gone: the sets are disjoint)
      codes.push_back(occupied_[i]);
      centres.push_back(centres_[i]);
      ++i;
      ++j;
    }
  }
  occupied_.swap(codes);
  centres_.swap(centres);
}

std::vector<Eigen::Vector3d> ObstacleMap::occupiedVoxelCentres() const { return centres_; }

const octomap::OcTree& ObstacleMap::tree() const {
  if (inner_stale_) {
    tree_->updateInnerOccupancy();
    inner_stale_ = false;
  }
  return *tree_;
}

std::optional<double> ObstacleMap::occupancy(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) throw std::invalid_argument("ObstacleMap::occupancy: point is not finite");
  const octomap::OcTreeNode* n = tree_->search(toOcto(p));
  if (n == nullptr) return std::nullopt;
  return n->getOccupancy();
}

bool ObstacleMap::isOccupied(const Eigen::Vector3d& p) const {
  const auto o = occupancy(p);
  return o.has_value() && *o > tree_->getOccupancyThres();
}

SectorResult ObstacleMap::querySector(const Eigen::Vector3d& pos, double heading,
                                      const SectorQuery& q) const {
  if (!pos.allFinite() || !std::isfinite(heading))
    throw std::invalid_argument("ObstacleMap::querySector: pose is not finite");
  if (!(q.range_max_m > q.range_min_m) || q.range_min_m < 0.0 || !std::isfinite(q.range_max_m))
    throw std::invalid_argument("ObstacleMap::querySector: need 0 <= range_min_m < range_max_m");
  if (!(q.bearing_max_rad >= q.bearing_min_rad) || !std::isfinite(q.bearing_min_rad) ||
      !std::isfinite(q.bearing_max_rad))
    throw std::invalid_argument(
        "ObstacleMap::querySector: need bearing_min_rad <= bearing_max_rad");
  if (!(q.half_height_m >= 0.0))
    throw std::invalid_argument("ObstacleMap::querySector: half_height_m must be >= 0");
  SectorResult out;
  const double res = tree_->getResolution();
  const double hz = q.half_height_m + 0.5 * res;
  const double rmax = q.range_max_m + res;
  const octomap::point3d bmin(static_cast<float>(pos.x() - rmax),
                              static_cast<float>(pos.y() - rmax), static_cast<float>(pos.z() - hz));
  const octomap::point3d bmax(static_cast<float>(pos.x() + rmax),
                              static_cast<float>(pos.y() + rmax), static_cast<float>(pos.z() + hz));
  const bool full_circle = q.bearing_max_rad - q.bearing_min_rad >= 2.0 * hrov::kPi;
  const double mid = 0.5 * (q.bearing_min_rad + q.bearing_max_rad);
  const double half = 0.5 * (q.bearing_max_rad - q.bearing_min_rad);
  for (auto it = tree_->begin_leafs_bbx(bmin, bmax), end = tree_->end_leafs_bbx(); it != end;
       ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    forEachCell(it.getCoordinate(), it.getSize(), res, [&](const Eigen::Vector3d& c) {
      if (std::abs(c.z() - pos.z()) > hz) return;
      const double dx = c.x() - pos.x(), dy = c.y() - pos.y();
      const double range = std::hypot(dx, dy);
      if (range < q.range_min_m || range > q.range_max_m) return;
      const double bearing = hrov::wrapPi(std::atan2(dy, dx) - heading);  // NED: + to starboard
      if (!full_circle && std::abs(hrov::wrapPi(bearing - mid)) > half) return;
      ++out.occupied_voxels;
      if (!out.has_closest || range < out.closest_range_m) {
        out.has_closest = true;
        out.closest_range_m = range;
        out.closest_bearing_rad = bearing;
        out.closest_ned = c;
      }
    });
  }
  return out;
}

void ObstacleMap::saveBinary(const std::string& path) const {
  if (path.empty()) throw std::runtime_error("ObstacleMap::saveBinary: empty file name");
  if (path.front() != '/')
    throw std::runtime_error(
        "ObstacleMap::saveBinary: path '" + path +
        "' is relative; give an absolute path (a relative one would depend on the process's "
        "working directory, ~/.ros for a ROS node)");
  // The file is in the ROS map frame (ENU), as the markers and the cloud are: octovis,
  // octomap_server and RViz read it without a frame of their own. NED -> ENU swaps x and y
  // and mirrors z; on OctoMap's grid (key = floor(c / res) + 2^15) the mirror of key k is
  // 2^16 - 1 - k, so every voxel maps onto exactly one voxel and keeps its log-odds.
  octomap::OcTree ned(tree());
  ned.expand();  // every leaf at full depth (the map is never pruned; this makes it certain)
  octomap::OcTree enu(ned.getResolution());
  enu.setOccupancyThres(ned.getOccupancyThres());
  enu.setProbHit(ned.getProbHit());
  enu.setProbMiss(ned.getProbMiss());
  enu.setClampingThresMin(ned.getClampingThresMin());
  enu.setClampingThresMax(ned.getClampingThresMax());
  for (auto it = ned.begin_leafs(); it != ned.end_leafs(); ++it) {
    const octomap::OcTreeKey k = it.getKey();
    const octomap::OcTreeKey e(k.k[1], k.k[0], static_cast<octomap::key_type>(0xFFFFu - k.k[2]));
    enu.setNodeValue(e, it->getLogOdds(), true);
  }
  enu.updateInnerOccupancy();
  if (!enu.writeBinary(path))
    throw std::runtime_error("ObstacleMap::saveBinary: cannot write '" + path + "'");
}

void ObstacleMap::clear() {
  tree_->clear();
  occupied_.clear();
  centres_.clear();
  inner_stale_ = false;
}

std::size_t ObstacleMap::numLeaves() const { return tree_->getNumLeafNodes(); }

}  // namespace hrov_sonar
