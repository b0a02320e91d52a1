// The parameters of hrov_oculus/OculusNodelet (config/oculus.yaml), read through the
// validating loader (hrov_common/ros/param_loader.h, issue 16): unknown keys are refused, every
// number is checked against its bound. One reading function for the nodelet and for
// test/config_files_test.cpp. The cross-field checks (range against the model's mode, the
// backoff bounds, the host address) are the core's own validate().
#ifndef HROV_OCULUS_OCULUS_OPTIONS_H
#define HROV_OCULUS_OCULUS_OPTIONS_H

#include <string>

#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_oculus/client.h"
#include "hrov_oculus/polar_layout.h"
#include "hrov_oculus/protocol.h"

namespace hrov_oculus {

struct OculusOptions {
  ClientOptions client;         // connection
  FireConfig fire;              // the SimpleFire v2 request
  std::string detector_config;  // hrov_sonar method file giving the raw image's range and fov
  DetectorLayout layout;        // the /hrov/sonar/raw layout
  double stale_after_s = 2.0;   // /diagnostics ERROR after this long without a ping [s]
  hrov::FrameIds frames;        // sonar: the frame of /hrov/sonar/raw and the ping
};

// Reads every key; problems are recorded in p (p.finish() throws). default_detector_config is
// used when ~detector_config is absent.
OculusOptions readOculusOptions(hrov::ParamLoader& p, const std::string& default_detector_config);

}  // namespace hrov_oculus

#endif  // HROV_OCULUS_OCULUS_OPTIONS_H
