// ROS layer of the references selection (thesis Fig. 7.1). It ticks on the mission
// references, which hrov_control publishes once per navigation state (invalid when no task
// runs), so exactly one selected set goes to the inner loops per control tick.
// It also watches the mode machine (mode_watch.h): without hrov_fsm's heartbeat for
// mode_heartbeat_timeout_s (wall clock) it holds the vehicle (STOP) and raises an alert and a
// logbook entry, which the links carry topside; mode requests are then refused, not left
// unanswered.
#include <hrov_msgs/Alert.h>
#include <hrov_msgs/LogEntry.h>
#include <hrov_msgs/ModeConfirmation.h>
#include <hrov_msgs/ModeRequest.h>
#include <hrov_msgs/NavState.h>
#include <hrov_msgs/OperationalMode.h>
#include <hrov_msgs/References.h>
#include <hrov_msgs/SelectionStatus.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Header.h>
#include <pluginlib/class_list_macros.hpp>

#include <cstdio>
#include <functional>
#include <memory>

#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_common/tick_clock.h"
#include "hrov_common/tick_schedule.h"
#include "hrov_fsm/mode_watch.h"
#include "hrov_fsm/reference_selection.h"
#include "hrov_fsm/ros/options.h"
#include "hrov_fsm/ros_conversions.h"

namespace hrov_fsm {

class RefSelNodelet : public nodelet::Nodelet {
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    RefSelOptions opt;
    try {
      hrov::ParamLoader params(getPrivateNodeHandle(), "hrov_fsm/RefSelNodelet");
      opt = readRefSelOptions(params);
      params.finish();
      watch_ = std::make_unique<ModeWatch>(opt.mode_heartbeat_timeout_s);
    } catch (const std::exception& e) {
      NODELET_FATAL("hrov_fsm/refsel: %s", e.what());
      throw std::runtime_error(std::string("hrov_fsm/RefSelNodelet: ") + e.what());
    }
    const RefLimits& lim = opt.limits;
    frames_ = opt.frames;
    sel_ = ReferenceSelector(lim);
    sel_pub_ = nh.advertise<hrov_msgs::References>("hrov/refs/selected", 10);
    status_pub_ = nh.advertise<hrov_msgs::SelectionStatus>("hrov/refs/status", 10, true);
    const auto hints = ros::TransportHints().tcpNoDelay();
    tick_.start(nh);  // before the other subscriptions: each callback sees the tick it is queued in
    mode_sub_ = nh.subscribe("hrov/mode", 10, &RefSelNodelet::onMode, this, hints);
    nav_sub_ = nh.subscribe("hrov/nav/state", 10, &RefSelNodelet::onNav, this, hints);
    joy_sub_ = nh.subscribe("hrov/refs/joystick", 10, &RefSelNodelet::onJoystick, this, hints);
    avoid_sub_ = nh.subscribe("hrov/refs/avoidance", 10, &RefSelNodelet::onAvoidance, this, hints);
    mission_sub_ = nh.subscribe("hrov/refs/mission", 10, &RefSelNodelet::onMission, this, hints);
    alert_pub_ = nh.advertise<hrov_msgs::Alert>("hrov/alerts", 10, true);
    alert_req_pub_ = nh.advertise<hrov_msgs::Alert>("hrov/fsm/alert_request", 10);
    log_pub_ = nh.advertise<hrov_msgs::LogEntry>("hrov/logbook", 10, true);
    beat_sub_ = nh.subscribe("hrov/fsm/heartbeat", 10, &RefSelNodelet::onHeartbeat, this, hints);
    conf_pub_ = nh.advertise<hrov_msgs::ModeConfirmation>("hrov/mode_confirmation", 10, true);
    req_sub_ = nh.subscribe("hrov/mode_request", 10, &RefSelNodelet::onModeRequest, this, hints);
    surface_sub_ = nh.subscribe("hrov/fsm/surfacing", 10, &RefSelNodelet::onSurfacing, this, hints);
    surface_rate_ = opt.limits.surface_rate;
    watch_timer_ = nh.createWallTimer(ros::WallDuration(0.1), &RefSelNodelet::onWatch, this);
  }

