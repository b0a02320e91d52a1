// The parameters of hrov_sonar/DetectionNodelet, read through the validating loader
// (hrov_common/ros/param_loader.h, issue 16). One reading function for the nodelet and for
// test/config_files_test.cpp, so every shipped configuration file is checked by the code that
// runs it. The method file (`config_file`, format config/sonar_detection.yaml) goes to the
// core's own validator (hrov_sonar/config.h), which refuses unknown keys too.
#ifndef HROV_SONAR_DETECTION_OPTIONS_H
#define HROV_SONAR_DETECTION_OPTIONS_H

#include <string>

#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_sonar/config.h"

namespace hrov_sonar {

struct DetectionOptions {
  std::string config_file;       // the method file (detection, sonar, OctoMap)
  SonarPipelineConfig pipeline;  // its contents (defaults when it could not be read)
  double nav_wait_s = 0.5;       // wall time a ping waits for its navigation state [s]
  double nav_buffer_s = 2.0;     // navigation states kept [s sim]
  double max_nav_age_s = 0.25;   // a ping farther from every state is not localised [s]
  bool octomap_enabled = true;
  int cloud_every_n_pings = 1;
  double octomap_markers_period_s = 2.0;  // 0 = never [s sim]
  double octomap_marker_tile_m = 10.0;    // [OctoMap resolution, 1000] m
  std::string octomap_save_path;          // absolute, or "" (the request must give one)
  hrov::FrameIds frames;                  // map (markers, cloud, saved map)
};

// Reads every key of the nodelet except ~lockstep_participant (hrov::LockstepParticipant
// reads that one). A bad value or an unreadable method file is recorded in p (p.finish()
// throws); default_config is the method file when ~config_file is absent.
DetectionOptions readDetectionOptions(hrov::ParamLoader& p, const std::string& default_config);

}  // namespace hrov_sonar

#endif  // HROV_SONAR_DETECTION_OPTIONS_H
