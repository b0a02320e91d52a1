// ROS layer of the simulator: owns /clock, steps the ROS-free hrov_sim::Simulator and
// publishes ground truth and the vehicle's sensors. Lockstep mode: after each control tick
// the simulator waits until the vehicle side has answered with a thruster command stamped
// with that tick, so a run repeats and goes as fast as the machine allows.
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <hrov_msgs/Ahrs.h>
#include <hrov_msgs/Depth.h>
#include <hrov_msgs/Dvl.h>
#include <hrov_msgs/FaultEvent.h>
#include <hrov_msgs/NavState.h>
#include <hrov_msgs/ScenarioEvent.h>
#include <hrov_msgs/StepAck.h>  // the participants' acknowledgements (hrov_common/ros/lockstep.h)
#include <hrov_msgs/ThrusterRpm.h>
#include <hrov_msgs/UsblFix.h>
#include <hrov_msgs/Wrench6.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/NodeletList.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Float64.h>
#include <pluginlib/class_list_macros.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "hrov_common/angles.h"
#include "hrov_common/frames.h"
#include "hrov_common/ros/frame_ids.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_sim/ros/options.h"
#include "hrov_sim/simulator.h"
#include "hrov_sim/tick_profile.h"

namespace hrov_sim {

class SimNodelet : public nodelet::Nodelet {
 public:
  ~SimNodelet() override {
    running_ = false;
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    const ros::NodeHandle& pnh = getPrivateNodeHandle();
    SimOptions opt;
    try {
      hrov::ParamLoader params(pnh, "hrov_sim/SimNodelet");
      opt = readSimOptions(params);
      params.finish();
    } catch (const hrov::ParamError& e) {
      fail(e.what());
    }
    SimConfig cfg = opt.sim;
    control_period_ = opt.control_period_s;
    rtf_ = opt.rtf;
    lockstep_ = opt.lockstep;
    lockstep_timeout_ = opt.lockstep_timeout_s;
    startup_timeout_ = opt.startup_timeout_s;
    tick_profile_path_ = opt.tick_profile_path;
    max_sim_time_ = opt.max_sim_time_s;
    give_up_misses_ = opt.give_up_misses;
    participants_ = opt.participants;
    for (const std::string& p : participants_) acks_[p] = -1.0;
    command_relay_ = opt.command_relay;
    wait_for_wrench_ = !opt.wrench_participant.empty() && acks_.count(opt.wrench_participant);
    wrench_participant_ = opt.wrench_participant;
    // Processes outside the manager (use_nodelets:=false, a rostest's test node) still get
    // the settle that follows the start-up barrier (~startup_settle_s, 1 s by default).
    startup_manager_ = opt.startup_manager;
    startup_nodelets_ = opt.startup_nodelets;
    startup_settle_ = opt.startup_settle_s;
    steps_per_tick_ = opt.steps_per_tick;
    frames_ = opt.frames;
    const std::string& world_file = opt.world_file;
    const std::string& faults_file = opt.faults_file;
    const int seed = static_cast<int>(cfg.seed);
    // Injected faults: the `faults:` list of this file (a scenario), checked whole.
    World world;
    try {
      if (!faults_file.empty())
        cfg.faults = loadFaultsFromFile(faults_file, Simulator::thrusterNames(cfg.thrusters));
      if (!world_file.empty()) world = World::loadFile(world_file);
      sim_ = std::make_unique<Simulator>(cfg, world);
    } catch (const std::exception& e) {
      fail(e.what());
    }
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    truth_pub_ = nh.advertise<hrov_msgs::NavState>("sim/ground_truth", 10);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("sim/odom", 10);
    applied_pub_ = nh.advertise<hrov_msgs::ThrusterRpm>("sim/thrusters/applied", 10);
    current_pub_ = nh.advertise<geometry_msgs::Vector3Stamped>("sim/current", 10);
    ship_pub_ = nh.advertise<geometry_msgs::PointStamped>("sim/ship", 1, true);
    dvl_pub_ = nh.advertise<hrov_msgs::Dvl>("hrov/sensors/dvl", 10);
    depth_pub_ = nh.advertise<hrov_msgs::Depth>("hrov/sensors/depth", 10);
    alt_pub_ = nh.advertise<sensor_msgs::Range>("hrov/sensors/altimeter", 10);
    usbl_pub_ = nh.advertise<hrov_msgs::UsblFix>("hrov/sensors/usbl", 10);
    ahrs_pub_ = nh.advertise<hrov_msgs::Ahrs>("hrov/sensors/ahrs", 10);
    rtf_pub_ = nh.advertise<std_msgs::Float64>("sim/real_time_factor", 1);
    // The ESCs' RPM telemetry: what each motor turns at (a vehicle sensor, as the real ESCs
    // report it), in the command's thruster order.
    esc_pub_ = nh.advertise<hrov_msgs::ThrusterRpm>("hrov/thrusters/rpm", 10);
    fault_pub_ = nh.advertise<hrov_msgs::FaultEvent>("sim/faults", 20, true);
    inject_sub_ = nh.subscribe("sim/faults/inject", 10, &SimNodelet::onInject, this);
    for (const Fault& f : cfg.faults)
      NODELET_INFO("hrov_sim: fault scheduled: %s", f.describe().c_str());
    cmd_sub_ = nh.subscribe("hrov/thrusters/command", 10, &SimNodelet::onCommand, this,
                            ros::TransportHints().tcpNoDelay());
    ext_sub_ = nh.subscribe("sim/external_wrench", 10, &SimNodelet::onExternal, this,
                            ros::TransportHints().tcpNoDelay());
    ack_sub_ = nh.subscribe("sim/step_ack", 100, &SimNodelet::onAck, this,
                            ros::TransportHints().tcpNoDelay());
    // The command relay's (wired link's) acknowledgements of the operator's commands come on a
    // topic of their own, which the scripted operator reads too (hrov_comms/WiredLinkNodelet).
    command_ack_sub_ = nh.subscribe("sim/command_ack", 100, &SimNodelet::onAck, this,
                                    ros::TransportHints().tcpNoDelay());
    // The simulation freezes when the scenario ends, so a run's bag ends with it.
    if (!opt.stop_topic.empty())
      stop_sub_ = nh.subscribe(opt.stop_topic, 1, &SimNodelet::onStop, this);
    NODELET_INFO(
        "hrov_sim: world '%s', dt %.3f s, control tick %.3f s, rtf %s, lockstep %s, seed %d",
        world.name.c_str(), cfg.physics_dt_s, control_period_,
        rtf_ > 0 ? std::to_string(rtf_).c_str() : "max", lockstep_ ? "on" : "off", seed);
    running_ = true;
    thread_ = std::thread(&SimNodelet::loop, this);
  }

