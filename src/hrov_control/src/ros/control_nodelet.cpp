// ROS layer of hrov_control: the outer loops (waypoint, mission path following), the inner
// loops and the thrust allocation of Fig. 7.1.
//  - On each navigation state: run the outer loop and publish the mission references (every
//    tick, invalid when there is no running task: the references selection ticks on them).
//  - On each selected reference set: run the inner loops with the latest navigation state,
//    allocate and publish the thruster RPMs stamped with that tick.
//  - Faults (issue 19): the ESCs' RPM telemetry (/hrov/thrusters/rpm) against the command finds a
//    failed thruster (thruster_monitor.h); the allocation then goes over the others. Every fault
//    found here or by the navigation (/hrov/faults/detections) raises one alert through the mode
//    machine (/hrov/fsm/alert_request) proposing the way out: hand over to the operator (ROV),
//    hold (a stopping alert), or continue; the mode machine logs it and the answer.
#include <hrov_msgs/Alert.h>
#include <hrov_msgs/FaultDetection.h>
#include <hrov_msgs/Mission.h>
#include <hrov_msgs/NavState.h>
#include <hrov_msgs/OperationalMode.h>
#include <hrov_msgs/References.h>
#include <hrov_msgs/TaskStatus.h>
#include <hrov_msgs/ThrusterRpm.h>
#include <hrov_msgs/Waypoint.h>
#include <hrov_msgs/Wrench6.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <pluginlib/class_list_macros.hpp>

#include <functional>
#include <memory>

#include "hrov_common/angles.h"
#include "hrov_common/frames.h"
#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_common/tick_clock.h"
#include "hrov_common/tick_schedule.h"
#include "hrov_control/allocation.h"
#include "hrov_control/inner_loops.h"
#include "hrov_control/mission.h"
#include "hrov_control/outer_loop.h"
#include "hrov_control/ros/options.h"
#include "hrov_control/thruster_monitor.h"

#include <set>
#include <sstream>

namespace hrov_control {

namespace {
bool autonomous(uint8_t mode) {
  return mode == hrov_msgs::OperationalMode::AUV_UNT || mode == hrov_msgs::OperationalMode::AUV_T;
}
}  // namespace

class ControlNodelet : public nodelet::Nodelet {
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    try {
      hrov::ParamLoader params(getPrivateNodeHandle(), "hrov_control/ControlNodelet");
      const ControlOptions opt = readControlOptions(params);
      params.finish();
      limits_ = opt.limits;
      layout_ = opt.layout;
      frames_ = opt.frames;
      inner_ = std::make_unique<InnerLoops>(opt.inner);
      outer_ = std::make_unique<OuterLoop>(opt.outer);
      alloc_ = std::make_unique<ThrustAllocator>(opt.layout);
      monitor_ = std::make_unique<ThrusterMonitor>(opt.layout.thrusters.size(), opt.monitor);
    } catch (const std::exception& e) {
      NODELET_FATAL("hrov_control: %s", e.what());
      throw std::runtime_error(std::string("hrov_control/ControlNodelet: ") + e.what());
    }
    mission_pub_ = nh.advertise<hrov_msgs::References>("hrov/refs/mission", 10);
    status_pub_ = nh.advertise<hrov_msgs::TaskStatus>("hrov/control/task_status", 10);
    wrench_pub_ = nh.advertise<hrov_msgs::Wrench6>("hrov/control/wrench", 10);
    cmd_pub_ = nh.advertise<hrov_msgs::ThrusterRpm>("hrov/thrusters/command", 10);
    path_pub_ = nh.advertise<nav_msgs::Path>("hrov/control/path", 1, true);
    error_pub_ = nh.advertise<std_msgs::String>("hrov/control/errors", 10, true);
    const auto hints = ros::TransportHints().tcpNoDelay();
    tick_.start(nh);  // before the other subscriptions: each callback sees the tick it is queued in
    nav_sub_ = nh.subscribe("hrov/nav/state", 10, &ControlNodelet::onNav, this, hints);
    sel_sub_ = nh.subscribe("hrov/refs/selected", 10, &ControlNodelet::onSelected, this, hints);
    mode_sub_ = nh.subscribe("hrov/mode", 10, &ControlNodelet::onMode, this, hints);
    wp_sub_ = nh.subscribe("hrov/control/waypoint", 10, &ControlNodelet::onWaypoint, this, hints);
    mis_sub_ = nh.subscribe("hrov/control/mission", 10, &ControlNodelet::onMission, this, hints);
    cmd_sub_ =
        nh.subscribe("hrov/control/task_command", 10, &ControlNodelet::onTaskCommand, this, hints);
    detect_pub_ = nh.advertise<hrov_msgs::FaultDetection>("hrov/faults/detections", 10);
    alert_pub_ = nh.advertise<hrov_msgs::Alert>("hrov/fsm/alert_request", 10);
    esc_sub_ = nh.subscribe("hrov/thrusters/rpm", 10, &ControlNodelet::onEsc, this, hints);
    detect_sub_ =
        nh.subscribe("hrov/faults/detections", 50, &ControlNodelet::onDetection, this, hints);
  }

