// ROS layer of the sonar obstacle detection (thesis section 6.2 / 7.1.3) and the OctoMap of
// obstacles (hrov_sonar core).
//
// For each raw image (/hrov/sonar/raw, mono8) it waits until the navigation state of the ping
// time is in (/hrov/nav/state; a short buffer, the closest stamp is used), then detects
// (improved Otsu), localises (eq. 6.4), inserts the frame into the OctoMap and publishes:
//   /hrov/sonar/obstacles         hrov_msgs/SonarObstacles (image and NED quantities)
//   /hrov/sonar/closest_distance  std_msgs/Float64 (+inf when none), section 6.2.3
//   /hrov/sonar/detection_markers visualization_msgs/MarkerArray, centroids in map (ENU)
//   /hrov/sonar/octomap_points    sensor_msgs/PointCloud2 of the occupied voxel centres (map,
//                                 ENU), every `cloud_every_n_pings` pings (the avoidance
//                                 nodelet's occupancy veto uses it)
//   /hrov/sonar/octomap_markers   visualization_msgs/MarkerArray (CUBE_LIST per horizontal
//                                 tile of `octomap_marker_tile_m`), every
//                                 `octomap_markers_period_s` of simulation time: only the
//                                 tiles that changed (ADD, or DELETE once empty); a new
//                                 subscriber gets every tile once, on connection
// Service /hrov/sonar/save_octomap (hrov_msgs/SaveMap) writes the map as an OctoMap .bt file in
// the map frame (ENU, as the markers; the response says so in frame_id) to an absolute path
// (the request's, else parameter octomap_save_path); a relative path is refused.
//
// Lockstep: with `lockstep_participant` set (perception.launch: "perception", together with
// hrov_sim/PerceptionNodelet's defer_ping_ack) it acknowledges each ping's tick on
// /sim/step_ack after publishing (hrov::LockstepParticipant), so the detections of a ping are
// delivered before the simulation steps on.
//
// Parameters: detection_options.h (config/detection_node.yaml); unknown keys are refused.
// Frames: the map frame (~map_frame, default map) of the markers, the cloud and the saved map.
#include <hrov_msgs/NavState.h>
#include <hrov_msgs/SaveMap.h>
#include <hrov_msgs/SonarObstacles.h>
#include <nodelet/nodelet.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Float64.h>
#include <visualization_msgs/MarkerArray.h>
#include <pluginlib/class_list_macros.hpp>

#include <chrono>
#include <deque>
#include <memory>

#include "conversions.h"
#include "detection_options.h"
#include "hrov_common/ros/lockstep.h"
#include "hrov_sonar/config.h"
#include "hrov_sonar/detection.h"
#include "hrov_sonar/map_tiles.h"
#include "hrov_sonar/obstacle_map.h"