  [[noreturn]] void fail(const std::string& what) {
    NODELET_FATAL("hrov_sim: %s", what.c_str());
    throw std::runtime_error("hrov_sim: " + what);
  }

  void onCommand(const hrov_msgs::ThrusterRpm::ConstPtr& m) {
    std::lock_guard<std::mutex> lk(mu_);
    try {
      sim_->commandRpm(m->rpm, m->header.stamp.toSec());
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "hrov_sim: thruster command refused: %s", e.what());
      return;
    }
    last_cmd_stamp_ = m->header.stamp.toSec();
    got_cmd_ = true;
    if (last_cmd_stamp_ >= tick_ - 1e-6) profile_.arrived("thruster command", wallNow());
    notifyIfDone();
  }

  void onAck(const hrov_msgs::StepAck::ConstPtr& a) {
    std::lock_guard<std::mutex> lk(mu_);
    if (!command_relay_.empty() && a->participant == command_relay_) {
      commands_received_ = std::max<unsigned long>(commands_received_, a->commands_received);
      if (commands_pending_ && commandsDone())
        profile_.arrived(command_relay_ + " commands", wallNow());
      notifyIfDone();
    }
    commands_sent_ = std::max<unsigned long>(commands_sent_, a->commands_sent);
    auto it = acks_.find(a->participant);
    if (it == acks_.end()) return;
    it->second = std::max(it->second, a->header.stamp.toSec());
    if (it->second >= tick_ - 1e-6) profile_.arrived(a->participant, wallNow());
    notifyIfDone();
  }

