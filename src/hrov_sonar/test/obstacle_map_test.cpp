#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <octomap/OcTree.h>

#include "hrov_sonar/detection.h"
#include "hrov_sonar/obstacle_map.h"

using namespace hrov_sonar;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// One beam straight ahead (bearing 0, 60 m range) with the given hits, inserted three times
// with the sonar at `at` (NED, level, heading north).
void insertAhead(ObstacleMap& map, const std::vector<double>& hits, const Eigen::Vector3d& at) {
  SonarScan scan;
  scan.max_range_m = 60.0;
  SonarBeam beam;
  beam.bearing_rad = 0.0;
  beam.hit_ranges_m = hits;
  scan.beams.push_back(beam);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = at;
  for (int k = 0; k < 3; ++k) map.insertScan(scan, pose);
}

// A ship hull as an axis-aligned vertical box in NED (x north, y east), all depths.
struct Hull {
  double x0, x1, y0, y1;
  // Horizontal distance from p to the box (0 inside).
  double distance(const Eigen::Vector3d& p) const {
    const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1});
    const double dy = std::max({y0 - p.y(), 0.0, p.y() - y1});
    return std::hypot(dx, dy);
  }
  // First intersection range of a horizontal ray (slab method), or +inf.
  double raycast(double ox, double oy, double dx, double dy) const {
    double tmin = 0.0, tmax = std::numeric_limits<double>::infinity();
    const double o[2] = {ox, oy}, d[2] = {dx, dy}, lo[2] = {x0, y0}, hi[2] = {x1, y1};
    for (int i = 0; i < 2; ++i) {
      if (std::abs(d[i]) < 1e-12) {
        if (o[i] < lo[i] || o[i] > hi[i]) return std::numeric_limits<double>::infinity();
      } else {
        double a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
        if (a > b) std::swap(a, b);
        tmin = std::max(tmin, a);
        tmax = std::min(tmax, b);
      }
    }
    return tmin <= tmax ? tmin : std::numeric_limits<double>::infinity();
  }
};

// Minimal raw-image renderer for this test: a dark noisy water column, a seabed band with
// bright specks, and a 6-row echo at the first hull intersection of every beam.
cv::Mat renderFrame(const Hull& hull, const VehiclePose& v, const SonarMount& m,
                    const SonarImageGeometry& g, std::mt19937& rng) {
  cv::Mat img(g.height, g.width, CV_8UC1);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c)
      img.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(std::min(255.0, std::abs(noise(rng))));
  std::uniform_int_distribution<int> sr(g.height / 2, g.height - 2), sc(1, g.width - 2);
  std::uniform_int_distribution<int> sv(150, 230);
  for (int k = 0; k < 120; ++k) {  // seabed specks: 1-3 px
    const int r = sr(rng), c = sc(rng);
    const auto val = static_cast<std::uint8_t>(sv(rng));
    img.at<std::uint8_t>(r, c) = val;
    if (k % 2) img.at<std::uint8_t>(r, c + 1) = val;
    if (k % 3 == 0) img.at<std::uint8_t>(r + 1, c) = val;
  }
  const Eigen::Isometry3d w_T_s = sonarPoseInWorld(v, m);
  const Eigen::Vector3d o = w_T_s.translation();
  for (int c = 0; c < g.width; ++c) {
    const Eigen::Vector3d dir = w_T_s.linear() * sonarPlanePoint(1.0, g.colToBearing(c));
    const double r_hit = hull.raycast(o.x(), o.y(), dir.x(), dir.y());
    if (!(r_hit < g.max_range_m)) continue;
    const int row0 = static_cast<int>(std::lround(g.rangeToRow(r_hit)));
    for (int r = row0; r < std::min(g.height, row0 + 6); ++r) img.at<std::uint8_t>(r, c) = 240;
    for (int r = row0 + 6; r < g.height; ++r) img.at<std::uint8_t>(r, c) = 0;  // shadow
  }
  return img;
}

}  // namespace

