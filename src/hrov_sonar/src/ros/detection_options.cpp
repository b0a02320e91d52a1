#include "detection_options.h"

#include <exception>

#include "hrov_common/limits.h"

namespace hrov_sonar {

DetectionOptions readDetectionOptions(hrov::ParamLoader& p, const std::string& default_config) {
  DetectionOptions o;
  o.config_file = p.text("config_file", default_config);
  if (o.config_file.empty()) {
    p.fail("~config_file is empty (the detection method file is required)");
  } else {
    try {
      o.pipeline = loadSonarConfig(o.config_file);
    } catch (const std::exception& e) {
      p.fail("~config_file " + o.config_file + ": " + e.what());
    }
  }
  o.pipeline.detection.keep_obstacle_pixels = true;  // the OctoMap needs the obstacle pixels
  o.nav_wait_s = p.number("nav_wait_s", o.nav_wait_s, 0.0, 60.0, "s");
  o.nav_buffer_s = p.number("nav_buffer_s", o.nav_buffer_s, 0.0, 600.0, "s", true);
  o.max_nav_age_s = p.number("max_nav_age_s", o.max_nav_age_s, 0.0, 60.0, "s", true);
  o.octomap_enabled = p.flag("octomap/enabled", o.octomap_enabled);
  o.cloud_every_n_pings = p.integer("cloud_every_n_pings", o.cloud_every_n_pings, 1, 100000);
  o.octomap_markers_period_s = p.number("octomap_markers_period_s", o.octomap_markers_period_s, 0.0,
                                        hrov::limits::kMaxDurationS, "s");
  o.octomap_marker_tile_m =
      p.number("octomap_marker_tile_m", o.octomap_marker_tile_m, 0.0, 1000.0, "m", true);
  if (o.octomap_marker_tile_m < o.pipeline.octomap.resolution_m)
    p.fail("~octomap_marker_tile_m = " + std::to_string(o.octomap_marker_tile_m) +
           " is smaller than the OctoMap resolution " +
           std::to_string(o.pipeline.octomap.resolution_m) + " m");
  o.octomap_save_path = p.text("octomap_save_path", o.octomap_save_path);
  if (!o.octomap_save_path.empty() && o.octomap_save_path[0] != '/')
    p.fail("~octomap_save_path = '" + o.octomap_save_path +
           "' is relative (give an absolute path, or \"\")");
  o.frames = hrov::FrameIds::load(p);
  return o;
}

}  // namespace hrov_sonar
