// ROS layer of the Oculus driver (hrov_oculus core). Fires the sonar over TCP (OculusClient)
// and publishes every good ping:
//   /hrov/sonar/raw           sensor_msgs/Image mono8 in the sonar detector's polar layout
//                             (hrov_sonar/DetectionNodelet's input: columns = bearings over the
//                             detector's fov, rows = ranges 0..its max_range_m, both read from
//                             the detector's config file, so the two cannot disagree)
//   /hrov/sonar/oculus/ping   hrov_oculus/OculusPing: the ping in its own geometry (bearing
//                             table, range resolution, per-row gains, mono8/mono16 image) and
//                             the geometry of the /hrov/sonar/raw image
//   /diagnostics              diagnostic_msgs/DiagnosticArray "oculus: sonar": connection
//                             state, counters, last error; ERROR when no ping for stale_after_s
// Frame: ~sonar_frame (hrov::FrameIds, default sonar_link), stamped at reception. Parameters:
// config/oculus.yaml, read by readOculusOptions (oculus_options.h); unknown keys are refused.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <hrov_oculus/OculusPing.h>
#include <nodelet/nodelet.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>
#include <mutex>
#include <vector>

#include "hrov_common/angles.h"
#include "hrov_oculus/client.h"
#include "hrov_oculus/polar_layout.h"
#include "oculus_options.h"

