// Camera simulator: geometry of a box in front, determinism, configuration errors.
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <opencv2/imgproc.hpp>

#include "hrov_common/angles.h"
#include "hrov_sim/camera_sim.h"
#include "hrov_sim/raycast.h"
#include "hrov_sim/sonar_util.h"

#include "../src/core/camera_sim_detail.h"  // NoiseCells16 (internal to hrov_sim_core)

using namespace hrov_sim;

TEST(CameraSim, BoxInFrontChangesTheCentre) {
  const CameraSimulator cam;
  World open = World::loadString("name: c\nseabed: {depth_m: 30}\n");
  World box = open;
  Obstacle b;
  b.name = "box";
  b.type = Obstacle::Type::kBox;
  b.center_ned = {6, 0, 20};
  b.size = {1, 3, 3};
  b.color = {0.9, 0.3, 0.2};
  box.obstacles.push_back(b);
  VehiclePose pose;
  pose.position_ned = {0, 0, 20};
  const cv::Mat a = cam.render(open, pose, 0, 1), c = cam.render(box, pose, 0, 1);
  ASSERT_EQ(a.cols, 768);
  ASSERT_EQ(a.rows, 492);
  ASSERT_EQ(a.type(), CV_8UC3);
  // The box (3 m wide at 5.5 m: about 30 deg of the 80 deg field) covers the image centre,
  // but with the camera tilted 10 deg down the centre row is still on the box.
  const cv::Rect centre(384 - 40, 246 - 40, 80, 80);
  cv::Mat diff;
  cv::absdiff(a(centre), c(centre), diff);
  EXPECT_GT(cv::mean(diff)[0] + cv::mean(diff)[1] + cv::mean(diff)[2], 30.0);
  // Far corners (outside the box) stay the same scene: background, up to exposure.
  const cv::Rect corner(0, 0, 60, 40);
  cv::absdiff(a(corner), c(corner), diff);
  EXPECT_LT(cv::mean(diff)[1], 40.0);
}

TEST(CameraSim, DeterministicAndRealisticContent) {
  const CameraSimulator cam;
  const World w = World::loadFile(std::string(HROV_SIM_WORLDS_DIR) + "/wreck_site.yaml");
  VehiclePose pose;
  pose.position_ned = {48, 28, 26};
  pose.yaw = 35 * hrov::kDegToRad;
  const cv::Mat a = cam.render(w, pose, 0, 5), b = cam.render(w, pose, 0, 5),
                c = cam.render(w, pose, 0, 6);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
  // Not flat: texture and objects give grey-level variance; the water's colour cast is blue-green.
  cv::Scalar mean, sd;
  cv::meanStdDev(a, mean, sd);
  EXPECT_GT(sd[1], 8.0);
  EXPECT_GT(mean[1], mean[2]);  // green > red (red attenuates fastest)
  CameraConfig bad;
  bad.hfov_deg = 0;
  EXPECT_THROW(CameraSimulator{bad}, std::invalid_argument);
}

// Issue 18: the faster renderer gives the image of the previous ones (renderCameraReference
// within a grey level, renderCameraPrevious bit for bit: the fourth step is exact) on views that
// exercise prism caps and walls (under_ice: the inner face ahead, under the bottom cap, the outer
// face, along the arc; tile frustum culling and the inline wall test), boxes, spheres and a mesh, a
// textured seabed and a whole prism's walls and caps from beside and from above (wreck_site).
// CameraSimulator shades in single precision with a tabulated attenuation (its geometry is exact):
// its image may differ from the reference's by one grey level in rare channel values (measured on
// these views: max 1, mean below 1e-4); bounded here by max 1 and mean 1e-3. The image does not
// depend on the thread count (the finishing stage's bands too): bit for bit.
namespace {
// Camera poses (world, NED position m, yaw deg) for the renderer comparisons below.
struct CameraView {
  const char* world;
  double n, e, d, yaw_deg;
};
const CameraView kCameraViews[] = {{"under_ice", 33, 0, 5, 0},
                                   {"under_ice", 38, 2, 25, 0},
                                   {"under_ice", 66, 4, 10, 180},
                                   {"under_ice", 10, 0, 10, 20},
                                   {"wreck_site", 48, 28, 26, 35},
                                   // above the wreck's hull (a prism Scene keeps whole): its top
                                   // cap and walls seen from above, tested part by part inline
                                   {"wreck_site", 52, 33, 21, 30}};
}  // namespace

