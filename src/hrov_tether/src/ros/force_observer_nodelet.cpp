// ROS layer of the sensorless tether-force estimate (issue 15; thesis section 8.1, second item:
// "detecting significant tether forces without requiring additional hardware").
//
// Vehicle side only: it reads what the vehicle itself has, never the simulator's truth:
//   hrov/nav/state            (hrov_msgs/NavState)   the navigation filter's body velocity u, v, w,
//   r hrov/thrusters/command   (hrov_msgs/ThrusterRpm) the RPMs the controller commanded
// and the vehicle's own model: the thruster curve and first-order RPM lag of section 2.7 (the
// commanded RPMs go through the same ThrusterBank model the thrust allocation assumes, eq. (2.22))
// and the 4-DOF model of eq. (2.18) + heave (2.16)-(2.17) with the coefficients of Table 2.2 (from
// this nodelet's own parameters, config/force_observer.yaml).
// It publishes, per navigation sample, the estimated external force/moment in {B} (FRD) with its
// covariance (hrov_msgs/WrenchEstimate on hrov/tether/force_estimate) and, when
// `lockstep_participant` is set, acknowledges the lockstep tick of that sample (hrov_msgs/StepAck)
// after publishing it, so that the tether nodelet's emergency sees the estimate of tick t at tick t
// + 1 on every run.
//
// Why an extended Kalman filter with disturbance states and not a momentum-based observer (both
// estimate d in M nu_dot = tau - n(nu) + d; see force_observer.h):
//  - the emergency needs a level it can trust: the Kalman filter gives the covariance of d with
//    the estimate (published here; a momentum observer gives a number without an uncertainty);
//  - its two tuning numbers are physical (the navigation velocity noise, sim.yaml noise.dvl_sigma,
//    and how fast a tether force may change, N^2/s) instead of one observer gain per DOF, and the
//    gain follows the noise when the navigation degrades (e.g. the DVL's sigma);
//  - the velocity comes from the navigation filter at the control rate (20 Hz) with noise: the
//    momentum observer's generalised momentum needs the same velocity and would amplify its noise
//    by its gain; the Kalman gain weighs it explicitly.
// The cost (an 8x8 covariance per 50 ms tick) is negligible.
//
// Weakened thrusters (issue 19): the same residual d against each thruster's modelled force finds
// a thruster that gives less thrust than the model assumes, without RPM feedback
// (thruster_residual.h); a hit goes out as hrov_msgs/FaultDetection `thruster_weak` on
// /hrov/faults/detections (the control nodelet raises the alert). thruster_residual/* parameters.
//
// Limits (ours, measured in README "Sensorless tether force"): the model uses the velocity over
// ground (the vehicle does not measure the current), so the drag of a current shows up in d:
// 1.9 N for a vehicle at rest in 0.2 m/s (Table 2.2), plus about 2 |X_uu| |u| U_c for motion
// along the current (11 N at 0.5 m/s into 0.2 m/s); roll and pitch are not estimated (thesis
// section 2.4 keeps them zero): their covariance rows are -1 on the diagonal.
#include <hrov_msgs/FaultDetection.h>
#include <hrov_msgs/NavState.h>
#include <hrov_msgs/ThrusterRpm.h>
#include <hrov_msgs/WrenchEstimate.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <pluginlib/class_list_macros.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "hrov_common/ros/lockstep.h"
#include "hrov_tether/ros/nodelet_options.h"
#include "hrov_tether/thruster_residual.h"
#include "hrov_tether/vehicle_force_observer.h"

namespace hrov_tether {

class ForceObserverNodelet : public nodelet::Nodelet {
 private:
  [[noreturn]] void fail(const std::string& what) {
    NODELET_FATAL("hrov_tether/ForceObserver: %s", what.c_str());
    throw std::runtime_error("hrov_tether/ForceObserver: " + what);
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ForceObserverOptions o;
    try {
      hrov::ParamLoader p(getPrivateNodeHandle(), "hrov_tether/ForceObserverNodelet");
      o = readForceObserverOptions(p);
      p.finish();
      observer_ = std::make_unique<VehicleForceObserver>(o.vehicle, o.layout, o.observer,
                                                         o.thrust_substep_s, o.max_gap_s);
      residual_on_ = o.residual_enabled;
      residual_ =
          std::make_unique<ThrusterResidualMonitor>(o.layout.configurationMatrix(), o.residual);
      min_loss_ = o.residual.min_loss;
      for (const auto& t : o.layout.thrusters) names_.push_back(t.name);
      lockstep_.init(nh, p, "", "sim/step_ack");  // ~lockstep_participant, read above too
    } catch (const std::exception& e) {
      fail(e.what());
    }
    frames_ = o.frames;
    const auto hints = ros::TransportHints().tcpNoDelay();
    pub_ = nh.advertise<hrov_msgs::WrenchEstimate>(o.output_topic, 10);
    if (residual_on_)
      detect_pub_ = nh.advertise<hrov_msgs::FaultDetection>("hrov/faults/detections", 10);
    cmd_sub_ = nh.subscribe(o.command_topic, 10, &ForceObserverNodelet::onCommand, this, hints);
    nav_sub_ = nh.subscribe(o.nav_topic, 10, &ForceObserverNodelet::onNav, this, hints);
    NODELET_INFO(
        "hrov_tether/ForceObserver: %s + %s -> %s (EKF with disturbance states, 4 DOF)%s",
        nav_sub_.getTopic().c_str(), cmd_sub_.getTopic().c_str(), pub_.getTopic().c_str(),
        lockstep_.active() ? (", lockstep participant '" + lockstep_.name() + "'").c_str() : "");
  }
  void onCommand(const hrov_msgs::ThrusterRpm::ConstPtr& c) {
    std::lock_guard<std::mutex> lk(mu_);
    if (c->rpm.size() != observer_->thrusters()) {
      NODELET_ERROR_THROTTLE(
          5.0,
          "hrov_tether/ForceObserver: thruster command with %zu entries (expected %zu) ignored",
          c->rpm.size(), observer_->thrusters());
      return;
    }
    commands_.push_back({c->header.stamp.toSec(), c->rpm});
  }