TEST(ObstacleMapConfig, RejectsBadValues) {
  ObstacleMapConfig c;
  c.resolution_m = 0.0;
  EXPECT_THROW(ObstacleMap{c}, std::invalid_argument);
  c = ObstacleMapConfig();
  c.prob_hit = 0.4;
  EXPECT_THROW(ObstacleMap{c}, std::invalid_argument);
  c = ObstacleMapConfig();
  c.prob_miss = 0.6;
  EXPECT_THROW(ObstacleMap{c}, std::invalid_argument);
  c = ObstacleMapConfig();
  c.clamping_min = 0.99;
  EXPECT_THROW(ObstacleMap{c}, std::invalid_argument);
}

TEST(ObstacleMap, ScanWithoutHitsClearsToMaxRangeOnly) {
  ObstacleMap map;
  SonarImageGeometry g;
  g.width = 64;
  g.height = 100;
  g.max_range_m = 20.0;
  DetectionResult empty;
  empty.rows = 100;
  empty.cols = 64;
  VehiclePose v;
  v.z = 3.2;
  const auto stats = map.insertDetection(empty, g, v, SonarMount());
  EXPECT_EQ(stats.hit_voxels, 0u);
  EXPECT_GT(stats.miss_voxels, 0u);
  ASSERT_TRUE(map.occupancy({10.0, 0.0, 3.2}).has_value());
  EXPECT_LT(*map.occupancy({10.0, 0.0, 3.2}), 0.5);
  EXPECT_FALSE(map.occupancy({25.0, 0.0, 3.2}).has_value());   // beyond max range
  EXPECT_FALSE(map.occupancy({10.0, 10.0, 3.2}).has_value());  // outside the 60 deg fan
  EXPECT_TRUE(map.occupiedVoxelCentres().empty());
}

TEST(ObstacleMap, HitClearsBeforeAndNotBehind) {
  ObstacleMapConfig c;
  c.clear_empty_beams = false;
  ObstacleMap map(c);
  insertAhead(map, {20.2, 20.4}, Eigen::Vector3d(0.1, 0.1, 0.1));
  EXPECT_TRUE(map.isOccupied({20.3, 0.1, 0.1}));
  ASSERT_TRUE(map.occupancy({10.0, 0.1, 0.1}).has_value());
  EXPECT_FALSE(map.isOccupied({10.0, 0.1, 0.1}));
  EXPECT_FALSE(map.occupancy({25.0, 0.1, 0.1}).has_value());  // acoustic shadow: unknown
  // scanFromDetection needs pixels.
  DetectionResult res;
  res.rows = 10;
  res.cols = 10;
  Obstacle o;
  o.area_px = 12;
  res.obstacles.push_back(o);
  SonarImageGeometry g;
  g.width = 10;
  g.height = 10;
  EXPECT_THROW(scanFromDetection(res, g), std::invalid_argument);
  g.width = 11;
  EXPECT_THROW(scanFromDetection(res, g), std::invalid_argument);
}

