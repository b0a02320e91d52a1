#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "hrov_common/frames.h"
#include "hrov_sonar/detection.h"
#include "hrov_sonar/geometry.h"
#include "synthetic_frames.h"

using namespace hrov_sonar;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Brute force: label {image > t} with OpenCV (8-connectivity) and count small components.
int bruteForceN20(const cv::Mat& img, int t, int small_area) {
  cv::Mat bin = img > t;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(bin, labels, stats, centroids, 8, CV_32S);
  int small = 0;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) < small_area) ++small;
  return small;
}

// Otsu by direct evaluation of the between-class variance (different arithmetic from the
// cumulative-sum implementation under test).
int directOtsu(const std::array<std::int64_t, 256>& h) {
  int lo = 0, hi = 255;
  while (h[lo] == 0) ++lo;
  while (h[hi] == 0) --hi;
  if (lo == hi) return lo;
  double best = -1;
  int arg = lo;
  for (int t = lo; t < hi; ++t) {
    double w0 = 0, w1 = 0, s0 = 0, s1 = 0;
    for (int i = lo; i <= hi; ++i) {
      if (i <= t) {
        w0 += h[i];
        s0 += h[i] * static_cast<double>(i);
      } else {
        w1 += h[i];
        s1 += h[i] * static_cast<double>(i);
      }
    }
    const double v = w0 * w1 * std::pow(s0 / w0 - s1 / w1, 2);
    if (v > best * (1 + 1e-12)) {
      best = v;
      arg = t;
    }
  }
  return arg;
}

test::SyntheticFrame frame(std::uint32_t seed, int rows = 600, int cols = 512) {
  test::SyntheticFrameSpec spec;
  spec.seed = seed;
  spec.rows = rows;
  spec.cols = cols;
  return test::makeSyntheticFrame(spec);
}

}  // namespace

TEST(PowerLaw, DefaultLutMatchesFormulaAndIsMonotone) {
  const auto lut = powerLawLut(1.3, 0.1);
  EXPECT_EQ(lut[0], 0);
  EXPECT_EQ(lut[255], 25);  // floor(255 * 0.1 * 1^1.3) = floor(25.5)
  for (int i = 1; i < 256; ++i) {
    EXPECT_LE(lut[i - 1], lut[i]);
    EXPECT_EQ(lut[i], static_cast<int>(25.5 * std::pow(i / 255.0, 1.3) + 1e-9)) << i;
  }
}

TEST(PowerLaw, LiteralThesisReadingSaturatesAboveSevenPercent) {
  // y = 1.3 x^0.1 saturates for x >= (1/1.3)^10 = 0.0725, i.e. raw level >= 19.
  const auto lut = powerLawLut(0.1, 1.3);
  for (int i = 19; i < 256; ++i) EXPECT_EQ(lut[i], 255) << i;
  EXPECT_LT(lut[18], 255);
}

TEST(PowerLaw, RejectsBadParameters) {
  EXPECT_THROW(powerLawLut(-1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(powerLawLut(1.3, NAN), std::invalid_argument);
  EXPECT_THROW(applyPowerLaw(cv::Mat(4, 4, CV_16UC1, cv::Scalar(0)), 1.3, 0.1),
               std::invalid_argument);
  DetectorConfig c;
  c.power_law_gain = 0.0;
  EXPECT_THROW(ObstacleDetector{c}, std::invalid_argument);
  c = DetectorConfig();
  c.n20_area_px = 0;
  EXPECT_THROW(ObstacleDetector{c}, std::invalid_argument);
}

TEST(Otsu, MatchesDirectEvaluationOnRandomHistograms) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::array<std::int64_t, 256> h{};
    const int lo = static_cast<int>(rng() % 100), hi = lo + 1 + static_cast<int>(rng() % 150);
    for (int i = lo; i <= hi; ++i)
      h[i] = (rng() % 3 == 0) ? 0 : static_cast<std::int64_t>(rng() % 5000);
    h[lo] = 1 + rng() % 100;
    h[hi] = 1 + rng() % 100;
    EXPECT_EQ(otsuThreshold(h), directOtsu(h)) << "trial " << trial;
  }
}

TEST(Otsu, EdgeCases) {
  std::array<std::int64_t, 256> h{};
  EXPECT_EQ(otsuThreshold(h), -1);
  h[42] = 10;
  EXPECT_EQ(otsuThreshold(h), 42);  // uniform image: its own value
  h[200] = 10;
  EXPECT_EQ(otsuThreshold(h), 42);  // two levels: the lower one
}

TEST(N20Counter, OnePassEqualsBruteForceRelabelling) {
  struct Case {
    int rows, cols, levels;
    std::uint32_t seed;
    int t_min;
  };
  const Case cases[] = {{40, 50, 8, 1, -1},  {64, 64, 16, 2, 3},  {31, 77, 4, 3, 0},
                        {90, 33, 30, 4, 10}, {1, 200, 6, 5, -1},  {200, 1, 6, 6, -1},
                        {50, 50, 2, 7, -1},  {120, 90, 64, 8, 20}};
  N20Counter counter(20);
  for (const auto& k : cases) {
    const cv::Mat img = test::makeRandomLevelImage(k.rows, k.cols, k.levels, k.seed);
    counter.compute(img, k.t_min);
    for (int t = k.t_min; t <= 255; ++t)
      ASSERT_EQ(counter.count(t), bruteForceN20(img, t, 20)) << "seed " << k.seed << " t " << t;
  }
  // Other small-area bounds, and a reused counter on a different size.
  for (int s : {1, 2, 5, 50}) {
    N20Counter c2(s);
    const cv::Mat img = test::makeRandomLevelImage(70, 45, 12, 100 + s);
    c2.compute(img, -1);
    for (int t = -1; t <= 12; ++t) ASSERT_EQ(c2.count(t), bruteForceN20(img, t, s)) << s;
  }
  EXPECT_THROW(counter.count(-1), std::out_of_range);  // last t_min was 20
  EXPECT_THROW(counter.compute(cv::Mat(3, 3, CV_8UC3), 0), std::invalid_argument);
}

TEST(N20Counter, PrunedCountsAreExactAboveTheBoundAndBoundedBelow) {
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const cv::Mat img = test::makeRandomLevelImage(80, 70, 10, 200 + seed);
    for (int prune : {0, 5, 30}) {
      N20Counter counter(20);
      counter.compute(img, 0, prune);
      ASSERT_GE(counter.exactFrom(), 0);
      for (int t = 0; t <= 255; ++t) {
        const int truth = bruteForceN20(img, t, 20);
        EXPECT_LE(counter.isolatedCount(t), truth) << "t " << t;
        EXPECT_LE(counter.lowerBound(t), truth) << "t " << t;
        if (t < counter.exactFrom()) {
          EXPECT_GT(counter.lowerBound(t), prune);
          EXPECT_TRUE(counter.exceeds(t, prune));
          EXPECT_THROW(counter.count(t), std::out_of_range);
        } else {
          ASSERT_EQ(counter.count(t), truth) << "seed " << seed << " t " << t;
        }
      }
      if (counter.exactFrom() > 0) {
        EXPECT_THROW(counter.exceeds(0, counter.lowerBound(0) + 1), std::logic_error);
      }
    }
  }
}

