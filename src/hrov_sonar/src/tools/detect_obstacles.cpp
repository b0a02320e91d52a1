// detect_obstacles RAW.png [--range 60] [--fov 60] [--json] [--exponent 1.3] [--gain 0.1]
//                  [--max-steps N] [--search-budget F] [--bench N]
//                  [--region-contrast none|annulus|range_row] [--region-snr-db DB] [--region-peak
//                  L]
// Runs the section 6.2 detector on one raw sonar image and prints the result.
// Exit codes: 0 result printed (its "status" says whether a threshold was found),
//             2 bad arguments, an unreadable image file or one that is not mono8.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "hrov_common/angles.h"
#include "hrov_common/json_text.h"
#include "hrov_common/limits.h"
#include "hrov_sonar/detection.h"

namespace {

void usage(std::ostream& os) {
  os << "usage: detect_obstacles RAW.png [--range METRES] [--fov DEGREES] [--json]\n"
        "                        [--exponent R] [--gain C] [--max-steps N] [--search-budget F]\n"
        "                        [--bench N] [--region-contrast none|annulus|range_row]\n"
        "                        [--region-snr-db DB] [--region-peak L]\n"
        "  RAW.png      raw sonar image, mono8, one column per beam (column 0 = -fov/2)\n"
        "  --range      maximum range R of eq. (6.5) [m], default 60\n"
        "  --fov        horizontal field of view [deg], default 60\n"
        "  --json       print one JSON object instead of a table\n"
        "  --exponent   power-law exponent r of eq. (6.3), default 1.3\n"
        "  --gain       power-law gain c of eq. (6.3), default 0.1\n"
        "  --max-steps  bound on the improved-Otsu threshold steps, default 255\n"
        "  --search-budget F  work cap of the early-exit N20 search, pixel visits per image\n"
        "               pixel, default 1 (0: exact one-pass counts only; same result)\n"
        "  --bench N    run the detector N times and report the median time\n"
        "  --region-contrast B  region contrast test after the threshold (README), default none\n"
        "  --region-snr-db DB   its minimum echo / background ratio [dB], default 1.5\n"
        "  --region-peak L      its minimum peak level of a region [0, 255], default 0\n";
}

bool parseDouble(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && std::isfinite(out);
}

bool parseInt(const std::string& s, int& out) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0' || v < 0 || v > 1000000000) return false;
  out = static_cast<int>(v);
  return true;
}

