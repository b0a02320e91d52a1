// Loading config/sonar_detection.yaml (yaml-cpp). Unknown or ill-typed keys are refused with
// a message naming the key, so a typo cannot silently fall back to a default.
#ifndef HROV_SONAR_CONFIG_H
#define HROV_SONAR_CONFIG_H

#include <string>

#include "hrov_sonar/detection.h"
#include "hrov_sonar/geometry.h"
#include "hrov_sonar/obstacle_map.h"

namespace hrov_sonar {

struct SonarPipelineConfig {
  DetectorConfig detection;
  double max_range_m = 60.0;
  double fov_rad = 60.0 * 3.14159265358979323846 / 180.0;
  SonarMount mount;
  ObstacleMapConfig octomap;
};

/// Parses the YAML text; missing keys keep their defaults. Throws std::invalid_argument
/// naming the offending key (and validates every section).
SonarPipelineConfig parseSonarConfig(const std::string& yaml_text);
/// Reads and parses a file; throws std::runtime_error if it cannot be read.
SonarPipelineConfig loadSonarConfig(const std::string& path);

}  // namespace hrov_sonar

#endif  // HROV_SONAR_CONFIG_H
