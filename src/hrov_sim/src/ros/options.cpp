// Parameters of the simulator's nodelets (see hrov_sim/ros/options.h). Bounds are physical
// (hrov_common/limits.h where one applies); the core's own validate() checks the rest when
// the nodelet builds it (e.g. m - X_udot > 0, the sonar's ping rate <= c / 2R).
#include "hrov_sim/ros/options.h"

#include <climits>
#include <cmath>

#include "hrov_common/angles.h"
#include "hrov_common/limits.h"

namespace hrov_sim {

namespace lim = hrov::limits;

namespace {

// Added-mass and damping derivatives (thesis Table 2.2, eq. 2.15-2.18) are <= 0; 1e4 in SI
// units is two orders beyond a work-class ROV's, far beyond a BlueROV2's.
constexpr double kMaxCoefficient = 1.0e4;

}  // namespace

const std::vector<std::string>& modeNames() {
  static const std::vector<std::string> names{"AUV-UNT", "ROV-UNT", "AUV-T", "ROV-T"};
  return names;
}

SimOptions readSimOptions(hrov::ParamLoader& p) {
  SimOptions o;
  SimConfig& cfg = o.sim;
  cfg.physics_dt_s = p.number("physics_dt_s", 0.01, 0.0, 0.01, "s (RK4 at >= 100 Hz)", true);
  cfg.cmd_timeout_s = p.number("cmd_timeout_s", 0.5, 0.0, 60.0, "s", true);
  cfg.seed = static_cast<unsigned>(p.integer("seed", 1, 0, INT_MAX));
  o.control_period_s = p.number("control_period_s", 0.05, 0.0, 1.0, "s", true);
  o.rtf =
      p.number("rtf", 1.0, 0.0, lim::kMaxRealTimeFactor, "x real time (0 = as fast as possible)");
  o.lockstep = p.flag("lockstep", true);
  o.lockstep_timeout_s = p.number("lockstep_timeout_s", 2.0, 0.0, 600.0, "s (wall clock)", true);
  o.startup_timeout_s = p.number("startup_timeout_s", 30.0, 0.0, 3600.0, "s (wall clock)", true);
  o.max_sim_time_s = p.number("max_sim_time_s", 0.0, 0.0, lim::kMaxDurationS, "s (0 = no limit)");
  // Consecutive lockstep timeouts after which the simulation gives up: a participant that
  // died (a nodelet that failed to load, a crashed operator) would otherwise make the run
  // crawl at one tick per lockstep_timeout_s. 0 = never give up.
  o.give_up_misses = p.integer("lockstep_give_up_misses", 15, 0, 1000000);
  // Other processes (the scripted operator, the tether, ...) that must acknowledge each tick.
  o.participants = p.texts("lockstep_participants", {});
  for (const std::string& n : o.participants)
    if (n.empty())
      p.fail("~lockstep_participants: an empty name (nobody could acknowledge under it)");
  // The participant that relays the operator's commands to the vehicle (the wired link): a
  // tick is done only once it has received every command the operator sent by then.
  o.command_relay = p.text("lockstep_command_relay", "");
  // The participant that publishes sim/external_wrench every tick (the tether, eq. 5.25): its
  // acknowledgement of tick t counts only once its wrench stamped t has arrived. The wrench and
  // the acknowledgement travel on two connections, so the acknowledgement could come first and
  // the wrench be applied a tick late (measured: tethered runs with the same seed parted at
  // 1e-8 m at a random tick, 2.60 s / 3.00 s into tether_emergency). Only effective when the
  // name is in lockstep_participants; "" = do not wait for a wrench.
  o.wrench_participant = p.text("lockstep_wrench_participant", "tether");
  // Start-up barrier: the nodelets of this manager that must be loaded (their subscriptions
  // in place) before the first tick, so that none of them misses t = 0.
  o.startup_manager = p.text("startup_manager", "");
  // Then this much wall time for processes outside the manager (a rostest's test node,
  // use_nodelets:=false) to connect before t = 0. 0 when every such process holds t = 0 until it
  // is connected (run_scenario: the scripted operator waits for its connections before it
  // acknowledges t = 0, and its uplink bundles are held until it subscribes).
  o.startup_settle_s = p.number("startup_settle_s", 1.0, 0.0, 60.0, "s (wall clock)");
  o.startup_nodelets = p.texts("startup_nodelets", {});
  // Where to write the lockstep profile (TickProfile::json) when the run ends, besides the log:
  // an absolute path, or "" for the log only (run_scenario: OUT/tick_profile.json).
  o.tick_profile_path = p.text("tick_profile_path", "");
  if (!o.tick_profile_path.empty() && o.tick_profile_path[0] != '/')
    p.fail("~tick_profile_path: must be an absolute path or empty, got '" + o.tick_profile_path +
           "'");

  // Vehicle, thesis Table 2.2 and section 2.5 (defaults: hrov_sim/vehicle_model.h).
  VehicleParams& v = cfg.vehicle;
  v.m = p.number("vehicle/mass_kg", v.m, 0.0, 1000.0, "kg", true);
  v.iz = p.number("vehicle/iz_kg_m2", v.iz, 0.0, 1000.0, "kg m^2", true);
  v.x_udot = p.number("vehicle/x_udot_kg", v.x_udot, -kMaxCoefficient, 0.0, "kg");
  v.y_vdot = p.number("vehicle/y_vdot_kg", v.y_vdot, -kMaxCoefficient, 0.0, "kg");
  v.z_wdot = p.number("vehicle/z_wdot_kg", v.z_wdot, -kMaxCoefficient, 0.0, "kg");
  v.n_rdot = p.number("vehicle/n_rdot_kg_m2", v.n_rdot, -kMaxCoefficient, 0.0,
                      "kg m^2 (see vehicle_model.h)");
  v.x_u = p.number("vehicle/x_u_kg_s", v.x_u, -kMaxCoefficient, 0.0, "kg/s");
  v.y_v = p.number("vehicle/y_v_kg_s", v.y_v, -kMaxCoefficient, 0.0, "kg/s");
  v.z_w = p.number("vehicle/z_w_kg_s", v.z_w, -kMaxCoefficient, 0.0, "kg/s");
  v.n_r = p.number("vehicle/n_r_kg_m_s", v.n_r, -kMaxCoefficient, 0.0, "kg m/s");
  v.x_uu = p.number("vehicle/x_uu_kg_m", v.x_uu, -kMaxCoefficient, 0.0, "kg/m");
  v.y_vv = p.number("vehicle/y_vv_kg_m", v.y_vv, -kMaxCoefficient, 0.0, "kg/m");
  v.z_ww = p.number("vehicle/z_ww_kg_m", v.z_ww, -kMaxCoefficient, 0.0, "kg/m");
  v.n_rr = p.number("vehicle/n_rr_kg_m", v.n_rr, -kMaxCoefficient, 0.0, "kg m");
  v.net_weight_n =
      p.number("vehicle/net_weight_n", v.net_weight_n, -1000.0, 1000.0, "N (eq. 2.16 g_w)");
  v.linear = p.flag("vehicle/linear_model", v.linear);
  // Thrust curve, thrust = k rpm |rpm| (a T200: about 51 N forward at 3600 RPM).
  hrov::ThrusterCurve& tc = cfg.thrusters.curve;
  tc.k_forward = p.number("thrusters/k_forward_n_rpm2", tc.k_forward, 0.0, 1.0e-3, "N/rpm^2", true);
  tc.k_reverse = p.number("thrusters/k_reverse_n_rpm2", tc.k_reverse, 0.0, 1.0e-3, "N/rpm^2", true);
  tc.max_rpm = p.number("thrusters/max_rpm", tc.max_rpm, 0.0, 10000.0, "rpm", true);
  tc.time_constant_s = p.number("thrusters/time_constant_s", tc.time_constant_s, 0.0, 10.0, "s");
  // Ocean current (a constant part plus a first-order Gauss-Markov part).
  const std::vector<double> cur = p.numbers("current/mean_ned_m_s", {0.0, 0.0, 0.0},
                                            -lim::kMaxCurrentMS, lim::kMaxCurrentMS, 3, 3, "m/s");
  cfg.current.mean_ned = {cur[0], cur[1], cur[2]};
  cfg.current.gm_sigma = p.number("current/gm_sigma_m_s", 0.0, 0.0, lim::kMaxCurrentMS, "m/s");
  cfg.current.gm_time_constant_s =
      p.number("current/gm_time_constant_s", 60.0, 0.0, lim::kMaxDurationS, "s", true);
  // Sensor noise (1 sigma) and the USBL's timing.
  SensorNoise& n = cfg.noise;
  n.dvl_sigma_m_s = p.number("noise/dvl_sigma_m_s", n.dvl_sigma_m_s, 0.0, 1.0, "m/s");
  n.ahrs_yaw_sigma_rad =
      p.number("noise/ahrs_yaw_sigma_rad", n.ahrs_yaw_sigma_rad, 0.0, hrov::kPi, "rad");
  n.ahrs_rate_sigma_rad_s =
      p.number("noise/ahrs_rate_sigma_rad_s", n.ahrs_rate_sigma_rad_s, 0.0, 1.0, "rad/s");
  n.depth_sigma_m = p.number("noise/depth_sigma_m", n.depth_sigma_m, 0.0, 10.0, "m");
  n.altimeter_sigma_m = p.number("noise/altimeter_sigma_m", n.altimeter_sigma_m, 0.0, 10.0, "m");
  n.usbl_period_s = p.number("noise/usbl_period_s", n.usbl_period_s, 0.0, 3600.0, "s", true);
  n.usbl_range_sigma_m =
      p.number("noise/usbl_range_sigma_m", n.usbl_range_sigma_m, 0.0, 100.0, "m");
  n.usbl_bearing_sigma_rad =
      p.number("noise/usbl_bearing_sigma_rad", n.usbl_bearing_sigma_rad, 0.0, hrov::kPi, "rad");
  n.usbl_elevation_sigma_rad =
      p.number("noise/usbl_elevation_sigma_rad", n.usbl_elevation_sigma_rad, 0.0, hrov::kPi, "rad");
  n.usbl_processing_latency_s =
      p.number("noise/usbl_processing_latency_s", n.usbl_processing_latency_s, 0.0, 60.0, "s");
  // Initial state (the scenario's `initial`, same bounds as hrov_bringup/scenario.py).
  cfg.initial.x = p.number("initial/north_m", 0.0, -lim::kAreaHalfWidthM, lim::kAreaHalfWidthM,
                           "m (operating area)");
  cfg.initial.y = p.number("initial/east_m", 0.0, -lim::kAreaHalfWidthM, lim::kAreaHalfWidthM,
                           "m (operating area)");
  cfg.initial.z = p.number("initial/depth_m", 0.0, 0.0, lim::kDepthRatingM, "m (depth rating)");
  const double yaw_deg = p.number("initial/yaw_deg", 0.0, -360.0, 360.0, "deg");
  cfg.initial.psi = hrov::wrapPi(yaw_deg * hrov::kDegToRad);
  o.world_file = p.text("world_file", "");
  // Injected faults: the `faults:` list of this file (a scenario), checked whole.
  o.faults_file = p.text("faults_file", "");
  // The simulation freezes when the scenario ends, so a run's bag ends with it.
  o.stop_topic = p.text("stop_topic", o.stop_topic);
  o.frames = hrov::FrameIds::load(p);

  if (o.control_period_s < cfg.physics_dt_s) {
    p.fail("~control_period_s = " + std::to_string(o.control_period_s) +
           " is below ~physics_dt_s = " + std::to_string(cfg.physics_dt_s) +
           " (one tick is a whole number of physics steps)");
  } else {
    o.steps_per_tick = static_cast<int>(std::lround(o.control_period_s / cfg.physics_dt_s));
    if (std::abs(o.steps_per_tick * cfg.physics_dt_s - o.control_period_s) > 1e-9)
      p.fail("~control_period_s = " + std::to_string(o.control_period_s) +
             " is not a whole multiple of " +
             "~physics_dt_s = " + std::to_string(cfg.physics_dt_s));
  }
  return o;
}

PerceptionOptions readPerceptionOptions(hrov::ParamLoader& p) {
  PerceptionOptions o;
  o.world_file = p.text("world_file", "");
  o.seed = p.integer("seed", 1, 0, INT_MAX);
  o.lockstep_participant = p.text("lockstep_participant", o.lockstep_participant);
  o.defer_ping_ack = p.flag("defer_ping_ack", false);
  o.sonar_on = p.flag("sonar/enabled", true);
  o.display_on = p.flag("sonar/display", true);
  o.camera_on = p.flag("camera/enabled", false);
  o.camera_rate_hz = p.number("camera/rate_hz", 1.0, 0.0, 100.0, "Hz", true);
  // Render the camera only in these operational modes (names as hrov_msgs/OperationalMode,
  // e.g. [ROV-T, ROV-UNT]); empty = in every mode. A 768 x 492 frame costs 0.1-0.3 s here,
  // and the operator uses the camera in the remote modes (thesis 7.3.5): rendering it only
  // there keeps a full scenario well above 10x real time.
  o.camera_modes = p.texts("camera/modes", {});
  for (const std::string& m : o.camera_modes) {
    bool ok = false;
    for (const std::string& n : modeNames()) ok = ok || m == n;
    if (!ok) p.fail("~camera/modes: unknown mode '" + m + "' (AUV-UNT, ROV-UNT, AUV-T, ROV-T)");
  }
  // First frame at this simulation time, then every 1 / rate_hz: e.g. half a gateway period
  // before the vehicle's acoustic frames, so that the image a frame carries never depends on
  // which of two callbacks of the same tick ran first.
  o.camera_phase_s = p.number("camera/phase_s", 0.0, 0.0, lim::kMaxDurationS, "s");
  o.markers_period_s = p.number("markers/period_s", 1.0, 0.0, 3600.0, "s (0 = only at start-up)");
  // Forward-looking sonar, thesis section 6.1 (the simulator validates ping rate <= c / 2R).
  SonarConfig& sc = o.sonar;
  sc.ping_rate_hz = p.number("sonar/ping_rate_hz", 2.0, 0.0, 100.0, "Hz", true);
  sc.beams = p.integer("sonar/beams", sc.beams, 1, 4096);
  sc.rows = p.integer("sonar/rows", sc.rows, 1, 4096);
  sc.max_range_m = p.number("sonar/max_range_m", sc.max_range_m, 0.0, 1000.0, "m", true);
  sc.rays_per_beam = p.integer("sonar/rays_per_beam", sc.rays_per_beam, 1, 1000);
  sc.mount_tilt_deg = p.number("sonar/mount_tilt_deg", sc.mount_tilt_deg, -90.0, 90.0, "deg");
  // On the vehicle: within 2 m of the body origin (a BlueROV2 Heavy is 0.46 m long).
  const std::vector<double> mount =
      p.numbers("sonar/mount_frd_m", {sc.mount_frd.x(), sc.mount_frd.y(), sc.mount_frd.z()}, -2.0,
                2.0, 3, 3, "m");
  sc.mount_frd = {mount[0], mount[1], mount[2]};
  CameraConfig& cc = o.camera;
  cc.width = p.integer("camera/width", cc.width, 1, 8192);
  cc.height = p.integer("camera/height", cc.height, 1, 8192);
  o.frames = hrov::FrameIds::load(p);
  return o;
}

}  // namespace hrov_sim