  // Tick t (tick_) has every answer the loop waits for (with mu_ held).
  bool tickDone() const {
    return got_cmd_ && last_cmd_stamp_ >= tick_ - 1e-6 && participantsDone(tick_) && commandsDone();
  }
  // Wakes the loop only when its wait is over: on two cores a wake-up per answer (about ten a
  // tick) preempted the thread that was computing the next answer (issue 18, measured with the
  // threads' context switches).
  void notifyIfDone() {
    if (tickDone()) cv_.notify_all();
  }

  // Asks the manager which nodelets are loaded until every startup_nodelets_ entry is (or the
  // deadline passes); returns the ones still missing.
  std::string waitForNodelets(const ros::WallTime& until) {
    std::string missing;
    while (running_ && ros::ok()) {
      nodelet::NodeletList srv;
      missing.clear();
      if (ros::service::call(startup_manager_ + "/list", srv)) {
        const std::set<std::string> loaded(srv.response.nodelets.begin(),
                                           srv.response.nodelets.end());
        for (const std::string& n : startup_nodelets_)
          if (!loaded.count(ros::names::resolve(n))) missing += (missing.empty() ? "" : ", ") + n;
      } else {
        missing = startup_manager_ + "/list not answering";
      }
      if (missing.empty() || ros::WallTime::now() > until) break;
      publishClock(0.0);
      ros::WallDuration(0.02).sleep();
    }
    return missing;
  }

  // Every operator command sent so far has reached the relay (or was given up as lost).
  bool commandsDone() const {
    return command_relay_.empty() || commands_received_ + commands_lost_ >= commands_sent_;
  }

  // Who has not answered tick t yet (the thruster command and the participants), for the log.
  std::string missing(double t) const {
    std::string out;
    if (!got_cmd_ || last_cmd_stamp_ < t - 1e-6) out = "thruster command";
    for (const auto& kv : acks_)
      if (kv.second < t - 1e-6) out += (out.empty() ? "" : ", ") + kv.first;
    if (wait_for_wrench_ && ext_stamp_ < t - 1e-6)
      out += (out.empty() ? "" : ", ") + wrench_participant_ + "'s external wrench";
    if (!commandsDone())
      out += (out.empty() ? "" : ", ") + command_relay_ + " (" +
             std::to_string(commands_received_) + " of " +
             std::to_string(commands_sent_ - commands_lost_) + " operator commands received)";
    return out;
  }

  bool participantsDone(double t) const {
    for (const auto& kv : acks_)
      if (kv.second < t - 1e-6) return false;
    // The wrench of tick t is applied from t on (lockstep_wrench_participant, options.cpp).
    return !wait_for_wrench_ || ext_stamp_ >= t - 1e-6;
  }

  void onExternal(const hrov_msgs::Wrench6::ConstPtr& m) {
    Eigen::Matrix<double, 6, 1> tau;
    for (int i = 0; i < 6; ++i) tau[i] = m->tau[i];
    std::lock_guard<std::mutex> lk(mu_);
    // A refused wrench still answers its tick (the previous one stays applied): a participant
    // that sends garbage is logged, not waited for until the lockstep gives up.
    ext_stamp_ = std::max(ext_stamp_, m->header.stamp.toSec());
    if (wait_for_wrench_ && ext_stamp_ >= tick_ - 1e-6)
      profile_.arrived(wrench_participant_ + " wrench", wallNow());
    notifyIfDone();
    if (!tau.allFinite()) {
      NODELET_ERROR_THROTTLE(5.0, "hrov_sim: non-finite external wrench ignored");
      return;
    }
    sim_->setExternalWrench(tau);
  }