TEST(ObstacleMap, PassByShipMarksHullNotOpenWater) {
  const Hull hull{35.0, 41.0, -10.0, 10.0};  // broadside ahead of the track
  SonarImageGeometry g;
  g.width = 512;
  g.height = 600;
  g.max_range_m = 60.0;
  SonarMount mount;
  mount.offset_frd = Eigen::Vector3d(0.3, 0.0, 0.2);
  ObstacleDetector det;
  ObstacleMap map;
  std::mt19937 rng(5);
  int frames_with_hull = 0;
  for (int k = 0; k <= 20; ++k) {
    VehiclePose v;
    v.x = k * 1.0;
    v.y = 0.0;
    v.z = 5.0;
    v.yaw = 0.0;
    const cv::Mat img = renderFrame(hull, v, mount, g, rng);
    const auto res = det.detect(img, g.max_range_m, g.fov_rad);
    ASSERT_TRUE(res.ok()) << "frame " << k << ": " << res.message;
    if (!res.obstacles.empty()) ++frames_with_hull;
    map.insertDetection(res, g, v, mount);
  }
  EXPECT_GE(frames_with_hull, 20);
  const double z = 5.2;  // the sonar plane (vehicle depth + mount offset)
  // Every occupied voxel lies on / just behind the hull surface.
  const auto occupied = map.occupiedVoxelCentres();
  ASSERT_FALSE(occupied.empty());
  for (const auto& p : occupied) {
    EXPECT_LT(hull.distance(p), 1.0) << p.transpose();
    EXPECT_NEAR(p.z(), z, 0.3);
  }
  // The visible face x = 35, |y| <= 8 (inside the 60 deg fan from the track) is marked.
  int face = 0, face_occ = 0;
  for (double y = -7.75; y <= 7.75; y += 0.5) {
    ++face;
    if (map.isOccupied({35.25, y, z})) ++face_occ;
  }
  EXPECT_GE(face_occ, face * 9 / 10) << face_occ << " of " << face;
  // Open water between the track and the hull: observed, and free.
  int water = 0, water_free = 0;
  for (double x = 24.25; x <= 33.0; x += 0.5) {
    for (double y = -3.75; y <= 3.75; y += 0.5) {
      ++water;
      const auto occ = map.occupancy({x, y, z});
      if (occ && *occ < 0.5) ++water_free;
    }
  }
  EXPECT_EQ(water_free, water);
  // Sector query from the last pose: the hull is ~15 m ahead, nothing astern.
  SectorQuery q;
  q.bearing_min_rad = -30 * kDeg;
  q.bearing_max_rad = 30 * kDeg;
  q.range_max_m = 40.0;
  const auto ahead = map.querySector({20.0, 0.0, z}, 0.0, q);
  ASSERT_TRUE(ahead.has_closest);
  EXPECT_NEAR(ahead.closest_range_m, 15.0, 0.6);
  EXPECT_NEAR(ahead.closest_bearing_rad, 0.0, 3 * kDeg);
  EXPECT_GT(ahead.occupied_voxels, 20u);
  q.bearing_min_rad = 150 * kDeg;
  q.bearing_max_rad = 210 * kDeg;
  EXPECT_EQ(map.querySector({20.0, 0.0, z}, 0.0, q).occupied_voxels, 0u);
  // Heading east, the hull is on the port side (negative bearing).
  q.bearing_min_rad = -100 * kDeg;
  q.bearing_max_rad = -80 * kDeg;
  const auto port = map.querySector({20.0, 0.0, z}, 90 * kDeg, q);
  ASSERT_TRUE(port.has_closest);
  EXPECT_NEAR(port.closest_bearing_rad, -90 * kDeg, 5 * kDeg);

  // .bt round trip.
  const std::string path = ::testing::TempDir() + "hrov_sonar_map_test.bt";
  map.saveBinary(path);
  octomap::OcTree loaded(0.1);
  ASSERT_TRUE(loaded.readBinary(path));
  EXPECT_DOUBLE_EQ(loaded.getResolution(), 0.5);
  std::size_t loaded_occ = 0;
  for (auto it = loaded.begin_leafs(); it != loaded.end_leafs(); ++it)
    if (loaded.isNodeOccupied(*it)) loaded_occ += 1;
  EXPECT_GT(loaded_occ, 0u);
  std::remove(path.c_str());
  EXPECT_THROW(map.saveBinary("/nonexistent_dir_hrov/x.bt"), std::runtime_error);
  EXPECT_THROW(map.querySector({0, 0, 0}, 0.0, SectorQuery{0.0, 1.0, 5.0, 1.0, 1.0}),
               std::invalid_argument);
}

