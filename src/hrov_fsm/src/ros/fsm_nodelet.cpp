// ROS layer of the operational-mode state machine: mode requests, alerts (stop and ask),
// operator answers and the logbook.
#include <hrov_msgs/Alert.h>
#include <hrov_msgs/AlertResponse.h>
#include <hrov_msgs/LogEntry.h>
#include <hrov_msgs/ModeConfirmation.h>
#include <hrov_msgs/ModeRequest.h>
#include <hrov_msgs/OperationalMode.h>
#include <hrov_msgs/SetMode.h>
#include <hrov_msgs/StepAck.h>
#include <hrov_msgs/TaskStatus.h>
#include <hrov_msgs/ThrusterRpm.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Header.h>
#include <std_msgs/String.h>
#include <pluginlib/class_list_macros.hpp>

#include <map>
#include <memory>

#include "hrov_common/ros/lockstep.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_common/tick_clock.h"
#include "hrov_fsm/logbook.h"
#include "hrov_fsm/mode_machine.h"
#include "hrov_fsm/ros/options.h"
#include "hrov_fsm/ros_conversions.h"

namespace hrov_fsm {

class FsmNodelet : public nodelet::Nodelet {
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    FsmOptions opt;
    try {
      hrov::ParamLoader params(getPrivateNodeHandle(), "hrov_fsm/FsmNodelet");
      opt = readFsmOptions(params);
      lockstep_.init(nh, params, "");
      params.finish();
      checkLockstep(opt);
    } catch (const hrov::ParamError& e) {
      NODELET_FATAL("hrov_fsm: %s", e.what());
      throw std::runtime_error(std::string("hrov_fsm/FsmNodelet: ") + e.what());
    }
    const Mode m0 = opt.initial_mode;
    const std::string& logbook_path = opt.logbook_path;
    const double heartbeat_s = opt.heartbeat_period_s;
    if (!logbook_path.empty()) logfile_ = std::make_unique<LogbookFile>(logbook_path);
    mode_pub_ = nh.advertise<hrov_msgs::OperationalMode>("hrov/mode", 10, true);
    conf_pub_ = nh.advertise<hrov_msgs::ModeConfirmation>("hrov/mode_confirmation", 10, true);
    alert_pub_ = nh.advertise<hrov_msgs::Alert>("hrov/alerts", 10, true);
    log_pub_ = nh.advertise<hrov_msgs::LogEntry>("hrov/logbook", 100, true);
    surface_pub_ = nh.advertise<std_msgs::Bool>("hrov/fsm/surfacing", 1, true);
    fsm_ = std::make_unique<ModeMachine>(
        m0, opt.machine,
        [this](double t, const std::string& c, const std::string& x) { logEntry(t, c, x); });
    // Before the other subscriptions: each callback sees the tick it is queued in.
    tick_.start(nh, [this](const ros::Time&) { tryAck(); });
    const auto hints = ros::TransportHints().tcpNoDelay();
    req_sub_ = nh.subscribe("hrov/mode_request", 10, &FsmNodelet::onRequest, this, hints);
    alert_sub_ = nh.subscribe("hrov/fsm/alert_request", 10, &FsmNodelet::onAlert, this, hints);
    resp_sub_ = nh.subscribe("hrov/alert_response", 10, &FsmNodelet::onResponse, this, hints);
    task_sub_ = nh.subscribe("hrov/control/task_status", 10, &FsmNodelet::onTask, this, hints);
    err_sub_ = nh.subscribe("hrov/control/errors", 10, &FsmNodelet::onControlError, this, hints);
    note_sub_ = nh.subscribe("hrov/logbook_note", 10, &FsmNodelet::onNote, this, hints);
    srv_ = nh.advertiseService("hrov/fsm/set_mode", &FsmNodelet::onSetMode, this);
    if (lockstep_.active()) {
      for (const std::string& n : opt.lockstep_after) after_[n] = -1.0;
      step_ack_sub_ = nh.subscribe("/sim/step_ack", 1000, &FsmNodelet::onStepAck, this, hints);
      cmd_sub_ = nh.subscribe("hrov/thrusters/command", 10, &FsmNodelet::onCommand, this, hints);
    }
    // Heartbeat on the wall clock: the references selection holds the vehicle when it stops
    // (hrov_fsm/mode_watch.h). It runs in this nodelet's callback queue, so a hung mode
    // machine stops beating too.
    heartbeat_pub_ = nh.advertise<std_msgs::Header>("hrov/fsm/heartbeat", 1);
    heartbeat_timer_ =
        nh.createWallTimer(ros::WallDuration(heartbeat_s), [this](const ros::WallTimerEvent&) {
          std_msgs::Header h;
          h.stamp = ros::Time::now();
          h.frame_id = modeName(fsm_->mode());
          heartbeat_pub_.publish(h);
          // The tick's acknowledgement again, in case the first one went out before the
          // simulator's subscription was connected (a process of its own, use_nodelets:=false).
          if (acked_ >= 0) lockstep_.ack(acked_tick_);
          warnIfWaiting();
        });
    logEntry(now(), "MODE", std::string("initial mode ") + modeName(m0));
    publishMode();
  }

