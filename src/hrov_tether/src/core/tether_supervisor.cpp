#include "hrov_tether/tether_supervisor.h"

#include "hrov_common/angles.h"
#include "hrov_common/frames.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>

namespace hrov_tether {

namespace {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return buf;
}

}  // namespace

bool tetheredMode(OperationalMode m) {
  return m == OperationalMode::kAuvTethered || m == OperationalMode::kRovTethered;
}
bool autonomousMode(OperationalMode m) {
  return m == OperationalMode::kAuvTethered || m == OperationalMode::kAuvUntethered;
}

TetherSupervisor::TetherSupervisor(const TetherConfig& cfg, const Eigen::Vector3d& ship,
                                   const VehicleState& initial)
    : cfg_(cfg), ship_(ship), init_vehicle_(initial) {
  cfg_.node.validate();
  estimated_ = cfg_.node.emergency_source == "estimated";
  cable_ = std::make_unique<TetherCable>(cfg_.cable);
  detector_ = std::make_unique<TensionEmergencyDetector>(cfg_.emergency);
}

TetherSupervisor::~TetherSupervisor() = default;

bool TetherSupervisor::connected() const { return cable_->connected(); }

StaticSolveOptions TetherSupervisor::solveOptions() const {
  StaticSolveOptions opt;
  opt.relax_current = cfg_.startup.method == "relax";
  opt.relax_damping_1_s = cfg_.startup.relax_damping_1_s;
  opt.rest_velocity_m_s = cfg_.startup.rest_velocity_m_s;
  opt.max_relaxation_time_s = cfg_.startup.max_relax_time_s;
  return opt;
}

void TetherSupervisor::checkStart() const { cable_->checkStart(ship_, init_vehicle_); }

InitResult TetherSupervisor::initialize() {
  const auto w0 = std::chrono::steady_clock::now();
  InitResult r;
  r.report = cable_->initialize(ship_, init_vehicle_, solveOptions());
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  r.force_ned = cable_->vehicleForceNed();
  r.span_m = (cable_->attachmentPoint(init_vehicle_) - ship_).norm();
  r.lowest_z_m = cable_->lowestZ();
  const Eigen::Vector3d& v = init_vehicle_.position_ned;
  r.summary = format(
      "ship end [%.2f %.2f %.2f] m, vehicle [%.2f %.2f %.2f] m NED, span %.1f m; static "
      "equilibrium (%s) in %.3f s wall (%d Newton iterations, %.1f s relaxation, residual %.1e N): "
      "|F| = %.3f N, lowest %.1f m",
      ship_.x(), ship_.y(), ship_.z(), v.x(), v.y(), v.z(), r.span_m, cfg_.startup.method.c_str(),
      r.wall_s, r.report.newton_iterations, r.report.relaxation_time_s, r.report.residual_N,
      r.force_ned.norm(), r.lowest_z_m);
  return r;
}

VehicleState initialVehicleState(double north_m, double east_m, double depth_m, double yaw_deg) {
  VehicleState s;
  s.position_ned = Eigen::Vector3d(north_m, east_m, depth_m);
  s.yaw_rad = std::remainder(yaw_deg * hrov::kPi / 180.0, 2.0 * hrov::kPi);
  return s;
}

// ------------------------------------------------------------------ inputs (queued) -----------

void TetherSupervisor::enqueue(Queued q) {
  if (!queue_.empty()) q.stamp = std::max(q.stamp, queue_.back().stamp);  // keep the queue monotone
  queue_.push_back(q);
}

void TetherSupervisor::onMode(const ModeInput& m) { enqueue({m.stamp, m, 0}); }

void TetherSupervisor::onAlertEcho(double stamp, uint32_t alert_id) {
  if (alert_id > 0) enqueue({stamp, ModeInput{}, alert_id});
}

bool TetherSupervisor::onEstimate(double stamp, double fx_body_N) {
  if (!std::isfinite(fx_body_N)) return false;
  estimates_.push_back({stamp, fx_body_N});
  return true;
}

bool TetherSupervisor::setShip(double north_m, double east_m) {
  const Eigen::Vector3d p(north_m, east_m, cfg_.node.ship_depth_m);
  if ((p - ship_).norm() <= 0.01) return false;
  ship_ = p;
  reinit_ = true;
  return true;
}

void TetherSupervisor::requestConnected(bool on) { bench_request_ = on; }

// The emergency's input at tick t: the cable force (measured) or the newest estimate stamped
// before t (estimated; none yet: nothing to test).
std::optional<double> TetherSupervisor::emergencyInput(double t, double fx_measured) {
  if (!estimated_) return fx_measured;
  while (!estimates_.empty() && estimates_.front().first < t - 1e-9) {
    estimate_fx_ = estimates_.front().second;
    estimates_.pop_front();
  }
  return estimate_fx_;
}

