// ROS layer of hrov_nav: feeds the sensors to the NavFilter and publishes the estimate as
// hrov_msgs/NavState (NED/FRD, map_ned), nav_msgs/Odometry (ENU/FLU, odom -> base_link) and
// tf, REP-105 as mavros does it:
//   map (ENU) -> odom -> base_link (FLU)       odom -> base_link: the estimate, every ahrs tick
//   map -> map_ned (NED, static)              base_link -> base_link_frd (FRD, static)
// map -> odom is a static identity: the filter fuses absolute USBL fixes into one estimate and
// keeps no separate drift-free continuous odometry, so its odom frame is the map frame (a dead-
// reckoning-only filter would move map -> odom with each fix instead). With use_ground_truth
// the simulator's truth is passed through instead (debugging).
#include <geometry_msgs/TransformStamped.h>
#include <hrov_msgs/Ahrs.h>
#include <hrov_msgs/Depth.h>
#include <hrov_msgs/Dvl.h>
#include <hrov_msgs/FaultDetection.h>
#include <hrov_msgs/NavState.h>
#include <hrov_msgs/UsblFix.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>
#include <string>

#include "hrov_common/frames.h"
#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_nav/nav_filter.h"
#include "hrov_nav/ros/options.h"

namespace hrov_nav {

class NavNodelet : public nodelet::Nodelet {
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    NavOptions opt;
    try {
      hrov::ParamLoader params(getPrivateNodeHandle(), "hrov_nav/NavNodelet");
      opt = readNavOptions(params);
      params.finish();
      filter_ = std::make_unique<NavFilter>(opt.filter);
    } catch (const std::exception& e) {
      NODELET_FATAL("hrov_nav: %s", e.what());
      throw std::runtime_error(std::string("hrov_nav/NavNodelet: ") + e.what());
    }
    use_truth_ = opt.use_ground_truth;
    publish_tf_ = opt.publish_tf;
    frames_ = opt.frames;
    // The surface GPS fix before the dive (or the first USBL fix) initialises the filter.
    if (opt.have_initial) filter_->initialise(0.0, opt.initial_north_m, opt.initial_east_m);
    state_pub_ = nh.advertise<hrov_msgs::NavState>("hrov/nav/state", 10);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("hrov/nav/odom", 10);
    detect_pub_ = nh.advertise<hrov_msgs::FaultDetection>("hrov/faults/detections", 50);
    const auto hints = ros::TransportHints().tcpNoDelay();
    if (use_truth_) {
      truth_sub_ = nh.subscribe("sim/ground_truth", 10, &NavNodelet::onTruth, this, hints);
      NODELET_WARN("hrov_nav: passing the simulator's ground truth through (use_ground_truth)");
    } else {
      dvl_sub_ = nh.subscribe("hrov/sensors/dvl", 10, &NavNodelet::onDvl, this, hints);
      depth_sub_ = nh.subscribe("hrov/sensors/depth", 10, &NavNodelet::onDepth, this, hints);
      usbl_sub_ = nh.subscribe("hrov/sensors/usbl", 10, &NavNodelet::onUsbl, this, hints);
      ahrs_sub_ = nh.subscribe("hrov/sensors/ahrs", 10, &NavNodelet::onAhrs, this, hints);
    }
    // Static frames (see the top): map -> odom (identity), map -> map_ned, base_link ->
    // base_link_frd.
    static_tf_.sendTransform(std::vector<geometry_msgs::TransformStamped>{
        staticTf(frames_.map, frames_.odom, Eigen::Quaterniond::Identity()),
        staticTf(frames_.map, frames_.map_ned, hrov::quatEnuNed()),
        staticTf(frames_.base, frames_.base_frd, hrov::quatFluFrd())});
  }

  static geometry_msgs::TransformStamped staticTf(const std::string& parent,
                                                  const std::string& child,
                                                  const Eigen::Quaterniond& q) {
    geometry_msgs::TransformStamped t;
    t.header.frame_id = parent;
    t.child_frame_id = child;
    t.transform.rotation.w = q.w();
    t.transform.rotation.x = q.x();
    t.transform.rotation.y = q.y();
    t.transform.rotation.z = q.z();
    return t;
  }

