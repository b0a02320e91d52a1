#include "hrov_sonar/config.h"

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "hrov_common/angles.h"

namespace hrov_sonar {

namespace {

void checkKeys(const YAML::Node& node, const std::string& section,
               const std::set<std::string>& allowed) {
  if (!node.IsMap()) throw std::invalid_argument("sonar config: '" + section + "' must be a map");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key))
      throw std::invalid_argument("sonar config: unknown key '" + section + "." + key + "'");
  }
}

template <typename T>
void read(const YAML::Node& node, const std::string& section, const std::string& key, T& out) {
  if (!node[key]) return;
  try {
    out = node[key].as<T>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument("sonar config: '" + section + "." + key + "' has the wrong type");
  }
}

Eigen::Vector3d readVec3(const YAML::Node& node, const std::string& section, const std::string& key,
                         const Eigen::Vector3d& def) {
  if (!node[key]) return def;
  std::vector<double> v;
  read(node, section, key, v);
  if (v.size() != 3)
    throw std::invalid_argument("sonar config: '" + section + "." + key + "' needs 3 numbers");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

std::string wrap(const std::string& what, const std::exception& e) {
  return "sonar config: " + what + ": " + e.what();
}

}  // namespace

SonarPipelineConfig parseSonarConfig(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(wrap("YAML syntax error", e));
  }
  SonarPipelineConfig c;
  if (!root || root.IsNull()) return c;
  checkKeys(root, "<root>", {"detection", "sonar", "octomap"});
  if (const YAML::Node d = root["detection"]) {
    checkKeys(d, "detection",
              {"power_law_exponent",
               "power_law_gain",
               "n20_area_px",
               "n20_max_count",
               "min_obstacle_area_px",
               "max_threshold_steps",
               "n20_search_budget",
               "range_gain_normalization",
               "range_gain_percentile",
               "range_gain_max",
               "speckle_filter",
               "speckle_window_px",
               "lee_noise_cv",
               "min_persistence_pings",
               "persistence_gate_px",
               "region_contrast",
               "region_min_snr_db",
               "region_min_peak_level",
               "region_guard_px",
               "region_ring_px",
               "region_classifier_trees",
               "region_classifier_bias",
               "region_classifier_min_score"});
    read(d, "detection", "power_law_exponent", c.detection.power_law_exponent);
    read(d, "detection", "power_law_gain", c.detection.power_law_gain);
    read(d, "detection", "n20_area_px", c.detection.n20_area_px);
    read(d, "detection", "n20_max_count", c.detection.n20_max_count);
    read(d, "detection", "min_obstacle_area_px", c.detection.min_obstacle_area_px);
    read(d, "detection", "max_threshold_steps", c.detection.max_threshold_steps);
    read(d, "detection", "n20_search_budget", c.detection.n20_search_budget);
    read(d, "detection", "range_gain_normalization", c.detection.range_gain_normalization);
    read(d, "detection", "range_gain_percentile", c.detection.range_gain_percentile);
    read(d, "detection", "range_gain_max", c.detection.range_gain_max);
    std::string speckle = toString(c.detection.speckle_filter);
    read(d, "detection", "speckle_filter", speckle);
    try {
      c.detection.speckle_filter = speckleFilterFromString(speckle);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("sonar config: 'detection.speckle_filter' ") +
                                  e.what());
    }
    read(d, "detection", "speckle_window_px", c.detection.speckle_window_px);
    read(d, "detection", "lee_noise_cv", c.detection.lee_noise_cv);
    read(d, "detection", "min_persistence_pings", c.detection.min_persistence_pings);
    read(d, "detection", "persistence_gate_px", c.detection.persistence_gate_px);
    std::string background = toString(c.detection.region_contrast);
    read(d, "detection", "region_contrast", background);
    try {
      c.detection.region_contrast = regionBackgroundFromString(background);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("sonar config: 'detection.region_contrast' ") +
                                  e.what());
    }
    read(d, "detection", "region_min_snr_db", c.detection.region_min_snr_db);
    read(d, "detection", "region_min_peak_level", c.detection.region_min_peak_level);
    read(d, "detection", "region_guard_px", c.detection.region_guard_px);
    read(d, "detection", "region_ring_px", c.detection.region_ring_px);
    if (const YAML::Node trees = d["region_classifier_trees"]) {
      // A list of trees, each a map of five equally long lists (region_classifier.h).
      if (!trees.IsSequence())
        throw std::invalid_argument(
            "sonar config: 'detection.region_classifier_trees' must be a list of trees");
      for (std::size_t k = 0; k < trees.size(); ++k) {
        const std::string name = "detection.region_classifier_trees[" + std::to_string(k) + "]";
        checkKeys(trees[k], name, {"feature", "threshold", "left", "right", "value"});
        RegionTree t;
        read(trees[k], name, "feature", t.feature);
        read(trees[k], name, "threshold", t.threshold);
        read(trees[k], name, "left", t.left);
        read(trees[k], name, "right", t.right);
        read(trees[k], name, "value", t.value);
        c.detection.region_classifier_trees.push_back(std::move(t));
      }
    }
    read(d, "detection", "region_classifier_bias", c.detection.region_classifier_bias);
    read(d, "detection", "region_classifier_min_score", c.detection.region_classifier_min_score);
  }
  if (const YAML::Node s = root["sonar"]) {
    checkKeys(s, "sonar", {"max_range_m", "fov_deg", "mount_offset_frd_m", "mount_rpy_deg"});
    read(s, "sonar", "max_range_m", c.max_range_m);
    double fov_deg = c.fov_rad / hrov::kDegToRad;
    read(s, "sonar", "fov_deg", fov_deg);
    c.fov_rad = fov_deg * hrov::kDegToRad;
    c.mount.offset_frd = readVec3(s, "sonar", "mount_offset_frd_m", c.mount.offset_frd);
    const Eigen::Vector3d rpy = readVec3(s, "sonar", "mount_rpy_deg", Eigen::Vector3d::Zero());
    c.mount.roll = rpy.x() * hrov::kDegToRad;
    c.mount.pitch = rpy.y() * hrov::kDegToRad;
    c.mount.yaw = rpy.z() * hrov::kDegToRad;
  }
  if (const YAML::Node o = root["octomap"]) {
    checkKeys(o, "octomap",
              {"resolution_m", "prob_hit", "prob_miss", "clamping_min", "clamping_max",
               "occupancy_threshold", "clear_empty_beams", "clear_beam_stride"});
    read(o, "octomap", "resolution_m", c.octomap.resolution_m);
    read(o, "octomap", "prob_hit", c.octomap.prob_hit);
    read(o, "octomap", "prob_miss", c.octomap.prob_miss);
    read(o, "octomap", "clamping_min", c.octomap.clamping_min);
    read(o, "octomap", "clamping_max", c.octomap.clamping_max);
    read(o, "octomap", "occupancy_threshold", c.octomap.occupancy_threshold);
    read(o, "octomap", "clear_empty_beams", c.octomap.clear_empty_beams);
    read(o, "octomap", "clear_beam_stride", c.octomap.clear_beam_stride);
  }
  try {
    c.detection.validate();
    c.octomap.validate();
    SonarImageGeometry g;
    g.height = 1;
    g.max_range_m = c.max_range_m;
    g.fov_rad = c.fov_rad;
    g.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(wrap("invalid value", e));
  }
  return c;
}

SonarPipelineConfig loadSonarConfig(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("sonar config: cannot read '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  try {
    return parseSonarConfig(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace hrov_sonar