  // ESC telemetry: a thruster whose RPM does not follow its command is failed and re-allocated.
  void onEsc(const hrov_msgs::ThrusterRpm::ConstPtr& m) {
    for (size_t i : monitor_->feedback(m->header.stamp.toSec(), m->rpm)) {
      alloc_->setFailed(monitor_->failed());
      const Eigen::Matrix<double, 6, 2> e = alloc_->axisEnvelope();
      std::ostringstream os;
      os.precision(3);
      os << "re-allocated over the other thrusters; envelope surge " << e(0, 0) << "/" << e(0, 1)
         << " N, sway " << e(1, 0) << "/" << e(1, 1) << " N, heave " << e(2, 0) << "/" << e(2, 1)
         << " N, yaw " << e(5, 0) << "/" << e(5, 1) << " N m";
      hrov_msgs::FaultDetection d;
      d.header.stamp = m->header.stamp;
      d.kind = "thruster_failed";
      d.target = layout_.thrusters[i].name;
      d.active = true;
      d.value = monitor_->residual(i);
      d.bound = monitor_->bound(i);
      d.confidence = 1.0 - d.bound / std::max(std::abs(d.value), d.bound);
      d.response = os.str();
      d.detail = "reported " + std::to_string(static_cast<int>(m->rpm[i])) + " RPM, expected " +
                 std::to_string(static_cast<int>(monitor_->expected(i)));
      NODELET_WARN("hrov_control: t=%.2f thruster %s failed (%s): %s", d.header.stamp.toSec(),
                   d.target.c_str(), d.detail.c_str(), d.response.c_str());
      detect_pub_.publish(d);
      // The alert now, not from onDetection when the message comes back through this queue: the
      // navigation state of this tick may be queued ahead of it, and the thruster command of the
      // tick would then go out before the alert, so that the mode machine could acknowledge the
      // tick without it (its answer stamped a tick later in some runs). onDetection then finds
      // the fault already alerted.
      raiseAlert(d);
    }
  }

  // One alert per fault kind and target, with the way out through the modes (thesis ch. 3):
  // sensor faults that blind the depth or position loops hold the vehicle (stopping alert);
  // a failed thruster or heading leaves it running. The hold alerts also offer "surface" (the
  // mode machine then takes the depth reference to 0 at the ascent rate, mode_machine.h).
  // A silent link (link_silent, from the vehicle gateway): in an autonomous mode the task goes
  // on (the vehicle needs no operator), in ROV it is held (the joystick is gone); either way the
  // answer comes when the link is back: continue or surface (hand-over to ROV is no way out
  // of a dead link).
  void onDetection(const hrov_msgs::FaultDetection::ConstPtr& d) { raiseAlert(*d); }

