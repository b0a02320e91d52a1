// ROS layer of the tether cable (thesis chapter 5, section 5.5, section 7.1.2). The policy (cable
// stepping, connection by mode, the tension emergency and its answers, fail safe) is the ROS-free
// TetherSupervisor (tether_supervisor.h); this file converts messages and publishes.
//
// On each sim/ground_truth (one per control tick) the supervisor steps the cable to this tick;
// then, from the same thread and in this order, the nodelet publishes the cable wrench
// sim/external_wrench ((5.23)-(5.25), {B} FRD, stamped with the tick; the simulator applies it
// during the next tick), the tension (WrenchStamped, norm, TetherState), every shape_period_s the
// cable shape, and finally the lockstep acknowledgement of the tick (~lockstep_participant,
// "tether" by default).
//
// Inputs: hrov/mode (connection follows the mode; a mode stamped s takes effect at the first tick
// t > s), hrov/alerts (the mode machine's echo of our alert), sim/ship (ship end), the service
// hrov/tether/set_connected (std_srvs/SetBool, bench use) and, with node.emergency_source
// "estimated" (or ~emergency_source), the sensorless estimate ~estimate_topic (issue 15). On
// firing, an hrov_msgs/Alert (TYPE_TETHER_FORCE, stops_vehicle, value = Fx, options left to the
// FSM) goes to hrov/fsm/alert_request; the answer is read back from hrov/mode.
#include <geometry_msgs/PointStamped.h>
#include <hrov_msgs/Wrench6.h>
#include <hrov_msgs/WrenchEstimate.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_srvs/SetBool.h>
#include <pluginlib/class_list_macros.hpp>

#include <future>
#include <memory>
#include <mutex>

#include "hrov_common/ros/lockstep.h"
#include "hrov_tether/ros/msg_conversion.h"
#include "hrov_tether/ros/nodelet_options.h"
#include "hrov_tether/tether_supervisor.h"

