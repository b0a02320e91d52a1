// Forward-looking sonar simulator: image geometry (eq. 6.5 / column layout of section 6.1),
// shadows, water column, seabed specks, display fan, determinism, moving obstacles.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "hrov_common/angles.h"
#include "hrov_common/frames.h"
#include "hrov_sim/sonar_sim.h"

using namespace hrov_sim;

namespace {

World deepWorld() {
  World w = World::loadString("name: deep\nseabed: {depth_m: 500, scatterer_density: 0}\n");
  return w;
}

// Leading edge (first row with signal) and intensity-weighted column centroid of the pixels
// above thr.
bool blob(const cv::Mat& raw, int thr, int* first_row, double* col) {
  double sw = 0, sc = 0;
  *first_row = -1;
  for (int r = 0; r < raw.rows; ++r)
    for (int c = 0; c < raw.cols; ++c) {
      const int v = raw.at<uchar>(r, c);
      if (v < thr) continue;
      if (*first_row < 0) *first_row = r;
      sw += v;
      sc += v * c;
    }
  if (sw <= 0) return false;
  *col = sc / sw;
  return true;
}

}  // namespace

TEST(SonarSim, ConfigValidatedAndPingBoundedByTravelTime) {
  SonarSimulator s;
  EXPECT_NEAR(s.minPingPeriod(), 2 * 60.0 / 1500.0, 1e-12);
  EXPECT_GE(s.pingPeriod(), s.minPingPeriod());
  SonarConfig c;
  c.ping_rate_hz = 13.0;  // > c / 2R = 12.5 Hz
  EXPECT_THROW(SonarSimulator{c}, std::invalid_argument);
  c = SonarConfig();
  c.beams = 0;
  EXPECT_THROW(SonarSimulator{c}, std::invalid_argument);
  c = SonarConfig();
  c.rays_per_beam = 1;
  EXPECT_THROW(SonarSimulator{c}, std::invalid_argument);
  EXPECT_NEAR(s.beamAzimuth(0), -30 * hrov::kDegToRad, 1e-12);
  EXPECT_NEAR(s.beamAzimuth(256), 0.0, 1e-12);
  EXPECT_NEAR(s.rowRange(256), 30.0, 1e-12);  // eq. (6.5)
  VehiclePose bad;
  bad.yaw = std::nan("");
  EXPECT_THROW(s.render(deepWorld(), bad, 0, 1), std::invalid_argument);
}

TEST(SonarSim, SphereAppearsAtItsRangeAndBearing) {
  SonarConfig cfg;
  cfg.mount_tilt_deg = 0;
  const SonarSimulator sim(cfg);
  for (double bearing_deg : {-20.0, 0.0, 10.0}) {
    for (double range : {12.0, 30.0, 48.0}) {
      World w = deepWorld();
      VehiclePose pose;
      pose.position_ned = {5, -3, 20};
      pose.yaw = 30 * hrov::kDegToRad;
      const Eigen::Vector3d o =
          pose.position_ned + hrov::rotationNedFrd(0, 0, pose.yaw) * cfg.mount_frd;
      const double az = pose.yaw + bearing_deg * hrov::kDegToRad;
      Obstacle sph;
      sph.name = "ball";
      sph.type = Obstacle::Type::kSphere;
      sph.radius = 1.0;
      sph.center_ned = o + (range + sph.radius) * Eigen::Vector3d(std::cos(az), std::sin(az), 0);
      w.obstacles.push_back(sph);
      const SonarFrame f = sim.render(w, pose, 0, 3);
      ASSERT_EQ(f.raw.rows, 512);
      ASSERT_EQ(f.raw.cols, 512);
      int row;
      double col;
      ASSERT_TRUE(blob(f.raw, 120, &row, &col)) << bearing_deg << " " << range;
      const double want_row = range * cfg.rows / cfg.max_range_m;  // eq. (6.5)
      const double want_col =
          bearing_deg / (cfg.fov_azimuth_deg / cfg.beams) + cfg.beams / 2.0;  // section 6.1
      EXPECT_NEAR(row, want_row, 1.0) << bearing_deg << " " << range;
      EXPECT_NEAR(col, want_col, 1.0) << bearing_deg << " " << range;
      // Ground truth of the centre beam.
      const BeamTruth& bt = f.truth[static_cast<int>(std::lround(want_col))];
      EXPECT_NEAR(bt.obstacle_range_m, range, 0.05);
      EXPECT_EQ(bt.obstacle, 0);
      EXPECT_NEAR(bt.bearing_rad * hrov::kRadToDeg, bearing_deg, 0.06);
    }
  }
}

