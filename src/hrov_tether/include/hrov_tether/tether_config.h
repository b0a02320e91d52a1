// Loader of the tether configuration file (config/tether.yaml), ROS-free (yaml-cpp).
//
// The file has the sections cable, environment, integration, vehicle, ship, emergency, startup
// and node (see config/tether.yaml for every key, its unit and where it comes from). Every key is
// optional (the default is TetherParams' / EmergencyConfig's, i.e. Table 5.1 and section 7.1.5);
// an unknown key, a value of the wrong type or a value that fails validation is an error whose
// message names the file and the key (e.g. "tether.yaml: cable.length_m: must be a number").
#pragma once

#include "hrov_tether/emergency_detector.h"
#include "hrov_tether/tether_cable.h"
#include "hrov_tether/tether_params.h"

#include <stdexcept>
#include <string>

namespace hrov_tether {

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& what) : std::runtime_error(what) {}
};

/// How the cable gets to rest at t = 0 (see TetherCable::initializeFast and README).
struct StartupOptions {
  // "relax": static solve without the current (Newton, fast), then damped dynamic relaxation with
  // the current until the nodes are at rest, then a Newton polish with the current.
  // "static": the full static solve with the current ramped by continuation (slower).
  std::string method = "relax";
  double max_relax_time_s = 300.0;  // simulated time of the damped relaxation, upper bound
  double relax_damping_1_s = 0.5;   // mass-proportional damping during the relaxation only
  double rest_velocity_m_s = 1e-4;  // max |e_dot| at which the cable counts as at rest
  void validate() const;            // throws ConfigError naming the field
};

/// Settings of the ROS nodelet that are not physics (kept here so the whole configuration of the
/// tether lives in one documented file).
struct NodeSettings {
  double shape_period_s = 0.5;           // cable shape (marker, path) publication period, sim s
  int shape_points_per_element = 10;     // samples per element in the published shape
  std::string inflow_source = "config";  // "config": environment.inflow_m_s; "sim": the simulator's
                                         // mean current (param /sim/current/mean_ned_m_s)
  double ship_depth_m = 0.0;             // depth of the ship end of the cable (NED z), m
  double alert_timeout_s = 5.0;          // no /hrov/alerts echo within this: alert refused, re-arm
  // Input of the tension emergency (issue 15): "measured" = the cable force at the vehicle (a load
  // cell; here the ANCF wrench), "estimated" = the sensorless estimate of ForceObserverNodelet
  // (/hrov/tether/force_estimate), no load cell needed.
  std::string emergency_source = "measured";
  void validate() const;
};

struct TetherConfig {
  TetherParams cable;
  EmergencyConfig emergency;
  StartupOptions startup;
  NodeSettings node;
};

/// Parses YAML text; `source` names it in error messages. Validates everything.
TetherConfig parseTetherConfig(const std::string& yaml_text,
                               const std::string& source = "<string>");
/// Reads and parses a file. Throws ConfigError (also when the file cannot be read).
TetherConfig loadTetherConfigFile(const std::string& path);

}  // namespace hrov_tether