  static double wallNow() { return ros::WallTime::now().toSec(); }

  void onHeartbeat(const std_msgs::Header::ConstPtr&) { watch_->beat(wallNow()); }

  void onWatch(const ros::WallTimerEvent&) {
    const double t = wallNow();
    const double age = watch_->age(t);
    switch (watch_->check(t)) {
      case ModeWatch::Change::kLost: {
        lost_at_ = t;
        sel_.setMode(mode_, true);  // STOP from the next tick on
        char text[200];
        std::snprintf(text, sizeof text,
                      "mode machine lost: no heartbeat from hrov_fsm for %.2f s (timeout %.2f s); "
                      "vehicle held "
                      "(STOP), mode requests refused",
                      age, watch_->timeout());
        NODELET_ERROR("refsel: %s", text);
        hrov_msgs::Alert a;
        a.header.stamp = ros::Time::now();
        a.type = hrov_msgs::Alert::TYPE_OTHER;
        a.text = text;
        a.stops_vehicle = true;
        a.value = age;
        alert_pub_.publish(a);
        log(hrov_msgs::LogEntry::ALARM, text);
        break;
      }
      case ModeWatch::Change::kRecovered:
        log(hrov_msgs::LogEntry::SYSTEM,
            "mode machine back (hrov_fsm heartbeat); waiting for its mode");
        NODELET_WARN("refsel: mode machine heartbeat back");
        // Held until the (new) mode machine has published a mode after the loss.
        if (mode_received_ > lost_at_) sel_.setMode(mode_, stopped_, mask_);
        break;
      case ModeWatch::Change::kNone:
        break;
    }
  }

  // Answered here only while the mode machine is lost (else hrov_fsm answers).
  void onModeRequest(const hrov_msgs::ModeRequest::ConstPtr& r) {
    if (!watch_->lost()) return;
    hrov_msgs::ModeConfirmation c;
    c.header.stamp = ros::Time::now();
    c.request_id = r->request_id;
    c.accepted = false;
    c.mode = static_cast<uint8_t>(mode_);
    c.reason =
        "mode machine lost (no hrov_fsm heartbeat): the vehicle is held, no mode change possible";
    conf_pub_.publish(c);
    log(hrov_msgs::LogEntry::OPERATOR,
        "mode request " + std::to_string(r->request_id) + " refused: " + c.reason);
  }

  void log(uint8_t category, const std::string& text) {
    hrov_msgs::LogEntry e;
    e.header.stamp = tick_.now();
    e.category = category;
    e.text = text;
    log_pub_.publish(e);
  }

  // A mode (and a surfacing change) is applied at the first tick after its stamp
  // (hrov_common/tick_schedule.h), not on arrival: the mode machine answers an input of tick t
  // with a mode stamped t while this tick may be selected before or after it arrives, and the
  // stop of an emergency (thesis section 3.2) took effect at t in one run and t + 0.05 s in
  // another. The mode machine acknowledges tick t only after publishing (FsmNodelet), so the
  // mode is here before tick t + 0.05 s in every run.
  void onMode(const hrov_msgs::OperationalMode::ConstPtr& m) {
    const auto mode = modeFromValue(m->mode);
    if (!mode) {
      NODELET_ERROR("refsel: unknown mode %d: holding the vehicle", m->mode);
      modes_.push(m->header.stamp.toSec(), [this] { sel_.setMode(Mode::kAuvT, true); });
      return;
    }
    const std::string bad_mask = checkMask(*mode, m->dof_mask);
    if (!bad_mask.empty()) {  // fail safe: hold rather than guess whose DOF they are
      NODELET_ERROR("refsel: %s: holding the vehicle", bad_mask.c_str());
      modes_.push(m->header.stamp.toSec(), [this] { sel_.setMode(Mode::kAuvT, true); });
      return;
    }
    const Mode md = *mode;
    const uint8_t mask = m->dof_mask;
    const bool stopped = m->stopped;
    modes_.push(m->header.stamp.toSec(), [this, md, mask, stopped] {
      mode_ = md;
      mask_ = mask;
      stopped_ = stopped;
      mode_received_ = wallNow();  // applied: a hold after a loss of hrov_fsm may end (onWatch)
      sel_.setMode(mode_, stopped_ || watch_->lost(), mask_);
    });
  }