TEST(SonarSim, WaterColumnNearZero) {
  const SonarSimulator sim;
  VehiclePose pose;
  pose.position_ned = {0, 0, 20};
  const SonarFrame f = sim.render(deepWorld(), pose, 0, 11);
  EXPECT_LT(cv::mean(f.raw)[0], 1.5);
  EXPECT_LT(cv::countNonZero(f.raw > 40), f.raw.total() / 1000);
  for (const BeamTruth& bt : f.truth) EXPECT_TRUE(std::isinf(bt.first_range_m));
}

TEST(SonarSim, WallCastsAnAcousticShadow) {
  const SonarSimulator sim;
  World open = World::loadString("name: s\nseabed: {depth_m: 24, scatterer_density: 0.05}\n");
  World wall = open;
  Obstacle b;
  b.name = "wall";
  b.type = Obstacle::Type::kBox;
  b.center_ned = {21, 0, 12};
  b.size = {2, 60, 24};
  wall.obstacles.push_back(b);
  VehiclePose pose;
  pose.position_ned = {0, 0, 20};
  const SonarFrame fo = sim.render(open, pose, 0, 5);
  const SonarFrame fw = sim.render(wall, pose, 0, 5);
  const int wall_row = static_cast<int>(20.0 * 512 / 60);
  const cv::Rect behind(0, wall_row + 30, 512, 512 - wall_row - 30);
  const double open_mean = cv::mean(fo.raw(behind))[0], wall_mean = cv::mean(fw.raw(behind))[0];
  EXPECT_GT(open_mean, 5.0);  // the seabed is seen without the wall
  EXPECT_LT(wall_mean, 1.5);  // and nothing behind the wall
  // The wall itself is bright across the whole fan, at its range (20 m - mount) / cos(bearing).
  const SonarConfig& c = sim.config();
  for (int b = 0; b < c.beams; ++b) {
    const double r = (20.0 - c.mount_frd.x()) / std::cos(sim.beamAzimuth(b));
    const int row = static_cast<int>(std::lround(r * c.rows / c.max_range_m));
    double mx;
    cv::minMaxLoc(fw.raw(cv::Rect(b, row - 3, 1, 7)), nullptr, &mx);
    EXPECT_GT(mx, 150) << "beam " << b;
    if (mx <= 150) break;
  }
}

TEST(SonarSim, SeabedGivesSmallBrightSpecks) {
  const SonarSimulator sim;
  World w = World::loadString("name: s\nseabed: {depth_m: 24, scatterer_density: 0.02}\n");
  VehiclePose pose;
  pose.position_ned = {0, 0, 21};  // 3 m altitude
  const SonarFrame f = sim.render(w, pose, 0, 7);
  cv::Mat bin = f.raw > 150, labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(bin, labels, stats, centroids, 8);
  int small = 0, large = 0;
  for (int i = 1; i < n; ++i) (stats.at<int>(i, cv::CC_STAT_AREA) < 20 ? small : large)++;
  EXPECT_GT(small, 30) << "specks";  // the N20 > 30 regime of section 6.2.1
  EXPECT_LT(large, small / 3);
  // Upper rows (water column before the seabed is reached) stay dark.
  EXPECT_LT(cv::mean(f.raw(cv::Rect(0, 5, 512, 20)))[0], 2.0);
}