TEST(CameraSim, ImageOfTheReferenceRenderer) {
  const auto& views = kCameraViews;
  CameraConfig small;  // a quarter of the pixels keeps the test fast; same code paths
  small.width = 384;
  small.height = 246;
  for (const CameraView& v : views) {
    const World w = World::loadFile(std::string(HROV_SIM_WORLDS_DIR) + "/" + v.world + ".yaml");
    VehiclePose pose;
    pose.position_ned = {v.n, v.e, v.d};
    pose.yaw = v.yaw_deg * hrov::kDegToRad;
    const cv::Mat ref = renderCameraReference(small, w, pose, 1.5, 3);
    const cv::Mat prev = renderCameraPrevious(small, w, pose, 1.5, 3);
    cv::Mat one;
    for (int threads : {1, 2, 3}) {
      CameraConfig c = small;
      c.threads = threads;
      const cv::Mat img = CameraSimulator(c).render(w, pose, 1.5, 3);
      if (threads == 1) {
        one = img;
        cv::Mat diff;
        cv::absdiff(ref, img, diff);
        EXPECT_LE(cv::norm(ref, img, cv::NORM_INF), 1.0) << v.world;
        EXPECT_LE(cv::mean(diff.reshape(1))[0], 1e-3) << v.world;
        EXPECT_EQ(cv::norm(prev, img, cv::NORM_INF), 0.0) << v.world << " previous";
      } else {
        EXPECT_EQ(cv::norm(one, img, cv::NORM_INF), 0.0) << v.world << " threads " << threads;
      }
    }
  }
  // Odd sizes: rows of 3 x 37 = 111 channel values (not a multiple of the 5 draws of one
  // noise number, nor of the 16 values of a store), 23 rows split into 2 and 3 bands.
  CameraConfig odd;
  odd.width = 37;
  odd.height = 23;
  const World w = World::loadFile(std::string(HROV_SIM_WORLDS_DIR) + "/under_ice.yaml");
  VehiclePose pose;
  pose.position_ned = {33, 0, 5};
  const cv::Mat ref = renderCameraReference(odd, w, pose, 1.5, 5);
  CameraConfig c1 = odd;
  c1.threads = 1;
  const cv::Mat one = CameraSimulator(c1).render(w, pose, 1.5, 5);
  EXPECT_LE(cv::norm(ref, one, cv::NORM_INF), 1.0) << "37x23";
  for (int threads : {2, 3}) {
    CameraConfig c = odd;
    c.threads = threads;
    EXPECT_EQ(cv::norm(one, CameraSimulator(c).render(w, pose, 1.5, 5), cv::NORM_INF), 0.0)
        << "37x23, threads " << threads;
  }
  CameraConfig bad;
  bad.threads = 0;
  EXPECT_THROW(CameraSimulator{bad}, std::invalid_argument);
  bad.threads = 17;
  EXPECT_THROW(CameraSimulator{bad}, std::invalid_argument);
}

// Issue 18, fifth step: where the CPU has AVX2 (runtime check) the shading's lamp terms run
// eight points per AVX2 register, the ray directions and the rays' wall tests four per AVX2
// register (castRay4), and otherwise the SSE2 kernels (four points, two rays per register). The
// SSE2 fallback, forced here on any CPU, and the default path give the same image bit for bit, and
// both the previous renderer's (the fourth step's); on a CPU without AVX2 both runs take the SSE2
// path and the comparison with the previous renderer still checks it.
TEST(CameraSim, Sse2FallbackSameImage) {
  const auto& views = kCameraViews;
  CameraConfig small;
  small.width = 384;
  small.height = 246;
  small.threads = 1;
  std::cout << "CameraSim.Sse2FallbackSameImage: this CPU "
            << (cameraUsesAvx2() ? "has AVX2 (both paths compared)" : "has no AVX2 (SSE2 only)")
            << "\n";
  for (const CameraView& v : views) {
    const World w = World::loadFile(std::string(HROV_SIM_WORLDS_DIR) + "/" + v.world + ".yaml");
    VehiclePose pose;
    pose.position_ned = {v.n, v.e, v.d};
    pose.yaw = v.yaw_deg * hrov::kDegToRad;
    const CameraSimulator cam(small);
    const cv::Mat fast = cam.render(w, pose, 1.5, 3);
    cameraForceSse2(true);
    EXPECT_FALSE(cameraUsesAvx2());
    const cv::Mat sse2 = cam.render(w, pose, 1.5, 3);
    cameraForceSse2(false);
    const cv::Mat prev = renderCameraPrevious(small, w, pose, 1.5, 3);
    EXPECT_EQ(cv::norm(fast, sse2, cv::NORM_INF), 0.0) << v.world << " " << v.n;
    EXPECT_EQ(cv::norm(prev, sse2, cv::NORM_INF), 0.0) << v.world << " " << v.n;
  }
}