TEST(N20Counter, EarlyExitSearchBoundsCoarseSpeckle) {
  // Coarse speckle has no isolated pixels: the isolated-pixel bound proves nothing and the
  // early-exit search must settle the low levels. Its bound never exceeds the true N20, the
  // levels above exactFrom() stay exact, and a zero budget falls back to the exact pass.
  struct Case {
    int grain, speckle_max, specks;
    std::uint32_t seed;
  };
  for (const Case& k : {Case{2, 72, 12, 42}, Case{2, 72, 30, 43}, Case{3, 120, 20, 43}}) {
    const int grain = k.grain;
    test::SyntheticFrameSpec spec;  // small frame: no blobs, few specks (else Otsu is high)
    spec.rows = 240;
    spec.cols = 256;
    spec.seed = k.seed;
    spec.num_blobs = 0;
    spec.num_specks = k.specks;
    spec.speckle_grain = grain;
    spec.seabed_start = 0.001;
    spec.seabed_speckle_max = k.speckle_max;
    const cv::Mat tr = applyPowerLaw(test::makeSyntheticFrame(spec).image, 1.3, 0.1);
    std::array<std::int64_t, 256> hist{};
    for (int r = 0; r < tr.rows; ++r)
      for (int c = 0; c < tr.cols; ++c) ++hist[tr.at<std::uint8_t>(r, c)];
    const int otsu = otsuThreshold(hist);
    N20Counter counter(20);
    counter.compute(tr, otsu, 30);
    EXPECT_GT(counter.provenLevels(), 0) << "grain " << grain;
    EXPECT_GT(counter.proofWork(), 0);
    EXPECT_LE(counter.proofWork(), static_cast<std::int64_t>(tr.total()) + 20 + 2 * tr.cols);
    EXPECT_GT(counter.exactFrom(), otsu);
    for (int t = otsu; t <= 30; ++t) {
      const int truth = bruteForceN20(tr, t, 20);
      if (t < counter.exactFrom()) {
        EXPECT_GT(counter.lowerBound(t), 30) << t;
        EXPECT_LE(counter.lowerBound(t), truth) << t;
      } else {
        ASSERT_EQ(counter.count(t), truth) << "grain " << grain << " t " << t;
      }
    }
    N20Counter exact(20);
    exact.setProofBudget(0.0);
    exact.compute(tr, otsu, 30);
    EXPECT_EQ(exact.provenLevels(), 0);
    EXPECT_LE(exact.exactFrom(), counter.exactFrom());
    for (int t = counter.exactFrom(); t <= 255; ++t) ASSERT_EQ(exact.count(t), counter.count(t));
    // A tiny budget stops the search early, never wrongly.
    N20Counter tight(20);
    tight.setProofBudget(1e-4);
    tight.compute(tr, otsu, 30);
    for (int t = tight.exactFrom(); t <= 30; ++t)
      ASSERT_EQ(tight.count(t), bruteForceN20(tr, t, 20));
  }
  N20Counter c;
  EXPECT_THROW(c.setProofBudget(-1.0), std::invalid_argument);
}

TEST(Detector, CoarseSpeckleWalkMatchesBruteForce) {
  test::SyntheticFrameSpec spec;
  spec.rows = 600;
  spec.seed = 5;
  spec.speckle_grain = 2;
  spec.seabed_start = 0.001;
  spec.seabed_speckle_max = 72;
  const cv::Mat raw = test::makeSyntheticFrame(spec).image;
  ObstacleDetector det;
  const auto a = det.detect(raw, 60.0);
  EXPECT_GT(a.threshold_steps, 0);
  // The walk's final threshold is where the brute-force N20 first drops to <= 30.
  const cv::Mat tr = applyPowerLaw(raw, 1.3, 0.1);
  if (a.ok()) {
    EXPECT_LE(bruteForceN20(tr, a.threshold, 20), 30);
    EXPECT_EQ(a.n20, bruteForceN20(tr, a.threshold, 20));
    EXPECT_FALSE(a.n20_is_lower_bound);
  }
  for (int t = a.otsu_threshold; t < a.threshold; ++t) EXPECT_GT(bruteForceN20(tr, t, 20), 30) << t;
}

TEST(N20Counter, SyntheticFrameEqualsBruteForce) {
  const auto f = frame(11);
  const cv::Mat tr = applyPowerLaw(f.image, 1.3, 0.1);
  N20Counter counter(20);
  counter.compute(tr, 0);
  for (int t = 0; t <= 26; ++t) ASSERT_EQ(counter.count(t), bruteForceN20(tr, t, 20)) << t;
}

TEST(Detector, SpecksRejectedBlobsKeptOnSyntheticFrames) {
  ObstacleDetector det;
  for (std::uint32_t seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    const auto f = frame(seed);
    const auto res = det.detect(f.image, 60.0);
    ASSERT_EQ(res.status, DetectionStatus::kOk) << res.message;
    EXPECT_LE(res.n20, 30);
    EXPECT_GT(res.threshold_steps, 0) << "the N20 walk should have been needed";
    ASSERT_EQ(res.obstacles.size(), f.blobs.size()) << "seed " << seed;
    for (const auto& b : f.blobs) {
      int matches = 0;
      for (const auto& o : res.obstacles) {
        if (std::abs(o.centroid_row - b.row) < 1.5 && std::abs(o.centroid_col - b.col) < 1.5) {
          ++matches;
          const double area = kPi * b.half_rows * b.half_cols;
          EXPECT_GT(o.area_px, 0.7 * area);
          EXPECT_LT(o.area_px, 1.6 * area);
        }
      }
      EXPECT_EQ(matches, 1) << "blob at " << b.row << "," << b.col << " seed " << seed;
    }
  }
}

TEST(Detector, PlainOtsuKeepsSpecks) {
  // Without the N20 walk (conventional Otsu) the seabed specks become obstacles or at least
  // many small regions: the improved method is what removes them.
  DetectorConfig c;
  c.max_threshold_steps = 0;
  ObstacleDetector det(c);
  const auto f = frame(3);
  const auto res = det.detect(f.image, 60.0);
  EXPECT_EQ(res.status, DetectionStatus::kThresholdSearchFailed);
  EXPECT_GT(res.n20, 30);
}

TEST(Detector, LabellingMatchesOpenCvAtFinalThreshold) {
  ObstacleDetector det;
  const auto f = frame(21);
  const auto res = det.detect(f.image, 60.0);
  ASSERT_TRUE(res.ok());
  const cv::Mat bin = applyPowerLaw(f.image, 1.3, 0.1) > res.threshold;
  cv::Mat labels, stats, cent;
  const int n = cv::connectedComponentsWithStats(bin, labels, stats, cent, 8, CV_32S);
  EXPECT_EQ(res.num_regions, n - 1);
  std::size_t big = 0;
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) <= 10) continue;
    ++big;
    bool found = false;
    for (const auto& o : res.obstacles) {
      if (o.area_px == stats.at<int>(i, cv::CC_STAT_AREA) &&
          std::abs(o.centroid_col - cent.at<double>(i, 0)) < 1e-9 &&
          std::abs(o.centroid_row - cent.at<double>(i, 1)) < 1e-9) {
        found = true;
        EXPECT_EQ(static_cast<int>(o.pixels.size()), o.area_px);
        EXPECT_EQ(o.min_col, stats.at<int>(i, cv::CC_STAT_LEFT));
        EXPECT_EQ(o.min_row, stats.at<int>(i, cv::CC_STAT_TOP));
      }
    }
    EXPECT_TRUE(found) << "component " << i;
  }
  EXPECT_EQ(big, res.obstacles.size());
}