TEST(ObstacleMap, OccupiedListMatchesTheTreeAfterEveryScan) {
  // occupiedVoxelCentres() is kept up to date from the keys each scan updates; it must equal,
  // in content and order, a walk over every leaf of the tree (what it was computed from before),
  // also when hits are later cleared (an obstacle that moves away) and around the map origin
  // (negative coordinates). tree() must also have up-to-date inner nodes: the root holds the
  // largest log-odds of all leaves (inner occupancy = max of the children).
  ObstacleMap map;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::size_t max_occupied = 0, erased = 0, prev = 0;
  for (int k = 0; k < 60; ++k) {
    SonarScan scan;
    scan.max_range_m = 30.0;
    // An obstacle that is there for the first 30 scans and gone after (its voxels get cleared),
    // plus random hits, from a pose moving around the origin.
    for (int b = 0; b < 128; ++b) {
      SonarBeam beam;
      beam.bearing_rad = (-60.0 + 120.0 * b / 127.0) * kDeg;
      if (k < 30 && b > 40 && b < 90) beam.hit_ranges_m.push_back(12.0 + 0.05 * b);
      if (u01(rng) < 0.1) beam.hit_ranges_m.push_back(30.0 * u01(rng));
      scan.beams.push_back(beam);
    }
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(-5.0 + 0.2 * k, 3.0 - 0.1 * k, 2.0);
    pose.linear() = Eigen::AngleAxisd(0.02 * k - 0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    map.insertScan(scan, pose);
    const std::vector<Eigen::Vector3d> got = map.occupiedVoxelCentres();
    const octomap::OcTree& tree = map.tree();
    std::vector<Eigen::Vector3d> walk;
    float max_log_odds = -1e9f;
    for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
      ASSERT_EQ(it.getDepth(), tree.getTreeDepth()) << "pruned leaf";
      max_log_odds = std::max(max_log_odds, it->getLogOdds());
      if (tree.isNodeOccupied(*it))
        walk.emplace_back(it.getCoordinate().x(), it.getCoordinate().y(), it.getCoordinate().z());
    }
    ASSERT_EQ(got.size(), walk.size()) << "scan " << k;
    for (std::size_t i = 0; i < got.size(); ++i)
      ASSERT_EQ(got[i], walk[i]) << "scan " << k << ", voxel " << i;
    EXPECT_EQ(tree.getRoot()->getLogOdds(), max_log_odds) << "scan " << k;
    max_occupied = std::max(max_occupied, got.size());
    if (got.size() < prev) erased += prev - got.size();
    prev = got.size();
  }
  EXPECT_GT(max_occupied, 50u);
  EXPECT_GT(erased, 20u);  // the vanished obstacle's voxels were cleared again
  map.clear();
  EXPECT_TRUE(map.occupiedVoxelCentres().empty());
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

TEST(ObstacleMap, SavedFileIsInTheEnuMapFrameAndNeedsAnAbsolutePath) {
  // A hit 20.3 m north, 4.1 m east, at 23.2 m depth (NED). The .bt file is in map (ENU):
  // the voxel is at x = 4.1 (east), y = 20.3 (north), z = -23.2 (below the surface).
  ObstacleMapConfig c;
  c.clear_empty_beams = false;
  ObstacleMap map(c);
  insertAhead(map, {20.2}, Eigen::Vector3d(0.1, 4.1, 23.2));
  const Eigen::Vector3d hit_ned(20.3, 4.1, 23.2), free_ned(10.0, 4.1, 23.2);
  ASSERT_TRUE(map.isOccupied(hit_ned));
  const std::string path = ::testing::TempDir() + "hrov_sonar_map_enu_test.bt";
  map.saveBinary(path);
  octomap::OcTree loaded(0.1);
  ASSERT_TRUE(loaded.readBinary(path));
  std::remove(path.c_str());
  const auto enu = [](const Eigen::Vector3d& n) { return octomap::point3d(n.y(), n.x(), -n.z()); };
  const octomap::OcTreeNode* hit = loaded.search(enu(hit_ned));
  ASSERT_NE(hit, nullptr) << "no voxel at the ENU position of the hit";
  EXPECT_TRUE(loaded.isNodeOccupied(hit));
  const octomap::OcTreeNode* fr = loaded.search(enu(free_ned));
  ASSERT_NE(fr, nullptr);
  EXPECT_FALSE(loaded.isNodeOccupied(fr));
  EXPECT_EQ(loaded.search(octomap::point3d(hit_ned.x(), hit_ned.y(), hit_ned.z())), nullptr)
      << "the NED position (above the surface in ENU) holds a voxel: the file is not ENU";
  // as many occupied leaves as the map (at full resolution)
  loaded.expand();
  std::size_t occ = 0;
  for (auto it = loaded.begin_leafs(); it != loaded.end_leafs(); ++it)
    occ += loaded.isNodeOccupied(*it) ? 1 : 0;
  EXPECT_EQ(occ, map.occupiedVoxelCentres().size());
  // a relative path is refused, naming it
  try {
    map.saveBinary("octomap.bt");
    FAIL() << "a relative path was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'octomap.bt' is relative"), std::string::npos)
        << e.what();
  }
}