TEST(SonarSim, DisplayFanBlackOutside) {
  const SonarSimulator sim;
  const cv::Mat raw(512, 512, CV_8UC1, cv::Scalar(200));
  const cv::Mat fan = sim.displayImage(raw);
  ASSERT_EQ(fan.cols, 600);
  ASSERT_EQ(fan.rows, 504);
  ASSERT_EQ(fan.type(), CV_8UC3);
  const cv::Mat mask = sim.displayMask();
  cv::Mat grey;
  cv::cvtColor(fan, grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::countNonZero(grey & ~mask), 0);                            // black outside the fan
  EXPECT_EQ(cv::countNonZero((grey > 0) & mask), cv::countNonZero(mask));  // lit inside
  EXPECT_EQ(mask.at<uchar>(500, 300), 255);  // apex at the bottom centre: narrow there
  EXPECT_EQ(mask.at<uchar>(500, 295), 0);
  EXPECT_EQ(mask.at<uchar>(0, 0), 0);
  EXPECT_EQ(mask.at<uchar>(503, 10), 0);
  EXPECT_EQ(mask.at<uchar>(2, 300), 255);  // top of the arc, centre
  // Edges at +-30 deg: 200 px from the apex.
  const double r = 200;
  EXPECT_EQ(mask.at<uchar>(503 - int(r * std::cos(0.5)), 300 + int(r * std::sin(0.5))), 255);
  EXPECT_EQ(mask.at<uchar>(503 - int(r * std::cos(0.56)), 300 + int(r * std::sin(0.56))), 0);
  EXPECT_THROW(sim.displayImage(cv::Mat(10, 10, CV_8UC1)), std::invalid_argument);
}

