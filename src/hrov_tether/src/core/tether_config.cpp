#include "hrov_tether/tether_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace hrov_tether {

namespace {

class Reader {
 public:
  explicit Reader(std::string source) : src_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ConfigError(src_ + ": " + key + ": " + what);
  }

  // Checks that `node` (a section) is a mapping with only the given keys.
  void onlyKeys(const YAML::Node& node, const std::string& where,
                const std::set<std::string>& keys) const {
    if (!node.IsMap()) fail(where, "must be a mapping");
    for (const auto& kv : node) {
      const std::string k = kv.first.as<std::string>();
      if (!keys.count(k)) {
        std::string list;
        for (const auto& a : keys) list += (list.empty() ? "" : ", ") + a;
        fail(where.empty() ? k : where + "." + k, "unknown key (expected one of: " + list + ")");
      }
    }
  }

  void number(const YAML::Node& sec, const std::string& where, const char* key, double* out) const {
    const YAML::Node n = sec[key];
    if (!n) return;
    const std::string name = where + "." + key;
    if (!n.IsScalar()) fail(name, "must be a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(name, "must be a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(name, "must be finite");
    *out = v;
  }

  void integer(const YAML::Node& sec, const std::string& where, const char* key, int* out) const {
    const YAML::Node n = sec[key];
    if (!n) return;
    const std::string name = where + "." + key;
    double v = 0;
    number(sec, where, key, &v);
    if (std::floor(v) != v || std::abs(v) > 1e9)
      fail(name, "must be an integer, got " + n.Scalar());
    *out = static_cast<int>(v);
  }

  void boolean(const YAML::Node& sec, const std::string& where, const char* key, bool* out) const {
    const YAML::Node n = sec[key];
    if (!n) return;
    try {
      *out = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(where + "." + key, "must be true or false");
    }
  }

  void string(const YAML::Node& sec, const std::string& where, const char* key,
              std::string* out) const {
    const YAML::Node n = sec[key];
    if (!n) return;
    if (!n.IsScalar()) fail(where + "." + key, "must be a string");
    *out = n.Scalar();
  }

  void vec3(const YAML::Node& sec, const std::string& where, const char* key,
            Eigen::Vector3d* out) const {
    const YAML::Node n = sec[key];
    if (!n) return;
    const std::string name = where + "." + key;
    if (!n.IsSequence() || n.size() != 3) fail(name, "must be a list of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      try {
        v[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(name + "[" + std::to_string(i) + "]", "must be a number");
      }
      if (!std::isfinite(v[i])) fail(name + "[" + std::to_string(i) + "]", "must be finite");
    }
    *out = v;
  }

 private:
  std::string src_;
};

}  // namespace

void StartupOptions::validate() const {
  if (method != "relax" && method != "static")
    throw ConfigError("startup.method must be 'relax' or 'static', got '" + method + "'");
  if (!(max_relax_time_s > 0.0) || !std::isfinite(max_relax_time_s))
    throw ConfigError("startup.max_relax_time_s must be > 0");
  if (!(relax_damping_1_s > 0.0) || !std::isfinite(relax_damping_1_s))
    throw ConfigError("startup.relax_damping_1_s must be > 0");
  if (!(rest_velocity_m_s > 0.0) || !std::isfinite(rest_velocity_m_s))
    throw ConfigError("startup.rest_velocity_m_s must be > 0");
}

void NodeSettings::validate() const {
  if (!(shape_period_s > 0.0) || !std::isfinite(shape_period_s))
    throw ConfigError("node.shape_period_s must be > 0");
  if (shape_points_per_element < 1 || shape_points_per_element > 100)
    throw ConfigError("node.shape_points_per_element must be in [1, 100]");
  if (inflow_source != "config" && inflow_source != "sim")
    throw ConfigError("node.inflow_source must be 'config' or 'sim', got '" + inflow_source + "'");
  if (!std::isfinite(ship_depth_m)) throw ConfigError("node.ship_depth_m must be finite");
  if (emergency_source != "measured" && emergency_source != "estimated")
    throw ConfigError("node.emergency_source must be 'measured' or 'estimated', got '" +
                      emergency_source + "'");
  if (!(alert_timeout_s > 0.0) || !std::isfinite(alert_timeout_s))
    throw ConfigError("node.alert_timeout_s must be > 0");
}