TEST(Detector, DistanceBearingAndSide) {
  // One bright blob at a known pixel position in an otherwise dark image with a few specks.
  const int rows = 480, cols = 512;
  cv::Mat img(rows, cols, CV_8UC1, cv::Scalar(2));
  cv::circle(img, cv::Point(100, 240), 6, cv::Scalar(250), cv::FILLED);  // col 100, row 240
  cv::circle(img, cv::Point(400, 120), 5, cv::Scalar(250), cv::FILLED);  // col 400, row 120
  ObstacleDetector det;
  const auto res = det.detect(img, 60.0);
  ASSERT_TRUE(res.ok()) << res.message;
  ASSERT_EQ(res.obstacles.size(), 2u);
  const Obstacle& near = res.obstacles[0];  // sorted by distance
  const Obstacle& far = res.obstacles[1];
  EXPECT_NEAR(near.centroid_row, 120.0, 1e-9);
  EXPECT_NEAR(near.centroid_col, 400.0, 1e-9);
  EXPECT_NEAR(near.centroid_distance_m, 120.0 * 60.0 / rows, 1e-9);  // eq. (6.5), centroid
  // The range is read at the near edge on the centroid bearing: row 120 - 5 of column 400.
  EXPECT_EQ(near.near_col, 400);
  EXPECT_EQ(near.near_row, 115);
  EXPECT_NEAR(near.distance_m, 115.0 * 60.0 / rows, 1e-9);
  EXPECT_NEAR(near.bearing_rad, (400.0 - 256.0) * 60.0 / 512.0 * kDeg, 1e-9);
  EXPECT_EQ(near.side, Side::kRight);
  EXPECT_NEAR(far.centroid_distance_m, 30.0, 1e-9);
  EXPECT_NEAR(far.distance_m, 234.0 * 60.0 / rows, 1e-9);
  EXPECT_NEAR(far.bearing_rad, (100.0 - 256.0) * 60.0 / 512.0 * kDeg, 1e-9);
  EXPECT_EQ(far.side, Side::kLeft);
  EXPECT_DOUBLE_EQ(res.closestDistance(), near.distance_m);
  // Range scales with --range.
  const auto res30 = det.detect(img, 30.0);
  ASSERT_EQ(res30.obstacles.size(), 2u);
  EXPECT_NEAR(res30.obstacles[0].distance_m, 115.0 * 30.0 / rows, 1e-9);
  EXPECT_NEAR(res30.obstacles[0].centroid_distance_m, 7.5, 1e-9);
}

TEST(Detector, RangeOfABowIsItsApexNotTheCentroid) {
  // A bow seen head-on: two faces meeting at the apex (row 200, col 256) and receding to
  // row 260 at columns 226 / 286, 3 px thick (an inverted V in the raw image). The centroid
  // row lies ~30 rows behind the apex, inside the hull; the near edge on the centroid
  // bearing is the apex itself.
  const int rows = 512, cols = 512;
  cv::Mat img(rows, cols, CV_8UC1, cv::Scalar(2));
  cv::line(img, cv::Point(256, 200), cv::Point(226, 260), cv::Scalar(250), 3);
  cv::line(img, cv::Point(256, 200), cv::Point(286, 260), cv::Scalar(250), 3);
  ObstacleDetector det;
  const auto res = det.detect(img, 60.0);
  ASSERT_TRUE(res.ok()) << res.message;
  ASSERT_EQ(res.obstacles.size(), 1u);
  const Obstacle& o = res.obstacles[0];
  EXPECT_NEAR(o.centroid_col, 256.0, 0.5);
  EXPECT_GT(o.centroid_row, 220.0);
  EXPECT_EQ(o.near_col, 256);
  EXPECT_EQ(o.near_row, o.min_row);
  EXPECT_NEAR(o.near_row, 199, 1);  // the line is 3 px thick
  EXPECT_NEAR(o.distance_m, o.near_row * 60.0 / rows, 1e-12);
  EXPECT_GT(o.centroid_distance_m - o.distance_m, 2.0);  // > 2 m behind the apex
}

TEST(Geometry, ColumnsAndRowsFollowSection61) {
  SonarImageGeometry g;
  g.width = 512;
  g.height = 2392;
  EXPECT_NEAR(g.colToBearing(0), -30.0 * kDeg, 1e-12);
  EXPECT_NEAR(g.colToBearing(256), 0.0, 1e-12);
  EXPECT_NEAR(g.colToBearing(511), (30.0 - 60.0 / 512.0) * kDeg, 1e-12);
  EXPECT_NEAR(g.bearingToCol(g.colToBearing(123.4)), 123.4, 1e-9);
  EXPECT_NEAR(g.rowToRange(2392), 60.0, 1e-12);
  EXPECT_NEAR(g.rowToRange(0), 0.0, 1e-12);
  EXPECT_TRUE(g.isLeft(255.9));
  EXPECT_FALSE(g.isLeft(256.0));  // eq. (6.6): y >= width/2 is right
  g.height = 0;
  EXPECT_THROW(g.validate(), std::invalid_argument);
}

TEST(Geometry, LocalizeFollowsEq64) {
  DetectionResult res;
  Obstacle o;
  o.distance_m = 10.0;
  o.bearing_rad = 0.0;
  res.obstacles.push_back(o);
  o.bearing_rad = 30.0 * kDeg;
  res.obstacles.push_back(o);
  VehiclePose v;
  v.x = 100.0;
  v.y = -50.0;
  v.z = 12.0;
  v.yaw = 90.0 * kDeg;  // heading east
  SonarMount m;
  m.offset_frd = Eigen::Vector3d(0.3, 0.0, 0.1);
  ObstacleDetector::localize(res, v, m);
  ASSERT_TRUE(res.obstacles[0].has_world_position);
  EXPECT_NEAR(res.obstacles[0].position_ned.x(), 100.0, 1e-9);
  EXPECT_NEAR(res.obstacles[0].position_ned.y(), -50.0 + 10.3, 1e-9);
  EXPECT_NEAR(res.obstacles[0].position_ned.z(), 12.1, 1e-9);
  // 30 deg to starboard of east = south-east: x decreases.
  EXPECT_NEAR(res.obstacles[1].position_ned.x(), 100.0 - 10.0 * std::sin(30 * kDeg), 1e-9);
  EXPECT_NEAR(res.obstacles[1].position_ned.y(), -50.0 + 0.3 + 10.0 * std::cos(30 * kDeg), 1e-9);
  // Eq. (2.2) against the explicit matrix for a general attitude.
  const double ph = 0.1, th = -0.2, ps = 0.7;
  Eigen::Matrix3d r;
  r << std::cos(ps) * std::cos(th),
      -std::sin(ps) * std::cos(ph) + std::cos(ps) * std::sin(th) * std::sin(ph),
      std::sin(ps) * std::sin(ph) + std::cos(ps) * std::cos(ph) * std::sin(th),
      std::sin(ps) * std::cos(th),
      std::cos(ps) * std::cos(ph) + std::sin(ph) * std::sin(th) * std::sin(ps),
      -std::cos(ps) * std::sin(ph) + std::sin(th) * std::sin(ps) * std::cos(ph), -std::sin(th),
      std::cos(th) * std::sin(ph), std::cos(th) * std::cos(ph);
  EXPECT_TRUE(
      hrov::rotationNedFrd(ph, th, ps).isApprox(r, 1e-12));  // the one sonarPoseInWorld uses
}

