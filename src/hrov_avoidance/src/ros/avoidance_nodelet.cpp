// ROS layer of the obstacle avoidance (thesis section 6.3): wraps hrov_avoidance::Avoider.
//
// Inputs: /hrov/sonar/obstacles (hrov_msgs/SonarObstacles, NED positions of each ping),
// /hrov/sonar/octomap_points (PointCloud2 of the OctoMap's occupied voxels, map ENU: the
// occupancy veto of the gradual manoeuvre), /hrov/nav/state, /hrov/control/task_status (the
// waypoint or the path-following virtual target), /hrov/mode, /hrov/avoidance/enable
// (std_msgs/Bool, the operator flag of Table A.2), /hrov/alerts + /hrov/alert_response (the
// emergency's id and the operator's answer).
// Outputs: /hrov/refs/avoidance (References, SOURCE_AVOIDANCE, surge + yaw rate, or surge +
// yaw during the gradual hold) on every tick while avoidance is active and nothing otherwise;
// /hrov/avoidance/status (AvoidanceStatus) every tick; /hrov/fsm/alert_request: the obstacle
// emergency (autonomous modes, stops the vehicle, the FSM adds the options switch_to_rov /
// continue) and the proximity alert (ROV modes, informative).
//
// Tick and determinism: one decision per control tick, triggered by the thruster command of
// the tick (/hrov/thrusters/command, stamped with the tick). By then the references selection
// has already selected for this tick, so the references published now are used from the next
// tick on whatever the thread timing (like the operator's joystick), and sonar data are used
// only when stamped before the tick (they may arrive during it). The decision of tick t uses
// the navigation state stamped t (the latest one stamped at or before t) and the task status
// stamped at or before t, whatever their arrival order: a tick whose navigation state has not
// arrived yet waits for it (at most nav_wait_s of wall time, and not at all when the navigation
// is more than nav_stale_s behind, a dropout). Live, the state of the tick always arrives first
// (the control computed the command from it), so nothing waits; a bag replayed over separate
// TCP connections per topic (tests/rosbag) can deliver them the other way round. As lockstep
// participant "avoidance" the nodelet acknowledges the tick after publishing; when it raised an
// alert it acknowledges once the FSM has answered with /hrov/mode (the stop is then in place), or
// after opt_.alert_ack_timeout_ss of wall time.
//
// Design of the shared occupancy: the detection nodelet owns the OctoMap; this nodelet keeps
// the latest occupied-voxel list from /hrov/sonar/octomap_points (works across processes too).
#include <hrov_msgs/Alert.h>
#include <hrov_msgs/AlertResponse.h>
#include <hrov_msgs/AvoidanceStatus.h>
#include <hrov_msgs/NavState.h>
#include <hrov_msgs/OperationalMode.h>
#include <hrov_msgs/References.h>
#include <hrov_msgs/SonarObstacles.h>
#include <hrov_msgs/TaskStatus.h>
#include <hrov_msgs/ThrusterRpm.h>
#include <nodelet/nodelet.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <pluginlib/class_list_macros.hpp>

#include <algorithm>
#include <cstring>
#include <deque>
#include <functional>
#include <limits>
#include <memory>

#include "conversions.h"
#include "hrov_avoidance/avoider.h"
#include "hrov_avoidance/params.h"
#include "hrov_avoidance/vertical.h"
#include "hrov_common/angles.h"
#include "hrov_common/ros/lockstep.h"
#include "hrov_common/tick_schedule.h"
#include "options.h"