  void checkLockstep(const FsmOptions& opt) const {
    std::string err;
    if (!lockstep_.active() && !opt.lockstep_after.empty())
      err = "~lockstep_after is set but ~lockstep_participant is empty (not a participant)";
    for (const std::string& n : opt.lockstep_after)
      if (lockstep_.active() && n == lockstep_.name())
        err = "~lockstep_after names '" + n + "', this nodelet's own ~lockstep_participant " +
              "(it would wait for itself)";
    if (err.empty()) return;
    NODELET_FATAL("hrov_fsm: %s", err.c_str());
    throw std::runtime_error("hrov_fsm/FsmNodelet: " + err);
  }

  // Lockstep (hrov_common/ros/lockstep.h; ~lockstep_participant "fsm" in hrov_bringup's
  // sim.launch). The mode machine acknowledges tick t once it has handled every input of tick
  // t that can change the mode: the requests of the tether's and the avoidance's emergencies
  // (thesis section 3.2), the operator's mode requests and answers (through the wired or
  // acoustic link), the control's fault alerts and the selection's co-control alert. Each
  // producer publishes a request before its own acknowledgement of t (the avoidance after it
  // has seen the mode that answers it; the operator after the link has relayed its command;
  // the control and the selection before the thruster command of t), and in one nodelet
  // manager a message goes into this queue when it is published. So once this queue has
  // delivered tick t, the acknowledgements of t of every ~lockstep_after participant and the
  // thruster command of t, it has handled those requests, and the modes they produced are
  // published: the simulator, waiting for this acknowledgement, cannot start tick t + 0.05 s
  // before the references selection and the control have them (they apply a mode at the first
  // tick after its stamp, hrov_common/tick_schedule.h). None of those participants waits for
  // this acknowledgement, so the wait cannot deadlock.
  void onStepAck(const hrov_msgs::StepAck::ConstPtr& a) {
    const auto it = after_.find(a->participant);
    if (it == after_.end()) return;
    it->second = std::max(it->second, a->header.stamp.toSec());
    tryAck();
  }

  void onCommand(const hrov_msgs::ThrusterRpm::ConstPtr& c) {
    cmd_stamp_ = std::max(cmd_stamp_, c->header.stamp.toSec());
    tryAck();
  }