namespace hrov_oculus {

class OculusNodelet : public nodelet::Nodelet {
 public:
  ~OculusNodelet() override {
    if (client_) client_->stop();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    hrov::ParamLoader params(getPrivateNodeHandle(), "hrov_oculus/OculusNodelet");
    try {
      // oculus.launch passes config/sonar_detection_oculus.yaml as detector_config.
      const OculusOptions o = readOculusOptions(
          params, ros::package::getPath("hrov_sonar") + "/config/sonar_detection.yaml");
      params.finish();
      frame_id_ = o.frames.sonar;
      stale_after_s_ = o.stale_after_s;
      resampler_ = std::make_unique<PolarResampler>(o.layout);  // validates the layout
      const DetectorLayout& l = o.layout;
      const ModeLimits lim = modeLimits(o.fire.model, o.fire.master_mode);
      if (o.fire.range_m > l.max_range_m)
        NODELET_WARN(
            "oculus: range_m %.1f m > the detector's max_range_m %.1f m (%s): echoes beyond are "
            "cut",
            o.fire.range_m, l.max_range_m, o.detector_config.c_str());
      if (lim.aperture_deg * hrov::kDegToRad > l.fov_rad + 1e-9)
        NODELET_WARN(
            "oculus: the %.0f deg aperture is wider than the detector's %.0f deg fov: the sides "
            "are cut",
            lim.aperture_deg, l.fov_rad * hrov::kRadToDeg);
      client_ = std::make_unique<OculusClient>(
          o.client, o.fire, [this](const Ping& p) { onPing(p); },
          [this](ClientState s, const std::string& d) {
            NODELET_INFO("oculus: %s %s", toString(s), d.c_str());
          });
    } catch (const std::exception& e) {
      NODELET_FATAL("oculus: %s", e.what());
      throw std::runtime_error(std::string("hrov_oculus/OculusNodelet: ") + e.what());
    }
    // Relative names (resolved in the nodelet's namespace: /hrov/... in the root one).
    raw_pub_ = nh.advertise<sensor_msgs::Image>("hrov/sonar/raw", 5);
    ping_pub_ = nh.advertise<hrov_oculus::OculusPing>("hrov/sonar/oculus/ping", 5);
    diag_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("diagnostics", 5);
    diag_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0), &OculusNodelet::publishDiagnostics, this);
    last_ping_ = ros::WallTime::now();
    client_->start();
  }

  void onPing(const Ping& p) {
    const ros::Time stamp = ros::Time::now();
    sensor_msgs::Image raw;
    raw.header.stamp = stamp;
    raw.header.frame_id = frame_id_;
    const DetectorLayout& l = resampler_->layout();
    resampler_->resample(p, raw.data);
    raw.height = l.height;
    raw.width = l.width;
    raw.encoding = "mono8";
    raw.step = l.width;
    raw_pub_.publish(raw);
    if (ping_pub_.getNumSubscribers() > 0) {
      hrov_oculus::OculusPing m;
      m.header = raw.header;
      m.ping_id = p.ping_id;
      m.device_id = p.src_device;
      m.version = static_cast<uint8_t>(p.version);
      m.master_mode = static_cast<uint8_t>(p.master_mode);
      m.frequency_hz = p.frequency_hz;
      m.range_resolution_m = p.range_resolution_m;
      m.max_range_m = p.maxRange();
      m.gain_percent = p.gain_percent;
      m.gamma = static_cast<uint8_t>(p.gamma);
      m.speed_of_sound_m_s = p.speed_of_sound_m_s;
      m.temperature_c = p.temperature_c;
      m.pressure_bar = p.pressure_bar;
      m.bearings_rad.assign(p.bearings_rad.begin(), p.bearings_rad.end());
      m.row_gains.assign(p.row_gains.begin(), p.row_gains.end());
      m.image.header = raw.header;
      m.image.height = p.n_ranges;
      m.image.width = p.n_beams;
      m.image.encoding = p.bytes_per_pixel == 2 ? "mono16" : "mono8";
      m.image.is_bigendian = 0;
      m.image.step = p.n_beams * p.bytes_per_pixel;
      m.image.data.resize(static_cast<size_t>(m.image.step) * p.n_ranges);
      for (size_t i = 0; i < p.image.size(); ++i) {
        if (p.bytes_per_pixel == 2) {
          m.image.data[2 * i] = p.image[i] & 0xff;
          m.image.data[2 * i + 1] = p.image[i] >> 8;
        } else {
          m.image.data[i] = static_cast<uint8_t>(p.image[i]);
        }
      }
      m.raw_max_range_m = l.max_range_m;
      m.raw_fov_rad = l.fov_rad;
      m.raw_range_resolution_m = l.rangeResolution();
      ping_pub_.publish(m);
    }
    std::lock_guard<std::mutex> g(mu_);
    last_ping_ = ros::WallTime::now();
    have_ping_ = true;
  }

  void publishDiagnostics(const ros::WallTimerEvent&) {
    const ClientCounters k = client_->counters();
    diagnostic_msgs::DiagnosticStatus s;
    s.name = "oculus: sonar";
    s.hardware_id = k.device.empty() ? "unknown" : k.device;
    double age;
    bool have;
    {
      std::lock_guard<std::mutex> g(mu_);
      age = (ros::WallTime::now() - last_ping_).toSec();
      have = have_ping_;
    }
    const ClientState st = client_->state();
    if (st == ClientState::kStreaming && have && age <= stale_after_s_) {
      s.level = diagnostic_msgs::DiagnosticStatus::OK;
      s.message = "streaming";
    } else {
      s.level = age > stale_after_s_ ? diagnostic_msgs::DiagnosticStatus::ERROR
                                     : diagnostic_msgs::DiagnosticStatus::WARN;
      s.message = std::string(toString(st)) + (have ? ", last ping " : ", no ping yet after ") +
                  std::to_string(age) + " s" + (k.last_error.empty() ? "" : ": " + k.last_error);
    }
    auto kv = [&s](const std::string& key, const std::string& v) {
      diagnostic_msgs::KeyValue e;
      e.key = key;
      e.value = v;
      s.values.push_back(e);
    };
    kv("state", toString(st));
    kv("pings", std::to_string(k.pings));
    kv("bad_messages", std::to_string(k.bad_messages));
    kv("truncated", std::to_string(k.truncated));
    kv("out_of_sequence", std::to_string(k.out_of_sequence));
    kv("missed_pings", std::to_string(k.missed_pings));
    kv("discarded_bytes", std::to_string(k.discarded_bytes));
    kv("connects", std::to_string(k.connects));
    kv("connect_failures", std::to_string(k.connect_failures));
    kv("disconnects", std::to_string(k.disconnects));
    kv("backoff_s", std::to_string(k.backoff_s));
    kv("last_error", k.last_error);
    diagnostic_msgs::DiagnosticArray a;
    a.header.stamp = ros::Time::now();
    a.status.push_back(s);
    diag_pub_.publish(a);
  }

  std::unique_ptr<OculusClient> client_;
  std::unique_ptr<PolarResampler> resampler_;  // used only from the client's thread
  std::string frame_id_;
  double stale_after_s_ = 2.0;
  ros::Publisher raw_pub_, ping_pub_, diag_pub_;
  ros::WallTimer diag_timer_;
  std::mutex mu_;
  ros::WallTime last_ping_;
  bool have_ping_ = false;
};

}  // namespace hrov_oculus

PLUGINLIB_EXPORT_CLASS(hrov_oculus::OculusNodelet, nodelet::Nodelet)
