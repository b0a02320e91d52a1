// detect_sequence --config SONAR.yaml --list FRAMES.txt [--features]
// Runs one detector (config/sonar_detection.yaml format: detection and sonar sections) over a
// sequence of raw sonar images in ping order, so that the persistence filter sees consecutive
// pings; prints one JSON line per image with the status, the threshold and every obstacle's
// pixels ([row, col]). In FRAMES.txt: one image path a line; an empty line starts a new
// sequence (the detector forgets the previous pings). Used by scripts/eval_fls_dataset.py.
// --features: every obstacle also carries its region-classifier features ("features", in
// RegionFeature order, region_classifier.h) and "score" (scripts/fit_region_classifier.py).
// Exit codes: 0 every image processed, 2 bad arguments, an unreadable config, list or image.
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "hrov_sonar/config.h"
#include "hrov_sonar/detection.h"

int main(int argc, char** argv) {
  std::string config_path, list_path;
  bool features = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--config" || a == "--list") && i + 1 < argc) {
      (a == "--config" ? config_path : list_path) = argv[++i];
    } else if (a == "--features") {
      features = true;
    } else if (a == "-h" || a == "--help") {
      std::cout << "usage: detect_sequence --config SONAR.yaml --list FRAMES.txt [--features]\n";
      return 0;
    } else {
      std::cerr
          << "detect_sequence: unknown or incomplete argument '" << a
          << "' (usage: detect_sequence --config SONAR.yaml --list FRAMES.txt [--features])\n";
      return 2;
    }
  }
  if (config_path.empty() || list_path.empty()) {
    std::cerr << "detect_sequence: --config and --list are required\n";
    return 2;
  }
  try {
    const hrov_sonar::SonarPipelineConfig cfg = hrov_sonar::loadSonarConfig(config_path);
    hrov_sonar::DetectorConfig dc = cfg.detection;
    dc.keep_obstacle_pixels = true;
    dc.compute_region_features = features;
    hrov_sonar::ObstacleDetector det(dc);
    std::ifstream list(list_path);
    if (!list) {
      std::cerr << "detect_sequence: cannot read list '" << list_path << "'\n";
      return 2;
    }
    std::string path;
    while (std::getline(list, path)) {
      if (path.empty()) {
        det.resetPersistence();
        continue;
      }
      const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
      if (raw.empty() || raw.type() != CV_8UC1) {
        std::cerr << "detect_sequence: '" << path << "' is missing, unreadable or not mono8\n";
        return 2;
      }
      const hrov_sonar::DetectionResult r = det.detect(raw, cfg.max_range_m, cfg.fov_rad);
      std::ostringstream os;
      os << "{\"image\": \"" << path << "\", \"status\": \"" << hrov_sonar::toString(r.status)
         << "\", \"threshold\": " << r.threshold
         << ", \"persistence_rejected\": " << r.persistence_rejected
         << ", \"contrast_rejected\": " << r.contrast_rejected
         << ", \"classifier_rejected\": " << r.classifier_rejected << ", \"obstacles\": [";
      for (std::size_t i = 0; i < r.obstacles.size(); ++i) {
        os << (i ? ", " : "") << "{\"pixels\": [";
        const auto& px = r.obstacles[i].pixels;
        for (std::size_t k = 0; k < px.size(); ++k)
          os << (k ? ", " : "") << "[" << px[k].row << ", " << px[k].col << "]";
        os << "]";
        if (features) {
          os << std::setprecision(9) << ", \"score\": " << r.obstacles[i].region_score
             << ", \"features\": [";
          const auto& f = r.obstacles[i].region_features;
          for (std::size_t k = 0; k < f.size(); ++k) os << (k ? ", " : "") << f[k];
          os << "]";
        }
        os << "}";
      }
      os << "]}";
      std::cout << os.str() << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "detect_sequence: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