  void onNav(const hrov_msgs::NavState::ConstPtr& n) {
    std::lock_guard<std::mutex> lk(mu_);
    const double t = n->header.stamp.toSec();
    const double last = observer_->lastTime();
    // The thrust over [last, t] is the one commanded at last: the controller answers the
    // navigation sample of `last`, the thrusters apply it until the next tick, and its command has
    // arrived by now (the simulator waits for it before the next tick; on the vehicle it is ours).
    while (!commands_.empty() && commands_.front().stamp <= last + 1e-9) {
      observer_->command(commands_.front().rpm);
      commands_.pop_front();
    }
    try {
      const bool continued = observer_->update(t, Eigen::Vector4d(n->u, n->v, n->w, n->r));
      if (!continued && last >= 0.0)
        NODELET_WARN(
            "hrov_tether/ForceObserver: navigation at t = %.3f after %.3f (gap, time going back or "
            "a "
            "failed update): estimate restarted from 0",
            t, last);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "hrov_tether/ForceObserver: t = %.3f: %s: sample ignored", t,
                             e.what());
      lockstep_.ack(n->header.stamp);
      return;
    }
    const Eigen::VectorXd& d = observer_->disturbance();
    if (residual_on_ && last >= 0.0) checkThrusters(n->header.stamp, d);
    hrov_msgs::WrenchEstimate m;
    m.header.stamp = n->header.stamp;
    m.header.frame_id = frames_.base_frd;
    m.wrench.force.x = d(0);
    m.wrench.force.y = d(1);
    m.wrench.force.z = d(2);
    m.wrench.torque.z = d(3);
    const std::array<double, 36> c = observer_->covariance6();
    std::copy(c.begin(), c.end(), m.covariance.begin());
    pub_.publish(m);
    lockstep_.ack(n->header.stamp);
  }

  void checkThrusters(const ros::Time& stamp, const Eigen::VectorXd& d) {
    for (size_t i : residual_->update(stamp.toSec(), Eigen::Vector4d(d(0), d(1), d(2), d(3)),
                                      observer_->thrusterForces())) {
      hrov_msgs::FaultDetection f;
      f.header.stamp = stamp;
      f.kind = "thruster_weak";
      f.target = names_[i];
      f.active = true;
      f.value = residual_->loss(i);
      f.bound = min_loss_;
      f.confidence = std::min(1.0, residual_->explained());
      f.response = "alert; the integral terms make up the lost thrust";
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "gives %.0f %% of the modelled thrust (%.1f standard errors): the fit explains "
                    "%.0f %% of the "
                    "model residual",
                    100.0 * (1.0 - f.value), residual_->zScore(), 100.0 * residual_->explained());
      f.detail = buf;
      NODELET_WARN("hrov_tether/ForceObserver: t=%.2f thruster %s weak: %s", stamp.toSec(),
                   f.target.c_str(), buf);
      detect_pub_.publish(f);
    }
  }

  struct Command {
    double stamp;
    std::vector<double> rpm;
  };
  std::mutex mu_;
  std::unique_ptr<VehicleForceObserver> observer_;
  std::unique_ptr<ThrusterResidualMonitor> residual_;
  bool residual_on_ = true;
  double min_loss_ = 0.3;
  std::vector<std::string> names_;
  ros::Publisher detect_pub_;
  std::deque<Command> commands_;
  hrov::LockstepParticipant lockstep_;
  hrov::FrameIds frames_;
  ros::Publisher pub_;
  ros::Subscriber nav_sub_, cmd_sub_;
};

}  // namespace hrov_tether

PLUGINLIB_EXPORT_CLASS(hrov_tether::ForceObserverNodelet, nodelet::Nodelet)