namespace hrov_tether {

class TetherNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      params_ =
          std::make_unique<hrov::ParamLoader>(getPrivateNodeHandle(), "hrov_tether/TetherNodelet");
      opt_ = readTetherOptions(*params_);
      params_->finish();
    } catch (const std::exception& e) {
      fail(e.what());
    }
    TetherConfig cfg = opt_.config;
    // The vehicle's initial pose, as given to the simulator (its private parameters), so the
    // static equilibrium is solved before the first tick.
    const std::string& sim_ns = opt_.sim_namespace;
    double n = 0.0, e = 0.0, d = 0.0, yaw_deg = 0.0;
    ros::param::param(sim_ns + "/initial/north_m", n, 0.0);
    ros::param::param(sim_ns + "/initial/east_m", e, 0.0);
    ros::param::param(sim_ns + "/initial/depth_m", d, 0.0);
    ros::param::param(sim_ns + "/initial/yaw_deg", yaw_deg, 0.0);
    const VehicleState init = initialVehicleState(n, e, d, yaw_deg);
    if (cfg.node.inflow_source == "sim") {
      std::vector<double> cur;
      if (!ros::param::get(sim_ns + "/current/mean_ned_m_s", cur) || cur.size() != 3)
        fail("node.inflow_source is 'sim' but " + sim_ns +
             "/current/mean_ned_m_s is not a list of 3 numbers");
      cfg.cable.inflow_m_s = Eigen::Vector3d(cur[0], cur[1], cur[2]);
    }
    try {
      sup_ = std::make_unique<TetherSupervisor>(cfg, opt_.ship_ned, init);
      sup_->checkStart();  // a bad geometry fails the load at once; only the solve is deferred
    } catch (const std::exception& e) {
      fail(e.what());
    }
    ros::NodeHandle& nh = getNodeHandle();
    wrench_pub_ = nh.advertise<hrov_msgs::Wrench6>("sim/external_wrench", 10);
    tension_pub_ = nh.advertise<geometry_msgs::WrenchStamped>("hrov/tether/wrench", 10);
    norm_pub_ = nh.advertise<std_msgs::Float64>("hrov/tether/tension", 10);
    state_pub_ = nh.advertise<hrov_msgs::TetherState>("hrov/tether/state", 10);
    connected_pub_ = nh.advertise<std_msgs::Bool>("hrov/tether/connected", 1, true);
    marker_pub_ = nh.advertise<visualization_msgs::Marker>("hrov/tether/marker", 2);
    shape_pub_ = nh.advertise<nav_msgs::Path>("hrov/tether/shape", 2);
    alert_pub_ = nh.advertise<hrov_msgs::Alert>("hrov/fsm/alert_request", 10);
    // The static solve (0.5 s here, several seconds on a loaded machine) runs on a thread of its
    // own, so that the manager goes on loading the other nodelets meanwhile (it loads them one
    // after the other) and the solve overlaps their loading: 0.4 s less start-up in under_ice
    // (measured 2026-12-25, before the settle was dropped from run_scenario). The subscriptions are
    // in place when onInit returns, as the simulator's start-up barrier (startup_nodelets)
    // expects, and every callback first waits for the solve (started()), so the first tick is
    // stepped from the solved shape however long the solve takes, in every run.
    const bool estimated = sup_->estimated();  // read before the solve thread uses sup_
    solve_ = std::async(std::launch::async, [this] { return sup_->initialize(); });
    subscribe(estimated);
  }

  ~TetherNodelet() override {
    if (solve_.valid()) solve_.wait();  // the solve uses sup_: it ends before the members go
  }

  [[noreturn]] void fail(const std::string& what) {
    NODELET_FATAL("hrov_tether: %s", what.c_str());
    throw std::runtime_error("hrov_tether: " + what);
  }

  void subscribe(bool estimated) {
    ros::NodeHandle& nh = getNodeHandle();
    const auto hints = ros::TransportHints().tcpNoDelay();
    mode_sub_ = nh.subscribe("hrov/mode", 10, &TetherNodelet::onMode, this, hints);
    alerts_sub_ = nh.subscribe("hrov/alerts", 10, &TetherNodelet::onAlertEcho, this, hints);
    ship_sub_ = nh.subscribe("sim/ship", 1, &TetherNodelet::onShip, this);
    if (estimated) {
      estimate_sub_ =
          nh.subscribe(opt_.estimate_topic, 10, &TetherNodelet::onEstimate, this, hints);
      NODELET_INFO("hrov_tether: emergency on the estimated force (%s), not on the cable force",
                   nh.resolveName(opt_.estimate_topic).c_str());
    }
    srv_ = nh.advertiseService("hrov/tether/set_connected", &TetherNodelet::onSetConnected, this);
    lockstep_.init(nh, *params_, "tether", "sim/step_ack");  // ~lockstep_participant
    truth_sub_ = nh.subscribe("sim/ground_truth", 10, &TetherNodelet::onTruth, this, hints);
  }

  // Waits for the start-up solve (once; the callbacks run on one thread). False when it failed:
  // the cable then has no shape to step, the error is logged once and the run is shut down (no
  // tick is acknowledged: the vehicle side never runs on a cable that was not solved).
  bool started() {
    if (solve_.valid()) {
      try {
        const InitResult r = solve_.get();
        NODELET_INFO("hrov_tether: %s", r.summary.c_str());
        if (!r.report.notes.empty())
          NODELET_WARN("hrov_tether: start-up: %s", r.report.notes.c_str());
        std::lock_guard<std::mutex> lk(mu_);
        publishConnected(sup_->connected());
        solved_ = true;
      } catch (const std::exception& e) {
        NODELET_FATAL("hrov_tether: initial static equilibrium failed: %s (shutting down)",
                      e.what());
        ros::requestShutdown();
      }
    }
    return solved_;
  }

  // ------------------------------------------------------------------ inputs (queued) ---------

  void onMode(const hrov_msgs::OperationalMode::ConstPtr& m) {
    if (!started()) return;
    std::lock_guard<std::mutex> lk(mu_);
    sup_->onMode(toModeInput(*m));
  }

  void onAlertEcho(const hrov_msgs::Alert::ConstPtr& a) {
    if (!started()) return;
    std::lock_guard<std::mutex> lk(mu_);
    if (a->type == hrov_msgs::Alert::TYPE_TETHER_FORCE)
      sup_->onAlertEcho(a->header.stamp.toSec(), a->id);
  }

  void onEstimate(const hrov_msgs::WrenchEstimate::ConstPtr& e) {
    if (!started()) return;
    std::lock_guard<std::mutex> lk(mu_);
    if (!sup_->onEstimate(e->header.stamp.toSec(), e->wrench.force.x))
      NODELET_ERROR_THROTTLE(5.0, "hrov_tether: non-finite force estimate ignored");
  }

  void onShip(const geometry_msgs::PointStamped::ConstPtr& s) {
    if (!started()) return;
    std::lock_guard<std::mutex> lk(mu_);
    const Eigen::Vector3d old = sup_->ship();
    if (sup_->setShip(s->point.x, s->point.y))
      NODELET_WARN(
          "hrov_tether: sim/ship [%.2f %.2f] differs from the world file's support_ship [%.2f "
          "%.2f]: "
          "re-solving the cable at the next tick",
          s->point.x, s->point.y, old.x(), old.y());
  }

  bool onSetConnected(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    if (!started()) {
      res.success = false;
      res.message = "the cable's start-up static equilibrium failed (see the log)";
      return true;
    }
    std::lock_guard<std::mutex> lk(mu_);
    sup_->requestConnected(req.data);
    res.success = true;
    res.message = std::string("cable will be ") + (req.data ? "connected" : "disconnected") +
                  " at the next tick";
    return true;
  }

  // ------------------------------------------------------------------ the tick ----------------

  void onTruth(const hrov_msgs::NavState::ConstPtr& g) {
    if (!started()) return;
    std::lock_guard<std::mutex> lk(mu_);
    const double t = g->header.stamp.toSec();
    const TickResult r = sup_->tick(t, toVehicleSample(*g));
    if (r.ignored) {
      NODELET_ERROR_THROTTLE(
          5.0, "hrov_tether: non-finite ground truth at t = %.3f ignored (tick acknowledged)", t);
      // The simulator waits for the wrench of every tick (hrov_sim lockstep_wrench_participant):
      // the last one again, stamped with this tick.
      last_wrench_.header.stamp = g->header.stamp;
      wrench_pub_.publish(last_wrench_);
      lockstep_.ack(g->header.stamp);
      return;
    }
    for (const LogLine& l : r.log) {
      if (l.level == LogLine::kInfo)
        NODELET_INFO("hrov_tether: %s", l.text.c_str());
      else if (l.level == LogLine::kWarn)
        NODELET_WARN("hrov_tether: %s", l.text.c_str());
      else
        NODELET_ERROR("hrov_tether: %s", l.text.c_str());
    }
    for (const bool c : r.connected_published) publishConnected(c);
    publishOutputs(g->header.stamp, r);
    lockstep_.ack(g->header.stamp);
  }

  void publishOutputs(const ros::Time& stamp, const TickResult& r) {
    if (r.alert) alert_pub_.publish(toAlert(*r.alert, stamp));
    const TickMessages m = toTickMessages(r, stamp, opt_.frames);
    last_wrench_ = m.external_wrench;
    wrench_pub_.publish(m.external_wrench);  // eq. (5.25), applied by the simulator next tick
    tension_pub_.publish(m.wrench);
    norm_pub_.publish(m.tension);
    state_pub_.publish(m.state);
    if (!r.shape_due) return;
    shape_pub_.publish(toShapePath(r, stamp, opt_.frames));     // NED, for plots
    marker_pub_.publish(toShapeMarker(r, stamp, opt_.frames));  // ENU, for RViz
  }

  void publishConnected(bool c) {
    std_msgs::Bool b;
    b.data = c;
    connected_pub_.publish(b);
  }

  std::unique_ptr<hrov::ParamLoader> params_;
  TetherNodeOptions opt_;
  std::unique_ptr<TetherSupervisor> sup_;
  hrov::LockstepParticipant lockstep_;
  hrov_msgs::Wrench6 last_wrench_;  // zero until the first tick
  std::mutex mu_;
  std::future<InitResult> solve_;  // the start-up static solve (valid until started() took it)
  bool solved_ = false;            // it succeeded
  ros::Publisher wrench_pub_, tension_pub_, norm_pub_, state_pub_, connected_pub_, marker_pub_,
      shape_pub_, alert_pub_;
  ros::Subscriber truth_sub_, mode_sub_, alerts_sub_, ship_sub_, estimate_sub_;
  ros::ServiceServer srv_;
};

}  // namespace hrov_tether

PLUGINLIB_EXPORT_CLASS(hrov_tether::TetherNodelet, nodelet::Nodelet)
