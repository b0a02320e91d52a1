// Fault injection (issue 19; thesis section 8.1, last item): thruster, sensor and link faults
// with a start time and a duration (or permanent), applied by the simulator to what the
// vehicle sees. ROS-free. A scenario lists them under `faults:` (hrov_bringup/scenarios), the
// topic /sim/faults/inject adds one at run time, and /sim/faults marks each start and end in
// the bag.
//
//   faults:
//     - {kind: stopped,  target: t3_rear_starboard, start_s: 60, permanent: true}
//     - {kind: weakened, target: t1_front_starboard, start_s: 10, duration_s: 30, fraction: 0.5}
//     - {kind: reversed, target: t2_front_port, start_s: 10, duration_s: 5}
//     - {kind: dropout,  target: dvl,   start_s: 30, duration_s: 60}     # no DVL message at all
//     - {kind: invalid,  target: dvl,   start_s: 30, duration_s: 60}     # messages, no bottom lock
//     - {kind: stuck,    target: depth, start_s: 12, permanent: true}    # repeats its last value
//     - {kind: bias,     target: depth, start_s: 12, duration_s: 20, bias_m: 1.5}
//     - {kind: drift,    target: ahrs,  start_s: 12, duration_s: 60, rate_deg_s: 0.5}
//     - {kind: outliers, target: usbl,  start_s: 20, duration_s: 60, magnitude_m: 25, probability:
//     0.3}
//     - {kind: dropout,  target: usbl,  start_s: 20, duration_s: 30}
//     - {kind: loss,     target: link,  start_s: 30, duration_s: 40, probability: 0.9}
//
// Thruster faults: `stopped` (the motor does not turn: 0 RPM, 0 thrust), `weakened` (turns at
// the commanded RPM but gives `fraction` of the thrust: a fouled or chipped propeller),
// `reversed` (turns the wrong way: the ESC reports -RPM and the thrust is reversed). The ESC's
// RPM telemetry (/hrov/thrusters/rpm) reports what the motor does.
// The link: `loss` raises the acoustic modem link's packet loss rate to `probability` (1 = a
// blackout, as the modem config's blackouts_s). The simulator does not apply it itself: the
// modem emulator (hrov_comms AcousticLinkNodelet) takes it from the mark on /sim/faults, from
// the tick of the mark on (so a fault injected on /sim/faults/inject works the same way).
// A malformed list is refused whole: FaultError names the entry, the key, its value, the bound
// and the line.
#pragma once
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "hrov_sim/sensors.h"
#include "hrov_sim/thrusters.h"

namespace YAML {
class Node;
}

namespace hrov_sim {

struct FaultError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Fault {
  std::string kind;  // stopped, weakened, reversed, dropout, invalid, stuck, bias, drift, outliers
  std::string target;  // a thruster name of the layout, or dvl, depth, ahrs, usbl, link
  double start_s = 0.0;
  double duration_s = std::numeric_limits<double>::infinity();  // infinity = permanent
  double fraction = 0.5;      // weakened: thrust fraction in [0, 1)
  double bias_m = 1.0;        // depth bias step, m, 0 < |bias| <= 100
  double rate_deg_s = 0.5;    // AHRS heading drift, deg/s, 0 < |rate| <= 10
  double magnitude_m = 25.0;  // USBL outlier displacement, m, [20, 1000]
  double probability = 1.0;   // USBL: fraction of the fixes made outliers; link: loss rate; (0, 1]

  bool permanent() const { return !(duration_s < std::numeric_limits<double>::infinity()); }
  double end() const { return start_s + duration_s; }
  bool activeAt(double t) const { return t + 1e-9 >= start_s && t + 1e-9 < end(); }
  std::string describe() const;  // "stopped t3_rear_starboard at 60 s, permanent"
  // Throws FaultError naming the key, its value and the bound (what: "faults[2]").
  void validate(const std::vector<std::string>& thrusters, const std::string& what) const;
};

// The kinds each target takes.
std::vector<std::string> faultKindsFor(const std::string& target,
                                       const std::vector<std::string>& thrusters);

// The `faults:` list of a scenario file (absent: none). Throws FaultError with the line.
std::vector<Fault> loadFaultsFromFile(const std::string& path,
                                      const std::vector<std::string>& thrusters);
std::vector<Fault> parseFaults(const YAML::Node& list, const std::vector<std::string>& thrusters);

// A start or end of a fault, for the bag.
struct FaultMark {
  double t;
  bool start;
  Fault fault;
};

// Applies the faults to the sensors and reports their starts and ends. Its own random stream
// (seeded), so a run without faults draws exactly the numbers it drew before.
class FaultInjector {
 public:
  FaultInjector(std::vector<Fault> faults, const std::vector<std::string>& thrusters,
                unsigned seed);
  // Adds one at run time (validated; throws FaultError). A start in the past starts now.
  void add(Fault f, double now);
  const std::vector<Fault>& faults() const { return faults_; }
  bool empty() const { return faults_.empty(); }

  std::vector<ThrusterFaultState> thrusterStates(double t) const;
  bool dvlDropped(double t) const;
  void applyDvl(double t, DvlMeasurement& m) const;
  void applyDepth(double t, double& depth);
  void applyAhrs(double t, AhrsMeasurement& m) const;
  void applyUsbl(const std::vector<UsblMeasurement>& in, const Eigen::Vector3d& ship,
                 std::vector<UsblMeasurement>& out);
  // Starts and ends since the last call (in time order).
  std::vector<FaultMark> marks(double t);

 private:
  bool active(double t, const char* target, const char* kind, const Fault** which = nullptr) const;
  std::vector<Fault> faults_;
  std::vector<std::string> thrusters_;
  std::vector<int> started_, ended_;
  std::vector<double> stuck_value_;  // per fault: the depth it repeats (NaN until it starts)
  double last_depth_ = 0.0;
  std::mt19937_64 rng_;
};

}  // namespace hrov_sim