// The same bound on a scenario's frames: every eighth pose of under_ice's remote modes
// (test/under_ice_rov_poses.txt, from a run's /sim/ground_truth), at a quarter of the pixels.
// Measured at full size over all 63 poses (camera_bench --poses): max 1, mean 1e-5.
TEST(CameraSim, ScenarioFramesNearTheReference) {
  std::ifstream in(std::string(HROV_SIM_WORLDS_DIR) + "/../test/under_ice_rov_poses.txt");
  ASSERT_TRUE(in.good());
  const World w = World::loadFile(std::string(HROV_SIM_WORLDS_DIR) + "/under_ice.yaml");
  CameraConfig small;
  small.width = 384;
  small.height = 246;
  small.threads = 1;
  const CameraSimulator cam(small);
  std::string line;
  int k = 0, frames = 0;
  double sum = 0, vals = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || k++ % 8 != 0) continue;
    std::istringstream ls(line);
    std::string name;
    VehiclePose pose;
    double n, e, d, t;
    ASSERT_TRUE(
        static_cast<bool>(ls >> name >> n >> e >> d >> pose.roll >> pose.pitch >> pose.yaw >> t))
        << line;
    ASSERT_EQ(name, "under_ice");
    pose.position_ned = {n, e, d};
    const cv::Mat ref = renderCameraReference(small, w, pose, t, 11);
    const cv::Mat img = cam.render(w, pose, t, 11);
    EXPECT_LE(cv::norm(ref, img, cv::NORM_INF), 1.0) << line;
    cv::Mat diff;
    cv::absdiff(ref, img, diff);
    sum += cv::sum(diff.reshape(1))[0];
    vals += static_cast<double>(diff.total() * 3);
    ++frames;
  }
  EXPECT_EQ(frames, 8);
  EXPECT_LE(sum / vals, 1e-3);
}

// Issue 18, fourth step: valueNoise through the 16-cell cache (camera_detail::NoiseCells16)
// gives valueNoise's value bit for bit, on a scan that walks cells forwards and backwards,
// on both sides of 0 and across lattice lines, and with two seeds sharing one cache.
TEST(CameraSim, NoiseCacheSameValues) {
  camera_detail::NoiseCells16 cache;
  ValueNoiseCell last;
  int n = 0;
  for (int row = 0; row < 60; ++row)
    for (int k = 0; k < 200; ++k) {
      const double x = -7.3 + 0.071 * (row % 2 ? 199 - k : k), y = -3.9 + 0.137 * row;
      const std::uint64_t seed = (k % 7 == 0) ? 12 : 11;
      const double plain = valueNoise(x, y, seed);
      ASSERT_EQ(camera_detail::valueNoise(x, y, seed, &cache), plain) << x << " " << y;
      ASSERT_EQ(valueNoise(x, y, seed, &last), plain) << x << " " << y;
      ++n;
    }
  EXPECT_EQ(n, 12000);
  EXPECT_EQ(
      camera_detail::valueNoise(2.5, -1.5, 3, static_cast<camera_detail::NoiseCells16*>(nullptr)),
      valueNoise(2.5, -1.5, 3));
}

// Scene::accelerateCaps: the cap grid gives the same hits as the crossing test, on rays
// through the iceberg's top and bottom caps (a 50-vertex arc) and near its edges.
TEST(CameraSim, CapGridSameHitsAsCrossingTest) {
  const World w = World::loadFile(std::string(HROV_SIM_WORLDS_DIR) + "/under_ice.yaml");
  const Scene plain(w, 0.0);
  Scene fast(w, 0.0);
  fast.accelerateCaps(16);  // coarse: many cells near an edge, many classified
  Rng rng(11);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d o(20 + 40 * rng.uniformOpen(), -50 + 100 * rng.uniformOpen(), 7.5);
    const Eigen::Vector3d d = Eigen::Vector3d(rng.uniformOpen() - 0.5, rng.uniformOpen() - 0.5,
                                              rng.uniformOpen() < 0.5 ? -1.0 : 1.0)
                                  .normalized();
    RayHit a, b;
    const bool ha = plain.intersect(o, d, 60.0, &a), hb = fast.intersect(o, d, 60.0, &b);
    ASSERT_EQ(ha, hb) << i;
    if (ha) {
      EXPECT_EQ(a.t, b.t);
      EXPECT_EQ(a.object, b.object);
      hits += a.object >= 0;
    }
  }
  EXPECT_GT(hits, 1000);
  EXPECT_THROW(fast.accelerateCaps(3), std::invalid_argument);
}