  static hrov_msgs::FaultEvent toMsg(const Fault& f, const std::string& event, double t) {
    hrov_msgs::FaultEvent m;
    m.header.stamp.fromSec(t);
    m.event = event;
    m.kind = f.kind;
    m.target = f.target;
    m.start_s = f.start_s;
    m.permanent = f.permanent();
    m.duration_s = f.permanent() ? 0.0 : f.duration_s;
    m.value = f.kind == "weakened"   ? f.fraction
              : f.kind == "bias"     ? f.bias_m
              : f.kind == "drift"    ? f.rate_deg_s
              : f.kind == "outliers" ? f.magnitude_m
                                     : 0.0;
    m.probability = f.kind == "outliers" || f.kind == "loss" ? f.probability : 0.0;
    m.detail = f.describe();
    return m;
  }

  // An interactive fault (rostopic pub /sim/faults/inject ...): checked like a scenario's.
  void onInject(const hrov_msgs::FaultEvent::ConstPtr& r) {
    Fault f;
    f.kind = r->kind;
    f.target = r->target;
    f.start_s = r->start_s;
    f.duration_s = r->permanent ? std::numeric_limits<double>::infinity() : r->duration_s;
    if (r->value != 0.0) {
      if (f.kind == "weakened") f.fraction = r->value;
      if (f.kind == "bias") f.bias_m = r->value;
      if (f.kind == "drift") f.rate_deg_s = r->value;
      if (f.kind == "outliers") f.magnitude_m = r->value;
    }
    if (r->probability != 0.0) f.probability = r->probability;
    std::lock_guard<std::mutex> lk(mu_);
    try {
      sim_->faults().add(f, sim_->time());
      NODELET_INFO("hrov_sim: fault injected: %s",
                   sim_->faults().faults().back().describe().c_str());
    } catch (const FaultError& e) {
      NODELET_ERROR("hrov_sim: fault refused: %s", e.what());
      hrov_msgs::FaultEvent m = toMsg(f, "refused", sim_->time());
      m.detail = e.what();
      fault_pub_.publish(m);
    }
  }

  void onStop(const hrov_msgs::ScenarioEvent::ConstPtr& e) {
    NODELET_INFO("hrov_sim: scenario ended (%s): simulation frozen at t = %.2f s", e->event.c_str(),
                 sim_->time());
    running_ = false;
    cv_.notify_all();
  }

  void publishClock(double t) {
    rosgraph_msgs::Clock c;
    c.clock.fromSec(t);
    clock_pub_.publish(c);
  }

