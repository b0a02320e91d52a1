// ROS layer of the perception simulators (issue 4): forward-looking sonar (thesis section 6.1)
// and bow camera rendered from the world at simulation time, plus the true obstacles for RViz.
//
// Lockstep participant (default name "perception"): on every /sim/ground_truth message (one per
// 50 ms control tick) it renders what is due at that tick, publishes it, then acknowledges
// the tick on /sim/step_ack. With defer_ping_ack (set by hrov_sonar/launch/perception.launch)
// the ticks with a sonar ping are acknowledged by the consumer of /hrov/sonar/raw (the
// hrov_sonar detection nodelet) once it has published its obstacles, so that the detections
// of a ping are in every queue before the simulation steps on: a run repeats exactly.
//
// Topics:
//   /hrov/sonar/raw      sensor_msgs/Image mono8, one column per beam (column 0 = -fov/2), row d =
//                        range d R / h (eq. 6.5), frame sonar_link, stamp = ping time
//   /hrov/sonar/display  sensor_msgs/Image bgr8, the 600 x 504 operator fan (Fig. 6.2)
//   /hrov/camera/image   sensor_msgs/Image bgr8, frame camera_link
//   /sim/world_markers   visualization_msgs/MarkerArray, true obstacles in map (ENU)
//   /tf_static           base_link -> sonar_link, base_link -> camera_link (FLU frames)
#include <geometry_msgs/TransformStamped.h>
#include <hrov_msgs/NavState.h>
#include <hrov_msgs/OperationalMode.h>
#include <hrov_msgs/StepAck.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "hrov_common/angles.h"
#include "hrov_common/frames.h"
#include "hrov_sim/camera_sim.h"
#include "hrov_sim/mesh.h"
#include "hrov_sim/sonar_sim.h"
#include "hrov_sim/sonar_util.h"
#include "hrov_sim/world.h"