TEST(Detector, MalformedImagesGiveCleanResults) {
  ObstacleDetector det;
  auto r = det.detect(cv::Mat());
  EXPECT_EQ(r.status, DetectionStatus::kEmptyImage);
  EXPECT_FALSE(r.message.empty());
  EXPECT_TRUE(r.obstacles.empty());

  r = det.detect(cv::Mat(10, 10, CV_8UC3, cv::Scalar(9, 9, 9)));
  EXPECT_EQ(r.status, DetectionStatus::kInvalidType);
  EXPECT_NE(r.message.find("mono8"), std::string::npos);
  r = det.detect(cv::Mat(10, 10, CV_16UC1, cv::Scalar(9)));
  EXPECT_EQ(r.status, DetectionStatus::kInvalidType);
  r = det.detect(cv::Mat(10, 10, CV_32FC1, cv::Scalar(0.5)));
  EXPECT_EQ(r.status, DetectionStatus::kInvalidType);

  r = det.detect(cv::Mat(600, 512, CV_8UC1, cv::Scalar(0)));
  EXPECT_EQ(r.status, DetectionStatus::kUniformImage);
  EXPECT_TRUE(r.obstacles.empty());
  r = det.detect(cv::Mat(600, 512, CV_8UC1, cv::Scalar(255)));
  EXPECT_EQ(r.status, DetectionStatus::kUniformImage);
  EXPECT_TRUE(r.obstacles.empty());
  // Levels that all map to the same transformed level are uniform too.
  cv::Mat low(50, 50, CV_8UC1);
  cv::randu(low, 0, 20);
  EXPECT_EQ(det.detect(low).status, DetectionStatus::kUniformImage);

  r = det.detect(cv::Mat(1, 1, CV_8UC1, cv::Scalar(200)));
  EXPECT_EQ(r.status, DetectionStatus::kUniformImage);
  // Two levels, no small regions: a clean single obstacle.
  cv::Mat half(40, 40, CV_8UC1, cv::Scalar(0));
  half(cv::Rect(0, 0, 40, 20)).setTo(255);
  r = det.detect(half);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.obstacles.size(), 1u);
  EXPECT_EQ(r.obstacles[0].area_px, 800);

  // Salt noise everywhere: N20 cannot be brought to <= 30 before the foreground vanishes.
  cv::Mat salt(200, 200, CV_8UC1, cv::Scalar(0));
  std::mt19937 rng(3);
  for (int k = 0; k < 2000; ++k) salt.at<std::uint8_t>(rng() % 200, rng() % 200) = 255;
  r = det.detect(salt);
  EXPECT_EQ(r.status, DetectionStatus::kThresholdSearchFailed);
  EXPECT_FALSE(r.message.empty());
  EXPECT_TRUE(r.obstacles.empty());

  // Bad range is a programming error: exception naming the field.
  EXPECT_THROW(det.detect(half, -1.0), std::invalid_argument);
}

TEST(Detector, NonContinuousRoiEqualsCopy) {
  const auto f = frame(8);
  cv::Mat big(f.image.rows + 10, f.image.cols + 20, CV_8UC1, cv::Scalar(0));
  f.image.copyTo(big(cv::Rect(7, 3, f.image.cols, f.image.rows)));
  const cv::Mat roi = big(cv::Rect(7, 3, f.image.cols, f.image.rows));
  ASSERT_FALSE(roi.isContinuous());
  ObstacleDetector det;
  const auto a = det.detect(roi);
  const auto b = det.detect(f.image.clone());
  ASSERT_EQ(a.status, b.status);
  EXPECT_EQ(a.threshold, b.threshold);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].area_px, b.obstacles[i].area_px);
    EXPECT_DOUBLE_EQ(a.obstacles[i].centroid_row, b.obstacles[i].centroid_row);
  }
}

TEST(Detector, ReusedDetectorIsStatelessAcrossFrames) {
  ObstacleDetector det;
  const auto f1 = frame(31), f2 = frame(32, 300, 256);
  const auto a1 = det.detect(f1.image);
  det.detect(f2.image);
  det.detect(cv::Mat(5, 5, CV_8UC1, cv::Scalar(1)));
  const auto a2 = det.detect(f1.image);
  ASSERT_EQ(a1.obstacles.size(), a2.obstacles.size());
  EXPECT_EQ(a1.threshold, a2.threshold);
  EXPECT_EQ(a1.n20, a2.n20);
  for (std::size_t i = 0; i < a1.obstacles.size(); ++i)
    EXPECT_EQ(a1.obstacles[i].area_px, a2.obstacles[i].area_px);
}

// ---- Robust options (issue 18) ----

// Every option off (the defaults) gives exactly what the detector gave before the options
// existed: results recorded from the previous build on these frames (seed, speckle grain):
// status, Otsu level, final threshold, N20, regions, obstacles and a checksum of their pixels
// (sum of 1000 row + col).
TEST(RobustOptions, AllOffEqualsThePreviousOutput) {
  struct Expected {
    std::uint32_t seed;
    int grain, status, otsu, threshold, n20, regions;
    std::size_t obstacles;
    long long pixel_sum;
  };
  const Expected expected[] = {{7, 0, 0, 10, 16, 18, 21, 3, 146143642LL},
                               {8, 0, 0, 11, 15, 25, 28, 3, 279916669LL},
                               {7, 3, 0, 11, 15, 23, 26, 3, 244041602LL},
                               {8, 3, 0, 7, 15, 25, 28, 3, 144188791LL}};
  DetectorConfig explicit_off;  // the same, spelled out
  explicit_off.range_gain_normalization = false;
  explicit_off.speckle_filter = SpeckleFilter::kNone;
  explicit_off.min_persistence_pings = 1;
  for (const DetectorConfig& cfg : {DetectorConfig(), explicit_off}) {
    ObstacleDetector det(cfg);
    for (const Expected& e : expected) {
      test::SyntheticFrameSpec spec;
      spec.seed = e.seed;
      spec.speckle_grain = e.grain;
      const auto res = det.detect(test::makeSyntheticFrame(spec).image, 60.0);
      long long sum = 0;
      for (const auto& o : res.obstacles)
        for (const auto& p : o.pixels) sum += 1000LL * p.row + p.col;
      EXPECT_EQ(static_cast<int>(res.status), e.status) << e.seed;
      EXPECT_EQ(res.otsu_threshold, e.otsu) << e.seed;
      EXPECT_EQ(res.threshold, e.threshold) << e.seed;
      EXPECT_EQ(res.n20, e.n20) << e.seed;
      EXPECT_EQ(res.num_regions, e.regions) << e.seed;
      EXPECT_EQ(res.obstacles.size(), e.obstacles) << e.seed;
      EXPECT_EQ(sum, e.pixel_sum) << e.seed;
      EXPECT_EQ(res.persistence_rejected, 0);
    }
  }
}