  void publishTick() {
    const double t = sim_->time();
    const ros::Time stamp(t);
    const VehicleState& s = sim_->state();
    const World& w = sim_->world();
    hrov_msgs::NavState gt;
    gt.header.stamp = stamp;
    gt.header.frame_id = frames_.map_ned;
    gt.north = s.x;
    gt.east = s.y;
    gt.depth = s.z;
    gt.altitude = w.seabedDepthAt(s.x, s.y) - s.z;
    gt.yaw = s.psi;
    gt.u = s.u;
    gt.v = s.v;
    gt.w = s.w;
    gt.r = s.r;
    truth_pub_.publish(gt);
    nav_msgs::Odometry od;
    od.header.stamp = stamp;
    od.header.frame_id = frames_.map;
    od.child_frame_id = frames_.base;
    const Eigen::Vector3d pe = hrov::nedToEnu({s.x, s.y, s.z});
    od.pose.pose.position.x = pe.x();
    od.pose.pose.position.y = pe.y();
    od.pose.pose.position.z = pe.z();
    const Eigen::Quaterniond q = hrov::orientationEnuFlu(0, 0, s.psi);
    od.pose.pose.orientation.w = q.w();
    od.pose.pose.orientation.x = q.x();
    od.pose.pose.orientation.y = q.y();
    od.pose.pose.orientation.z = q.z();
    const Eigen::Vector3d vb = hrov::frdToFlu({s.u, s.v, s.w});
    od.twist.twist.linear.x = vb.x();
    od.twist.twist.linear.y = vb.y();
    od.twist.twist.linear.z = vb.z();
    od.twist.twist.angular.z = -s.r;
    odom_pub_.publish(od);
    hrov_msgs::ThrusterRpm ap;
    ap.header.stamp = stamp;
    ap.header.frame_id = frames_.base_frd;
    ap.rpm = sim_->thrusters().rpm();
    applied_pub_.publish(ap);
    esc_pub_.publish(ap);
    FaultInjector& faults = sim_->faults();
    for (const FaultMark& fm : faults.marks(t)) {
      NODELET_INFO("hrov_sim: t=%.2f fault %s: %s", t, fm.start ? "starts" : "ends",
                   fm.fault.describe().c_str());
      fault_pub_.publish(toMsg(fm.fault, fm.start ? "start" : "end", fm.t));
    }
    geometry_msgs::Vector3Stamped cur;
    cur.header.stamp = stamp;
    cur.header.frame_id = frames_.map_ned;
    const Eigen::Vector3d c = sim_->current();
    cur.vector.x = c.x();
    cur.vector.y = c.y();
    cur.vector.z = c.z();
    current_pub_.publish(cur);
    // Sensors. The AHRS goes last: the navigation filter publishes its estimate on it, so
    // within a nodelet manager every sensor of the tick has been seen by then.
    SensorSuite& sens = sim_->sensors();
    DvlMeasurement dm = sens.dvl(s, w.seabedDepthAt(s.x, s.y));
    faults.applyDvl(t, dm);
    hrov_msgs::Dvl dvl;
    dvl.header.stamp = stamp;
    dvl.header.frame_id = frames_.base_frd;
    dvl.u = dm.u;
    dvl.v = dm.v;
    dvl.w = dm.w;
    dvl.altitude = dm.altitude;
    dvl.valid = dm.valid;
    if (!faults.dvlDropped(t)) dvl_pub_.publish(dvl);
    hrov_msgs::Depth dp;
    dp.header.stamp = stamp;
    dp.header.frame_id = frames_.base_frd;
    dp.depth = sens.depth(s);
    faults.applyDepth(t, dp.depth);
    depth_pub_.publish(dp);
    sensor_msgs::Range alt;
    alt.header.stamp = stamp;
    alt.header.frame_id = frames_.base;
    alt.radiation_type = sensor_msgs::Range::ULTRASOUND;
    alt.field_of_view = 0.17;
    alt.min_range = 0.3;
    alt.max_range = 100.0;
    alt.range = static_cast<float>(sens.altimeter(s, w.seabedDepthAt(s.x, s.y)));
    alt_pub_.publish(alt);
    faults.applyUsbl(sens.usbl(t, s, w.ship_ned), w.ship_ned, usbl_fixes_);
    for (const UsblMeasurement& u : usbl_fixes_) {
      hrov_msgs::UsblFix f;
      f.header.stamp.fromSec(u.stamp);
      f.header.frame_id = frames_.map_ned;
      f.range = u.range;
      f.bearing = u.bearing;
      f.elevation = u.elevation;
      f.north = u.position_ned.x();
      f.east = u.position_ned.y();
      f.depth = u.position_ned.z();
      usbl_pub_.publish(f);
    }
    AhrsMeasurement am = sens.ahrs(s);
    faults.applyAhrs(t, am);
    hrov_msgs::Ahrs ah;
    ah.header.stamp = stamp;
    ah.header.frame_id = frames_.base_frd;
    ah.roll = am.roll;
    ah.pitch = am.pitch;
    ah.yaw = am.yaw;
    ah.p = am.p;
    ah.q = am.q;
    ah.r = am.r;
    ahrs_pub_.publish(ah);
  }