namespace hrov_sonar {

class DetectionNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    hrov::ParamLoader p(getPrivateNodeHandle(), "hrov_sonar/DetectionNodelet");
    try {
      lockstep_.init(nh, p, "");
      opts_ = readDetectionOptions(
          p, ros::package::getPath("hrov_sonar") + "/config/sonar_detection.yaml");
      p.finish();
      cfg_ = opts_.pipeline;
      detector_ = std::make_unique<ObstacleDetector>(cfg_.detection);
      map_ = std::make_unique<ObstacleMap>(cfg_.octomap);
      tiles_ = std::make_unique<MapTiles>(opts_.octomap_marker_tile_m);
    } catch (const std::exception& e) {
      NODELET_FATAL("sonar detection: %s", e.what());
      throw std::runtime_error(std::string("hrov_sonar/DetectionNodelet: ") + e.what());
    }
    // Relative names (resolved in the nodelet's namespace: /hrov/... in the root one).
    obstacles_pub_ = nh.advertise<hrov_msgs::SonarObstacles>("hrov/sonar/obstacles", 10);
    closest_pub_ = nh.advertise<std_msgs::Float64>("hrov/sonar/closest_distance", 10);
    det_markers_pub_ =
        nh.advertise<visualization_msgs::MarkerArray>("hrov/sonar/detection_markers", 2);
    cloud_pub_ = nh.advertise<sensor_msgs::PointCloud2>("hrov/sonar/octomap_points", 2, true);
    // Not latched: the messages are changes. A new subscriber gets the whole map on connection
    // (the callback runs on this nodelet's single-threaded queue, as process() does).
    map_markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>(
        "hrov/sonar/octomap_markers", 10, [this](const ros::SingleSubscriberPublisher& p) {
          const std::vector<MapTiles::Tile> all = tiles_->all();
          if (!all.empty()) p.publish(markersOf(all, tiles_stamp_));
        });
    const auto hints = ros::TransportHints().tcpNoDelay();
    raw_sub_ = nh.subscribe("hrov/sonar/raw", 5, &DetectionNodelet::onRaw, this, hints);
    nav_sub_ = nh.subscribe("hrov/nav/state", 20, &DetectionNodelet::onNav, this, hints);
    save_srv_ = nh.advertiseService("hrov/sonar/save_octomap", &DetectionNodelet::onSave, this);
    timer_ = nh.createWallTimer(ros::WallDuration(0.05), &DetectionNodelet::onTimer, this);
    NODELET_INFO("sonar detection: power law r=%.2f c=%.2f, OctoMap %s (%.2f m), lockstep '%s'",
                 cfg_.detection.power_law_exponent, cfg_.detection.power_law_gain,
                 opts_.octomap_enabled ? "on" : "off", cfg_.octomap.resolution_m,
                 lockstep_.name().c_str());
  }

  struct Pending {
    sensor_msgs::Image::ConstPtr img;
    ros::WallTime arrived;
  };

  void onRaw(const sensor_msgs::Image::ConstPtr& img) {
    pending_.push_back({img, ros::WallTime::now()});
    processReady(false);
  }

  void onNav(const hrov_msgs::NavState::ConstPtr& n) {
    nav_.push_back(*n);
    const double t = n->header.stamp.toSec();
    while (!nav_.empty() && nav_.front().header.stamp.toSec() < t - opts_.nav_buffer_s)
      nav_.pop_front();
    processReady(false);
  }

  void onTimer(const ros::WallTimerEvent&) { processReady(true); }

  // A frame is processed once the navigation state at (or after) its stamp has arrived; with
  // `timeout`, also frames that waited longer than nav_wait_s (wall) for it.
  void processReady(bool timeout) {
    while (!pending_.empty()) {
      const Pending& p = pending_.front();
      const double t = p.img->header.stamp.toSec();
      const bool have = !nav_.empty() && nav_.back().header.stamp.toSec() >= t - 1e-6;
      if (!have && !(timeout && (ros::WallTime::now() - p.arrived).toSec() >= opts_.nav_wait_s))
        return;
      if (!have)
        NODELET_WARN_THROTTLE(
            10.0, "sonar detection: no navigation state at t=%.2f after %.2f s; using the latest",
            t, opts_.nav_wait_s);
      const sensor_msgs::Image::ConstPtr img = p.img;
      pending_.pop_front();
      process(*img);
    }
  }

  void process(const sensor_msgs::Image& img) {
    const auto w0 = std::chrono::steady_clock::now();
    const double t = img.header.stamp.toSec();
    hrov_msgs::SonarObstacles out;
    out.header = img.header;
    SonarImageGeometry g;
    g.width = static_cast<int>(img.width);
    g.height = static_cast<int>(img.height);
    g.max_range_m = cfg_.max_range_m;
    g.fov_rad = cfg_.fov_rad;
    DetectionResult r;
    try {
      r = detector_->detect(ros_conv::monoView(img), cfg_.max_range_m, cfg_.fov_rad);
    } catch (const std::exception& e) {
      r = DetectionResult();
      r.status = DetectionStatus::kInvalidType;
      r.message = e.what();
    }
    if (!r.ok())
      NODELET_WARN_THROTTLE(10.0, "sonar detection: frame at t=%.2f: %s (%s)", t,
                            toString(r.status), r.message.c_str());
    const int k = ros_conv::closestStamp(nav_, t);
    const bool localised =
        k >= 0 && std::abs(nav_[k].header.stamp.toSec() - t) <= opts_.max_nav_age_s;
    if (localised) {
      const VehiclePose pose = ros_conv::poseFromNav(nav_[k]);
      ObstacleDetector::localize(r, pose, cfg_.mount);
      out.nav_north = pose.x;
      out.nav_east = pose.y;
      out.nav_depth = pose.z;
      out.nav_yaw = pose.yaw;
      if (opts_.octomap_enabled && r.ok() && g.height > 0) {
        try {
          map_->insertDetection(r, g, pose, cfg_.mount);
        } catch (const std::exception& e) {
          NODELET_ERROR_THROTTLE(10.0, "sonar detection: OctoMap insertion failed: %s", e.what());
        }
      }
    } else {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      out.nav_north = out.nav_east = out.nav_depth = out.nav_yaw = nan;
      NODELET_WARN_THROTTLE(
          10.0,
          "sonar detection: no navigation state within %.2f s of t=%.2f: obstacles not localised",
          opts_.max_nav_age_s, t);
    }
    if (g.height > 0 && g.width > 0)
      ros_conv::toMsg(r, g, out);
    else {
      out.status = toString(r.status);
      out.closest_distance_m = std::numeric_limits<double>::infinity();
    }
    obstacles_pub_.publish(out);
    std_msgs::Float64 cd;
    cd.data = out.closest_distance_m;
    closest_pub_.publish(cd);
    publishDetectionMarkers(out);
    ++pings_;
    if (opts_.octomap_enabled && pings_ % opts_.cloud_every_n_pings == 0) {
      const std::vector<Eigen::Vector3d> vox = map_->occupiedVoxelCentres();
      sensor_msgs::PointCloud2 c = ros_conv::cloudEnu(vox, opts_.frames.map);
      c.header.stamp = img.header.stamp;
      cloud_pub_.publish(c);
      if (opts_.octomap_markers_period_s > 0 && t + 1e-6 >= next_markers_) {
        next_markers_ = t + opts_.octomap_markers_period_s;
        publishMapMarkers(vox, img.header.stamp);
      }
    }
    total_ms_ +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
    if (pings_ % 200 == 0)
      NODELET_INFO("sonar detection: %lu pings, mean %.2f ms per ping (detection + OctoMap)",
                   static_cast<unsigned long>(pings_), total_ms_ / pings_);
    lockstep_.ack(img.header.stamp);
  }

  void publishDetectionMarkers(const hrov_msgs::SonarObstacles& o) {
    if (det_markers_pub_.getNumSubscribers() == 0) return;
    visualization_msgs::MarkerArray arr;
    visualization_msgs::Marker m;
    m.header.frame_id = opts_.frames.map;
    m.header.stamp = o.header.stamp;
    m.ns = "sonar_detections";
    m.id = 0;
    m.type = visualization_msgs::Marker::SPHERE_LIST;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = 1.0;
    m.color.r = 1.0f;
    m.color.g = 0.3f;
    m.color.a = 1.0f;
    for (const auto& ob : o.obstacles) {
      if (!std::isfinite(ob.north)) continue;
      geometry_msgs::Point p;
      p.x = ob.east;
      p.y = ob.north;
      p.z = -ob.depth;
      m.points.push_back(p);
    }
    arr.markers.push_back(m);
    det_markers_pub_.publish(arr);
  }

  // The OctoMap's occupied voxels as one CUBE_LIST per tile of the horizontal plane (map ENU,
  // hrov_sonar/map_tiles.h); only the tiles that changed since the last publication are sent
  // (RViz and the headless snapshots replace a marker by ns/id), an emptied tile as DELETE.
  visualization_msgs::Marker tileMarker(const MapTiles::Tile& t, const ros::Time& stamp) const {
    visualization_msgs::Marker m;
    m.header.frame_id = opts_.frames.map;
    m.header.stamp = stamp;
    m.ns = "octomap_occupied";
    m.id = t.id;
    m.pose.orientation.w = 1.0;
    if (t.points.empty()) {
      m.action = visualization_msgs::Marker::DELETE;
      return m;
    }
    m.type = visualization_msgs::Marker::CUBE_LIST;
    m.action = visualization_msgs::Marker::ADD;
    m.scale.x = m.scale.y = m.scale.z = cfg_.octomap.resolution_m;
    m.color.r = 0.2f;
    m.color.g = 0.6f;
    m.color.b = 1.0f;
    m.color.a = 0.8f;
    m.points.reserve(t.points.size());
    for (const Eigen::Vector3d& e : t.points) {
      geometry_msgs::Point p;
      p.x = e.x();
      p.y = e.y();
      p.z = e.z();
      m.points.push_back(p);
    }
    return m;
  }

  visualization_msgs::MarkerArray markersOf(const std::vector<MapTiles::Tile>& tiles,
                                            const ros::Time& stamp) const {
    visualization_msgs::MarkerArray arr;
    for (const MapTiles::Tile& t : tiles) arr.markers.push_back(tileMarker(t, stamp));
    return arr;
  }

  void publishMapMarkers(const std::vector<Eigen::Vector3d>& vox, const ros::Time& stamp) {
    std::vector<Eigen::Vector3d> enu;
    enu.reserve(vox.size());
    for (const Eigen::Vector3d& v : vox) enu.push_back(ros_conv::nedToEnu(v));
    const std::vector<MapTiles::Tile> changed = tiles_->update(enu);
    tiles_stamp_ = stamp;
    if (!changed.empty()) map_markers_pub_.publish(markersOf(changed, stamp));
  }

  bool onSave(hrov_msgs::SaveMap::Request& req, hrov_msgs::SaveMap::Response& res) {
    res.path = req.path.empty() ? opts_.octomap_save_path : req.path;
    res.frame_id = opts_.frames.map;
    try {
      if (res.path.empty())
        throw std::runtime_error(
            "no path: the request's path is empty and parameter octomap_save_path is not set "
            "(give an absolute path)");
      map_->saveBinary(res.path);
      res.success = true;
      res.occupied_voxels = map_->occupiedVoxelCentres().size();
      NODELET_INFO("sonar detection: OctoMap saved to %s (%lu occupied voxels)", res.path.c_str(),
                   static_cast<unsigned long>(res.occupied_voxels));
    } catch (const std::exception& e) {
      res.success = false;
      res.message = e.what();
      NODELET_ERROR("sonar detection: OctoMap not saved: %s", e.what());
    }
    return true;
  }

  SonarPipelineConfig cfg_;
  std::unique_ptr<ObstacleDetector> detector_;
  std::unique_ptr<ObstacleMap> map_;
  DetectionOptions opts_;
  hrov::LockstepParticipant lockstep_;
  double next_markers_ = 0.0;
  std::unique_ptr<MapTiles> tiles_;  // what the subscribers hold, per tile
  ros::Time tiles_stamp_;
  std::uint64_t pings_ = 0;
  double total_ms_ = 0.0;
  std::deque<Pending> pending_;
  std::deque<hrov_msgs::NavState> nav_;
  ros::Publisher obstacles_pub_, closest_pub_, det_markers_pub_, cloud_pub_, map_markers_pub_;
  ros::Subscriber raw_sub_, nav_sub_;
  ros::ServiceServer save_srv_;
  ros::WallTimer timer_;
};

}  // namespace hrov_sonar

PLUGINLIB_EXPORT_CLASS(hrov_sonar::DetectionNodelet, nodelet::Nodelet)