std::string num(double v, int precision = 6) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os.precision(precision);
  os << std::fixed << v;
  std::string s = os.str();
  // Trim trailing zeros for readability, keep at least one decimal.
  while (s.size() > 2 && s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  double range_m = 60.0, fov_deg = 60.0;
  bool json = false;
  int bench = 0;
  hrov_sonar::DetectorConfig config;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto need = [&](const char* what) -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "detect_obstacles: " << a << " needs " << what << "\n";
        usage(std::cerr);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--json") {
      json = true;
    } else if (a == "-h" || a == "--help") {
      usage(std::cout);
      return 0;
    } else if (a == "--range") {
      if (!parseDouble(need("a range in metres"), range_m) || range_m <= 0.0) {
        std::cerr << "detect_obstacles: --range must be a positive number\n";
        return 2;
      }
    } else if (a == "--fov") {
      if (!parseDouble(need("a field of view in degrees"), fov_deg) || fov_deg <= 0.0 ||
          fov_deg >= 360.0) {
        std::cerr << "detect_obstacles: --fov must be in (0, 360) degrees\n";
        return 2;
      }
    } else if (a == "--exponent") {
      if (!parseDouble(need("a number"), config.power_law_exponent)) {
        std::cerr << "detect_obstacles: --exponent must be a number\n";
        return 2;
      }
    } else if (a == "--gain") {
      if (!parseDouble(need("a number"), config.power_law_gain)) {
        std::cerr << "detect_obstacles: --gain must be a number\n";
        return 2;
      }
    } else if (a == "--max-steps") {
      if (!parseInt(need("an integer"), config.max_threshold_steps)) {
        std::cerr << "detect_obstacles: --max-steps must be a non-negative integer\n";
        return 2;
      }
    } else if (a == "--search-budget") {
      if (!parseDouble(need("a number"), config.n20_search_budget) ||
          !(config.n20_search_budget >= 0.0)) {
        std::cerr << "detect_obstacles: --search-budget must be a number >= 0\n";
        return 2;
      }
    } else if (a == "--bench") {
      if (!parseInt(need("an integer"), bench) || bench < 1) {
        std::cerr << "detect_obstacles: --bench must be a positive integer\n";
        return 2;
      }
    } else if (a == "--region-contrast") {
      try {
        config.region_contrast = hrov_sonar::regionBackgroundFromString(need("a background"));
      } catch (const std::invalid_argument& e) {
        std::cerr << "detect_obstacles: --region-contrast " << e.what() << "\n";
        return 2;
      }
    } else if (a == "--region-snr-db") {
      if (!parseDouble(need("a number"), config.region_min_snr_db)) {
        std::cerr << "detect_obstacles: --region-snr-db must be a number\n";
        return 2;
      }
    } else if (a == "--region-peak") {
      if (!parseInt(need("an integer"), config.region_min_peak_level)) {
        std::cerr << "detect_obstacles: --region-peak must be a non-negative integer\n";
        return 2;
      }
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "detect_obstacles: unknown option " << a << "\n";
      usage(std::cerr);
      return 2;
    } else if (path.empty()) {
      path = a;
    } else {
      std::cerr << "detect_obstacles: more than one image given (" << path << ", " << a << ")\n";
      return 2;
    }
  }
  if (path.empty()) {
    std::cerr << "detect_obstacles: no image given\n";
    usage(std::cerr);
    return 2;
  }

  config.keep_obstacle_pixels = false;
  std::unique_ptr<hrov_sonar::ObstacleDetector> detector;
  try {
    detector = std::make_unique<hrov_sonar::ObstacleDetector>(config);
  } catch (const std::exception& e) {
    std::cerr << "detect_obstacles: " << e.what() << "\n";
    return 2;
  }

  cv::Mat raw;
  std::string bytes;  // bounded read: a device or a huge file is refused, not decoded
  const std::string read_error =
      hrov::limits::readFileBounded(path, hrov::limits::kMaxBulkFileBytes, &bytes);
  if (!read_error.empty() || bytes.empty()) {
    std::cerr << "detect_obstacles: cannot read image '" << path << "': the file "
              << (read_error.empty() ? "is empty" : read_error) << "\n";
    return 2;
  }
  try {
    raw = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, &bytes[0]),
                       cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    std::cerr << "detect_obstacles: cannot read image '" << path << "': " << e.what() << "\n";
    return 2;
  }
  if (raw.data == nullptr) {
    std::cerr << "detect_obstacles: cannot read image '" << path
              << "' (missing, unreadable or not an image)\n";
    return 2;
  }
  // The detector takes mono8 only (its status would say invalid_type and list no obstacle,
  // which reads as "nothing there"): any other pixel format is an input error.
  if (raw.type() != CV_8UC1) {
    std::cerr << "detect_obstacles: image '" << path << "' has " << raw.channels()
              << " channel(s) of "
              << (raw.depth() == CV_8U                             ? 8
                  : raw.depth() == CV_16U || raw.depth() == CV_16S ? 16
                                                                   : 32)
              << " bit; a raw sonar image is mono8 (1 channel, 8 bit)\n";
    return 2;
  }

  const double fov_rad = fov_deg * hrov::kPi / 180.0;
  hrov_sonar::DetectionResult res = detector->detect(raw, range_m, fov_rad);
  std::vector<double> times_ms;
  for (int k = 0; k < bench; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    res = detector->detect(raw, range_m, fov_rad);
    const auto t1 = std::chrono::steady_clock::now();
    times_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  double median_ms = NAN, min_ms = NAN, max_ms = NAN;
  if (!times_ms.empty()) {
    std::vector<double> s = times_ms;
    std::sort(s.begin(), s.end());
    median_ms = s.size() % 2 ? s[s.size() / 2] : 0.5 * (s[s.size() / 2 - 1] + s[s.size() / 2]);
    min_ms = s.front();
    max_ms = s.back();
  }

  if (json) {
    std::ostringstream os;
    os << "{\"image\": \"" << hrov::jsonEscape(path) << "\", \"rows\": " << res.rows
       << ", \"cols\": " << res.cols << ", \"status\": \"" << hrov_sonar::toString(res.status)
       << "\", \"message\": \"" << hrov::jsonEscape(res.message) << "\""
       << ", \"power_law\": {\"exponent\": " << num(config.power_law_exponent)
       << ", \"gain\": " << num(config.power_law_gain) << "}"
       << ", \"otsu_threshold\": " << res.otsu_threshold << ", \"threshold\": " << res.threshold
       << ", \"n20\": " << res.n20
       << ", \"n20_lower_bound\": " << (res.n20_is_lower_bound ? "true" : "false")
       << ", \"threshold_steps\": " << res.threshold_steps
       << ", \"n20_exact_from\": " << res.n20_exact_from
       << ", \"n20_proven_levels\": " << res.n20_proven_levels
       << ", \"num_regions\": " << res.num_regions;
    if (config.region_contrast != hrov_sonar::RegionBackground::kNone)
      os << ", \"contrast_rejected\": " << res.contrast_rejected;
    os << ", \"closest_distance_m\": " << num(res.closestDistance()) << ", \"obstacles\": [";
    for (std::size_t i = 0; i < res.obstacles.size(); ++i) {
      const auto& o = res.obstacles[i];
      os << (i ? ", " : "") << "{\"centroid_px\": [" << num(o.centroid_row, 9) << ", "
         << num(o.centroid_col, 9) << "], \"area_px\": " << o.area_px
         << ", \"distance_m\": " << num(o.distance_m)
         << ", \"centroid_distance_m\": " << num(o.centroid_distance_m) << ", \"near_px\": ["
         << o.near_row << ", " << o.near_col
         << "], \"bearing_deg\": " << num(o.bearing_rad * 180.0 / hrov::kPi) << ", \"side\": \""
         << hrov_sonar::toString(o.side) << "\"}";
    }
    os << "]";
    if (bench > 0)
      os << ", \"timing_ms\": {\"runs\": " << bench << ", \"median\": " << num(median_ms)
         << ", \"min\": " << num(min_ms) << ", \"max\": " << num(max_ms) << "}";
    os << "}";
    std::cout << os.str() << std::endl;
  } else {
    std::printf("image %s: %d x %d (rows x beams), status %s%s%s\n", path.c_str(), res.rows,
                res.cols, hrov_sonar::toString(res.status), res.message.empty() ? "" : ": ",
                res.message.c_str());
    std::printf("otsu threshold %d, final threshold %d after %d step(s), N20 %d, %d region(s)\n",
                res.otsu_threshold, res.threshold, res.threshold_steps, res.n20, res.num_regions);
    std::printf("%3s %10s %10s %8s %11s %12s %6s\n", "#", "row", "col", "area_px", "distance_m",
                "bearing_deg", "side");
    for (std::size_t i = 0; i < res.obstacles.size(); ++i) {
      const auto& o = res.obstacles[i];
      std::printf("%3zu %10.3f %10.3f %8d %11.3f %12.3f %6s\n", i, o.centroid_row, o.centroid_col,
                  o.area_px, o.distance_m, o.bearing_rad * 180.0 / hrov::kPi,
                  hrov_sonar::toString(o.side));
    }
    if (res.obstacles.empty())
      std::printf("no obstacles\n");
    else
      std::printf("closest obstacle %.3f m\n", res.closestDistance());
    if (bench > 0)
      std::printf("timing over %d runs: median %.3f ms, min %.3f ms, max %.3f ms\n", bench,
                  median_ms, min_ms, max_ms);
  }
  return 0;
}