namespace hrov_sim {

namespace {

sensor_msgs::Image toImage(const cv::Mat& m, const std::string& encoding, const std::string& frame, const ros::Time& t) {
  sensor_msgs::Image img;
  img.header.stamp = t;
  img.header.frame_id = frame;
  img.height = static_cast<uint32_t>(m.rows);
  img.width = static_cast<uint32_t>(m.cols);
  img.encoding = encoding;
  img.is_bigendian = 0;
  img.step = static_cast<uint32_t>(m.cols * m.elemSize());
  img.data.resize(static_cast<size_t>(img.step) * m.rows);
  for (int r = 0; r < m.rows; ++r) std::memcpy(&img.data[static_cast<size_t>(r) * img.step], m.ptr(r), img.step);
  return img;
}

geometry_msgs::Point enuPoint(const Eigen::Vector3d& ned) {
  const Eigen::Vector3d e = hrov::nedToEnu(ned);
  geometry_msgs::Point p;
  p.x = e.x(); p.y = e.y(); p.z = e.z();
  return p;
}

// Orientation in map (ENU) of a body whose local x points along NED heading yaw (z up).
geometry_msgs::Quaternion enuYaw(double yaw_ned) {
  const double a = 0.5 * (0.5 * hrov::kPi - yaw_ned);
  geometry_msgs::Quaternion q;
  q.w = std::cos(a); q.z = std::sin(a); q.x = 0; q.y = 0;
  return q;
}

// FLU child frame at offset (FRD) with a downward tilt (deg) about the lateral axis.
geometry_msgs::TransformStamped mountTf(const std::string& child, const Eigen::Vector3d& offset_frd, double tilt_deg,
                                        double yaw_deg) {
  geometry_msgs::TransformStamped tf;
  tf.header.frame_id = "base_link";
  tf.child_frame_id = child;
  const Eigen::Vector3d o = hrov::frdToFlu(offset_frd);
  tf.transform.translation.x = o.x(); tf.transform.translation.y = o.y(); tf.transform.translation.z = o.z();
  // FLU: a positive pitch about y (left) turns x downwards; FRD yaw to starboard is -yaw in FLU.
  const Eigen::Quaterniond q = Eigen::AngleAxisd(-yaw_deg * hrov::kDegToRad, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(tilt_deg * hrov::kDegToRad, Eigen::Vector3d::UnitY());
  tf.transform.rotation.w = q.w(); tf.transform.rotation.x = q.x();
  tf.transform.rotation.y = q.y(); tf.transform.rotation.z = q.z();
  return tf;
}

}  // namespace

class PerceptionNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string world_file;
    pnh.param<std::string>("world_file", world_file, "");
    int seed = 1;
    pnh.param("seed", seed, 1);
    seed_ = static_cast<std::uint64_t>(seed);
    pnh.param<std::string>("lockstep_participant", participant_, "perception");
    pnh.param("defer_ping_ack", defer_ping_ack_, false);
    pnh.param("sonar/enabled", sonar_on_, true);
    pnh.param("sonar/display", display_on_, true);
    pnh.param("camera/enabled", camera_on_, false);
    pnh.param("camera/rate_hz", camera_rate_, 1.0);
    // Render the camera only in these operational modes (names as hrov_msgs/OperationalMode,
    // e.g. [ROV-T, ROV-UNT]); empty = in every mode. A 768 x 492 frame costs 0.1-0.3 s here,
    // and the operator uses the camera in the remote modes (thesis 7.3.5): rendering it only
    // there keeps a full scenario well above 10x real time.
    pnh.param("camera/modes", camera_modes_, camera_modes_);
    // First frame at this simulation time, then every 1 / rate_hz: e.g. half a gateway period
    // before the vehicle's acoustic frames, so that the image a frame carries never depends on
    // which of two callbacks of the same tick ran first.
    pnh.param("camera/phase_s", next_camera_, 0.0);
    pnh.param("markers/period_s", markers_period_, 1.0);
    SonarConfig sc;
    pnh.param("sonar/ping_rate_hz", sc.ping_rate_hz, 2.0);
    pnh.param("sonar/beams", sc.beams, sc.beams);
    pnh.param("sonar/rows", sc.rows, sc.rows);
    pnh.param("sonar/max_range_m", sc.max_range_m, sc.max_range_m);
    pnh.param("sonar/rays_per_beam", sc.rays_per_beam, sc.rays_per_beam);
    pnh.param("sonar/mount_tilt_deg", sc.mount_tilt_deg, sc.mount_tilt_deg);
    std::vector<double> mount{sc.mount_frd.x(), sc.mount_frd.y(), sc.mount_frd.z()};
    pnh.param("sonar/mount_frd_m", mount, mount);
    CameraConfig cc;
    pnh.param("camera/width", cc.width, cc.width);
    pnh.param("camera/height", cc.height, cc.height);
    try {
      if (world_file.empty()) throw std::invalid_argument("parameter world_file is empty");
      if (mount.size() != 3) throw std::invalid_argument("sonar/mount_frd_m must be a list of 3 numbers");
      sc.mount_frd = {mount[0], mount[1], mount[2]};
      if (!(camera_rate_ > 0) || !std::isfinite(camera_rate_)) throw std::invalid_argument("camera/rate_hz must be > 0");
      for (const auto& name : camera_modes_)
        if (modeValue(name) < 0) throw std::invalid_argument("camera/modes: unknown mode '" + name + "' (AUV-UNT, ROV-UNT, AUV-T, ROV-T)");
      if (!(next_camera_ >= 0) || !std::isfinite(next_camera_)) throw std::invalid_argument("camera/phase_s must be >= 0");
      if (!(markers_period_ >= 0)) throw std::invalid_argument("markers/period_s must be >= 0");
      world_ = World::loadFile(world_file);
      sonar_ = std::make_unique<SonarSimulator>(sc);  // validates (ping rate <= c / 2R, ...)
      camera_ = std::make_unique<CameraSimulator>(cc);
    } catch (const std::exception& e) {
      NODELET_FATAL("perception: %s", e.what());
      throw std::runtime_error(std::string("hrov_sim/PerceptionNodelet: ") + e.what());
    }
    ping_period_ = sonar_->pingPeriod();
    camera_period_ = 1.0 / camera_rate_;
    raw_pub_ = nh.advertise<sensor_msgs::Image>("/hrov/sonar/raw", 2);
    disp_pub_ = nh.advertise<sensor_msgs::Image>("/hrov/sonar/display", 2);
    cam_pub_ = nh.advertise<sensor_msgs::Image>("/hrov/camera/image", 2);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("/sim/world_markers", 1, true);
    ack_pub_ = nh.advertise<hrov_msgs::StepAck>("/sim/step_ack", 10);
    tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
    tf2_msgs::TFMessage tfs;
    tfs.transforms.push_back(mountTf("sonar_link", sc.mount_frd, sc.mount_tilt_deg, sc.mount_yaw_deg));
    tfs.transforms.push_back(mountTf("camera_link", cc.mount_frd, cc.tilt_deg, 0.0));
    for (auto& t : tfs.transforms) t.header.stamp = ros::Time(0);
    tf_pub_.publish(tfs);
    publishMarkers(0.0);
    if (!camera_modes_.empty())
      mode_sub_ = nh.subscribe<hrov_msgs::OperationalMode>("/hrov/mode", 5, [this](const hrov_msgs::OperationalMode::ConstPtr& m) {
        mode_ = m->mode;
      });
    truth_sub_ = nh.subscribe("/sim/ground_truth", 10, &PerceptionNodelet::onTruth, this, ros::TransportHints().tcpNoDelay());
    NODELET_INFO("perception: world '%s', sonar %s (%d beams x %d rows, %.0f m, %.2f Hz), camera %s (%.2f Hz), "
                 "lockstep '%s'%s",
                 world_.name.c_str(), sonar_on_ ? "on" : "off", sc.beams, sc.rows, sc.max_range_m, sc.ping_rate_hz,
                 camera_on_ ? "on" : "off", camera_rate_, participant_.c_str(),
                 defer_ping_ack_ ? " (ping ticks acknowledged by the detector)" : "");
  }