namespace {

// A frame of multiplicative speckle (exponential intensity, one look) over a grey level
// `level`, with a `size` x `size` bright square target at (row, col).
cv::Mat speckleFrame(std::uint32_t seed, double level, int row, int col, int size,
                     int target = 240) {
  std::mt19937 rng(seed);
  std::exponential_distribution<double> ex(1.0);
  cv::Mat img(300, 256, CV_8UC1);
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c)
      img.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(level * ex(rng));
  img(cv::Rect(col, row, size, size)).setTo(target);
  return img;
}

int obstaclesAt(const DetectionResult& r, int row, int col, int size) {
  int n = 0;
  for (const auto& o : r.obstacles)
    if (o.centroid_row >= row && o.centroid_row < row + size && o.centroid_col >= col &&
        o.centroid_col < col + size)
      ++n;
  return n;
}

}  // namespace

TEST(RobustOptions, SpeckleFiltersLetTheWalkFindTheTargetInHeavySpeckle) {
  // Heavy one-look speckle: its bright tail leaves more than 30 small regions at every level
  // up to the target's, so the thesis pipeline fails (measured: threshold_search_failed on
  // all four frames) and the target is lost. A median or Lee filter before the threshold
  // removes the speckle: the walk succeeds and the target is the only obstacle.
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    const cv::Mat img = speckleFrame(seed, 60.0, 120, 100, 14);
    DetectorConfig med, lee;
    med.speckle_filter = SpeckleFilter::kMedian;
    med.speckle_window_px = 5;
    lee.speckle_filter = SpeckleFilter::kLee;
    lee.speckle_window_px = 7;
    lee.lee_noise_cv = 1.0;  // one look: the coefficient of variation of exponential speckle
    const auto r_off = ObstacleDetector().detect(img);
    EXPECT_EQ(r_off.status, DetectionStatus::kThresholdSearchFailed) << seed;
    EXPECT_EQ(obstaclesAt(r_off, 120, 100, 14), 0) << seed;
    for (const DetectorConfig& c : {med, lee}) {
      const auto r = ObstacleDetector(c).detect(img);
      ASSERT_TRUE(r.ok()) << toString(c.speckle_filter) << ": " << r.message;
      EXPECT_EQ(r.obstacles.size(), 1u) << toString(c.speckle_filter) << " seed " << seed;
      EXPECT_EQ(obstaclesAt(r, 120, 100, 14), 1) << toString(c.speckle_filter) << " seed " << seed;
    }
  }
}

TEST(RobustOptions, LeeFilterFlattensSpeckleKeepsEdges) {
  const cv::Mat img = speckleFrame(9, 60.0, 100, 100, 40);
  cv::Mat out;
  leeSpeckle(img, out, 7, 1.0);
  cv::Scalar m0, s0, m1, s1;
  const cv::Rect flat(10, 200, 100, 80);
  cv::meanStdDev(img(flat), m0, s0);
  cv::meanStdDev(out(flat), m1, s1);
  EXPECT_LT(s1[0], 0.5 * s0[0]);                   // speckle variance down
  EXPECT_NEAR(m1[0], m0[0], 0.15 * m0[0]);         // mean level kept
  EXPECT_EQ(out.at<std::uint8_t>(120, 120), 240);  // inside the target (Ci = 0 there: its mean)
}

TEST(RobustOptions, RangeGainNormalizationFindsAFarTargetUnderABrightNearField) {
  // A bright near field (rows 0..59, 6x the level) and a faint far target that is bright
  // only relative to its own range: without normalisation the near field is what the
  // threshold picks; with it, the far target.
  std::mt19937 rng(5);
  std::exponential_distribution<double> ex(1.0);
  cv::Mat img(300, 256, CV_8UC1);
  for (int r = 0; r < img.rows; ++r) {
    const double level = r < 60 ? 60.0 : 6.0;
    for (int c = 0; c < img.cols; ++c)
      img.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(level * ex(rng));
  }
  img(cv::Rect(150, 240, 12, 12)).setTo(110);
  DetectorConfig gain;
  gain.range_gain_normalization = true;
  gain.speckle_filter = SpeckleFilter::kMedian;
  DetectorConfig med_only;
  med_only.speckle_filter = SpeckleFilter::kMedian;
  const auto r_off = ObstacleDetector(med_only).detect(img);
  const auto r_on = ObstacleDetector(gain).detect(img);
  ASSERT_TRUE(r_on.ok()) << r_on.message;
  EXPECT_EQ(obstaclesAt(r_off, 240, 150, 12), 0);
  EXPECT_EQ(obstaclesAt(r_on, 240, 150, 12), 1);
  int near_on = 0;
  for (const auto& o : r_on.obstacles) near_on += o.centroid_row < 60;
  EXPECT_EQ(near_on, 0);
  // The normalised rows have the same median level.
  cv::Mat n;
  normalizeRangeGain(img, n, 50, 8.0);
  cv::Mat a = n.row(10).clone(), b = n.row(200).clone();
  std::sort(a.begin<std::uint8_t>(), a.end<std::uint8_t>());
  std::sort(b.begin<std::uint8_t>(), b.end<std::uint8_t>());
  EXPECT_NEAR(a.at<std::uint8_t>(128), b.at<std::uint8_t>(128), 1);
}

TEST(RobustOptions, PersistenceKeepsTheStaticTargetDropsMovingClutter) {
  // A static target and a clutter blob that jumps to a new place every ping.
  DetectorConfig cfg;
  cfg.min_persistence_pings = 3;
  cfg.persistence_gate_px = 3;
  ObstacleDetector det(cfg);
  for (int ping = 0; ping < 6; ++ping) {
    cv::Mat img = speckleFrame(20 + ping, 8.0, 100, 60, 12);
    img(cv::Rect(20 + 35 * ping, 220, 12, 12)).setTo(240);  // clutter, 35 px further each ping
    const auto r = det.detect(img);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(obstaclesAt(r, 100, 60, 12), ping >= 2 ? 1 : 0) << "ping " << ping;
    EXPECT_EQ(r.obstacles.size(), ping >= 2 ? 1u : 0u) << "ping " << ping;
    EXPECT_GE(r.persistence_rejected, ping >= 2 ? 1 : 2) << "ping " << ping;
  }
  // A failed frame breaks the streak: two more pings before the target is reported again.
  det.detect(cv::Mat(300, 256, CV_8UC1, cv::Scalar(0)));
  EXPECT_EQ(det.detect(speckleFrame(40, 8.0, 100, 60, 12)).obstacles.size(), 0u);
  EXPECT_EQ(det.detect(speckleFrame(41, 8.0, 100, 60, 12)).obstacles.size(), 0u);
  EXPECT_EQ(det.detect(speckleFrame(42, 8.0, 100, 60, 12)).obstacles.size(), 1u);
  // keep_obstacle_pixels = false still works (pixels used internally, not returned).
  cfg.keep_obstacle_pixels = false;
  ObstacleDetector det2(cfg);
  for (int ping = 0; ping < 3; ++ping) {
    const auto r = det2.detect(speckleFrame(50 + ping, 8.0, 100, 60, 12));
    EXPECT_EQ(r.obstacles.size(), ping >= 2 ? 1u : 0u);
    for (const auto& o : r.obstacles) EXPECT_TRUE(o.pixels.empty());
  }
}

