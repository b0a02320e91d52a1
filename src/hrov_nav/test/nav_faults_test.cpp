// Fault detection in the navigation filter (issue 19): each detection fires on its fault,
// within a bounded delay, and never on a healthy noisy run.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hrov_common/angles.h"
#include "hrov_nav/nav_filter.h"

using namespace hrov_nav;

namespace {
// A vehicle diving at 0.3 m/s from 3 m, turning at 0.3 rad/s, with the simulator's noise
// (depth 2 cm, DVL 1 cm/s, heading 0.005 rad, yaw rate 0.002 rad/s). stuck_at < 0: healthy.
struct DiveResult {
  double first_detection = -1;
  std::string kind;
  double depth_error_end = 0;  // |estimate - truth| at the end
  unsigned detections = 0;
  double yaw_end = 0, yaw_measured_end = 0;  // the estimate's heading and the last measured one
};

DiveResult dive(double stuck_at, double drift_at, double duration, unsigned seed,
                bool substitute = true) {
  NavParams p;
  p.depth_substitute = p.heading_substitute = substitute;
  NavFilter f(p);
  f.initialise(0, 0, 0);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  double z = 3.0, yaw = 0.0, stuck = 0.0;
  DiveResult out;
  for (int i = 1; i * 0.05 <= duration; ++i) {
    const double t = i * 0.05;
    // Down and up between 3 and 30 m (0.3 m/s), turning back and forth.
    const double w = std::fmod(t, 180.0) < 90.0 ? 0.3 : -0.3;
    const double r = 0.3 * std::sin(0.05 * t);
    z += w * 0.05;
    yaw = hrov::wrapPi(yaw + r * 0.05);
    double zm = z + 0.02 * n(rng);
    if (stuck_at >= 0 && t >= stuck_at)
      zm = stuck;
    else
      stuck = zm;
    double ym = yaw + 0.005 * n(rng);
    if (drift_at >= 0 && t >= drift_at) ym += (t - drift_at) * M_PI / 180.0;  // 1 deg/s
    f.dvl(t, 0.5 + 0.01 * n(rng), 0.01 * n(rng), w + 0.01 * n(rng), 20, true);
    f.depth(t, zm);
    f.ahrs(t, 0, 0, hrov::wrapPi(ym), 0, 0, r + 0.002 * n(rng));
    for (const Detection& d : f.takeDetections()) {
      ++out.detections;
      if (out.first_detection < 0) {
        out.first_detection = t;
        out.kind = d.kind;
      }
    }
    out.depth_error_end = std::abs(f.estimate().depth - z);
    out.yaw_end = f.estimate().yaw;
    out.yaw_measured_end = hrov::wrapPi(ym);
  }
  return out;
}
}  // namespace

TEST(NavFaults, HealthyRunsRaiseNothing) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const DiveResult r = dive(-1, -1, 1800.0, seed);  // 5 x 30 min
    EXPECT_EQ(r.detections, 0u) << "seed " << seed << ": " << r.kind << " at " << r.first_detection;
  }
}

TEST(NavFaults, StuckDepthDetectedAndReplacedByHeaveIntegration) {
  const DiveResult r = dive(20.0, -1, 60.0, 2);
  ASSERT_GT(r.first_detection, 0);
  EXPECT_EQ(r.kind, "depth_stuck");
  EXPECT_LT(r.first_detection - 20.0, 1.5);  // 0.3 m at 0.3 m/s: about 1 s
  EXPECT_GE(r.first_detection, 20.0);
  // 40 s on the integrated heave speed: centimetres, not the 12 m the stuck sensor is off.
  EXPECT_LT(r.depth_error_end, 0.2);
}

TEST(NavFaults, HeadingDriftDetected) {
  const DiveResult r = dive(-1, 100.0, 160.0, 3);
  ASSERT_GT(r.first_detection, 0);
  EXPECT_EQ(r.kind, "heading_drift");
  EXPECT_LT(r.first_detection - 100.0, 5.0);  // 0.05 rad at 1 deg/s: 2.9 s
  EXPECT_GE(r.first_detection, 100.0);
}