  // Names what tick t still waits for, when it has waited for 2 s of wall time (the simulator
  // then reports "fsm" as missing; this says why).
  void warnIfWaiting() {
    if (!lockstep_.active() || !tick_.seen()) return;
    const double t = tick_.nowSec();
    if (t <= acked_ + 1e-6) return;
    if (t != waiting_tick_) {
      waiting_tick_ = t;
      waiting_since_ = ros::WallTime::now();
      return;
    }
    if ((ros::WallTime::now() - waiting_since_).toSec() < 2.0) return;
    std::string missing = cmd_stamp_ < t - 1e-6 ? "the thruster command" : "";
    for (const auto& kv : after_)
      if (kv.second < t - 1e-6) missing += (missing.empty() ? "" : ", ") + kv.first;
    NODELET_WARN_THROTTLE(10.0, "hrov_fsm: tick t=%.2f not acknowledged yet: waiting for %s", t,
                          missing.c_str());
  }

  void tryAck() {
    if (!lockstep_.active() || !tick_.seen()) return;
    const double t = tick_.nowSec();
    constexpr double kEps = 1e-6;  // s; ticks are 0.05 s apart
    if (t <= acked_ + kEps || cmd_stamp_ < t - kEps) return;
    for (const auto& kv : after_)
      if (kv.second < t - kEps) return;
    acked_ = t;
    acked_tick_ = tick_.now();
    lockstep_.ack(acked_tick_);
  }

  // The tick this queue is at (hrov_common/tick_clock.h), not the process clock: the same in
  // every run for a message queued before the simulator advanced.
  double now() const { return tick_.nowSec(); }

  void logEntry(double t, const std::string& cat, const std::string& text) {
    static const std::map<std::string, uint8_t> cats{{"MODE", 1}, {"ALARM", 2},    {"TASK", 3},
                                                     {"NOTE", 4}, {"OPERATOR", 5}, {"SYSTEM", 6}};
    hrov_msgs::LogEntry e;
    e.header.stamp.fromSec(std::max(0.0, t));
    const auto it = cats.find(cat);
    e.category = it == cats.end() ? 6 : it->second;
    e.text = text;
    log_pub_.publish(e);
    if (logfile_) logfile_->write(t, cat, text);
    NODELET_INFO("logbook: %s", formatLogLine(t, cat, text).c_str());
  }

  void publishMode() {
    // Surfacing first (latched, on change): the references selection holds on `stopped` until
    // it has it, so the two topics may arrive in either order.
    if (!surface_published_ || fsm_->surfacing() != surfacing_) {
      surface_published_ = true;
      surfacing_ = fsm_->surfacing();
      std_msgs::Bool b;
      b.data = surfacing_;
      surface_pub_.publish(b);
    }
    hrov_msgs::OperationalMode m;
    m.header.stamp = tick_.now();
    m.mode = static_cast<uint8_t>(fsm_->mode());
    m.name = modeLabel(fsm_->mode(), fsm_->dofMask());
    m.dof_mask = fsm_->dofMask();
    m.stopped = fsm_->stopped();
    m.pending_alert = fsm_->pending().empty() ? 0 : fsm_->pending().front().id;
    mode_pub_.publish(m);
  }

  void confirm(uint32_t id, const Outcome& o) {
    hrov_msgs::ModeConfirmation c;
    c.header.stamp = tick_.now();
    c.request_id = id;
    c.accepted = o.accepted;
    c.mode = static_cast<uint8_t>(o.mode);
    c.reason = o.reason;
    conf_pub_.publish(c);
  }

  void onRequest(const hrov_msgs::ModeRequest::ConstPtr& r) {
    const auto m = modeFromValue(r->mode);
    Outcome o;
    if (!m) {
      o.mode = fsm_->mode();
      o.reason = "mode value " + std::to_string(r->mode) + " is not 1..4";
      logEntry(now(), "OPERATOR", "mode request refused: " + o.reason);
    } else {
      o = fsm_->request(*m, now(), "operator", r->dof_mask);
    }
    confirm(r->request_id, o);
    publishMode();
  }