  void raiseAlert(const hrov_msgs::FaultDetection& d) {
    if (!d.active || d.kind == "usbl_outlier") return;  // rejected fixes are routine, not alerts
    const bool link = d.kind == "link_silent";
    const std::string key = d.kind + "/" + d.target;
    // A link that comes back and goes silent again is a new fault: alerted again.
    if (link) alerted_.erase(key);
    if (!alerted_.insert(key).second) return;
    const bool hold = d.kind == "depth_stuck" || d.kind == "depth_jump" || d.kind == "dvl_lost" ||
                      (link && !autonomous(mode_));
    hrov_msgs::Alert a;
    a.header.stamp = d.header.stamp;
    a.type = hrov_msgs::Alert::TYPE_OTHER;
    a.stops_vehicle = hold;
    a.value = d.value;
    if (link)
      a.options = {autonomous(mode_) ? "continue" : "acknowledge", "surface"};
    else if (autonomous(mode_))
      a.options = {"switch_to_rov", "continue"};
    else
      a.options = {"acknowledge"};
    if (hold && !link) a.options.push_back("surface");
    a.text = "fault: " + d.kind + " " + d.target + " (" + d.response + "); proposed: " +
             (link   ? (hold ? "hold (vehicle stopped) until the link is back, or surface"
                             : "continue the task, or surface")
              : hold ? "hold (vehicle stopped), hand over to ROV or surface"
                     : "continue or hand over to ROV");
    alert_pub_.publish(a);
  }

  void reportError(const std::string& e) {
    NODELET_ERROR("hrov_control: %s", e.c_str());
    std_msgs::String m;
    m.data = e;
    error_pub_.publish(m);
  }

  void startTask(const Mission& m) {
    outer_->start(m, have_nav_ ? nav_.depth : 0.0);
    publishPath(m);
    if (!autonomous(mode_) || stopped_) outer_->pause();
    NODELET_INFO(
        "hrov_control: task '%s' started (%zu sections)%s", m.name.c_str(), m.sections.size(),
        outer_->state() == OuterLoop::State::kPaused ? ", paused until an autonomous mode" : "");
  }

  void onWaypoint(const hrov_msgs::Waypoint::ConstPtr& w) {
    // Rejected whole before any task starts; the running task (if any) goes on.
    if (const std::string e =
            checkWaypoint(w->north, w->east, w->depth, w->speed, w->radius, limits_);
        !e.empty()) {
      reportError("waypoint '" + w->name + "' rejected: " + e);
      return;
    }
    Mission m;
    m.name = w->name.empty() ? "waypoint" : w->name;
    Section s;
    s.kind = Section::Kind::kWaypoint;
    s.start = s.end = {w->north, w->east};
    s.speed = w->speed;
    s.depth = w->depth;
    s.radius = w->radius;
    m.sections.push_back(s);
    scheduleTask(m);
  }

  void onMission(const hrov_msgs::Mission::ConstPtr& msg) {
    try {
      scheduleTask(parseMission(msg->text, msg->name.empty() ? "mission" : msg->name, limits_));
    } catch (const MissionError& e) {
      reportError(std::string("mission '") + msg->name + "': " + e.what());
    }
  }

  void onTaskCommand(const std_msgs::String::ConstPtr& c) {
    if (c->data == "abort")
      tick_.afterThisTick(tasks_, [this] { outer_->abort(); });
    else
      reportError("unknown task command '" + c->data + "' (abort)");
  }

  // A task (checked whole on arrival, refused at once) starts, and an abort acts, at the first
  // navigation tick after the tick it arrived in (hrov_common/tick_schedule.h), as a mode does.
  // Applied on arrival, a mission from the acoustic link (hrov_comms vehicle gateway, published
  // at tick t) started at t or t + 0.05 s depending on whether the gateway or this nodelet ran
  // first (under_ice: "task 'acoustic_wp_1' started" at 586.70 or 586.75 s, measured 2026-12-25
  // when the lockstep chain moved onto one callback thread). Same tick as before whenever the
  // input came after this tick's update, which was the usual case. On the real vehicle (wall
  // time, no tick seen) it is applied on arrival, as before.
  void scheduleTask(const Mission& m) {
    tick_.afterThisTick(tasks_, [this, m] { startTask(m); });
  }