TEST(NavFaults, StuckDepthAtASteadyDepthIsFrozen) {
  // Holding 6 m: the stuck sensor contradicts nothing, but a noisy sensor never repeats itself.
  NavFilter f;
  f.initialise(0, 0, 0);
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0, 1);
  double first = -1;
  std::string kind;
  for (int i = 1; i <= 600; ++i) {
    const double t = i * 0.05;
    f.dvl(t, 0.4, 0, 0.01 * n(rng), 20, true);
    f.depth(t, t >= 10.0 ? 6.0 : 6.0 + 0.02 * n(rng));
    f.ahrs(t, 0, 0, 0, 0, 0, 0);
    for (const Detection& d : f.takeDetections())
      if (first < 0) {
        first = t;
        kind = d.kind;
      }
  }
  EXPECT_EQ(kind, "depth_stuck");
  EXPECT_NEAR(first, 12.0, 0.11);  // 2 s of the same value
  EXPECT_NEAR(f.estimate().depth, 6.0, 0.1);
}

TEST(NavFaults, DepthStepIsAJump) {
  NavFilter f;
  f.initialise(0, 0, 0);
  std::string kind;
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 0.02);
  for (int i = 1; i <= 200; ++i) {
    const double t = i * 0.05;
    f.dvl(t, 0, 0, 0, 20, true);
    f.depth(t, (t >= 5.0 ? 11.5 : 10.0) + n(rng));
    f.ahrs(t, 0, 0, 0, 0, 0, 0);
    for (const Detection& d : f.takeDetections()) kind = d.kind;
  }
  EXPECT_EQ(kind, "depth_jump");
  EXPECT_NEAR(f.estimate().depth, 10.0, 0.1);  // the step is not followed
}

TEST(NavFaults, DvlLossAndReturnUsblOutlierAndSilence) {
  NavFilter f;
  f.initialise(0, 0, 0);
  std::vector<Detection> all;
  for (int i = 1; i <= 400; ++i) {
    const double t = i * 0.05;
    if (t < 5.0 || t > 12.0) f.dvl(t, 0.0, 0, 0, 10, true);
    f.ahrs(t, 0, 0, 0, 0, 0, 0);
    if (i % 20 == 0 && t < 10.0) f.usbl(t - 0.5, t == 3.0 ? 30.0 : 0.0, 0.0);
    for (const Detection& d : f.takeDetections()) all.push_back(d);
  }
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].kind, "usbl_outlier");
  EXPECT_NEAR(all[0].t, 3.0, 1e-9);
  EXPECT_GT(all[0].value, 5.0);
  EXPECT_NEAR(f.estimate().north, 0.0, 1e-9);  // the outlier did not move the estimate
  EXPECT_EQ(all[1].kind, "dvl_lost");
  EXPECT_TRUE(all[1].active);
  EXPECT_NEAR(all[1].t, 6.0,
              1e-6);  // more than the 1 s DVL timeout after the last message at 4.95 s
  EXPECT_EQ(all[2].kind, "dvl_lost");
  EXPECT_FALSE(all[2].active);
  EXPECT_EQ(all[3].kind, "usbl_dropout");  // last fix at 9 s, 5 s timeout
  EXPECT_NEAR(all[3].t, 14.05, 1e-6);
}

// Detect-only (the real vehicle's setting, vehicle.launch): each fault is reported once, and
// the estimate keeps following the sensors instead of the integrated rates.
TEST(NavFaults, DetectOnlyReportsOnceAndKeepsTheSensors) {
  const DiveResult d = dive(20.0, -1, 60.0, 2, false);
  EXPECT_EQ(d.kind, "depth_stuck");
  EXPECT_EQ(d.detections, 1u);
  EXPECT_GT(d.depth_error_end, 5.0);  // the stuck value is used: 40 s at 0.3 m/s off
  const DiveResult h = dive(-1, 100.0, 160.0, 3, false);
  EXPECT_EQ(h.kind, "heading_drift");
  EXPECT_EQ(h.detections, 1u);
  EXPECT_NEAR(h.yaw_end, h.yaw_measured_end, 1e-9);
  const DiveResult s = dive(-1, 100.0, 160.0, 3, true);
  EXPECT_GT(std::abs(hrov::wrapPi(s.yaw_end - s.yaw_measured_end)),
            0.5);  // substituted: not the sensor
}
