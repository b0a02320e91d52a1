#include <gtest/gtest.h>

#include <cmath>

#include "hrov_sonar/config.h"

using namespace hrov_sonar;

TEST(Config, ShippedFileLoadsWithThesisValues) {
  const auto c = loadSonarConfig(std::string(HROV_SONAR_CONFIG_DIR) + "/sonar_detection.yaml");
  EXPECT_DOUBLE_EQ(c.detection.power_law_exponent, 1.3);  // thesis_tables.yaml
  EXPECT_DOUBLE_EQ(c.detection.power_law_gain, 0.1);
  EXPECT_EQ(c.detection.n20_area_px, 20);
  EXPECT_EQ(c.detection.n20_max_count, 30);
  EXPECT_EQ(c.detection.min_obstacle_area_px, 10);
  EXPECT_DOUBLE_EQ(c.max_range_m, 60.0);
  EXPECT_NEAR(c.fov_rad, 60.0 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.octomap.resolution_m, 0.5);
  EXPECT_NO_THROW(ObstacleDetector{c.detection});
  EXPECT_NO_THROW(ObstacleMap{c.octomap});
}

TEST(Config, RefusesTyposBadTypesAndBadValues) {
  EXPECT_THROW(parseSonarConfig("detection: {power_law_gian: 0.1}"), std::invalid_argument);
  EXPECT_THROW(parseSonarConfig("detections: {}"), std::invalid_argument);
  EXPECT_THROW(parseSonarConfig("detection: {n20_area_px: twenty}"), std::invalid_argument);
  EXPECT_THROW(parseSonarConfig("octomap: {prob_hit: 0.3}"), std::invalid_argument);
  EXPECT_THROW(parseSonarConfig("sonar: {mount_offset_frd_m: [1, 2]}"), std::invalid_argument);
  EXPECT_THROW(parseSonarConfig("sonar: {max_range_m: -5}"), std::invalid_argument);
  EXPECT_THROW(parseSonarConfig("detection: [1, 2"), std::invalid_argument);
  EXPECT_THROW(loadSonarConfig("/nonexistent/sonar.yaml"), std::runtime_error);
  try {
    parseSonarConfig("octomap: {resolution: 0.5}");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("octomap.resolution"), std::string::npos);
  }
  const auto c = parseSonarConfig("sonar: {mount_rpy_deg: [0, -10, 0]}\n");
  EXPECT_NEAR(c.mount.pitch, -10.0 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.detection.power_law_exponent, 1.3);  // default kept
}