  void onNav(const hrov_msgs::NavState::ConstPtr& n) { nav_ = *n; }

  // The mode machine's "surface" answer (mode_machine.h): the depth ramp starts at the first
  // tick after it, as a mode does (onMode). The message has no header: it is stamped with the
  // tick this queue is at, which is the mode machine's (it publishes before acknowledging).
  void onSurfacing(const std_msgs::Bool::ConstPtr& b) {
    const bool on = b->data;
    modes_.push(tick_.nowSec(), [this, on] {
      if (on == sel_.surfacing()) return;
      sel_.setSurfacing(on);
      surface_logged_ = false;
      if (!on) log(hrov_msgs::LogEntry::MODE, "surfacing ended: depth reference released");
    });
  }

  void onJoystick(const hrov_msgs::References::ConstPtr& r) { onSource(*r, Source::kJoystick); }
  void onAvoidance(const hrov_msgs::References::ConstPtr& r) { onSource(*r, Source::kAvoidance); }
  void onSource(const hrov_msgs::References& r, Source s) {
    // Checked against the time of arrival: a set stamped far in the future (a wall-clock
    // stamp under simulated time) is counted and reported, not dropped silently.
    const double arrived = tick_.nowSec();
    auto submit = [this, arrived, s, set = fromMsg(r)] {
      std::string why;
      if (!sel_.submitAt(arrived, s, set, &why)) reject(why);
    };
    // Under simulated time a set takes part from the first selection after the tick it arrived
    // in, like a mode. Submitted on arrival, a joystick set from the acoustic link (vehicle
    // gateway, published at tick t) was selected at t or t + 0.05 s depending on the threads
    // (under_ice at 435.00 s, measured 2026-12-25); the operator's joystick over the wired link
    // and the avoidance arrive after the selection of their tick, so nothing changes for them.
    // On the real vehicle (wall time) a set is submitted on arrival: no added latency.
    tick_.afterThisTick(sources_, std::move(submit));
  }

  void reject(const std::string& why) {
    NODELET_WARN_THROTTLE(2.0, "refsel: rejected %s", why.c_str());
    publishStatus(last_tick_);
  }

  void onMission(const hrov_msgs::References::ConstPtr& r) {
    const RefSet m = fromMsg(*r);
    if (m.any()) {
      std::string why;
      if (!sel_.submit(Source::kMission, m, &why)) reject(why);
    }
    const double now = r->header.stamp.toSec();
    last_tick_ = r->header.stamp;
    for (const auto& apply : modes_.due(now)) apply();
    for (const auto& apply : sources_.due(now)) apply();
    NavSample nav;
    nav.north = nav_.north;
    nav.east = nav_.east;
    nav.depth = nav_.depth;
    nav.yaw = nav_.yaw;
    const Selected s = sel_.select(now, nav);
    if (sel_.surfacing()) logSurfacing(nav.depth);
    hrov_msgs::References out;
    out.header.stamp = r->header.stamp;
    out.header.frame_id = frames_.map_ned;
    out.source = static_cast<uint8_t>(s.source);
    toMsg(s.refs, out);
    // The alert request before the set: the mode machine waits for the thruster command of the
    // tick (its lockstep acknowledgement, FsmNodelet), which follows the set.
    if (s.avoidance_conflict & ~last_.avoidance_conflict) alertConflict(s);
    sel_pub_.publish(out);
    const bool changed = s.source != last_.source || s.dof_source != last_.dof_source ||
                         s.mask != last_.mask || s.avoidance_conflict != last_.avoidance_conflict;
    last_ = s;
    if (changed) publishStatus(r->header.stamp);
  }