  bool onSetMode(hrov_msgs::SetMode::Request& req, hrov_msgs::SetMode::Response& res) {
    const auto m = modeFromValue(req.mode);
    Outcome o;
    if (!m) {
      o.mode = fsm_->mode();
      o.reason = "mode value " + std::to_string(req.mode) + " is not 1..4";
    } else {
      o = fsm_->request(*m, now(), "service");
    }
    res.accepted = o.accepted;
    res.mode = static_cast<uint8_t>(o.mode);
    res.reason = o.reason;
    publishMode();
    return true;
  }

  void onAlert(const hrov_msgs::Alert::ConstPtr& a) {
    std::string why;
    const uint32_t id = fsm_->raise(fromMsg(*a), now(), &why);
    if (id) {
      for (const Alert& p : fsm_->pending())
        if (p.id == id) alert_pub_.publish(toMsg(p));
    }
    publishMode();  // publishes the stop at once
  }

  void onResponse(const hrov_msgs::AlertResponse::ConstPtr& r) {
    const Outcome o = fsm_->answer(r->alert_id, r->option, now());
    if (!o.accepted)
      logEntry(now(), "OPERATOR",
               "answer '" + r->option + "' to alert " + std::to_string(r->alert_id) +
                   " refused: " + o.reason);
    confirm(0, o);
    publishMode();
  }

  void onTask(const hrov_msgs::TaskStatus::ConstPtr& t) {
    static const char* names[] = {"idle", "running", "paused", "done", "aborted"};
    if (t->state == last_task_state_ && t->name == last_task_name_) return;
    const char* to = t->state < 5 ? names[t->state] : "?";
    std::string text;
    if (t->state == hrov_msgs::TaskStatus::STATE_RUNNING &&
        last_task_state_ == hrov_msgs::TaskStatus::STATE_PAUSED && t->name == last_task_name_)
      text = "task '" + t->name + "' resumed";
    else if (t->state == hrov_msgs::TaskStatus::STATE_RUNNING)
      text = "task '" + t->name + "' started";
    else
      text = "task '" + t->name + "' " + to;
    if (t->state == hrov_msgs::TaskStatus::STATE_DONE &&
        t->type == hrov_msgs::TaskStatus::TYPE_WAYPOINT) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), " (%.2f m from the waypoint)", t->distance_to_target);
      text += buf;
    }
    if (t->state != hrov_msgs::TaskStatus::STATE_IDLE)
      logEntry(t->header.stamp.toSec(), "TASK", text);
    last_task_state_ = t->state;
    last_task_name_ = t->name;
  }

  void onControlError(const std_msgs::String::ConstPtr& e) { logEntry(now(), "SYSTEM", e->data); }
  void onNote(const std_msgs::String::ConstPtr& n) { logEntry(now(), "NOTE", n->data); }

  hrov::TickClock tick_;
  hrov::LockstepParticipant lockstep_;      // "" (default): not a participant
  std::map<std::string, double> after_;     // ~lockstep_after: last tick each acknowledged
  double cmd_stamp_ = -1.0, acked_ = -1.0;  // s: last thruster command, last tick acknowledged
  ros::Time acked_tick_;
  double waiting_tick_ = -1.0;  // warnIfWaiting
  ros::WallTime waiting_since_;
  ros::Subscriber step_ack_sub_, cmd_sub_;
  std::unique_ptr<ModeMachine> fsm_;
  std::unique_ptr<LogbookFile> logfile_;
  uint8_t last_task_state_ = 0;
  std::string last_task_name_;
  ros::Publisher mode_pub_, conf_pub_, alert_pub_, log_pub_;
  ros::Subscriber req_sub_, alert_sub_, resp_sub_, task_sub_, err_sub_, note_sub_;
  ros::ServiceServer srv_;
  ros::Publisher heartbeat_pub_, surface_pub_;
  bool surface_published_ = false, surfacing_ = false;
  ros::WallTimer heartbeat_timer_;
};

}  // namespace hrov_fsm

PLUGINLIB_EXPORT_CLASS(hrov_fsm::FsmNodelet, nodelet::Nodelet)
