#include "hrov_tether/ros/nodelet_options.h"

#include <yaml-cpp/yaml.h>

#include <vector>

namespace hrov_tether {

TetherNodeOptions readTetherOptions(hrov::ParamLoader& p) {
  TetherNodeOptions o;
  o.config_file = p.text("config_file", o.config_file);
  o.world_file = p.text("world_file", o.world_file);
  o.sim_namespace = p.text("sim_namespace", o.sim_namespace);
  o.lockstep_participant = p.text("lockstep_participant", o.lockstep_participant);
  o.emergency_source =
      p.choice("emergency_source", o.emergency_source, {"", "measured", "estimated"});
  o.estimate_topic = p.text("estimate_topic", o.estimate_topic);
  if (o.estimate_topic.empty()) p.fail("~estimate_topic is empty");
  o.frames = hrov::FrameIds::load(p);
  // The method file has its own validator (unknown keys, types and bounds, naming file and key).
  try {
    if (!o.config_file.empty()) o.config = loadTetherConfigFile(o.config_file);
    if (!o.emergency_source.empty()) {
      o.config.node.emergency_source = o.emergency_source;
      o.config.node.validate();
    }
  } catch (const std::exception& e) {
    p.fail(std::string("~config_file: ") + e.what());
  }
  // Ship end (5.22): the world's support ship at the surface (or node.ship_depth_m).
  o.ship_ned = Eigen::Vector3d(0.0, 0.0, o.config.node.ship_depth_m);
  if (!o.world_file.empty()) {
    try {
      const YAML::Node w = YAML::LoadFile(o.world_file);
      if (const YAML::Node s = w["support_ship"]) {
        o.ship_ned.x() = s["north"] ? s["north"].as<double>() : 0.0;
        o.ship_ned.y() = s["east"] ? s["east"].as<double>() : 0.0;
      }
    } catch (const std::exception& e) {
      p.fail("~world_file '" + o.world_file + "': support_ship: " + e.what());
    }
  }
  return o;
}

namespace {

// A 4-vector (surge, sway, heave, yaw) of positive numbers up to hi.
Eigen::VectorXd positive4(hrov::ParamLoader& p, const std::string& key, const Eigen::Vector4d& def,
                          double hi, const std::string& unit) {
  const std::vector<double> v =
      p.numbers(key, std::vector<double>(def.data(), def.data() + 4), 0.0, hi, 4, 4, unit);
  Eigen::Vector4d out = def;
  if (v.size() != 4) return out;  // already reported
  for (size_t i = 0; i < 4; ++i) {
    if (!(v[i] > 0.0))
      p.fail("~" + key + "[" + std::to_string(i) + "] = " + std::to_string(v[i]) + " must be > 0");
    out[static_cast<int>(i)] = v[i];
  }
  return out;
}

}  // namespace

ForceObserverOptions readForceObserverOptions(hrov::ParamLoader& p) {
  ForceObserverOptions o;
  // The vehicle's own model (Table 2.2, section 2.5; keys and units as in sim.yaml's vehicle:).
  hrov_sim::VehicleParams& vp = o.vehicle;
  struct Key {
    const char* name;
    double* field;
    const char* unit;
  };
  const Key keys[] = {{"mass_kg", &vp.m, "kg"},
                      {"iz_kg_m2", &vp.iz, "kg m^2"},
                      {"x_udot_kg", &vp.x_udot, "kg"},
                      {"y_vdot_kg", &vp.y_vdot, "kg"},
                      {"z_wdot_kg", &vp.z_wdot, "kg"},
                      {"n_rdot_kg_m2", &vp.n_rdot, "kg m^2"},
                      {"x_u_kg_s", &vp.x_u, "kg/s"},
                      {"y_v_kg_s", &vp.y_v, "kg/s"},
                      {"z_w_kg_s", &vp.z_w, "kg/s"},
                      {"n_r_kg_m_s", &vp.n_r, "kg m/s"},
                      {"x_uu_kg_m", &vp.x_uu, "kg/m"},
                      {"y_vv_kg_m", &vp.y_vv, "kg/m"},
                      {"z_ww_kg_m", &vp.z_ww, "kg/m"},
                      {"n_rr_kg_m", &vp.n_rr, "kg m"},
                      {"net_weight_n", &vp.net_weight_n, "N"}};
  for (const Key& k : keys)
    *k.field = p.number(std::string("vehicle/") + k.name, *k.field, -1e4, 1e4, k.unit);
  vp.linear = p.flag("vehicle/linear_model", vp.linear);
  hrov::ThrusterCurve& c = o.layout.curve;
  c.k_forward = p.number("thrusters/k_forward_n_rpm2", c.k_forward, 1e-9, 1e-3, "N/rpm^2");
  c.k_reverse = p.number("thrusters/k_reverse_n_rpm2", c.k_reverse, 1e-9, 1e-3, "N/rpm^2");
  c.max_rpm = p.number("thrusters/max_rpm", c.max_rpm, 1.0, 1e5, "rpm");
  c.time_constant_s = p.number("thrusters/time_constant_s", c.time_constant_s, 0.0, 10.0, "s");
  ForceObserverParams& op = o.observer;
  op.velocity_process_noise = positive4(p, "observer/velocity_process_noise",
                                        Eigen::Vector4d::Constant(1e-6), 1e3, "(m/s)^2/s");
  op.disturbance_process_noise = positive4(p, "observer/disturbance_process_noise",
                                           Eigen::Vector4d(20, 20, 20, 2), 1e8, "N^2/s");
  op.velocity_measurement_sigma = positive4(p, "observer/velocity_measurement_sigma",
                                            Eigen::Vector4d(0.01, 0.01, 0.01, 0.002), 10.0, "m/s");
  op.initial_disturbance_sigma =
      positive4(p, "observer/initial_disturbance_sigma", Eigen::Vector4d(50, 50, 50, 10), 1e5, "N");
  o.thrust_substep_s = p.number("observer/thrust_substep_s", o.thrust_substep_s, 1e-4, 0.1, "s");
  o.max_gap_s = p.number("observer/max_gap_s", o.max_gap_s, 0.01, 1.0, "s");
  o.nav_topic = p.text("nav_topic", o.nav_topic);
  o.command_topic = p.text("command_topic", o.command_topic);
  o.output_topic = p.text("output_topic", o.output_topic);
  if (o.nav_topic.empty()) p.fail("~nav_topic is empty");
  if (o.command_topic.empty()) p.fail("~command_topic is empty");
  if (o.output_topic.empty()) p.fail("~output_topic is empty");
  o.lockstep_participant = p.text("lockstep_participant", o.lockstep_participant);
  o.frames = hrov::FrameIds::load(p);
  // Weakened thrusters from the model residual (issue 19, thruster_residual.h).
  ThrusterResidualParams& rp = o.residual;
  const std::string r = "thruster_residual/";
  o.residual_enabled = p.flag(r + "enabled", o.residual_enabled);
  rp.window_s = p.number(r + "window_s", rp.window_s, 1.0, 600.0, "s");
  rp.eval_period_s = p.number(r + "eval_period_s", rp.eval_period_s, 0.01, 600.0, "s");
  rp.min_loss = p.number(r + "min_loss", rp.min_loss, 0.05, 0.99);
  rp.max_loss = p.number(r + "max_loss", rp.max_loss, 0.06, 3.0);
  rp.min_excitation_n = p.number(r + "min_excitation_n", rp.min_excitation_n, 1e-3, 1e3, "N");
  rp.min_explained = p.number(r + "min_explained", rp.min_explained, 1e-3, 1.0);
  rp.max_other_loss = p.number(r + "max_other_loss", rp.max_other_loss, 0.0, 0.99);
  rp.min_z = p.number(r + "min_z", rp.min_z, 0.0, 1e3);
  rp.min_condition = p.number(r + "min_condition", rp.min_condition, 1e-12, 0.999);
  rp.hold_s = p.number(r + "hold_s", rp.hold_s, 0.0, 600.0, "s");
  const char* sigma_keys[3] = {"sigma_surge_n", "sigma_sway_n", "sigma_yaw_n_m"};
  const char* sigma_units[3] = {"N", "N", "N m"};
  for (int k = 0; k < 3; ++k)
    rp.sigma(k) = p.number(r + sigma_keys[k], rp.sigma(k), 1e-3, 1e3, sigma_units[k]);
  // the cross-field bounds (eval period within the window, max_loss above min_loss, ...)
  const std::string bad = rp.check();
  if (!bad.empty()) p.fail("~thruster_residual/" + bad);
  return o;
}

}  // namespace hrov_tether