  void loop() {
    geometry_msgs::PointStamped ship;
    ship.header.frame_id = frames_.map_ned;
    ship.point.x = sim_->world().ship_ned.x();
    ship.point.y = sim_->world().ship_ned.y();
    ship_pub_.publish(ship);
    publishClock(0.0);
    // Wait for the vehicle side (the thruster command publisher) before time starts.
    if (lockstep_) {
      const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(startup_timeout_);
      while (running_ && ros::ok() && cmd_sub_.getNumPublishers() == 0 &&
             ros::WallTime::now() < until) {
        publishClock(0.0);
        ros::WallDuration(0.02).sleep();
      }
      if (cmd_sub_.getNumPublishers() == 0)
        NODELET_WARN("hrov_sim: no thruster command publisher after %.0f s; running without one",
                     startup_timeout_);
      if (!startup_manager_.empty() && !startup_nodelets_.empty()) {
        const std::string missing = waitForNodelets(until);
        if (!missing.empty())
          NODELET_WARN(
              "hrov_sim: after %.0f s, nodelets not loaded in %s: %s; starting without them",
              startup_timeout_, startup_manager_.c_str(), missing.c_str());
      }
      // Processes outside the manager (standalone nodes, a rostest's test node) have no barrier:
      // give their subscriptions startup_settle_ s of wall time to connect before t = 0.
      const ros::WallTime settle = ros::WallTime::now() + ros::WallDuration(startup_settle_);
      while (running_ && ros::ok() && ros::WallTime::now() < settle) {
        publishClock(0.0);
        ros::WallDuration(0.02).sleep();
      }
    }
    {
      std::lock_guard<std::mutex> lk(mu_);
      // t = 0's /clock once more, now that every nodelet of the barrier is subscribed: the earlier
      // ones may have gone out before some of them were (with no settle, nothing else repeats
      // it, and e.g. the uplink bundles start at a tick mark of /clock).
      publishClock(0.0);
      publishTick();
    }
    const ros::WallTime wall0 = ros::WallTime::now();
    double last_rtf_t = 0.0;
    ros::WallTime last_rtf_wall = wall0;
    unsigned long misses = 0, consecutive = 0;
    // The first tick waits up to startup_timeout_s: participants may still be initialising
    // (the tether solves its static shape, the operator's process is starting); each of them
    // acknowledges t = 0 once ready.
    bool first = true;
    while (running_ && ros::ok()) {
      if (lockstep_) {
        std::unique_lock<std::mutex> lk(mu_);
        const double t = sim_->time();
        const double timeout = first ? startup_timeout_ : lockstep_timeout_;
        first = false;
        const bool ok = cv_.wait_for(lk, std::chrono::duration<double>(timeout),
                                     [&] { return !running_ || tickDone(); });
        if (running_) profile_.endWait(wallNow());
        if (ok) {
          consecutive = 0;
        } else if (got_cmd_ && last_cmd_stamp_ >= t - 1e-6 && participantsDone(t)) {
          // Only commands are missing: a command published before the relay subscribed is lost
          // for good. Count it as lost, say so, and go on (one lockstep timeout, not a give-up).
          NODELET_WARN("hrov_sim: tick t=%.2f: %s; counting %lu command(s) as lost", t,
                       missing(t).c_str(), commands_sent_ - commands_lost_ - commands_received_);
          commands_lost_ = commands_sent_ - commands_received_;
        } else {
          ++consecutive;
          if (++misses % 10 == 1)
            NODELET_WARN(
                "hrov_sim: tick t=%.2f not answered within %.1f s wall by: %s (%lu misses)", t,
                timeout, missing(t).c_str(), misses);
          if (give_up_misses_ > 0 && consecutive >= static_cast<unsigned long>(give_up_misses_)) {
            NODELET_FATAL(
                "hrov_sim: %lu ticks in a row not answered by: %s -- giving up at t=%.2f (is it "
                "running? "
                "see its log)",
                consecutive, missing(t).c_str(), t);
            running_ = false;
            lk.unlock();
            ros::requestShutdown();
            break;
          }
        }
      }
      double t;
      {
        std::lock_guard<std::mutex> lk(mu_);
        const double w0 = wallNow();
        for (int i = 0; i < steps_per_tick_; ++i) sim_->step();
        t = sim_->time();
        const double w1 = wallNow();
        // Tick t starts when its /clock goes out: the lockstep latencies count from here.
        tick_ = t;
        profile_.beginTick(w1);
        commands_pending_ = !commandsDone();
        publishClock(t);
        publishTick();
        profile_.phase("sim step", w1 - w0);
        profile_.phase("sim publish", wallNow() - w1);
      }
      if (rtf_ > 0) {
        const ros::WallTime due = wall0 + ros::WallDuration(t / rtf_);
        const ros::WallTime now = ros::WallTime::now();
        if (due > now) (due - now).sleep();
      }
      const ros::WallTime now = ros::WallTime::now();
      if ((now - last_rtf_wall).toSec() >= 1.0) {
        std_msgs::Float64 r;
        r.data = (t - last_rtf_t) / (now - last_rtf_wall).toSec();
        rtf_pub_.publish(r);
        last_rtf_t = t;
        last_rtf_wall = now;
      }
      if (max_sim_time_ > 0 && t >= max_sim_time_) {
        NODELET_INFO("hrov_sim: reached max_sim_time_s = %.1f", max_sim_time_);
        break;
      }
    }
    logProfile();
  }