namespace hrov_avoidance {

namespace {
// Cloud decoding (float32 x, y, z; ENU map -> NED), as hrov_sonar's conversions.
std::vector<Eigen::Vector3d> cloudToNed(const sensor_msgs::PointCloud2& c) {
  int off[3] = {-1, -1, -1};
  for (const auto& f : c.fields)
    for (int i = 0; i < 3; ++i)
      if (f.name == std::string(1, "xyz"[i]) && f.datatype == sensor_msgs::PointField::FLOAT32)
        off[i] = static_cast<int>(f.offset);
  const size_t n = static_cast<size_t>(c.width) * c.height;
  if (off[0] < 0 || off[1] < 0 || off[2] < 0 || c.is_bigendian || c.data.size() < n * c.point_step)
    throw std::invalid_argument(
        "occupied-voxel cloud needs float32 x, y, z fields and width x height points");
  std::vector<Eigen::Vector3d> out(n);
  for (size_t i = 0; i < n; ++i) {
    float v[3];
    for (int k = 0; k < 3; ++k) std::memcpy(&v[k], &c.data[i * c.point_step + off[k]], 4);
    out[i] = Eigen::Vector3d(v[1], v[0], -v[2]);
  }
  return out;
}
bool autonomousMode(uint8_t m) {
  return m == hrov_msgs::OperationalMode::AUV_UNT || m == hrov_msgs::OperationalMode::AUV_T;
}
}  // namespace

class AvoidanceNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    try {
      hrov::ParamLoader p(getPrivateNodeHandle(), "hrov_avoidance/AvoidanceNodelet");
      opt_ = readOptions(p, ros::package::getPath("hrov_avoidance") + "/config/avoidance.yaml");
      lockstep_.init(nh, p, "");
      p.finish();
      params_ = paramsFromYamlFile(opt_.config_file);
      avoider_ = std::make_unique<Avoider>(params_);
      vertical_ = std::make_unique<VerticalAvoider>(params_.vertical);
    } catch (const std::exception& e) {
      NODELET_FATAL("avoidance: %s (config %s)", e.what(), opt_.config_file.c_str());
      throw std::runtime_error(std::string("hrov_avoidance/AvoidanceNodelet: ") + e.what());
    }
    enabled_ = opt_.enabled;
    if (opt_.use_occupancy_veto)
      avoider_->setOccupancyQuery([this](double range, double bmin, double bmax) {
        return ros_conv::sectorOccupied(voxels_, pose_, range, bmin, bmax, opt_.veto_half_height_m,
                                        opt_.veto_min_range_m);
      });
    // Relative names: the nodelet is loaded in the root namespace (same resolved names), and a
    // launch <group ns> can push the whole stack into a namespace.
    refs_pub_ = nh.advertise<hrov_msgs::References>("hrov/refs/avoidance", 10);
    status_pub_ = nh.advertise<hrov_msgs::AvoidanceStatus>("hrov/avoidance/status", 10);
    // The vertical decision for the operator (vertical.h verticalReportJson), latched, on each
    // change only; advertised only with the vertical avoidance on (the default graph unchanged).
    if (params_.vertical.enabled)
      vertical_pub_ = nh.advertise<std_msgs::String>("hrov/avoidance/vertical", 10, true);
    alert_pub_ = nh.advertise<hrov_msgs::Alert>("hrov/fsm/alert_request", 10);
    const auto hints = ros::TransportHints().tcpNoDelay();
    subs_.push_back(
        nh.subscribe("hrov/sonar/obstacles", 10, &AvoidanceNodelet::onObstacles, this, hints));
    subs_.push_back(
        nh.subscribe("hrov/sonar/octomap_points", 2, &AvoidanceNodelet::onCloud, this, hints));
    subs_.push_back(nh.subscribe("hrov/nav/state", 50, &AvoidanceNodelet::onNav, this, hints));
    subs_.push_back(
        nh.subscribe("hrov/control/task_status", 50, &AvoidanceNodelet::onTask, this, hints));
    subs_.push_back(nh.subscribe("hrov/mode", 10, &AvoidanceNodelet::onMode, this, hints));
    subs_.push_back(
        nh.subscribe("hrov/avoidance/enable", 10, &AvoidanceNodelet::onEnable, this, hints));
    subs_.push_back(nh.subscribe("hrov/alerts", 10, &AvoidanceNodelet::onAlert, this, hints));
    subs_.push_back(
        nh.subscribe("hrov/alert_response", 10, &AvoidanceNodelet::onResponse, this, hints));
    subs_.push_back(
        nh.subscribe("hrov/thrusters/command", 50, &AvoidanceNodelet::onTick, this, hints));
    timer_ = nh.createWallTimer(ros::WallDuration(0.05), &AvoidanceNodelet::onTimer, this);
    NODELET_INFO("avoidance: %s by default, veto %s, vertical %s, lockstep '%s'",
                 enabled_ ? "enabled" : "disabled", opt_.use_occupancy_veto ? "on" : "off",
                 params_.vertical.enabled ? "on" : "off", lockstep_.name().c_str());
  }

  // --- inputs ---
  void onObstacles(const hrov_msgs::SonarObstacles::ConstPtr& m) { obstacle_queue_.push_back(m); }
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& c) { cloud_queue_.push_back(c); }
  void onNav(const hrov_msgs::NavState::ConstPtr& n) {
    if (!std::isfinite(n->north) || !std::isfinite(n->east) || !std::isfinite(n->yaw)) {
      NODELET_WARN_THROTTLE(
          10.0, "avoidance: navigation state at t=%.2f with NaN/Inf position or yaw ignored",
          n->header.stamp.toSec());
      return;
    }
    nav_.push_back(n);
    const double newest = nav_.back()->header.stamp.toSec();
    while (nav_.size() > 1 && nav_.front()->header.stamp.toSec() < newest - kNavBufferS)
      nav_.pop_front();
    processTicks(false);
  }
  void onTask(const hrov_msgs::TaskStatus::ConstPtr& t) {
    task_queue_.push_back(t);           // applied at the first tick stamped at or after it (decide)
    while (task_queue_.size() > 100) {  // no tick for a long time: keep only the latest statuses
      task_ = *task_queue_.front();
      have_task_ = true;
      task_queue_.pop_front();
    }
  }
  void onEnable(const std_msgs::Bool::ConstPtr& b) {
    if (b->data != enabled_)
      NODELET_INFO("avoidance: %s by the operator", b->data ? "enabled" : "disabled");
    enabled_ = b->data;
  }
  void onMode(const hrov_msgs::OperationalMode::ConstPtr& m) {
    // The decision uses the mode from the first tick after its stamp (hrov_common/
    // tick_schedule.h), as the control and the references selection do: the mode machine answers
    // a request of tick t (e.g. from the acoustic link) with a mode stamped t, which came before
    // or after this tick's decision depending on the threads (under_ice: the status of 430.70 s
    // said autonomous in one run and not in the other, measured 2026-12-25).
    const uint8_t mode = m->mode;
    modes_.push(m->header.stamp.toSec(), [this, mode] {
      mode_ = mode;
      have_mode_ = true;
    });
    // The emergency was answered some other way (e.g. by a mode request) and is no longer pending.
    if (emergency_alert_id_ != 0 && m->pending_alert != emergency_alert_id_ &&
        avoider_->emergencyPending() && autonomousMode(m->mode)) {
      NODELET_INFO("avoidance: emergency alert %u no longer pending: the task resumes",
                   emergency_alert_id_);
      avoider_->declineEmergency(last_tick_);
      emergency_alert_id_ = 0;
    }
    if (ack_pending_)
      sendAck();  // the FSM has processed our alert request (it publishes the mode after it)
  }
  void onAlert(const hrov_msgs::Alert::ConstPtr& a) {
    if (a->type == hrov_msgs::Alert::TYPE_OBSTACLE_EMERGENCY && avoider_->emergencyPending())
      emergency_alert_id_ = a->id;
  }
  void onResponse(const hrov_msgs::AlertResponse::ConstPtr& r) {
    if (emergency_alert_id_ == 0 || r->alert_id != emergency_alert_id_) return;
    if (r->option == "switch_to_rov") {
      avoider_->acceptEmergency(last_tick_);
      NODELET_INFO("avoidance: emergency %u accepted (switch to ROV mode)", emergency_alert_id_);
    } else {
      avoider_->declineEmergency(last_tick_);
      NODELET_INFO("avoidance: emergency %u declined ('%s'): the task resumes", emergency_alert_id_,
                   r->option.c_str());
    }
    emergency_alert_id_ = 0;
  }

  // --- the ticks: queued until their navigation state is here ---
  void onTick(const hrov_msgs::ThrusterRpm::ConstPtr& c) {
    const double t = c->header.stamp.toSec();
    const double last = pending_.empty() ? last_tick_ : pending_.back().first->header.stamp.toSec();
    if (t <= last + 1e-9 && (ticks_ > 0 || !pending_.empty())) return;  // one decision per tick
    pending_.emplace_back(c, ros::WallTime::now());
    processTicks(false);
  }

  // Decides the queued ticks in order, each once the navigation state stamped at or after it
  // has arrived; `timeout` (the wall timer): also the first one after nav_wait_s without it.
  void processTicks(bool timeout) {
    while (!pending_.empty()) {
      const double t = pending_.front().first->header.stamp.toSec();
      if (!nav_.empty()) {
        const double newest = nav_.back()->header.stamp.toSec();
        const bool have = newest >= t - 1e-6;
        const bool dropout = newest < t - opt_.nav_stale_s;
        if (!have && !dropout) {
          if (!(timeout &&
                (ros::WallTime::now() - pending_.front().second).toSec() >= opt_.nav_wait_s))
            return;
          NODELET_WARN_THROTTLE(
              10.0,
              "avoidance: no navigation state for the tick t=%.2f after %.2f s wall; "
              "deciding on the latest (t=%.2f)",
              t, opt_.nav_wait_s, newest);
        }
      }
      const auto c = pending_.front().first;
      pending_.pop_front();
      decide(c);
    }
  }

  // Pose of tick t: the latest navigation state stamped at or before t (the earliest buffered
  // one when all are newer).
  bool poseAt(double t) {
    if (nav_.empty()) return false;
    const hrov_msgs::NavState* best = nav_.front().get();
    for (const auto& n : nav_)
      if (n->header.stamp.toSec() <= t + 1e-6) best = n.get();
    pose_.north = best->north;
    pose_.east = best->east;
    pose_.depth = best->depth;
    pose_.yaw = best->yaw;
    altitude_ = best->altitude;
    return true;
  }

  // --- the decision of one tick ---
  void decide(const hrov_msgs::ThrusterRpm::ConstPtr& c) {
    const double t = c->header.stamp.toSec();
    if (ack_pending_) sendAck();  // never hold two ticks
    last_tick_ = t;
    ++ticks_;
    for (const auto& apply : modes_.due(t)) apply();
    while (!task_queue_.empty() && task_queue_.front()->header.stamp.toSec() <= t + 1e-6) {
      task_ = *task_queue_.front();
      have_task_ = true;
      task_queue_.pop_front();
    }
    const double cutoff = t - 0.5 * opt_.control_period_s;  // data stamped before this tick
    while (!obstacle_queue_.empty() && obstacle_queue_.front()->header.stamp.toSec() <= cutoff) {
      last_obstacles_ = obstacle_queue_.front();
      obstacle_queue_.pop_front();
    }
    while (!cloud_queue_.empty() && cloud_queue_.front()->header.stamp.toSec() <= cutoff) {
      try {
        voxels_ = cloudToNed(*cloud_queue_.front());
      } catch (const std::exception& e) {
        NODELET_ERROR_THROTTLE(10.0, "avoidance: %s", e.what());
      }
      cloud_queue_.pop_front();
    }
    if (!poseAt(t)) {
      sendAckNow(c->header.stamp);
      return;
    }
    std::vector<Obstacle> obs;
    if (last_obstacles_ && t - last_obstacles_->header.stamp.toSec() <= opt_.obstacle_timeout_s)
      obs = ros_conv::obstaclesRelative(*last_obstacles_, pose_);
    obs.erase(
        std::remove_if(obs.begin(), obs.end(),
                       [&](const Obstacle& o) { return o.distance_m > opt_.max_obstacle_range_m; }),
        obs.end());
    const bool task_active = have_task_ && (task_.state == hrov_msgs::TaskStatus::STATE_RUNNING ||
                                            task_.state == hrov_msgs::TaskStatus::STATE_PAUSED);
    Target target;
    double tb = 0.0, td = 0.0;
    if (task_active) ros_conv::relative(pose_, task_.target_north, task_.target_east, &tb, &td);
    target.bearing_rad = tb;
    avoider_->setAvoidanceEnabled(enabled_ && (task_active || !opt_.require_task));
    avoider_->setAutonomous(!have_mode_ || autonomousMode(mode_));
    if (avoider_->emergencyPending() && emergency_alert_id_ == 0 &&
        t - emergency_time_ > opt_.emergency_confirm_timeout_s) {
      NODELET_ERROR(
          "avoidance: the FSM did not raise the emergency within %.1f s: treated as declined",
          opt_.emergency_confirm_timeout_s);
      avoider_->declineEmergency(t);
    }
    AvoidanceOutput out;
    try {
      out = avoider_->update(obs, target, pose_.yaw, t);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "avoidance: update refused: %s (clock jump? state reset)",
                             e.what());
      avoider_->reset();
      sendAckNow(c->header.stamp);
      return;
    }
    // Vertical avoidance (vertical.h, method parameter vertical.enabled): over, under or around
    // when the horizontal way is blocked; it overrides surge, heading and depth while active.
    const char* method = methodName(out.method);
    bool depth_valid = false;
    double depth_ref = 0.0;
    if (params_.vertical.enabled) {
      if (!(enabled_ && (task_active || !opt_.require_task) && avoider_->autonomous())) {
        vertical_->reset();
        publishVertical(VerticalOutput(), t);  // none / idle (published if it is a change)
      } else {
        const double decision_range = params_.bk_decision_range_m;
        VerticalInput vin;
        vin.time_s = t;
        vin.north = pose_.north;
        vin.east = pose_.east;
        vin.depth = pose_.depth;
        vin.yaw = pose_.yaw;
        vin.altitude = altitude_;
        vin.target_bearing_rad = tb;
        vin.encounter = out.closest_distance_m <= decision_range;
        vin.horizontally_blocked = out.unbounded && vin.encounter;
        vin.closest_m = out.closest_distance_m;
        vin.fov_rad = params_.fov_deg * hrov::kDegToRad;
        vin.obstacles = &obs;
        vin.voxels = &voxels_;
        VerticalOutput v;
        try {
          v = vertical_->update(vin);
        } catch (const std::exception& e) {
          NODELET_ERROR_THROTTLE(5.0, "avoidance: vertical update refused: %s (state reset)",
                                 e.what());
          vertical_->reset();
        }
        if (!v.note.empty())
          NODELET_INFO("avoidance: t=%.2f vertical (%s, %s): %s", t,
                       verticalDecisionName(v.decision), verticalPhaseName(v.phase),
                       v.note.c_str());
        publishVertical(v, t);
        if (v.active && !out.emergency_pending) {
          out.active = true;
          out.surge_ref_m_s = v.surge_ref_m_s;
          out.has_yaw_ref = true;
          out.yaw_ref_rad = v.yaw_ref_rad;
          out.yaw_rate_ref_rad_s = 0.0;
          depth_valid = true;
          depth_ref = v.depth_ref_m;
          method = v.decision == VerticalDecision::kOver ? "vertical_over" : "vertical_under";
        }
      }
    }
    bool alerted = false;
    if (out.emergency_request) {
      emergency_time_ = t;
      emergency_alert_id_ = 0;
      ++emergencies_;
      alerted = raise(hrov_msgs::Alert::TYPE_OBSTACLE_EMERGENCY, true, out.emergency_distance_m,
                      "obstacle emergency: obstacle %.1f m ahead during autonomous avoidance");
    }
    if (out.proximity_alert)
      alerted = raise(hrov_msgs::Alert::TYPE_PROXIMITY, false, out.closest_distance_m,
                      "proximity alert: obstacle at %.1f m") ||
                alerted;
    if (out.active) {
      hrov_msgs::References r;
      r.header.stamp = c->header.stamp;
      r.header.frame_id = opt_.frames.map_ned;
      r.source = hrov_msgs::References::SOURCE_AVOIDANCE;
      r.surge = out.surge_ref_m_s;
      r.surge_valid = true;
      if (out.has_yaw_ref) {
        r.yaw = out.yaw_ref_rad;
        r.yaw_valid = true;
      } else {
        r.yaw_rate = out.yaw_rate_ref_rad_s;
        r.yaw_rate_valid = true;
      }
      r.depth = depth_ref;
      r.depth_valid = depth_valid;
      refs_pub_.publish(r);
    }
    hrov_msgs::AvoidanceStatus s;
    s.header.stamp = c->header.stamp;
    s.method = method;
    s.enabled = enabled_;
    s.autonomous = avoider_->autonomous();
    s.active = out.active;
    s.section = out.section;
    s.yaw_rate_ref = out.active && !out.has_yaw_ref ? out.yaw_rate_ref_rad_s : 0.0;
    s.yaw_ref_valid = out.has_yaw_ref;
    s.yaw_ref = out.yaw_ref_rad;
    s.surge_ref = out.surge_ref_m_s;
    s.closest_distance_m = out.closest_distance_m;
    s.target_bearing_rad = tb;
    s.unbounded = out.unbounded;
    s.gradual_holding = out.gradual_holding;
    s.vetoed = out.vetoed;
    s.alpha = out.alpha;
    s.safety.assign(out.safety.begin(), out.safety.end());
    s.remoteness.assign(out.remoteness.begin(), out.remoteness.end());
    s.emergency_request = out.emergency_request;
    s.emergency_pending = out.emergency_pending;
    s.emergency_armed = avoider_->emergencyArmed();
    s.proximity_alert = out.proximity_alert;
    s.num_obstacles = static_cast<int>(obs.size());
    status_pub_.publish(s);
    if (last_method_ != method) {
      NODELET_INFO("avoidance: t=%.2f method %s (closest %.1f m)", t, method,
                   out.closest_distance_m);
      last_method_ = method;
    }
    if (alerted && lockstep_.active()) {
      ack_pending_ = true;
      ack_stamp_ = c->header.stamp;
      ack_since_ = ros::WallTime::now();
    } else {
      sendAckNow(c->header.stamp);
    }
  }

  bool raise(uint8_t type, bool stops, double value, const char* fmt) {
    hrov_msgs::Alert a;
    a.header.stamp.fromSec(last_tick_);
    a.type = type;
    a.stops_vehicle = stops;
    a.value = value;
    char buf[160];
    std::snprintf(buf, sizeof(buf), fmt, value);
    a.text = buf;
    alert_pub_.publish(
        a);  // options empty: the FSM fills them in (switch_to_rov / continue, acknowledge)
    NODELET_WARN("avoidance: %s", buf);
    return true;
  }

  void onTimer(const ros::WallTimerEvent&) {
    processTicks(true);
    if (ack_pending_ && (ros::WallTime::now() - ack_since_).toSec() >= opt_.alert_ack_timeout_s) {
      NODELET_WARN(
          "avoidance: no mode update after the alert request within %.2f s wall; acknowledging",
          opt_.alert_ack_timeout_s);
      sendAck();
    }
  }

  void sendAck() {
    ack_pending_ = false;
    sendAckNow(ack_stamp_);
  }
  void sendAckNow(const ros::Time& stamp) { lockstep_.ack(stamp); }

  AvoidanceParams params_;
  std::unique_ptr<Avoider> avoider_;
  NodeOptions opt_;
  hrov::LockstepParticipant lockstep_;
  std::unique_ptr<VerticalAvoider> vertical_;
  bool enabled_ = true;
  std::deque<hrov_msgs::SonarObstacles::ConstPtr> obstacle_queue_;
  std::deque<sensor_msgs::PointCloud2::ConstPtr> cloud_queue_;
  static constexpr double kNavBufferS = 2.0;  // navigation states kept behind the newest [s sim]
  std::deque<hrov_msgs::NavState::ConstPtr> nav_;
  std::deque<hrov_msgs::TaskStatus::ConstPtr> task_queue_;
  std::deque<std::pair<hrov_msgs::ThrusterRpm::ConstPtr, ros::WallTime>> pending_;
  hrov_msgs::SonarObstacles::ConstPtr last_obstacles_;
  std::vector<Eigen::Vector3d> voxels_;
  ros_conv::Pose2 pose_;
  bool have_task_ = false, have_mode_ = false;
  hrov_msgs::TaskStatus task_;
  uint8_t mode_ = 0;
  hrov::TickSchedule<std::function<void()>> modes_;  // /hrov/mode, applied by decide()
  uint32_t emergency_alert_id_ = 0;
  double emergency_time_ = -1e9, last_tick_ = -1.0;
  unsigned long ticks_ = 0, emergencies_ = 0;
  std::string last_method_ = "none";
  double altitude_ = std::numeric_limits<double>::quiet_NaN();
  bool ack_pending_ = false;
  ros::Time ack_stamp_;
  ros::WallTime ack_since_;
  // Publishes the vertical report when the decision or phase changed or there is a note.
  void publishVertical(const VerticalOutput& v, double t) {
    if (!vertical_pub_) return;
    const int key = static_cast<int>(v.decision) * 8 + static_cast<int>(v.phase);
    if (key == vertical_key_ && v.note.empty()) return;
    vertical_key_ = key;
    std_msgs::String m;
    m.data = verticalReportJson(v, t);
    vertical_pub_.publish(m);
  }

  ros::Publisher refs_pub_, status_pub_, alert_pub_, vertical_pub_;
  int vertical_key_ = 0;  // decision none, phase idle
  std::vector<ros::Subscriber> subs_;
  ros::WallTimer timer_;
};

}  // namespace hrov_avoidance

PLUGINLIB_EXPORT_CLASS(hrov_avoidance::AvoidanceNodelet, nodelet::Nodelet)