TEST(Config, RegionClassifierOffInTheShippedFileParsedAndChecked) {
  const auto shipped =
      loadSonarConfig(std::string(HROV_SONAR_CONFIG_DIR) + "/sonar_detection.yaml");
  EXPECT_TRUE(shipped.detection.region_classifier_trees.empty());  // off: the thesis
  const auto c = parseSonarConfig(
      "detection:\n  region_classifier_bias: -0.25\n  region_classifier_min_score: 0.5\n"
      "  region_classifier_trees:\n"
      "    - {feature: [3, -1, -1], threshold: [20.5, 0, 0], left: [1, -1, -1],"
      " right: [2, -1, -1], value: [0, -1.5, 2]}\n");
  ASSERT_EQ(c.detection.region_classifier_trees.size(), 1u);
  const RegionTree& t = c.detection.region_classifier_trees[0];
  EXPECT_EQ(t.feature, (std::vector<int>{3, -1, -1}));
  EXPECT_DOUBLE_EQ(t.threshold[0], 20.5);
  EXPECT_DOUBLE_EQ(t.value[2], 2.0);
  EXPECT_DOUBLE_EQ(c.detection.region_classifier_bias, -0.25);
  EXPECT_DOUBLE_EQ(c.detection.region_classifier_min_score, 0.5);
  const RegionClassifier rc(c.detection.region_classifier_trees, -0.25, 0.5);
  RegionFeatures x{};
  x[kFeatAreaPx] = 20.0;
  EXPECT_DOUBLE_EQ(rc.score(x), -1.75);
  EXPECT_FALSE(rc.keeps(rc.score(x)));
  x[kFeatAreaPx] = 21.0;
  EXPECT_DOUBLE_EQ(rc.score(x), 1.75);
  EXPECT_TRUE(rc.keeps(rc.score(x)));
  auto refused = [](const std::string& yaml, const std::string& part) {
    try {
      parseSonarConfig(yaml);
      ADD_FAILURE() << yaml << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  refused(
      "detection: {region_classifier_trees: [{feature: [-1], threshold: [0], left: [-1],"
      " right: [-1], value: [0], depth: 3}]}",
      "detection.region_classifier_trees[0].depth");
  refused(
      "detection: {region_classifier_trees: [{feature: [12, -1, -1], threshold: [0, 0, 0],"
      " left: [1, -1, -1], right: [2, -1, -1], value: [0, 1, 2]}]}",
      "region_classifier_trees[0].feature[0] must be in [-1, 11] (-1 = leaf), got 12");
  refused("detection: {region_classifier_trees: {feature: [-1]}}",
          "'detection.region_classifier_trees' must be a list of trees");
  refused("detection: {region_classifier_min_score: 200}",
          "region_classifier_min_score must be finite in [-100, 100], got 200");
}

TEST(Config, ArisRegionClassifierKeepsAnObjectDropsTheNearField) {
  // config/sonar_detection_aris.yaml (fit_region_classifier.py): on the median feature vector
  // of the held-out frames' regions on an object (mid-range) it keeps, on that of the
  // regions on nothing in the nearest quarter of the range it drops (README "Region
  // classifier"; scores 1.17 and -4.01 against the bound 0.41 when fitted).
  const auto c = loadSonarConfig(std::string(HROV_SONAR_CONFIG_DIR) + "/sonar_detection_aris.yaml");
  EXPECT_EQ(c.detection.n20_max_count, 60);
  ASSERT_EQ(c.detection.region_classifier_trees.size(), 20u);
  const RegionClassifier rc(c.detection.region_classifier_trees, c.detection.region_classifier_bias,
                            c.detection.region_classifier_min_score);
  const RegionFeatures object = {0.561, 0.588, 0.525, 41.0,  12.0,  213.0,
                                 179.5, 2.055, 2.902, 1.085, 26.77, 4.0};
  const RegionFeatures near_field = {0.074, 0.085, 0.526, 33.0,  13.0,  190.0,
                                     172.6, 1.575, 1.348, 0.376, 23.31, 3.0};
  EXPECT_TRUE(rc.keeps(rc.score(object))) << rc.score(object);
  EXPECT_FALSE(rc.keeps(rc.score(near_field))) << rc.score(near_field);
  EXPECT_GT(rc.score(object), rc.score(near_field) + 3.0);
  EXPECT_NO_THROW(ObstacleDetector{c.detection});
}

TEST(Config, RobustOptionsOffInTheShippedFileAndParsed) {
  const auto shipped =
      loadSonarConfig(std::string(HROV_SONAR_CONFIG_DIR) + "/sonar_detection.yaml");
  EXPECT_FALSE(shipped.detection.range_gain_normalization);
  EXPECT_EQ(shipped.detection.speckle_filter, SpeckleFilter::kNone);
  EXPECT_EQ(shipped.detection.min_persistence_pings, 1);
  const auto c = parseSonarConfig(
      "detection: {range_gain_normalization: true, range_gain_percentile: 40, range_gain_max: 4,"
      " speckle_filter: lee, speckle_window_px: 7, lee_noise_cv: 0.8, min_persistence_pings: 3,"
      " persistence_gate_px: 5}");
  EXPECT_TRUE(c.detection.range_gain_normalization);
  EXPECT_EQ(c.detection.range_gain_percentile, 40);
  EXPECT_DOUBLE_EQ(c.detection.range_gain_max, 4.0);
  EXPECT_EQ(c.detection.speckle_filter, SpeckleFilter::kLee);
  EXPECT_EQ(c.detection.speckle_window_px, 7);
  EXPECT_DOUBLE_EQ(c.detection.lee_noise_cv, 0.8);
  EXPECT_EQ(c.detection.min_persistence_pings, 3);
  EXPECT_EQ(c.detection.persistence_gate_px, 5);
  auto message = [](const std::string& yaml) {
    try {
      parseSonarConfig(yaml);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("detection: {speckle_filter: gauss}").find("detection.speckle_filter"),
            std::string::npos);
  EXPECT_NE(message("detection: {speckle_filter: gauss}").find("gauss"), std::string::npos);
  EXPECT_NE(message("detection: {speckle_window_px: 4}").find("speckle_window_px"),
            std::string::npos);
  EXPECT_NE(message("detection: {min_persistence_pings: 0}").find("min_persistence_pings"),
            std::string::npos);
  EXPECT_NE(message("detection: {range_gain_max: 0.5}").find("range_gain_max"), std::string::npos);
  EXPECT_NE(
      message("detection: {range_gain_normalization: maybe}").find("range_gain_normalization"),
      std::string::npos);
}

TEST(Config, RegionContrastOffInTheShippedFileParsedAndChecked) {
  const auto shipped =
      loadSonarConfig(std::string(HROV_SONAR_CONFIG_DIR) + "/sonar_detection.yaml");
  EXPECT_EQ(shipped.detection.region_contrast, RegionBackground::kNone);
  const auto c = parseSonarConfig(
      "detection: {region_contrast: annulus, region_min_snr_db: 2.5, region_min_peak_level: 200,"
      " region_guard_px: 3, region_ring_px: 8}");
  EXPECT_EQ(c.detection.region_contrast, RegionBackground::kAnnulus);
  EXPECT_DOUBLE_EQ(c.detection.region_min_snr_db, 2.5);
  EXPECT_EQ(c.detection.region_min_peak_level, 200);
  EXPECT_EQ(c.detection.region_guard_px, 3);
  EXPECT_EQ(c.detection.region_ring_px, 8);
  auto message = [](const std::string& yaml) {
    try {
      parseSonarConfig(yaml);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string bad_name = message("detection: {region_contrast: cfar}");
  EXPECT_NE(bad_name.find("detection.region_contrast"), std::string::npos) << bad_name;
  EXPECT_NE(bad_name.find("cfar"), std::string::npos) << bad_name;
  const std::string bad_snr = message("detection: {region_min_snr_db: 41}");
  EXPECT_NE(bad_snr.find("region_min_snr_db must be in [-20, 40] dB, got 41"), std::string::npos)
      << bad_snr;
  EXPECT_NE(message("detection: {region_ring_px: 0}").find("region_ring_px"), std::string::npos);
  EXPECT_NE(
      message("detection: {region_min_peak: 3}").find("unknown key 'detection.region_min_peak'"),
      std::string::npos);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
