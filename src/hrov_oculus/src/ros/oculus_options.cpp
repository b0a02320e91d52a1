#include "oculus_options.h"

#include <exception>

#include "hrov_sonar/config.h"

namespace hrov_oculus {

namespace {

// The core's own cross-field check; its message names the field, value and bound.
template <typename T>
void check(hrov::ParamLoader& p, const T& part) {
  try {
    part.validate();
  } catch (const std::exception& e) {
    p.fail(e.what());
  }
}

}  // namespace

OculusOptions readOculusOptions(hrov::ParamLoader& p, const std::string& default_detector_config) {
  OculusOptions o;
  ClientOptions& c = o.client;
  c.host = p.text("host", c.host);
  c.data_port = p.integer("data_port", c.data_port, 1, 65535);
  c.status_port = p.integer("status_port", c.status_port, 1, 65535);
  c.discovery_timeout_s =
      p.number("discovery_timeout_s", c.discovery_timeout_s, 0.0, 60.0, "s", true);
  c.connect_timeout_s = p.number("connect_timeout_s", c.connect_timeout_s, 0.0, 60.0, "s", true);
  c.data_timeout_s = p.number("data_timeout_s", c.data_timeout_s, 0.0, 60.0, "s", true);
  c.fire_period_s = p.number("fire_period_s", c.fire_period_s, 0.0, 60.0, "s");
  c.backoff_initial_s = p.number("backoff_initial_s", c.backoff_initial_s, 0.01, 60.0, "s");
  c.backoff_max_s = p.number("backoff_max_s", c.backoff_max_s, 0.01, 300.0, "s");
  o.stale_after_s = p.number("stale_after_s", o.stale_after_s, 0.0, 60.0, "s", true);

  FireConfig& f = o.fire;
  const std::string model = p.text("model", "M1200d");  // M750d or M1200d, any case
  try {
    f.model = modelFromString(model);
  } catch (const std::exception& e) {
    p.fail(e.what());
  }
  f.master_mode = p.integer("master_mode", f.master_mode, 1, 2);
  f.ping_rate = static_cast<PingRate>(p.integer("ping_rate", static_cast<int>(f.ping_rate), 0, 5));
  f.range_m =
      p.number("range_m", f.range_m, 0.1, 120.0, "m");  // the model's mode: FireConfig::validate
  f.gain_percent = p.number("gain_percent", f.gain_percent, 0.0, 100.0, "%");
  f.gamma = p.integer("gamma", f.gamma, 1, 255);
  f.data_16bit = p.flag("data_16bit", f.data_16bit);
  f.send_gain = p.flag("send_gain", f.send_gain);
  f.gain_assist = p.flag("gain_assist", f.gain_assist);
  f.beams_512 = p.flag("beams_512", f.beams_512);
  f.speed_of_sound_m_s = p.number("speed_of_sound_m_s", f.speed_of_sound_m_s, 0.0, 1600.0, "m/s");
  f.salinity_ppt = p.number("salinity_ppt", f.salinity_ppt, 0.0, 50.0, "ppt");

  o.frames = hrov::FrameIds::load(p);
  o.detector_config = p.text("detector_config", default_detector_config);
  o.layout.width = p.integer("raw_width", o.layout.width, 16, 4096);
  o.layout.height = p.integer("raw_height", o.layout.height, 16, 8192);
  try {
    const hrov_sonar::SonarPipelineConfig det = hrov_sonar::loadSonarConfig(o.detector_config);
    o.layout.max_range_m = det.max_range_m;
    o.layout.fov_rad = det.fov_rad;
  } catch (const std::exception& e) {
    p.fail("~detector_config " + o.detector_config + ": " + e.what());
  }
  check(p, c);
  check(p, f);
  check(p, o.layout);
  return o;
}

}  // namespace hrov_oculus