// ------------------------------------------------------------------ the tick ------------------

TickResult TetherSupervisor::tick(double t, const VehicleSample& g) {
  TickResult out;
  VehicleState v;
  v.position_ned = g.position_ned;
  const Eigen::Matrix3d R = hrov::rotationNedFrd(g.roll_rad, g.pitch_rad, g.yaw_rad);
  v.velocity_ned = R * g.velocity_body;  // {B} -> {I}, eq. (2.2)-(2.4)
  v.yaw_rad = g.yaw_rad;
  v.yaw_rate_rad_s = g.yaw_rate_rad_s;
  if (!v.position_ned.allFinite() || !v.velocity_ned.allFinite() || !std::isfinite(v.yaw_rad) ||
      !std::isfinite(v.yaw_rate_rad_s) || !std::isfinite(t)) {
    out.ignored = true;
    return out;
  }
  try {
    step(t, v, out);
  } catch (const NonFiniteStateError& e) {
    // Fail safe: the core kept its last finite state; the vehicle gets exactly zero force from
    // now on and the cable is not stepped any more (it would only blow up again) until a
    // reconnection or a ship change re-solves the statics successfully.
    out.log.push_back(
        {LogLine::kError, format("t = %.2f: %s. The cable model is stopped and disconnected: zero "
                                 "force on the vehicle from now on",
                                 t, e.what())});
    failed_ = true;
    if (cable_->connected()) cable_->disconnect();
    out.connected_published.push_back(cable_->connected());
  } catch (const std::exception& e) {
    out.log.push_back({LogLine::kError, format("t = %.2f: %s: cable disconnected", t, e.what())});
    if (cable_->connected()) cable_->disconnect();
    out.connected_published.push_back(cable_->connected());
  }
  outputs(t, R, out);
  return out;
}

void TetherSupervisor::step(double t, const VehicleState& v, TickResult& out) {
  const bool first = last_t_ < 0.0;
  bool stepped = false;
  if (reinit_ || (first && (v.position_ned - init_vehicle_.position_ned).norm() > 1e-3)) {
    out.log.push_back({LogLine::kWarn, format("re-solving the static equilibrium at t = %.2f", t)});
    reinit_ = false;
    cable_->initialize(ship_, v, solveOptions());
    failed_ = false;
    stepped = true;
  }
  if (!stepped && !first && t > last_t_ && !failed_) {
    const double dt = t - last_t_;
    if (dt > 1.0) out.log.push_back({LogLine::kWarn, format("%.2f s between ticks", dt)});
    const auto w0 = std::chrono::steady_clock::now();
    cable_->step(v, dt);  // ceil(dt / 1 ms) RK2 sub-steps, vehicle end interpolated
    step_wall_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    stepped_sim_ += dt;
    if (!cable_->isFinite()) throw NonFiniteStateError("cable state is not finite");
    if (stepped_sim_ - last_report_ >= 60.0) {
      last_report_ = stepped_sim_;
      out.log.push_back(
          {LogLine::kInfo,
           format("t = %.0f s, cable real-time factor %.0f (%.3f ms wall per 50 ms tick)", t,
                  stepped_sim_ / step_wall_, 1e3 * step_wall_ / stepped_sim_ * 0.05)});
    }
  }
  if (t < last_t_)
    out.log.push_back({LogLine::kWarn, format("time went back from %.3f to %.3f", last_t_, t)});
  last_t_ = std::max(t, last_t_);
  vehicle_ = v;
  applyModes(t, first, out);
  // Bench request.
  if (bench_request_) {
    setConnected(*bench_request_, v, "service", out);
    bench_request_.reset();
  }
}

void TetherSupervisor::setConnected(bool on, const VehicleState& v, const char* why,
                                    TickResult& out) {
  if (on == cable_->connected()) return;
  if (on) {
    const StaticSolveReport rep = cable_->connect(v, solveOptions());
    if (failed_)
      out.log.push_back({LogLine::kWarn, "the cable model runs again after a new static solve"});
    failed_ = false;
    detector_->reset();
    out.log.push_back(
        {LogLine::kInfo, format("cable connected (%s), |F| = %.3f N (%d Newton iterations)", why,
                                cable_->vehicleForceNed().norm(), rep.newton_iterations)});
  } else {
    cable_->disconnect();
    if (detector_->alerting()) detector_->acknowledge(OperatorResponse::kDisconnect, last_t_);
    out.log.push_back({LogLine::kInfo,
                       format("cable disconnected (%s) at t = %.2f: the force is zero from now on",
                              why, last_t_)});
  }
  out.connected_published.push_back(cable_->connected());
}