  // A mode is applied at the first navigation tick after its stamp (hrov_common/
  // tick_schedule.h), as in the references selection: the mode machine answers an input of
  // tick t with a mode stamped t, which arrived before or after this tick's update depending on
  // the threads, and the task paused at t in one run and t + 0.05 s in another (measured).
  void onMode(const hrov_msgs::OperationalMode::ConstPtr& m) {
    const uint8_t mode = m->mode;
    const bool stopped = m->stopped;
    modes_.push(m->header.stamp.toSec(), [this, mode, stopped] {
      mode_ = mode;
      stopped_ = stopped;
      // The task pauses while the operator drives or the vehicle is held, and resumes when
      // autonomy returns (thesis section 3.2).
      if (autonomous(mode_) && !stopped_)
        outer_->resume();
      else
        outer_->pause();
    });
  }

  void onNav(const hrov_msgs::NavState::ConstPtr& n) {
    for (const auto& apply : modes_.due(n->header.stamp.toSec())) apply();
    for (const auto& apply : tasks_.due(n->header.stamp.toSec())) apply();
    const double dt = have_nav_ ? (n->header.stamp - nav_.header.stamp).toSec() : 0.0;
    nav_ = *n;
    have_nav_ = true;
    Kinematics k;
    k.pos = {n->north, n->east};
    k.depth = n->depth;
    k.yaw = n->yaw;
    k.u = n->u;
    k.v = n->v;
    const OuterLoop::State before = outer_->state();
    OuterOutput o;
    if (dt > 0) o = outer_->update(k, dt);
    hrov_msgs::References r;
    r.header.stamp = n->header.stamp;
    r.header.frame_id = frames_.map_ned;
    r.source = hrov_msgs::References::SOURCE_MISSION;
    if (o.valid) {
      r.surge = o.surge;
      r.surge_valid = true;
      r.sway = 0.0;
      r.sway_valid = true;
      r.yaw = o.yaw;
      r.yaw_valid = true;
      r.depth = o.depth;
      r.depth_valid = o.depth_valid;
    }
    mission_pub_.publish(r);
    hrov_msgs::TaskStatus ts;
    ts.header.stamp = n->header.stamp;
    ts.header.frame_id = frames_.map_ned;
    const OuterLoop::State st = outer_->state();
    ts.type = outer_->mission().sections.empty() ? hrov_msgs::TaskStatus::TYPE_NONE
              : outer_->mission().sections.size() == 1 &&
                      outer_->mission().sections[0].kind == Section::Kind::kWaypoint
                  ? hrov_msgs::TaskStatus::TYPE_WAYPOINT
                  : hrov_msgs::TaskStatus::TYPE_PATH;
    ts.state = static_cast<uint8_t>(st);
    ts.name = outer_->mission().name;
    ts.section =
        static_cast<uint32_t>(std::min(outer_->section(), outer_->mission().sections.size()));
    ts.sections = static_cast<uint32_t>(outer_->mission().sections.size());
    if (o.valid || before != st) {
      last_out_ = o;
    }
    ts.target_north = last_out_.target.x();
    ts.target_east = last_out_.target.y();
    ts.target_depth = last_out_.depth;
    ts.distance_to_target = last_out_.distance;
    ts.cross_track_error = last_out_.cross_track;
    ts.along_track_error = last_out_.along_track;
    // On every change of task, state or section, else at 2 Hz of simulation time.
    const bool changed = ts.state != last_status_.state || ts.name != last_status_.name ||
                         ts.section != last_status_.section;
    if (changed || (n->header.stamp - last_status_.header.stamp).toSec() >= 0.5) {
      status_pub_.publish(ts);
      last_status_ = ts;
    }
  }