TEST(SonarSim, DisplayFanEqualsTheDirectRemap) {
  // displayImage uses precomputed fixed-point maps (and in-range sources outside the fan); it
  // must give exactly the image of the direct definition: cv::remap with the float polar maps
  // of the fan (displayMaps: outside at (-1, -1), i.e. the constant border), the palette,
  // black outside. (The fan geometry itself: DisplayFanBlackOutside.)
  const SonarSimulator sim;
  const SonarConfig& cfg = sim.config();
  const int W = cfg.display_width;
  cv::Mat mx, my;
  sim.displayMaps(&mx, &my);
  const cv::Mat mask = mx >= 0.0f;
  EXPECT_EQ(cv::countNonZero(mask), cv::countNonZero(my >= 0.0f));
  ASSERT_EQ(cv::countNonZero(mask != sim.displayMask()), 0);
  // The palette, read back from uniform images (a uniform source interpolates to itself).
  std::vector<cv::Vec3b> palette(256);
  for (int level = 0; level < 256; ++level)
    palette[level] = sim.displayImage(cv::Mat(cfg.rows, cfg.beams, CV_8UC1, cv::Scalar(level)))
                         .at<cv::Vec3b>(2, W / 2);
  EXPECT_NE(palette[255], cv::Vec3b(0, 0, 0));
  cv::RNG rng(3);
  for (int k = 0; k < 4; ++k) {
    cv::Mat raw(cfg.rows, cfg.beams, CV_8UC1);
    rng.fill(raw, cv::RNG::UNIFORM, 0, 256);
    if (k == 1) raw.setTo(0);
    if (k == 2) raw(cv::Rect(0, 0, cfg.beams / 2, cfg.rows)).setTo(255);  // a sharp edge
    if (k == 3) raw.row(cfg.rows - 1).setTo(255);                         // the fan's rim
    cv::Mat fan;
    cv::remap(raw, fan, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
    const cv::Mat got = sim.displayImage(raw);
    int diff = 0;
    for (int y = 0; y < got.rows; ++y)
      for (int x = 0; x < got.cols; ++x) {
        const cv::Vec3b expected =
            mask.at<uchar>(y, x) ? palette[fan.at<uchar>(y, x)] : cv::Vec3b(0, 0, 0);
        diff += got.at<cv::Vec3b>(y, x) != expected;
      }
    EXPECT_EQ(diff, 0) << "image " << k;
  }
}

TEST(SonarSim, DeterministicForASeed) {
  const SonarSimulator sim;
  const World w = World::loadFile(std::string(HROV_SIM_WORLDS_DIR) + "/wreck_site.yaml");
  VehiclePose pose;
  pose.position_ned = {30, 20, 25};
  pose.yaw = 35 * hrov::kDegToRad;
  const SonarFrame a = sim.render(w, pose, 0, 42), b = sim.render(w, pose, 0, 42),
                   c = sim.render(w, pose, 0, 43);
  EXPECT_EQ(cv::countNonZero(a.raw != b.raw), 0);
  EXPECT_GT(cv::countNonZero(a.raw != c.raw), 100);
  // The wreck is in view: some beam's first obstacle is a part of it.
  bool wreck = false;
  for (const BeamTruth& bt : a.truth)
    if (bt.obstacle >= 0) wreck |= a.obstacle_names[bt.obstacle].rfind("wreck", 0) == 0;
  EXPECT_TRUE(wreck);
}

TEST(SonarSim, MovingShipEntersTheView) {
  const SonarSimulator sim;
  const World w = World::loadFile(std::string(HROV_SIM_WORLDS_DIR) + "/dynamic_ship.yaml");
  VehiclePose pose;
  pose.position_ned = {30, 0, 20};
  auto seen = [&](double t) {
    const SonarFrame f = sim.render(w, pose, t, 1);
    double best = std::numeric_limits<double>::infinity();
    for (const BeamTruth& bt : f.truth)
      if (bt.obstacle >= 0 && f.obstacle_names[bt.obstacle] == "crossing_ship")
        best = std::min(best, bt.obstacle_range_m);
    return best;
  };
  EXPECT_TRUE(std::isinf(seen(0.0)));
  const double r = seen(200.0);  // stopped across the path, 40 m ahead minus half its beam
  EXPECT_NEAR(r, 40 - 4 - 0.22, 0.3);
}

// Issue 18's sonar step: the vectorised last stage gives the previous stage's image bit for bit,
// on three views, with the noise floor at its default, far below it (values clipped to 0) and at
// the reference level (values clipped to 255).
TEST(SonarSim, FinishingSameImageAsThePreviousStage) {
  struct Case {
    const char* world;
    Eigen::Vector3d position;
    double yaw_deg;
  };
  const Case cases[] = {{"wreck_site.yaml", {30, 20, 25}, 35},
                        {"under_ice.yaml", {5, 0, 10}, 10},
                        {"under_ice.yaml", {25, 0, 10}, 30}};
  int zeros = 0, full = 0, between = 0;
  for (const double noise_db : {SonarConfig().noise_db, -100.0, 0.0}) {
    SonarConfig cfg;
    cfg.noise_db = noise_db;
    const SonarSimulator sim(cfg);
    for (const Case& c : cases) {
      const World w = World::loadFile(std::string(HROV_SIM_WORLDS_DIR) + "/" + c.world);
      VehiclePose pose;
      pose.position_ned = c.position;
      pose.yaw = c.yaw_deg * hrov::kDegToRad;
      sonarUsePreviousFinish(true);
      const SonarFrame before = sim.render(w, pose, 1.0, 7);
      sonarUsePreviousFinish(false);
      const SonarFrame now = sim.render(w, pose, 1.0, 7);
      EXPECT_EQ(cv::countNonZero(before.raw != now.raw), 0) << c.world << " noise " << noise_db;
      zeros += cv::countNonZero(now.raw == 0);
      full += cv::countNonZero(now.raw == 255);
      between += cv::countNonZero((now.raw > 0) & (now.raw < 255));
    }
  }
  // Both ends of the 8-bit scale and the values between them were compared.
  EXPECT_GT(zeros, 1000);
  EXPECT_GT(full, 1000);
  EXPECT_GT(between, 1000);
}