TetherConfig parseTetherConfig(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": YAML syntax error: " + e.what());
  }
  TetherConfig c;
  if (root.IsNull()) return c;  // empty file: all defaults
  Reader r(source);
  r.onlyKeys(
      root, "",
      {"cable", "environment", "integration", "vehicle", "ship", "emergency", "startup", "node"});
  TetherParams& p = c.cable;
  if (const YAML::Node s = root["cable"]) {
    r.onlyKeys(s, "cable",
               {"length_m",
                "diameter_m",
                "density_kg_m3",
                "youngs_modulus_Pa",
                "area_m2",
                "area_moment_m4",
                "breaking_strain",
                "elements",
                "element_grading",
                "sag_refinement",
                "adaptive_mesh",
                "adaptive_reference_elements",
                "adaptive_turn_share",
                "adaptive_min_element_m",
                "adaptive_check_period_s",
                "adaptive_remesh_ratio",
                "adaptive_max_node_move_m",
                "end_condition",
                "axial_strain",
                "drag_law",
                "cd_normal",
                "cd_axial"});
    r.number(s, "cable", "length_m", &p.length_m);
    r.number(s, "cable", "diameter_m", &p.diameter_m);
    r.number(s, "cable", "density_kg_m3", &p.density_kg_m3);
    r.number(s, "cable", "youngs_modulus_Pa", &p.youngs_modulus_Pa);
    r.number(s, "cable", "area_m2", &p.area_m2);
    r.number(s, "cable", "area_moment_m4", &p.area_moment_m4);
    r.number(s, "cable", "breaking_strain", &p.breaking_strain);
    r.integer(s, "cable", "elements", &p.elements);
    r.number(s, "cable", "element_grading", &p.element_grading);
    r.number(s, "cable", "sag_refinement", &p.sag_refinement);
    r.boolean(s, "cable", "adaptive_mesh", &p.adaptive_mesh);
    r.integer(s, "cable", "adaptive_reference_elements", &p.adaptive_reference_elements);
    r.number(s, "cable", "adaptive_turn_share", &p.adaptive_turn_share);
    r.number(s, "cable", "adaptive_min_element_m", &p.adaptive_min_element_m);
    r.number(s, "cable", "adaptive_check_period_s", &p.adaptive_check_period_s);
    r.number(s, "cable", "adaptive_remesh_ratio", &p.adaptive_remesh_ratio);
    r.number(s, "cable", "adaptive_max_node_move_m", &p.adaptive_max_node_move_m);
    std::string word;
    if (s["end_condition"]) {
      r.string(s, "cable", "end_condition", &word);
      if (!parseEndCondition(word, &p.end_condition))
        r.fail("cable.end_condition", "must be 'pinned' or 'clamped' (5.22), got '" + word + "'");
    }
    if (s["axial_strain"]) {
      r.string(s, "cable", "axial_strain", &word);
      if (!parseAxialStrain(word, &p.axial_strain))
        r.fail("cable.axial_strain", "must be 'engineering' or 'green' (5.3), got '" + word + "'");
    }
    if (s["drag_law"]) {
      r.string(s, "cable", "drag_law", &word);
      if (!parseDragLaw(word, &p.drag_law))
        r.fail("cable.drag_law",
               "must be 'thesis' ((5.6)-(5.12)) or 'constant_coefficients' (MoorDyn's), got '" +
                   word + "'");
    }
    r.number(s, "cable", "cd_normal", &p.cd_normal);
    r.number(s, "cable", "cd_axial", &p.cd_axial);
  }
  if (const YAML::Node s = root["environment"]) {
    r.onlyKeys(s, "environment",
               {"water_density_kg_m3", "gravity_m_s2", "inflow_m_s", "kinematic_viscosity_m2_s",
                "added_mass_coefficient", "enable_drag", "enable_weight"});
    r.number(s, "environment", "water_density_kg_m3", &p.water_density_kg_m3);
    r.number(s, "environment", "gravity_m_s2", &p.gravity_m_s2);
    r.vec3(s, "environment", "inflow_m_s", &p.inflow_m_s);
    r.number(s, "environment", "kinematic_viscosity_m2_s", &p.kinematic_viscosity_m2_s);
    r.number(s, "environment", "added_mass_coefficient", &p.added_mass_coefficient);
    r.boolean(s, "environment", "enable_drag", &p.enable_drag);
    r.boolean(s, "environment", "enable_weight", &p.enable_weight);
  }
  if (const YAML::Node s = root["integration"]) {
    r.onlyKeys(s, "integration",
               {"dt_s", "axial_damping_s", "mass_refresh_steps", "reynolds_floor"});
    r.number(s, "integration", "dt_s", &p.dt_s);
    r.number(s, "integration", "axial_damping_s", &p.axial_damping_s);
    r.integer(s, "integration", "mass_refresh_steps", &p.mass_refresh_steps);
    r.number(s, "integration", "reynolds_floor", &p.reynolds_floor);
  }
  if (const YAML::Node s = root["vehicle"]) {
    r.onlyKeys(s, "vehicle", {"attachment_body_m"});
    r.vec3(s, "vehicle", "attachment_body_m", &p.attachment_body_m);
  }
  if (const YAML::Node s = root["ship"]) {
    r.onlyKeys(s, "ship", {"slope"});
    r.vec3(s, "ship", "slope", &p.ship_slope);
  }
  if (const YAML::Node s = root["emergency"]) {
    r.onlyKeys(s, "emergency", {"threshold_N", "rearm_fraction", "rearm_hold_s"});
    r.number(s, "emergency", "threshold_N", &c.emergency.threshold_N);
    r.number(s, "emergency", "rearm_fraction", &c.emergency.rearm_fraction);
    r.number(s, "emergency", "rearm_hold_s", &c.emergency.rearm_hold_s);
  }
  if (const YAML::Node s = root["startup"]) {
    r.onlyKeys(s, "startup",
               {"method", "max_relax_time_s", "relax_damping_1_s", "rest_velocity_m_s"});
    r.string(s, "startup", "method", &c.startup.method);
    r.number(s, "startup", "max_relax_time_s", &c.startup.max_relax_time_s);
    r.number(s, "startup", "relax_damping_1_s", &c.startup.relax_damping_1_s);
    r.number(s, "startup", "rest_velocity_m_s", &c.startup.rest_velocity_m_s);
  }
  if (const YAML::Node s = root["node"]) {
    r.onlyKeys(s, "node",
               {"shape_period_s", "shape_points_per_element", "inflow_source", "ship_depth_m",
                "alert_timeout_s", "emergency_source"});
    r.number(s, "node", "shape_period_s", &c.node.shape_period_s);
    r.integer(s, "node", "shape_points_per_element", &c.node.shape_points_per_element);
    r.string(s, "node", "inflow_source", &c.node.inflow_source);
    r.number(s, "node", "ship_depth_m", &c.node.ship_depth_m);
    r.number(s, "node", "alert_timeout_s", &c.node.alert_timeout_s);
    r.string(s, "node", "emergency_source", &c.node.emergency_source);
  }
  try {
    c.cable.validate();
  } catch (const ParameterError& e) {
    throw ConfigError(source + ": " + e.what());
  }
  try {
    c.emergency.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source + ": " + e.what());
  }
  try {
    c.startup.validate();
    c.node.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(source + ": " + e.what());
  }
  return c;
}

TetherConfig loadTetherConfigFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ConfigError("cannot read tether configuration file '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string name =
      path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  return parseTetherConfig(ss.str(), name);
}

}  // namespace hrov_tether