TEST(RobustOptions, ParametersAreBoundsChecked) {
  auto bad = [](auto set, const char* field) {
    DetectorConfig c;
    set(c);
    try {
      ObstacleDetector d(c);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  bad([](DetectorConfig& c) { c.range_gain_percentile = 0; }, "range_gain_percentile");
  bad([](DetectorConfig& c) { c.range_gain_percentile = 100; }, "range_gain_percentile");
  bad([](DetectorConfig& c) { c.range_gain_max = 0.99; }, "range_gain_max");
  bad([](DetectorConfig& c) { c.range_gain_max = 101; }, "range_gain_max");
  bad([](DetectorConfig& c) { c.range_gain_max = NAN; }, "range_gain_max");
  bad([](DetectorConfig& c) { c.speckle_window_px = 4; }, "speckle_window_px");
  bad([](DetectorConfig& c) { c.speckle_window_px = 1; }, "speckle_window_px");
  bad([](DetectorConfig& c) { c.speckle_window_px = 17; }, "speckle_window_px");
  bad([](DetectorConfig& c) { c.lee_noise_cv = 0; }, "lee_noise_cv");
  bad([](DetectorConfig& c) { c.lee_noise_cv = 2.01; }, "lee_noise_cv");
  bad([](DetectorConfig& c) { c.min_persistence_pings = 0; }, "min_persistence_pings");
  bad([](DetectorConfig& c) { c.min_persistence_pings = 51; }, "min_persistence_pings");
  bad([](DetectorConfig& c) { c.persistence_gate_px = -1; }, "persistence_gate_px");
  bad([](DetectorConfig& c) { c.persistence_gate_px = 51; }, "persistence_gate_px");
  bad([](DetectorConfig& c) { c.speckle_filter = static_cast<SpeckleFilter>(7); },
      "speckle_filter");
  // The edges themselves are accepted.
  DetectorConfig edge;
  edge.range_gain_percentile = 99;
  edge.range_gain_max = 100;
  edge.speckle_window_px = 15;
  edge.lee_noise_cv = 2.0;
  edge.min_persistence_pings = 50;
  edge.persistence_gate_px = 50;
  EXPECT_NO_THROW(ObstacleDetector{edge});
  EXPECT_EQ(speckleFilterFromString("lee"), SpeckleFilter::kLee);
  EXPECT_THROW(speckleFilterFromString("Median"), std::invalid_argument);
}

// Region contrast test (issue 18). A frame with a compact echo (level 200) on a dark floor
// (30..50) and a patch of floor texture (180) inside a bright band of floor (125..140) that
// spans every beam; 45 one-pixel specks (165) make the N20 walk end above them, so the band
// is below the final threshold and both the echo and the patch are regions > 10 px.
cv::Mat textureFrame(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> floor_level(30, 50), band_level(125, 140);
  cv::Mat img(200, 128, CV_8UC1);
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c)
      img.at<std::uint8_t>(r, c) =
          static_cast<std::uint8_t>(r >= 120 && r < 160 ? band_level(rng) : floor_level(rng));
  img(cv::Rect(30, 40, 8, 8)).setTo(200);   // echo: rows 40..47, cols 30..37
  img(cv::Rect(60, 135, 6, 6)).setTo(180);  // texture: rows 135..140, cols 60..65
  for (int r = 170; r <= 190; r += 5)
    for (int c = 10; c <= 90; c += 10) img.at<std::uint8_t>(r, c) = 165;
  return img;
}

TEST(RegionContrast, OffKeepsTheTextureOnKeepsOnlyTheEcho) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const cv::Mat img = textureFrame(seed);
    const auto off = ObstacleDetector().detect(img);
    ASSERT_TRUE(off.ok()) << off.message;
    ASSERT_EQ(off.obstacles.size(), 2u) << seed;  // the thesis keeps both
    EXPECT_EQ(obstaclesAt(off, 40, 30, 8), 1);
    EXPECT_EQ(obstaclesAt(off, 135, 60, 6), 1);
    EXPECT_EQ(off.contrast_rejected, 0);
    for (RegionBackground b : {RegionBackground::kAnnulus, RegionBackground::kRangeRow}) {
      DetectorConfig c;
      c.region_contrast = b;
      c.region_min_snr_db =
          3.0;  // echo 10 log10(200 / 40) = 7.0 dB, texture 10 log10(180 / 132) = 1.3 dB
      const auto on = ObstacleDetector(c).detect(img);
      ASSERT_TRUE(on.ok()) << on.message;
      EXPECT_EQ(on.threshold, off.threshold);  // the test runs after the threshold
      ASSERT_EQ(on.obstacles.size(), 1u) << toString(b) << " seed " << seed;
      EXPECT_EQ(obstaclesAt(on, 40, 30, 8), 1) << toString(b);
      EXPECT_EQ(on.contrast_rejected, 1) << toString(b);
      EXPECT_EQ(on.obstacles[0].pixels.size(), 64u);  // kept pixels untouched
      // A bound above the echo's contrast drops it too; one below the texture's keeps both.
      c.region_min_snr_db = 8.0;
      EXPECT_EQ(ObstacleDetector(c).detect(img).obstacles.size(), 0u) << toString(b);
      c.region_min_snr_db = 1.0;
      EXPECT_EQ(ObstacleDetector(c).detect(img).obstacles.size(), 2u) << toString(b);
    }
    // The minimum peak level alone (SNR bound at its floor): 190 drops the 180 patch.
    DetectorConfig peak;
    peak.region_contrast = RegionBackground::kRangeRow;
    peak.region_min_snr_db = -20.0;
    peak.region_min_peak_level = 190;
    const auto p = ObstacleDetector(peak).detect(img);
    ASSERT_EQ(p.obstacles.size(), 1u);
    EXPECT_EQ(obstaclesAt(p, 40, 30, 8), 1);
    // Without kept pixels the result carries none, as without the test.
    DetectorConfig nopix;
    nopix.region_contrast = RegionBackground::kAnnulus;
    nopix.region_min_snr_db = 3.0;
    nopix.keep_obstacle_pixels = false;
    const auto np = ObstacleDetector(nopix).detect(img);
    ASSERT_EQ(np.obstacles.size(), 1u);
    EXPECT_TRUE(np.obstacles[0].pixels.empty());
  }
}