  void logSurfacing(double depth) {
    char text[160];
    if (!surface_logged_) {
      surface_logged_ = true;
      surface_done_ = false;
      std::snprintf(text, sizeof text,
                    "surfacing from %.2f m at %.2f m/s (depth reference ramp to 0)", depth,
                    surface_rate_);
      NODELET_WARN("refsel: %s", text);
      log(hrov_msgs::LogEntry::MODE, text);
    } else if (!surface_done_ && sel_.surfaceDepthRef() <= 0.0 && depth < kSurfacedM) {
      surface_done_ = true;
      std::snprintf(text, sizeof text, "at the surface (depth %.2f m)", depth);
      NODELET_WARN("refsel: %s", text);
      log(hrov_msgs::LogEntry::MODE, text);
    }
  }

  // Co-control: active avoidance also commands a DOF the operator holds. The DOF stays the
  // operator's (reference_selection.h); the operator is told, once per conflict.
  void alertConflict(const Selected& s) {
    const std::string text = "avoidance active and commanding " + maskName(s.avoidance_conflict) +
                             ", held by the operator (co-control " + maskName(s.mask) +
                             "): the operator keeps it; steer clear or give it back";
    NODELET_WARN("refsel: %s", text.c_str());
    hrov_msgs::Alert a;
    a.header.stamp = last_tick_;
    a.type = hrov_msgs::Alert::TYPE_PROXIMITY;
    a.text = text;
    a.options = {"acknowledge"};
    a.stops_vehicle = false;
    a.value = s.avoidance_conflict;
    alert_req_pub_.publish(a);
  }

  // Stamped with the tick of the selection (the mission set's stamp), not ros::Time::now():
  // at rtf 0 this process's clock can trail the tick being computed by a second or more, and
  // the status then differed from run to run while the selection itself did not (measured).
  void publishStatus(const ros::Time& tick) {
    hrov_msgs::SelectionStatus st;
    st.header.stamp = tick;
    st.source = static_cast<uint8_t>(last_.source);
    st.source_name = sourceName(last_.source);
    for (int g = 0; g < kDofCount; ++g)
      st.dof_source[g] = static_cast<uint8_t>(last_.dof_source[g]);
    st.dof_mask = last_.mask;
    st.avoidance_conflict = last_.avoidance_conflict;
    st.rejected = sel_.rejected();
    st.last_rejection = sel_.lastRejection();
    status_pub_.publish(st);
  }

  hrov::FrameIds frames_;
  hrov::TickClock tick_;  // the tick this queue is at (hrov_common/tick_clock.h)
  ReferenceSelector sel_;
  hrov_msgs::NavState nav_;
  Selected last_ = [] {  // the last selection (status); none before the first
    Selected s;
    s.source = Source::kNone;
    return s;
  }();
  ros::Time last_tick_;  // stamp of the last mission set (the control tick)
  ros::Publisher sel_pub_, status_pub_;
  ros::Subscriber mode_sub_, nav_sub_, joy_sub_, avoid_sub_, mission_sub_, beat_sub_;
  ros::Publisher alert_pub_, alert_req_pub_, log_pub_, conf_pub_;
  ros::Subscriber req_sub_, surface_sub_;
  static constexpr double kSurfacedM = 0.5;  // "at the surface" below this depth, m
  double surface_rate_ = 0.25;
  bool surface_logged_ = false, surface_done_ = false;
  ros::WallTimer watch_timer_;
  std::unique_ptr<ModeWatch> watch_;
  // hrov_fsm's modes and surfacing changes, each applied at the first tick after its stamp.
  hrov::TickSchedule<std::function<void()>> modes_;
  hrov::TickSchedule<std::function<void()>> sources_;  // joystick / avoidance sets (onSource)
  Mode mode_ = Mode::kAuvT;  // the last mode from hrov_fsm (ReferenceSelector's initial one before)
  bool stopped_ = false;
  uint8_t mask_ = 0;
  double mode_received_ = -1, lost_at_ = 0;  // wall clock; mode_received_: when last applied
};

}  // namespace hrov_fsm

PLUGINLIB_EXPORT_CLASS(hrov_fsm::RefSelNodelet, nodelet::Nodelet)
