#include "hrov_avoidance/params.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hrov_avoidance {

namespace {
[[noreturn]] void fail(const std::string& key, double v, const std::string& need) {
  std::ostringstream os;
  os << "avoidance parameter " << key << " = " << v << ": " << need;
  throw std::invalid_argument(os.str());
}
void positive(const char* key, double v) {
  if (!std::isfinite(v) || v <= 0.0) fail(key, v, "must be a finite number > 0");
}
void nonNegative(const char* key, double v) {
  if (!std::isfinite(v) || v < 0.0) fail(key, v, "must be a finite number >= 0");
}
}  // namespace

void AvoidanceParams::validate() const {
  positive("fov_deg", fov_deg);
  if (fov_deg >= 360.0) fail("fov_deg", fov_deg, "must be < 360");
  positive("sonar_range_m", sonar_range_m);
  if (sections < 1 || sections % 2 == 0)
    fail("sections", sections, "must be a positive odd number (S5 of 9 is the heading)");
  if (static_cast<int>(bk_yaw_rate_deg_s.size()) != sections) {
    std::ostringstream os;
    os << "avoidance parameter bk_yaw_rate_deg_s has " << bk_yaw_rate_deg_s.size()
       << " entries, need one per section (" << sections << ")";
    throw std::invalid_argument(os.str());
  }
  for (double v : bk_yaw_rate_deg_s)
    if (!std::isfinite(v)) fail("bk_yaw_rate_deg_s[]", v, "must be finite");
  if (bk_membership_decimals < -1 || bk_membership_decimals > 15)
    fail("bk_membership_decimals", bk_membership_decimals, "must be -1 (exact) or 0..15");
  positive("emergency_range_m", emergency_range_m);
  positive("proximity_alert_range_m", proximity_alert_range_m);
  positive("reactive_range_m", reactive_range_m);
  positive("bk_decision_range_m", bk_decision_range_m);
  if (!(emergency_range_m <= reactive_range_m))
    fail("emergency_range_m", emergency_range_m, "must be <= reactive_range_m");
  if (!(reactive_range_m <= bk_decision_range_m))
    fail("reactive_range_m", reactive_range_m, "must be <= bk_decision_range_m");
  positive("safety_range_m", safety_range_m);
  if (safety_range_m < bk_decision_range_m)
    fail("safety_range_m", safety_range_m, "must be >= bk_decision_range_m");
  nonNegative("bk_unbounded_yaw_rate_deg_s", bk_unbounded_yaw_rate_deg_s);
  positive("reactive_gain", reactive_gain);
  nonNegative("reactive_saturation_deg_s", reactive_saturation_deg_s);
  nonNegative("reactive_unbounded_yaw_rate_deg_s", reactive_unbounded_yaw_rate_deg_s);
  nonNegative("gradual_near_yaw_rate_deg_s", gradual_near_yaw_rate_deg_s);
  nonNegative("gradual_far_yaw_rate_deg_s", gradual_far_yaw_rate_deg_s);
  nonNegative("avoidance_surge_m_s", avoidance_surge_m_s);
  nonNegative("gradual_hold_s_per_m", gradual_hold_s_per_m);
  nonNegative("gradual_align_tolerance_deg", gradual_align_tolerance_deg);
  if (gradual_align_tolerance_deg >= 180.0)
    fail("gradual_align_tolerance_deg", gradual_align_tolerance_deg, "must be < 180");
  positive("veto_range_m", veto_range_m);
  nonNegative("veto_sector_margin_deg", veto_sector_margin_deg);
  positive("veto_sector_max_deg", veto_sector_max_deg);
  if (veto_sector_max_deg > 180.0)
    fail("veto_sector_max_deg", veto_sector_max_deg, "must be <= 180");
  nonNegative("emergency_corridor_half_width_m", emergency_corridor_half_width_m);
  nonNegative("emergency_reactive_memory_s", emergency_reactive_memory_s);
  emergency_rearm.validate("avoidance parameter emergency_rearm");
  proximity_rearm.validate("avoidance parameter proximity_rearm");
  vertical.validate();
}

namespace {

double asDouble(const YAML::Node& n, const std::string& key) {
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument("avoidance parameter " + key + ": expected a number");
  }
}

bool asBool(const YAML::Node& n, const std::string& key) {
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument("avoidance parameter " + key + ": expected true/false");
  }
}

void readRule(const YAML::Node& n, const std::string& key, RearmRule& r) {
  if (!n.IsMap()) throw std::invalid_argument("avoidance parameter " + key + ": expected a map");
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    const std::string full = key + "." + k;
    if (k == "margin_m")
      r.margin_m = asDouble(kv.second, full);
    else if (k == "hold_s")
      r.hold_s = asDouble(kv.second, full);
    else if (k == "min_interval_s")
      r.min_interval_s = asDouble(kv.second, full);
    else if (k == "rearm_when_fov_empty")
      r.rearm_when_fov_empty = asBool(kv.second, full);
    else
      throw std::invalid_argument("unknown avoidance parameter " + full);
  }
}