TEST(RegionContrast, AnnulusMeanLeavesOutForegroundAndTheGuard) {
  // 2 x 2 region of 100 at rows/cols 4..5; guard 1 (level 90, not counted), ring 1 at level 20
  // except one foreground pixel (level 250, transformed > t) which is left out.
  cv::Mat level(10, 10, CV_8UC1, cv::Scalar(20));
  level(cv::Rect(3, 3, 4, 4)).setTo(90);
  level(cv::Rect(4, 4, 2, 2)).setTo(100);
  level.at<std::uint8_t>(2, 2) = 250;
  cv::Mat fg = level.clone();  // threshold 200: only the 250 pixel is foreground
  RegionContrastTest t(RegionBackground::kAnnulus, 1, 1, 6.0, 0);
  t.prepare(level, fg, 200);
  const std::vector<PixelRC> region = {{4, 4}, {4, 5}, {5, 4}, {5, 5}};
  const RegionContrast m = t.measure(region, 4, 5, 4, 5);
  EXPECT_DOUBLE_EQ(m.echo_mean, 100.0);
  EXPECT_EQ(m.echo_peak, 100);
  EXPECT_DOUBLE_EQ(m.background, 20.0);
  EXPECT_NEAR(m.snr_db, 10.0 * std::log10(5.0), 1e-12);
  EXPECT_TRUE(t.passes(m));  // 6.99 dB >= 6
  // The ring clipped at the image border: a region in the corner still has a background.
  const RegionContrast corner = t.measure({{0, 0}}, 0, 0, 0, 0);
  EXPECT_DOUBLE_EQ(corner.background, 20.0);
  // Range row: median of each row over the beams, averaged over the region's rows.
  RegionContrastTest rr(RegionBackground::kRangeRow, 2, 4, 0.0, 0);
  rr.prepare(level, fg, 200);
  EXPECT_DOUBLE_EQ(rr.measure(region, 4, 5, 4, 5).background, 20.0);  // 6 of 10 beams at 20
}

TEST(RegionContrast, RangeRowMediansAreEachRowsMiddleLevel) {
  // Row r of 5 beams: the 3rd smallest level (cols / 2 = 2 levels below it); a 4-beam row
  // takes the upper middle one (2 below it).
  cv::Mat a = (cv::Mat_<std::uint8_t>(3, 5) << 9, 1, 5, 3, 7,  //
               0, 0, 0, 200, 255,                              //
               4, 4, 4, 4, 4);
  const std::vector<double> m = hrov_sonar::rangeRowMedians(a);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0], 5.0);
  EXPECT_EQ(m[1], 0.0);
  EXPECT_EQ(m[2], 4.0);
  cv::Mat b = (cv::Mat_<std::uint8_t>(1, 4) << 10, 40, 20, 30);
  EXPECT_EQ(hrov_sonar::rangeRowMedians(b)[0], 30.0);
  EXPECT_THROW(hrov_sonar::rangeRowMedians(cv::Mat(2, 2, CV_16UC1)), std::invalid_argument);
}