  // Where the wall time of the ticks went (issue 18): from /clock to each answer, the wait as
  // a whole, the wake-up after the last answer and the simulator's own phases.
  void logProfile() {
    std::lock_guard<std::mutex> lk(mu_);
    if (!lockstep_ || profile_.ticks() == 0) return;
    NODELET_INFO("hrov_sim: lockstep profile over %zu ticks (rtf %g):\n%s", profile_.ticks(), rtf_,
                 profile_.table().c_str());
    if (tick_profile_path_.empty()) return;
    // Written whole to a temporary name, then renamed: a reader never sees half a file.
    const std::string tmp = tick_profile_path_ + ".tmp";
    std::ofstream f(tmp);
    f << profile_.json();
    f.close();
    if (!f || std::rename(tmp.c_str(), tick_profile_path_.c_str()) != 0)
      NODELET_ERROR("hrov_sim: cannot write the lockstep profile to %s",
                    tick_profile_path_.c_str());
  }

  static double wallNow() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }

  std::unique_ptr<Simulator> sim_;
  hrov::FrameIds frames_;
  int give_up_misses_ = 15;
  double control_period_ = 0.05, rtf_ = 1.0, lockstep_timeout_ = 2.0, startup_timeout_ = 30.0,
         max_sim_time_ = 0.0, startup_settle_ = 1.0;
  bool lockstep_ = true;
  int steps_per_tick_ = 5;
  std::mutex mu_;
  std::condition_variable cv_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  double last_cmd_stamp_ = -1.0;
  bool got_cmd_ = false;
  double ext_stamp_ = -1.0;       // newest sim/external_wrench stamp
  bool wait_for_wrench_ = false;  // lockstep_wrench_participant is a participant
  std::string wrench_participant_;
  ros::Publisher clock_pub_, truth_pub_, odom_pub_, applied_pub_, current_pub_, ship_pub_, dvl_pub_,
      depth_pub_, alt_pub_, usbl_pub_, ahrs_pub_, rtf_pub_, esc_pub_, fault_pub_;
  ros::Subscriber cmd_sub_, ext_sub_, stop_sub_, ack_sub_, command_ack_sub_, inject_sub_;
  std::vector<UsblMeasurement> usbl_fixes_;
  std::vector<std::string> participants_;
  std::map<std::string, double> acks_;
  std::string command_relay_;
  std::string startup_manager_;
  std::vector<std::string> startup_nodelets_;
  unsigned long commands_sent_ = 0, commands_received_ = 0, commands_lost_ = 0;
  double tick_ = 0.0;              // the tick being waited for (sim s)
  bool commands_pending_ = false;  // operator commands not yet received when it started
  std::string tick_profile_path_;  // ~tick_profile_path ("" = the log only)
  TickProfile profile_;            // where its wall time goes (logged at the end of the run)
};

}  // namespace hrov_sim

PLUGINLIB_EXPORT_CLASS(hrov_sim::SimNodelet, nodelet::Nodelet)
