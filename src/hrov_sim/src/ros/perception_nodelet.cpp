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
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>
#include <pluginlib/class_list_macros.hpp>

#include <boost/make_shared.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "hrov_common/angles.h"
#include "hrov_common/frames.h"
#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/lockstep.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_sim/camera_sim.h"
#include "hrov_sim/mesh.h"
#include "hrov_sim/ros/options.h"
#include "hrov_sim/sonar_sim.h"
#include "hrov_sim/sonar_util.h"
#include "hrov_sim/world.h"

namespace hrov_sim {

namespace {

// A shared message: published as a pointer, the nodelets of the same manager (detection, the
// acoustic gateway's image coders) get this very object, without the serialisation and copy
// that publishing a value costs intra-process (issue 18; a 600 x 504 bgr8 fan is 0.9 MB).
sensor_msgs::ImagePtr toImage(const cv::Mat& m, const std::string& encoding,
                              const std::string& frame, const ros::Time& t) {
  sensor_msgs::ImagePtr img = boost::make_shared<sensor_msgs::Image>();
  img->header.stamp = t;
  img->header.frame_id = frame;
  img->height = static_cast<uint32_t>(m.rows);
  img->width = static_cast<uint32_t>(m.cols);
  img->encoding = encoding;
  img->is_bigendian = 0;
  img->step = static_cast<uint32_t>(m.cols * m.elemSize());
  img->data.resize(static_cast<size_t>(img->step) * m.rows);
  for (int r = 0; r < m.rows; ++r)
    std::memcpy(&img->data[static_cast<size_t>(r) * img->step], m.ptr(r), img->step);
  return img;
}

geometry_msgs::Point enuPoint(const Eigen::Vector3d& ned) {
  const Eigen::Vector3d e = hrov::nedToEnu(ned);
  geometry_msgs::Point p;
  p.x = e.x();
  p.y = e.y();
  p.z = e.z();
  return p;
}

// Orientation in map (ENU) of a body whose local x points along NED heading yaw (z up).
geometry_msgs::Quaternion enuYaw(double yaw_ned) {
  const double a = 0.5 * (0.5 * hrov::kPi - yaw_ned);
  geometry_msgs::Quaternion q;
  q.w = std::cos(a);
  q.z = std::sin(a);
  q.x = 0;
  q.y = 0;
  return q;
}

// FLU child frame at offset (FRD) with a downward tilt (deg) about the lateral axis.
geometry_msgs::TransformStamped mountTf(const std::string& parent, const std::string& child,
                                        const Eigen::Vector3d& offset_frd, double tilt_deg,
                                        double yaw_deg) {
  geometry_msgs::TransformStamped tf;
  tf.header.frame_id = parent;
  tf.child_frame_id = child;
  const Eigen::Vector3d o = hrov::frdToFlu(offset_frd);
  tf.transform.translation.x = o.x();
  tf.transform.translation.y = o.y();
  tf.transform.translation.z = o.z();
  // FLU: a positive pitch about y (left) turns x downwards; FRD yaw to starboard is -yaw in FLU.
  const Eigen::Quaterniond q =
      Eigen::AngleAxisd(-yaw_deg * hrov::kDegToRad, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(tilt_deg * hrov::kDegToRad, Eigen::Vector3d::UnitY());
  tf.transform.rotation.w = q.w();
  tf.transform.rotation.x = q.x();
  tf.transform.rotation.y = q.y();
  tf.transform.rotation.z = q.z();
  return tf;
}

}  // namespace

class PerceptionNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    const ros::NodeHandle& pnh = getPrivateNodeHandle();
    PerceptionOptions opt;
    try {
      hrov::ParamLoader params(pnh, "hrov_sim/PerceptionNodelet");
      opt = readPerceptionOptions(params);
      lockstep_.init(nh, params, "perception", "sim/step_ack");
      params.finish();
      if (opt.world_file.empty())
        throw std::invalid_argument("parameter ~world_file is empty (a world is required)");
      world_ = World::loadFile(opt.world_file);
      sonar_ = std::make_unique<SonarSimulator>(opt.sonar);  // validates (ping rate <= c / 2R, ...)
      camera_ = std::make_unique<CameraSimulator>(opt.camera);
    } catch (const std::exception& e) {
      NODELET_FATAL("perception: %s", e.what());
      throw std::runtime_error(std::string("hrov_sim/PerceptionNodelet: ") + e.what());
    }
    seed_ = static_cast<std::uint64_t>(opt.seed);
    defer_ping_ack_ = opt.defer_ping_ack;
    sonar_on_ = opt.sonar_on;
    display_on_ = opt.display_on;
    camera_on_ = opt.camera_on;
    camera_rate_ = opt.camera_rate_hz;
    camera_modes_ = opt.camera_modes;
    next_camera_ = opt.camera_phase_s;
    markers_period_ = opt.markers_period_s;
    frames_ = opt.frames;
    const SonarConfig& sc = opt.sonar;
    const CameraConfig& cc = opt.camera;
    ping_period_ = sonar_->pingPeriod();
    camera_period_ = 1.0 / camera_rate_;
    raw_pub_ = nh.advertise<sensor_msgs::Image>("hrov/sonar/raw", 2);
    disp_pub_ = nh.advertise<sensor_msgs::Image>("hrov/sonar/display", 2);
    cam_pub_ = nh.advertise<sensor_msgs::Image>("hrov/camera/image", 2);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("sim/world_markers", 1, true);
    tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1,
                                                true);  // tf stays global, as tf2_ros has it
    tf2_msgs::TFMessage tfs;
    tfs.transforms.push_back(
        mountTf(frames_.base, frames_.sonar, sc.mount_frd, sc.mount_tilt_deg, sc.mount_yaw_deg));
    tfs.transforms.push_back(mountTf(frames_.base, frames_.camera, cc.mount_frd, cc.tilt_deg, 0.0));
    for (auto& t : tfs.transforms) t.header.stamp = ros::Time(0);
    tf_pub_.publish(tfs);
    publishMarkers(0.0);
    if (!camera_modes_.empty())
      mode_sub_ = nh.subscribe<hrov_msgs::OperationalMode>(
          "hrov/mode", 5,
          [this](const hrov_msgs::OperationalMode::ConstPtr& m) { mode_ = m->mode; });
    truth_sub_ = nh.subscribe("sim/ground_truth", 10, &PerceptionNodelet::onTruth, this,
                              ros::TransportHints().tcpNoDelay());
    NODELET_INFO(
        "perception: world '%s', sonar %s (%d beams x %d rows, %.0f m, %.2f Hz), camera %s (%.2f "
        "Hz), "
        "lockstep '%s'%s",
        world_.name.c_str(), sonar_on_ ? "on" : "off", sc.beams, sc.rows, sc.max_range_m,
        sc.ping_rate_hz, camera_on_ ? "on" : "off", camera_rate_, lockstep_.name().c_str(),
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

  // True when a periodic event at `period` with its next occurrence `next` is due at t; advances
  // next.
  static bool due(double t, double period, double* next) {
    if (t + 1e-6 < *next) return false;
    while (*next <= t + 1e-6) *next += period;
    return true;
  }

  void onTruth(const hrov_msgs::NavState::ConstPtr& m) {
    const double t = m->header.stamp.toSec();
    if (!std::isfinite(m->north) || !std::isfinite(m->east) || !std::isfinite(m->depth) ||
        !std::isfinite(m->yaw)) {
      NODELET_ERROR_THROTTLE(5.0, "perception: non-finite ground truth at t=%.2f ignored", t);
      ack(m->header.stamp);
      return;
    }
    const VehiclePose pose = poseOf(*m);
    bool pinged = false;
    try {
      if (sonar_on_ && due(t, ping_period_, &next_ping_)) {
        const auto w0 = std::chrono::steady_clock::now();
        const SonarFrame f =
            sonar_->render(world_, pose, t, splitmix64(seed_ ^ (0x50A4ull + ping_count_++)));
        render_ms_ +=
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0)
                .count();
        raw_pub_.publish(toImage(f.raw, "mono8", frames_.sonar, m->header.stamp));
        if (display_on_ && disp_pub_.getNumSubscribers() > 0)
          disp_pub_.publish(
              toImage(sonar_->displayImage(f.raw), "bgr8", frames_.sonar, m->header.stamp));
        pinged = true;
        if (ping_count_ % 100 == 0)
          NODELET_DEBUG("perception: %lu pings, mean render %.2f ms",
                        static_cast<unsigned long>(ping_count_), render_ms_ / ping_count_);
      }
      if (camera_on_ && cameraModeOk() && due(t, camera_period_, &next_camera_)) {
        const cv::Mat img =
            camera_->render(world_, pose, t, splitmix64(seed_ ^ (0xCA3ull + camera_count_++)));
        cam_pub_.publish(toImage(img, "bgr8", frames_.camera, m->header.stamp));
      }
      if (markers_period_ > 0 && !world_.moving_obstacles.empty() &&
          due(t, markers_period_, &next_markers_))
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

  void ack(const ros::Time& stamp) { lockstep_.ack(stamp); }

  void publishMarkers(double t) {
    visualization_msgs::MarkerArray arr;
    const ros::Time stamp(t);
    const std::vector<Obstacle> obs = world_.obstaclesAt(t);
    const size_t n_static = world_.obstacles.size();
    int id = 0;
    for (size_t i = 0; i < obs.size(); ++i) {
      const Obstacle& o = obs[i];
      visualization_msgs::Marker mk;
      mk.header.frame_id = frames_.map;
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
          mk.scale.x = o.size.x();
          mk.scale.y = o.size.y();
          mk.scale.z = o.size.z();
          break;
        case Obstacle::Type::kCylinder:
          mk.type = visualization_msgs::Marker::CYLINDER;
          mk.pose.position = enuPoint(o.center_ned);
          mk.scale.x = mk.scale.y = 2 * o.radius;
          mk.scale.z = o.height;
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
            const auto at = enuPoint({a.x(), a.y(), o.top_depth}),
                       ab = enuPoint({a.x(), a.y(), o.bottom_depth});
            const auto bt = enuPoint({b.x(), b.y(), o.top_depth}),
                       bb = enuPoint({b.x(), b.y(), o.bottom_depth});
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
            const Eigen::Matrix3d R =
                Eigen::AngleAxisd(o.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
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
      mk.header.frame_id = frames_.map;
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
  hrov::LockstepParticipant lockstep_;  // default name "perception"
  hrov::FrameIds frames_;
  bool defer_ping_ack_ = false, sonar_on_ = true, display_on_ = true, camera_on_ = false;
  double camera_rate_ = 1.0, markers_period_ = 1.0, ping_period_ = 0.5, camera_period_ = 1.0;
  double next_ping_ = 0.0, next_camera_ = 0.0, next_markers_ = 0.0;
  std::uint64_t ping_count_ = 0, camera_count_ = 0;
  double render_ms_ = 0.0;
  ros::Publisher raw_pub_, disp_pub_, cam_pub_, markers_pub_, tf_pub_;
  ros::Subscriber truth_sub_;
};

}  // namespace hrov_sim

PLUGINLIB_EXPORT_CLASS(hrov_sim::PerceptionNodelet, nodelet::Nodelet)