TEST(RegionContrast, ParametersAreBoundsChecked) {
  auto bad = [](auto set, const char* field) {
    DetectorConfig c;
    set(c);
    try {
      ObstacleDetector d(c);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  bad([](DetectorConfig& c) { c.region_min_snr_db = 40.5; }, "region_min_snr_db");
  bad([](DetectorConfig& c) { c.region_min_snr_db = -21; }, "region_min_snr_db");
  bad([](DetectorConfig& c) { c.region_min_snr_db = NAN; }, "region_min_snr_db");
  bad([](DetectorConfig& c) { c.region_min_peak_level = 256; }, "region_min_peak_level");
  bad([](DetectorConfig& c) { c.region_min_peak_level = -1; }, "region_min_peak_level");
  bad([](DetectorConfig& c) { c.region_guard_px = 21; }, "region_guard_px");
  bad([](DetectorConfig& c) { c.region_guard_px = -1; }, "region_guard_px");
  bad([](DetectorConfig& c) { c.region_ring_px = 0; }, "region_ring_px");
  bad([](DetectorConfig& c) { c.region_ring_px = 31; }, "region_ring_px");
  bad([](DetectorConfig& c) { c.region_contrast = static_cast<RegionBackground>(9); },
      "region_contrast");
  DetectorConfig edge;
  edge.region_contrast = RegionBackground::kAnnulus;
  edge.region_min_snr_db = 40;
  edge.region_min_peak_level = 255;
  edge.region_guard_px = 20;
  edge.region_ring_px = 30;
  EXPECT_NO_THROW(ObstacleDetector{edge});
  EXPECT_EQ(regionBackgroundFromString("range_row"), RegionBackground::kRangeRow);
  EXPECT_THROW(regionBackgroundFromString("Annulus"), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Region classifier (issue 18, region_classifier.h; README "Region classifier")

namespace {

// A stump on one feature: x[feature] <= threshold -> left_value, else right_value.
RegionTree stump(int feature, double threshold, double left_value, double right_value) {
  RegionTree t;
  t.feature = {feature, -1, -1};
  t.threshold = {threshold, 0.0, 0.0};
  t.left = {1, -1, -1};
  t.right = {2, -1, -1};
  t.value = {0.0, left_value, right_value};
  return t;
}

}  // namespace

TEST(RegionClassifier, FeaturesOfAHandMadeRegion) {
  // 40 x 10 frame at level 20; a 2 x 2 region of 100 at rows 4..5, cols 4..5; behind it (rows
  // 6..25 of its two beams) level 60, so its 20 samples per beam average 60 against row
  // medians of 20 (2 of 10 beams at 60).
  cv::Mat level(40, 10, CV_8UC1, cv::Scalar(20));
  level(cv::Rect(4, 6, 2, 20)).setTo(60);
  level(cv::Rect(4, 4, 2, 2)).setTo(100);
  RegionFeatureExtractor fx;
  fx.prepare(level, level, 90);  // foreground: the region only
  const std::vector<PixelRC> region = {{4, 4}, {4, 5}, {5, 4}, {5, 5}};
  const std::vector<cv::Point2d> centroids = {{4.5, 4.5}, {4.5, 53.4}, {4.5, 55.6}};
  const RegionFeatures x = fx.measure(region, 4, 5, 4, 5, centroids, 0);
  EXPECT_DOUBLE_EQ(x[kFeatRangeMinFrac], 4.0 / 40.0);
  EXPECT_DOUBLE_EQ(x[kFeatRangeMaxFrac], 5.0 / 40.0);
  EXPECT_DOUBLE_EQ(x[kFeatBearingFrac], 4.5 / 10.0);
  EXPECT_DOUBLE_EQ(x[kFeatAreaPx], 4.0);
  EXPECT_DOUBLE_EQ(x[kFeatExtentBearingPx], 2.0);
  EXPECT_DOUBLE_EQ(x[kFeatPeakLevel], 100.0);
  EXPECT_DOUBLE_EQ(x[kFeatMeanLevel], 100.0);
  // Annulus (Chebyshev distance 3..6): rows 0..11 x cols 0..9 (clipped) minus rows 2..7 x
  // cols 2..7, 84 pixels; at 60 those of rows 8..11 in cols 4, 5: 8 of them.
  EXPECT_NEAR(x[kFeatSnrAnnulusDb], 10.0 * std::log10(100.0 / ((76 * 20.0 + 8 * 60.0) / 84.0)),
              1e-9);
  EXPECT_NEAR(x[kFeatSnrRangeRowDb], 10.0 * std::log10(100.0 / 20.0), 1e-12);
  EXPECT_NEAR(x[kFeatBehindDb], 10.0 * std::log10(60.0 / 20.0), 1e-12);
  // Window: rows 0..13, cols 0..9 (clipped) without the region: 16 pixels at 60, 120 at 20.
  const double m = (16 * 60.0 + 120 * 20.0) / 136.0;
  const double sd = std::sqrt((16 * 60.0 * 60.0 + 120 * 20.0 * 20.0) / 136.0 - m * m);
  EXPECT_NEAR(x[kFeatWindowStd], sd, 1e-9);
  EXPECT_DOUBLE_EQ(x[kFeatNeighbours50], 1.0);  // 48.9 px away counts, 51.1 px does not
  // At the far edge there is nothing behind: 0 dB.
  const RegionFeatures far = fx.measure({{39, 0}}, 39, 39, 0, 0, {{0.0, 39.0}}, 0);
  EXPECT_DOUBLE_EQ(far[kFeatBehindDb], 0.0);
  EXPECT_DOUBLE_EQ(far[kFeatNeighbours50], 0.0);
  EXPECT_STREQ(regionFeatureName(kFeatNeighbours50), "neighbours_50px");
}

TEST(RegionClassifier, DropsTheRegionTheTreesScoreLowKeepsTheOther) {
  // textureFrame: the thesis keeps the echo (rows 40..47, peak 200) and the texture patch
  // (rows 135..140 of 200, peak 180). Trees: far edge <= 0.5 of the range +2 else -3; peak <=
  // 190 -1 else +1; bias 0.5. Echo 0.5 + 2 + 1 = 3.5, texture 0.5 - 3 - 1 = -3.5.
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const cv::Mat img = textureFrame(seed);
    DetectorConfig c;
    c.region_classifier_trees = {stump(kFeatRangeMaxFrac, 0.5, 2.0, -3.0),
                                 stump(kFeatPeakLevel, 190.0, -1.0, 1.0)};
    c.region_classifier_bias = 0.5;
    c.region_classifier_min_score = 0.0;
    const auto off = ObstacleDetector().detect(img);
    const auto on = ObstacleDetector(c).detect(img);
    ASSERT_TRUE(on.ok()) << on.message;
    ASSERT_EQ(off.obstacles.size(), 2u);
    EXPECT_EQ(on.threshold, off.threshold);  // the stage runs after the threshold
    ASSERT_EQ(on.obstacles.size(), 1u) << seed;
    EXPECT_EQ(obstaclesAt(on, 40, 30, 8), 1);
    EXPECT_DOUBLE_EQ(on.obstacles[0].region_score, 3.5);
    EXPECT_EQ(on.obstacles[0].pixels.size(), 64u);  // kept region untouched
    EXPECT_EQ(on.classifier_rejected, 1);
    // The bound decides: above 3.5 drops both, at -3.5 keeps both.
    c.region_classifier_min_score = 3.6;
    EXPECT_EQ(ObstacleDetector(c).detect(img).obstacles.size(), 0u);
    c.region_classifier_min_score = -3.5;
    const auto both = ObstacleDetector(c).detect(img);
    ASSERT_EQ(both.obstacles.size(), 2u);
    EXPECT_EQ(both.classifier_rejected, 0);
    // After the contrast test: the two stages combine (the SNR bound 8 dB drops the echo too).
    c.region_contrast = RegionBackground::kAnnulus;
    c.region_min_snr_db = 8.0;
    const auto combined = ObstacleDetector(c).detect(img);
    EXPECT_EQ(combined.obstacles.size(), 0u);
    EXPECT_EQ(combined.contrast_rejected, 2);
    EXPECT_EQ(combined.classifier_rejected, 0);
  }
}

TEST(RegionClassifier, OffOrFeaturesOnlyIsTheThesisOutput) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const cv::Mat img = textureFrame(seed);
    const auto off = ObstacleDetector().detect(img);
    DetectorConfig f;
    f.compute_region_features = true;
    const auto with = ObstacleDetector(f).detect(img);
    ASSERT_EQ(with.obstacles.size(), off.obstacles.size());
    for (std::size_t i = 0; i < off.obstacles.size(); ++i) {
      EXPECT_EQ(with.obstacles[i].area_px, off.obstacles[i].area_px);
      EXPECT_DOUBLE_EQ(with.obstacles[i].centroid_row, off.obstacles[i].centroid_row);
      EXPECT_EQ(with.obstacles[i].region_features.size(),
                static_cast<std::size_t>(kRegionFeatureCount));
      EXPECT_TRUE(off.obstacles[i].region_features.empty());
    }
    EXPECT_EQ(with.classifier_rejected, 0);
  }
}

TEST(RegionClassifier, ParametersAreBoundsCheckedNamingFieldValueAndBound) {
  auto bad = [](auto set, const std::vector<std::string>& parts) {
    DetectorConfig c;
    c.region_classifier_trees = {stump(kFeatAreaPx, 20.0, -1.0, 1.0)};
    set(c);
    try {
      ObstacleDetector d(c);
      ADD_FAILURE() << parts[0] << " accepted";
    } catch (const std::invalid_argument& e) {
      for (const auto& p : parts)
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  };
  bad([](DetectorConfig& c) { c.region_classifier_trees[0].feature[0] = 12; },
      {"DetectorConfig.region_classifier_trees[0].feature[0]", "in [-1, 11]", "got 12"});
  bad([](DetectorConfig& c) { c.region_classifier_trees[0].left[0] = 0; },
      {"region_classifier_trees[0].left[0]", "in [1, 2]", "got 0"});
  bad([](DetectorConfig& c) { c.region_classifier_trees[0].right[0] = 3; },
      {"region_classifier_trees[0].right[0]", "got 3"});
  bad([](DetectorConfig& c) { c.region_classifier_trees[0].value.pop_back(); },
      {"region_classifier_trees[0].value (length)", "got 2"});
  bad([](DetectorConfig& c) { c.region_classifier_trees[0].threshold[0] = NAN; },
      {"region_classifier_trees[0].threshold[0]", "finite"});
  bad([](DetectorConfig& c) { c.region_classifier_trees[0].value[2] = 101.0; },
      {"region_classifier_trees[0].value[2]", "[-100, 100]", "got 101"});
  bad([](DetectorConfig& c) { c.region_classifier_trees.push_back(RegionTree{}); },
      {"region_classifier_trees[1].feature (number of nodes)", "in [1, 255]", "got 0"});
  bad([](DetectorConfig& c) { c.region_classifier_bias = -100.5; },
      {"DetectorConfig.region_classifier_bias", "got -100.5"});
  bad([](DetectorConfig& c) { c.region_classifier_min_score = INFINITY; },
      {"DetectorConfig.region_classifier_min_score", "finite"});
  DetectorConfig ok;
  ok.region_classifier_trees = {stump(kFeatAreaPx, 20.0, -1.0, 1.0)};
  EXPECT_NO_THROW(ObstacleDetector{ok});
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