  void onSelected(const hrov_msgs::References::ConstPtr& s) {
    if (!have_nav_) return;
    const double now = s->header.stamp.toSec();
    const double src = s->source_stamp.toSec();
    InnerRefs refs;
    refs.surge = {s->surge, s->surge_valid != 0, src};
    refs.sway = {s->sway, s->sway_valid != 0, src};
    refs.heave = {s->heave, s->heave_valid != 0, src};
    refs.depth = {s->depth, s->depth_valid != 0, src};
    refs.yaw = {s->yaw, s->yaw_valid != 0, src};
    refs.yaw_rate = {s->yaw_rate, s->yaw_rate_valid != 0, src};
    Measured m;
    m.depth = nav_.depth;
    m.yaw = nav_.yaw;
    m.u = nav_.u;
    m.v = nav_.v;
    m.w = nav_.w;
    m.r = nav_.r;
    if (s->source != last_source_) inner_->resetSpeedIntegrators();
    last_source_ = s->source;
    const double dt = last_inner_ > 0 ? now - last_inner_ : 0.0;
    last_inner_ = now;
    Eigen::Matrix<double, 6, 1> tau = Eigen::Matrix<double, 6, 1>::Zero();
    if (dt > 0 && dt < 1.0) tau = inner_->update(refs, m, now, dt);
    const Allocation a = alloc_->allocate(tau);
    monitor_->command(a.rpm);
    hrov_msgs::Wrench6 w;
    w.header.stamp = s->header.stamp;
    w.header.frame_id = frames_.base_frd;
    for (int i = 0; i < 6; ++i) w.tau[i] = tau[i];
    wrench_pub_.publish(w);
    hrov_msgs::ThrusterRpm c;
    c.header.stamp = s->header.stamp;
    c.header.frame_id =
        frames_.base_frd;  // the thrusters' body frame (thruster layout, hrov_common)
    c.rpm = a.rpm;
    cmd_pub_.publish(c);
  }

  void publishPath(const Mission& m) {
    nav_msgs::Path p;
    p.header.frame_id = frames_.map;
    p.header.stamp = tick_.now();  // the tick the task starts at
    for (const Section& s : m.sections) {
      const double l = s.length();
      const int n = s.kind == Section::Kind::kArc ? std::max(2, static_cast<int>(l / 0.5)) : 2;
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector2d q = s.point(n > 1 ? l * i / (n - 1) : 0.0);
        const double depth = std::isnan(s.depth) ? nav_.depth : s.depth;
        const Eigen::Vector3d e = hrov::nedToEnu({q.x(), q.y(), depth});
        geometry_msgs::PoseStamped ps;
        ps.header = p.header;
        ps.pose.position.x = e.x();
        ps.pose.position.y = e.y();
        ps.pose.position.z = e.z();
        ps.pose.orientation.w = 1.0;
        p.poses.push_back(ps);
      }
    }
    path_pub_.publish(p);
  }

  std::unique_ptr<InnerLoops> inner_;
  std::unique_ptr<OuterLoop> outer_;
  std::unique_ptr<ThrustAllocator> alloc_;
  std::unique_ptr<ThrusterMonitor> monitor_;
  hrov::ThrusterLayout layout_;
  hrov::FrameIds frames_;
  std::set<std::string> alerted_;
  MissionLimits limits_;
  hrov_msgs::NavState nav_;
  bool have_nav_ = false;
  OuterOutput last_out_;
  hrov_msgs::TaskStatus last_status_;
  hrov::TickSchedule<std::function<void()>> modes_;  // /hrov/mode, applied by onNav
  hrov::TickSchedule<std::function<void()>> tasks_;  // waypoints, missions, aborts (after modes_)
  hrov::TickClock tick_;                             // the tick this queue is at
  uint8_t mode_ = 0;
  bool stopped_ = false;
  double last_inner_ = -1.0;
  uint8_t last_source_ = 0;
  ros::Publisher mission_pub_, status_pub_, wrench_pub_, cmd_pub_, path_pub_, error_pub_,
      detect_pub_, alert_pub_;
  ros::Subscriber nav_sub_, sel_sub_, mode_sub_, wp_sub_, mis_sub_, cmd_sub_, esc_sub_, detect_sub_;
};

}  // namespace hrov_control

PLUGINLIB_EXPORT_CLASS(hrov_control::ControlNodelet, nodelet::Nodelet)