void TetherSupervisor::applyModes(double t, bool first, TickResult& out) {
  while (!queue_.empty() && (first || queue_.front().stamp < t - 1e-9)) {
    const Queued q = queue_.front();
    queue_.pop_front();
    if (q.echo_id != 0) {
      if (detector_->alerting() && alert_id_ == 0) {
        alert_id_ = q.echo_id;
        out.log.push_back(
            {LogLine::kInfo,
             format("tether alert raised by the mode machine as alert %u", alert_id_)});
      }
      continue;
    }
    const ModeInput& m = q.mode;
    const bool had_mode = have_mode_;
    const ModeInput prev = mode_;
    mode_ = m;
    mode_.stamp = q.stamp;
    have_mode_ = true;
    const bool teth = tetheredMode(m.mode);
    if (!had_mode || teth != tetheredMode(prev.mode))
      setConnected(teth, vehicle_, "operational mode", out);
    // The operator's answer to our alert, read from the mode machine's state.
    if (detector_->alerting() && alert_id_ != 0 && m.pending_alert == 0) {
      OperatorResponse r = OperatorResponse::kDismiss;
      if (!teth)
        r = OperatorResponse::kDisconnect;  // already acknowledged by setConnected
      else if (had_mode && autonomousMode(prev.mode) && !autonomousMode(m.mode))
        r = OperatorResponse::kSwitchToRov;
      if (detector_->alerting()) detector_->acknowledge(r, t);
      out.log.push_back({LogLine::kInfo, format("alert %u answered (%s); detector %s", alert_id_,
                                                toString(r), toString(detector_->state()))});
      alert_id_ = 0;
    }
  }
}

void TetherSupervisor::outputs(double t, const Eigen::Matrix3d& R, TickResult& out) {
  const bool conn = cable_->connected();
  // (5.23)-(5.24): F_c = R^T T_c, M_c = r_c x F_c; exactly zero when disconnected.
  const Vector6d w = conn ? cable_->vehicleWrenchBody(R) : Vector6d::Zero();
  // Emergency on the longitudinal body force (section 5.5.1), measured or estimated.
  const std::optional<double> fx_in = emergencyInput(t, w[0]);
  if (conn && have_mode_ && tetheredMode(mode_.mode) && fx_in) {
    if (const auto ev = detector_->update(t, *fx_in)) {
      AlertRequest a;
      a.fx_body_N = ev->fx_body_N;
      if (estimated_)
        a.text = format("estimated tether force Fx = %.1f N exceeds %.0f N", ev->fx_body_N,
                        cfg_.emergency.threshold_N);
      else
        a.text = format("tether force Fx = %.1f N exceeds %.0f N (|F| = %.1f N)", ev->fx_body_N,
                        cfg_.emergency.threshold_N, w.head<3>().norm());
      out.log.push_back(
          {LogLine::kWarn, format("t = %.2f: %s: alert requested", t, a.text.c_str())});
      out.alert = a;
      alert_time_ = t;
      alert_id_ = 0;
    }
  }
  if (detector_->alerting() && alert_id_ == 0 && t - alert_time_ > cfg_.node.alert_timeout_s) {
    out.log.push_back(
        {LogLine::kWarn,
         format("the mode machine did not raise the tether alert within %.1f s: treated "
                "as dismissed (re-arm rule applies)",
                cfg_.node.alert_timeout_s)});
    detector_->acknowledge(OperatorResponse::kDismiss, t);
  }
  out.connected = conn;
  out.wrench_body = w;
  out.force_ned = conn ? cable_->vehicleForceNed() : Eigen::Vector3d::Zero();
  out.tension_N = w.head<3>().norm();
  out.ship_tension_N = cable_->shipForceNed().norm();
  out.shape_due = t >= next_shape_t_ - 1e-9;
  if (out.shape_due) out.shape = cable_->shape(cfg_.node.shape_points_per_element);
  double lowest = -1e300;
  for (const auto& p : out.shape) lowest = std::max(lowest, p.z());
  out.lowest_depth_m = out.shape_due ? lowest : last_lowest_;
  last_lowest_ = out.lowest_depth_m;
  out.span_m = conn ? (cable_->attachmentPoint(vehicle_) - ship_).norm() : 0.0;
  out.detector_state = toString(detector_->state());
  if (out.shape_due) next_shape_t_ = t + cfg_.node.shape_period_s;
}

}  // namespace hrov_tether