  static VehiclePose poseOf(const hrov_msgs::NavState& s) {
    VehiclePose p;
    p.position_ned = {s.north, s.east, s.depth};
    p.roll = s.roll;
    p.pitch = s.pitch;
    p.yaw = s.yaw;
    return p;
  }

  // True when a periodic event at `period` with its next occurrence `next` is due at t; advances next.
  static bool due(double t, double period, double* next) {
    if (t + 1e-6 < *next) return false;
    while (*next <= t + 1e-6) *next += period;
    return true;
  }

  void onTruth(const hrov_msgs::NavState::ConstPtr& m) {
    const double t = m->header.stamp.toSec();
    if (!std::isfinite(m->north) || !std::isfinite(m->east) || !std::isfinite(m->depth) || !std::isfinite(m->yaw)) {
      NODELET_ERROR_THROTTLE(5.0, "perception: non-finite ground truth at t=%.2f ignored", t);
      ack(m->header.stamp);
      return;
    }
    const VehiclePose pose = poseOf(*m);
    bool pinged = false;
    try {
      if (sonar_on_ && due(t, ping_period_, &next_ping_)) {
        const auto w0 = std::chrono::steady_clock::now();
        const SonarFrame f = sonar_->render(world_, pose, t, splitmix64(seed_ ^ (0x50A4ull + ping_count_++)));
        render_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
        raw_pub_.publish(toImage(f.raw, "mono8", "sonar_link", m->header.stamp));
        if (display_on_ && disp_pub_.getNumSubscribers() > 0)
          disp_pub_.publish(toImage(sonar_->displayImage(f.raw), "bgr8", "sonar_link", m->header.stamp));
        pinged = true;
        if (ping_count_ % 100 == 0)
          NODELET_DEBUG("perception: %lu pings, mean render %.2f ms", static_cast<unsigned long>(ping_count_),
                        render_ms_ / ping_count_);
      }
      if (camera_on_ && cameraModeOk() && due(t, camera_period_, &next_camera_)) {
        const cv::Mat img = camera_->render(world_, pose, t, splitmix64(seed_ ^ (0xCA3ull + camera_count_++)));
        cam_pub_.publish(toImage(img, "bgr8", "camera_link", m->header.stamp));
      }
      if (markers_period_ > 0 && !world_.moving_obstacles.empty() && due(t, markers_period_, &next_markers_))
        publishMarkers(t);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "perception: rendering failed at t=%.2f: %s", t, e.what());
      pinged = false;
    }
    if (!(pinged && defer_ping_ack_)) ack(m->header.stamp);
  }

  static int modeValue(const std::string& name) {
    using OM = hrov_msgs::OperationalMode;
    if (name == "AUV-UNT") return OM::AUV_UNT;
    if (name == "ROV-UNT") return OM::ROV_UNT;
    if (name == "AUV-T") return OM::AUV_T;
    if (name == "ROV-T") return OM::ROV_T;
    return -1;
  }

  bool cameraModeOk() const {
    if (camera_modes_.empty()) return true;
    for (const auto& name : camera_modes_)
      if (modeValue(name) == static_cast<int>(mode_)) return true;
    return false;
  }

  void ack(const ros::Time& stamp) {
    if (participant_.empty()) return;
    hrov_msgs::StepAck a;
    a.header.stamp = stamp;
    a.participant = participant_;
    ack_pub_.publish(a);
  }

  void publishMarkers(double t) {
    visualization_msgs::MarkerArray arr;
    const ros::Time stamp(t);
    const std::vector<Obstacle> obs = world_.obstaclesAt(t);
    const size_t n_static = world_.obstacles.size();
    int id = 0;
    for (size_t i = 0; i < obs.size(); ++i) {
      const Obstacle& o = obs[i];
      visualization_msgs::Marker mk;
      mk.header.frame_id = "map";
      mk.header.stamp = stamp;
      mk.ns = i < n_static ? "obstacles" : "moving_obstacles";
      mk.id = id++;
      mk.action = visualization_msgs::Marker::ADD;
      mk.pose.orientation.w = 1.0;
      mk.color.r = static_cast<float>(o.color.x());
      mk.color.g = static_cast<float>(o.color.y());
      mk.color.b = static_cast<float>(o.color.z());
      mk.color.a = 0.8f;
      mk.text = o.name;
      switch (o.type) {
        case Obstacle::Type::kBox:
          mk.type = visualization_msgs::Marker::CUBE;
          mk.pose.position = enuPoint(o.center_ned);
          mk.pose.orientation = enuYaw(o.yaw);
          mk.scale.x = o.size.x(); mk.scale.y = o.size.y(); mk.scale.z = o.size.z();
          break;
        case Obstacle::Type::kCylinder:
          mk.type = visualization_msgs::Marker::CYLINDER;
          mk.pose.position = enuPoint(o.center_ned);
          mk.scale.x = mk.scale.y = 2 * o.radius; mk.scale.z = o.height;
          break;
        case Obstacle::Type::kSphere:
          mk.type = visualization_msgs::Marker::SPHERE;
          mk.pose.position = enuPoint(o.center_ned);
          mk.scale.x = mk.scale.y = mk.scale.z = 2 * o.radius;
          break;
        case Obstacle::Type::kPrism: {
          // Side walls as triangles (two per polygon edge); the outline of the top as a strip.
          mk.type = visualization_msgs::Marker::TRIANGLE_LIST;
          mk.scale.x = mk.scale.y = mk.scale.z = 1.0;
          const size_t n = o.polygon_ne.size();
          for (size_t k = 0; k < n; ++k) {
            const Eigen::Vector2d& a = o.polygon_ne[k];
            const Eigen::Vector2d& b = o.polygon_ne[(k + 1) % n];
            const auto at = enuPoint({a.x(), a.y(), o.top_depth}), ab = enuPoint({a.x(), a.y(), o.bottom_depth});
            const auto bt = enuPoint({b.x(), b.y(), o.top_depth}), bb = enuPoint({b.x(), b.y(), o.bottom_depth});
            mk.points.insert(mk.points.end(), {at, ab, bb, at, bb, bt});
          }
          visualization_msgs::Marker top = mk;
          top.id = id++;
          top.type = visualization_msgs::Marker::LINE_STRIP;
          top.scale.x = 0.3;
          top.points.clear();
          for (size_t k = 0; k <= n; ++k) {
            const Eigen::Vector2d& a = o.polygon_ne[k % n];
            top.points.push_back(enuPoint({a.x(), a.y(), o.top_depth}));
          }
          arr.markers.push_back(top);
          break;
        }
        case Obstacle::Type::kMesh: {
          mk.type = visualization_msgs::Marker::TRIANGLE_LIST;
          mk.scale.x = mk.scale.y = mk.scale.z = 1.0;
          if (o.mesh) {
            const Eigen::Matrix3d R = Eigen::AngleAxisd(o.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
            const auto& v = o.mesh->vertices();
            for (const Eigen::Vector3i& f : o.mesh->triangles())
              for (int k = 0; k < 3; ++k) mk.points.push_back(enuPoint(R * v[f[k]] + o.center_ned));
          }
          break;
        }
      }
      arr.markers.push_back(mk);
      visualization_msgs::Marker label;
      label.header = mk.header;
      label.ns = "obstacle_names";
      label.id = id++;
      label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      label.action = visualization_msgs::Marker::ADD;
      label.pose.position = enuPoint(o.boundingCenter());
      label.pose.position.z += o.boundingRadius() + 1.0;
      label.pose.orientation.w = 1.0;
      label.scale.z = 2.0;
      label.color.r = label.color.g = label.color.b = 1.0f;
      label.color.a = 1.0f;
      label.text = o.name;
      arr.markers.push_back(label);
    }
    for (const Target& tg : world_.targets) {
      visualization_msgs::Marker mk;
      mk.header.frame_id = "map";
      mk.header.stamp = stamp;
      mk.ns = "targets";
      mk.id = id++;
      mk.type = visualization_msgs::Marker::SPHERE;
      mk.action = visualization_msgs::Marker::ADD;
      mk.pose.position = enuPoint(tg.position_ned);
      mk.pose.orientation.w = 1.0;
      mk.scale.x = mk.scale.y = mk.scale.z = 1.0;
      mk.color.g = 1.0f;
      mk.color.a = 1.0f;
      mk.text = tg.name;
      arr.markers.push_back(mk);
    }
    markers_pub_.publish(arr);
  }

  World world_;
  std::unique_ptr<SonarSimulator> sonar_;
  std::unique_ptr<CameraSimulator> camera_;
  std::vector<std::string> camera_modes_;
  std::atomic<int> mode_{-1};  // latest /hrov/mode (only followed when camera/modes is set)
  ros::Subscriber mode_sub_;
  std::uint64_t seed_ = 1;
  std::string participant_;
  bool defer_ping_ack_ = false, sonar_on_ = true, display_on_ = true, camera_on_ = false;
  double camera_rate_ = 1.0, markers_period_ = 1.0, ping_period_ = 0.5, camera_period_ = 1.0;
  double next_ping_ = 0.0, next_camera_ = 0.0, next_markers_ = 0.0;
  std::uint64_t ping_count_ = 0, camera_count_ = 0;
  double render_ms_ = 0.0;
  ros::Publisher raw_pub_, disp_pub_, cam_pub_, markers_pub_, ack_pub_, tf_pub_;
  ros::Subscriber truth_sub_;
};

}  // namespace hrov_sim

PLUGINLIB_EXPORT_CLASS(hrov_sim::PerceptionNodelet, nodelet::Nodelet)