void readVertical(const YAML::Node& n, VerticalParams& v) {
  if (!n.IsMap()) throw std::invalid_argument("avoidance parameter vertical: expected a map");
  struct D {
    const char* key;
    double* v;
  };
  const D doubles[] = {
      {"aperture_deg", &v.aperture_deg},
      {"corridor_half_width_m", &v.corridor_half_width_m},
      {"lookahead_m", &v.lookahead_m},
      {"keel_margin_m", &v.keel_margin_m},
      {"seabed_margin_m", &v.seabed_margin_m},
      {"min_depth_m", &v.min_depth_m},
      {"max_depth_m", &v.max_depth_m},
      {"step_m", &v.step_m},
      {"depth_tolerance_m", &v.depth_tolerance_m},
      {"clear_confirm_s", &v.clear_confirm_s},
      {"vertical_cost_per_m", &v.vertical_cost_per_m},
      {"around_unknown_penalty_m", &v.around_unknown_penalty_m},
      {"pass_beyond_m", &v.pass_beyond_m},
      {"pass_surge_m_s", &v.pass_surge_m_s},
      {"layer_half_height_m", &v.layer_half_height_m},
      {"standoff_m", &v.standoff_m},
  };
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    const std::string full = "vertical." + k;
    if (k == "enabled") {
      v.enabled = asBool(kv.second, full);
      continue;
    }
    bool done = false;
    for (const D& d : doubles)
      if (k == d.key) {
        *d.v = asDouble(kv.second, full);
        done = true;
        break;
      }
    if (!done) throw std::invalid_argument("unknown avoidance parameter " + full);
  }
}

AvoidanceParams fromNode(YAML::Node root) {
  if (root.IsMap()) {
    if (root["section_6_3_avoidance"])
      root = root["section_6_3_avoidance"];
    else if (root["avoidance"])
      root = root["avoidance"];
  }
  AvoidanceParams p;
  if (root.IsNull()) {
    p.validate();
    return p;
  }
  if (!root.IsMap()) throw std::invalid_argument("avoidance parameters: expected a YAML map");
  struct D {
    const char* key;
    double* v;
  };
  const D doubles[] = {
      {"fov_deg", &p.fov_deg},
      {"sonar_range_m", &p.sonar_range_m},
      {"bk_decision_range_m", &p.bk_decision_range_m},
      {"reactive_range_m", &p.reactive_range_m},
      {"emergency_range_m", &p.emergency_range_m},
      {"proximity_alert_range_m", &p.proximity_alert_range_m},
      {"bk_unbounded_yaw_rate_deg_s", &p.bk_unbounded_yaw_rate_deg_s},
      {"reactive_gain", &p.reactive_gain},
      {"reactive_saturation_deg_s", &p.reactive_saturation_deg_s},
      {"reactive_unbounded_yaw_rate_deg_s", &p.reactive_unbounded_yaw_rate_deg_s},
      {"gradual_near_yaw_rate_deg_s", &p.gradual_near_yaw_rate_deg_s},
      {"gradual_far_yaw_rate_deg_s", &p.gradual_far_yaw_rate_deg_s},
      {"avoidance_surge_m_s", &p.avoidance_surge_m_s},
      {"gradual_hold_s_per_m", &p.gradual_hold_s_per_m},
      {"gradual_align_tolerance_deg", &p.gradual_align_tolerance_deg},
      {"safety_range_m", &p.safety_range_m},
      {"veto_range_m", &p.veto_range_m},
      {"veto_sector_margin_deg", &p.veto_sector_margin_deg},
      {"veto_sector_max_deg", &p.veto_sector_max_deg},
      {"emergency_corridor_half_width_m", &p.emergency_corridor_half_width_m},
      {"emergency_reactive_memory_s", &p.emergency_reactive_memory_s},
  };
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    bool done = false;
    for (const D& d : doubles) {
      if (k == d.key) {
        *d.v = asDouble(kv.second, k);
        done = true;
        break;
      }
    }
    if (done) continue;
    if (k == "sections" || k == "bk_membership_decimals") {
      const double v = asDouble(kv.second, k);
      if (v != std::floor(v) || std::fabs(v) > 1e6) fail(k, v, "must be an integer");
      (k == "sections" ? p.sections : p.bk_membership_decimals) = static_cast<int>(v);
    } else if (k == "bk_yaw_rate_deg_s") {
      if (!kv.second.IsSequence())
        throw std::invalid_argument("avoidance parameter bk_yaw_rate_deg_s: expected a list");
      p.bk_yaw_rate_deg_s.clear();
      for (const auto& e : kv.second) p.bk_yaw_rate_deg_s.push_back(asDouble(e, k + "[]"));
    } else if (k == "outside_fov_direct") {
      p.outside_fov_direct = asBool(kv.second, k);
    } else if (k == "near_turn_latch") {
      p.near_turn_latch = asBool(kv.second, k);
    } else if (k == "emergency_corridor") {
      p.emergency_corridor = asBool(kv.second, k);
    } else if (k == "emergency_rearm") {
      readRule(kv.second, k, p.emergency_rearm);
    } else if (k == "proximity_rearm") {
      readRule(kv.second, k, p.proximity_rearm);
    } else if (k == "vertical") {
      readVertical(kv.second, p.vertical);
    } else if (k == "worked_example") {
      // thesis_tables.yaml test data; not a parameter
    } else {
      throw std::invalid_argument("unknown avoidance parameter " + k);
    }
  }
  p.validate();
  return p;
}

}  // namespace

AvoidanceParams paramsFromYamlString(const std::string& text) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("avoidance parameters: YAML parse error: ") + e.what());
  }
  return fromNode(n);
}

AvoidanceParams paramsFromYamlFile(const std::string& path) {
  YAML::Node n;
  try {
    n = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::invalid_argument("avoidance parameters: cannot read file " + path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("avoidance parameters: YAML parse error in " + path + ": " +
                                e.what());
  }
  return fromNode(n);
}

}  // namespace hrov_avoidance
