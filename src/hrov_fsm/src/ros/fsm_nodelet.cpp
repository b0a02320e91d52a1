// ROS layer of the operational-mode state machine: mode requests, alerts (stop and ask),
// operator answers and the logbook.
#include <hrov_msgs/Alert.h>
#include <hrov_msgs/AlertResponse.h>
#include <hrov_msgs/LogEntry.h>
#include <hrov_msgs/ModeConfirmation.h>
#include <hrov_msgs/ModeRequest.h>
#include <hrov_msgs/OperationalMode.h>
#include <hrov_msgs/SetMode.h>
#include <hrov_msgs/TaskStatus.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Header.h>
#include <std_msgs/String.h>
#include <pluginlib/class_list_macros.hpp>

#include <map>
#include <memory>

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
      params.finish();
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
    tick_.start(nh);  // before the other subscriptions: each callback sees the tick it is queued in
    const auto hints = ros::TransportHints().tcpNoDelay();
    req_sub_ = nh.subscribe("hrov/mode_request", 10, &FsmNodelet::onRequest, this, hints);
    alert_sub_ = nh.subscribe("hrov/fsm/alert_request", 10, &FsmNodelet::onAlert, this, hints);
    resp_sub_ = nh.subscribe("hrov/alert_response", 10, &FsmNodelet::onResponse, this, hints);
    task_sub_ = nh.subscribe("hrov/control/task_status", 10, &FsmNodelet::onTask, this, hints);
    err_sub_ = nh.subscribe("hrov/control/errors", 10, &FsmNodelet::onControlError, this, hints);
    note_sub_ = nh.subscribe("hrov/logbook_note", 10, &FsmNodelet::onNote, this, hints);
    srv_ = nh.advertiseService("hrov/fsm/set_mode", &FsmNodelet::onSetMode, this);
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
        });
    logEntry(now(), "MODE", std::string("initial mode ") + modeName(m0));
    publishMode();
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
