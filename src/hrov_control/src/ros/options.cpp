// Parameters of hrov_control/ControlNodelet (see hrov_control/ros/options.h). The core's
// validate() functions check the rest when the nodelet builds the loops.
#include "hrov_control/ros/options.h"

#include <string>

#include "hrov_common/limits.h"

namespace hrov_control {

namespace lim = hrov::limits;

namespace {

// PID gains (Fig. 7.1's inner loops) and the output saturation: eight T200s give about 200 N
// on one axis, so a limit beyond 1000 N (N m for the yaw loops) is a typo.
void readGains(hrov::ParamLoader& p, const std::string& name, PidGains& g) {
  const std::string k = "inner/" + name + "/";
  g.kp = p.number(k + "kp", g.kp, 0.0, 1.0e4);
  g.ki = p.number(k + "ki", g.ki, 0.0, 1.0e4);
  g.kd = p.number(k + "kd", g.kd, 0.0, 1.0e4);
  const double limit = p.number(k + "limit", g.out_max, 0.0, 1000.0, "N or N m", true);
  g.out_min = -limit;
  g.out_max = limit;
}

}  // namespace

ControlOptions readControlOptions(hrov::ParamLoader& p) {
  ControlOptions o;
  InnerLoopParams& ip = o.inner;
  readGains(p, "surge", ip.surge);
  readGains(p, "sway", ip.sway);
  readGains(p, "heave", ip.heave);
  readGains(p, "depth", ip.depth);
  readGains(p, "yaw", ip.yaw);
  readGains(p, "yaw_rate", ip.yaw_rate);
  ip.timeout_s = p.number("inner/reference_timeout_s", ip.timeout_s, 0.0, 60.0, "s", true);
  ip.depth_ref_rate_m_s = p.number("inner/depth_ref_rate_m_s", ip.depth_ref_rate_m_s, 0.0,
                                   lim::kVehicleMaxSpeedMS, "m/s", true);
  ip.depth_integral_band_m = p.number("inner/depth_integral_band_m", ip.depth_integral_band_m, 0.0,
                                      lim::kDepthRatingM, "m", true);
  // Outer loop: LOS path following (thesis section 7.2).
  OuterLoopParams& op = o.outer;
  op.lookahead_m = p.number("outer/lookahead_m", op.lookahead_m, 0.0, 1000.0, "m", true);
  op.k_along = p.number("outer/k_along", op.k_along, 0.0, 100.0, "1/s");
  op.sideslip_filter_s =
      p.number("outer/sideslip_filter_s", op.sideslip_filter_s, 0.0, 3600.0, "s");
  op.slow_down_distance_m =
      p.number("outer/slow_down_distance_m", op.slow_down_distance_m, 0.0, 1000.0, "m");
  op.depth_tolerance_m = p.number("outer/depth_tolerance_m", op.depth_tolerance_m, 0.0,
                                  lim::kMaxArrivalRadiusM, "m", true);
  // Missions and waypoints asking for more than these are refused (mission.h).
  o.limits.max_speed = p.number("mission/max_speed_m_s", o.limits.max_speed, 0.0,
                                lim::kVehicleMaxSpeedMS, "m/s (vehicle top speed)", true);
  o.limits.max_depth = p.number("mission/max_depth_m", o.limits.max_depth, 0.0, lim::kDepthRatingM,
                                "m (depth rating)", true);
  // The vehicle's thrusters (must match sim.yaml): the allocation's and the monitor's model.
  hrov::ThrusterCurve& tc = o.layout.curve;
  tc.k_forward = p.number("thrusters/k_forward_n_rpm2", tc.k_forward, 0.0, 1.0e-3, "N/rpm^2", true);
  tc.k_reverse = p.number("thrusters/k_reverse_n_rpm2", tc.k_reverse, 0.0, 1.0e-3, "N/rpm^2", true);
  tc.max_rpm = p.number("thrusters/max_rpm", tc.max_rpm, 0.0, 10000.0, "rpm", true);
  // The ESCs' first-order RPM dynamics, the thruster monitor's model (the allocation is static).
  ThrusterMonitorParams& mp = o.monitor;
  mp.time_constant_s = p.number("thrusters/time_constant_s", tc.time_constant_s, 0.0, 10.0, "s");
  mp.abs_bound_rpm =
      p.number("thruster_monitor/abs_bound_rpm", mp.abs_bound_rpm, 0.0, 10000.0, "rpm", true);
  mp.rel_bound = p.number("thruster_monitor/rel_bound", mp.rel_bound, 0.0, 10.0, "", true);
  mp.hold_s = p.number("thruster_monitor/hold_s", mp.hold_s, 0.0, 60.0, "s", true);
  o.frames = hrov::FrameIds::load(p);
  return o;
}

}  // namespace hrov_control