  void onDvl(const hrov_msgs::Dvl::ConstPtr& m) {
    filter_->dvl(m->header.stamp.toSec(), m->u, m->v, m->w, m->altitude, m->valid);
  }
  void onDepth(const hrov_msgs::Depth::ConstPtr& m) {
    filter_->depth(m->header.stamp.toSec(), m->depth);
    publishDetections();
  }
  void onUsbl(const hrov_msgs::UsblFix::ConstPtr& m) {
    if (!filter_->usbl(m->header.stamp.toSec(), m->north, m->east))
      NODELET_WARN_THROTTLE(10.0, "hrov_nav: USBL fix rejected (%u so far)",
                            filter_->rejectedFixes());
    publishDetections();
  }
  // The filter's fault detections (issue 19), stamped with the simulation time they were made.
  void publishDetections() {
    for (const Detection& d : filter_->takeDetections()) {
      hrov_msgs::FaultDetection f;
      f.header.stamp.fromSec(d.t);
      f.kind = d.kind;
      f.target = d.target;
      f.active = d.active;
      f.confidence = d.confidence;
      f.value = d.value;
      f.bound = d.bound;
      f.response = d.response;
      if (d.kind != "usbl_outlier" || !d.active)
        NODELET_WARN("hrov_nav: t=%.2f %s %s %s (%.3f, bound %.3f): %s", d.t, d.kind.c_str(),
                     d.target.c_str(), d.active ? "detected" : "cleared", d.value, d.bound,
                     d.response.c_str());
      detect_pub_.publish(f);
    }
  }
  void onAhrs(const hrov_msgs::Ahrs::ConstPtr& m) {
    const NavEstimate& e =
        filter_->ahrs(m->header.stamp.toSec(), m->roll, m->pitch, m->yaw, m->p, m->q, m->r);
    publishDetections();
    if (!filter_->initialised()) {
      NODELET_WARN_THROTTLE(
          5.0, "hrov_nav: waiting for an initial position (parameter initial/* or a USBL fix)");
      return;
    }
    hrov_msgs::NavState s;
    s.header.stamp = m->header.stamp;
    s.header.frame_id = frames_.map_ned;
    s.north = e.north;
    s.east = e.east;
    s.depth = e.depth;
    s.altitude = e.altitude;
    s.roll = e.roll;
    s.pitch = e.pitch;
    s.yaw = e.yaw;
    s.u = e.u;
    s.v = e.v;
    s.w = e.w;
    s.p = e.p;
    s.q = e.q;
    s.r = e.r;
    publish(s);
  }
  void onTruth(const hrov_msgs::NavState::ConstPtr& m) { publish(*m); }

  void publish(const hrov_msgs::NavState& s) {
    state_pub_.publish(s);
    nav_msgs::Odometry od;
    od.header.stamp = s.header.stamp;
    od.header.frame_id = frames_.odom;
    od.child_frame_id = frames_.base;
    const Eigen::Vector3d pe = hrov::nedToEnu({s.north, s.east, s.depth});
    od.pose.pose.position.x = pe.x();
    od.pose.pose.position.y = pe.y();
    od.pose.pose.position.z = pe.z();
    const Eigen::Quaterniond q = hrov::orientationEnuFlu(s.roll, s.pitch, s.yaw);
    od.pose.pose.orientation.w = q.w();
    od.pose.pose.orientation.x = q.x();
    od.pose.pose.orientation.y = q.y();
    od.pose.pose.orientation.z = q.z();
    const Eigen::Vector3d vb = hrov::frdToFlu({s.u, s.v, s.w});
    od.twist.twist.linear.x = vb.x();
    od.twist.twist.linear.y = vb.y();
    od.twist.twist.linear.z = vb.z();
    const Eigen::Vector3d wb = hrov::frdToFlu({s.p, s.q, s.r});
    od.twist.twist.angular.x = wb.x();
    od.twist.twist.angular.y = wb.y();
    od.twist.twist.angular.z = wb.z();
    odom_pub_.publish(od);
    if (publish_tf_ && s.header.stamp != last_tf_) {
      last_tf_ = s.header.stamp;
      // odom -> base_link: the Odometry's pose (ENU/FLU), as mavros' local position.
      geometry_msgs::TransformStamped t;
      t.header = od.header;
      t.child_frame_id = od.child_frame_id;
      t.transform.translation.x = pe.x();
      t.transform.translation.y = pe.y();
      t.transform.translation.z = pe.z();
      t.transform.rotation = od.pose.pose.orientation;
      tf_.sendTransform(t);
    }
  }

  std::unique_ptr<NavFilter> filter_;
  hrov::FrameIds frames_;
  bool use_truth_ = false, publish_tf_ = true;
  ros::Time last_tf_;
  ros::Publisher state_pub_, odom_pub_, detect_pub_;
  ros::Subscriber dvl_sub_, depth_sub_, usbl_sub_, ahrs_sub_, truth_sub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
};

}  // namespace hrov_nav

PLUGINLIB_EXPORT_CLASS(hrov_nav::NavNodelet, nodelet::Nodelet)
