// Where the wall time of a lockstep tick goes (issue 18): for each thing the simulator waits
// for (the thruster command, each lockstep participant, the tether's wrench, the operator's
// commands), the wall time from the start of the tick (the simulator publishing /clock) to the
// moment it was in; plus the simulator's own phases. Collected over a run, summarised at its
// end (median, 90th / 99th percentile, mean, how often each one was the last to answer).
// ROS-free: the simulator nodelet (src/ros/sim_nodelet.cpp) feeds it wall-clock seconds.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace hrov_sim {

class TickProfile {
 public:
  // A tick starts: what is waited for in it (each named once, in this order in the summary).
  void beginTick(double wall_s);
  // `name` is in for the current tick at wall_s (only its first report of a tick counts).
  void arrived(const std::string& name, double wall_s);
  // The tick's wait is over at wall_s (the simulator's thread woke up); the last arrival is
  // the tick's critical path.
  void endWait(double wall_s);
  // A phase of the simulator's own (stepping, publishing) that took `seconds`.
  void phase(const std::string& name, double seconds);

  struct Row {
    std::string name;
    std::size_t count = 0;
    double median_s = 0, p90_s = 0, p99_s = 0, mean_s = 0;
    std::size_t last = 0;     // ticks at which it arrived last (the others were in before it)
    double last_total_s = 0;  // the summed waits of those ticks: its share of the critical path
  };
  // One row per name, arrivals first (in the order first seen), then "wait" (tick start to
  // wake-up), "wake" (last arrival to wake-up) and the phases.
  std::vector<Row> rows() const;
  std::size_t ticks() const { return ticks_; }
  // The rows as a fixed-width table (milliseconds), for the log at the end of a run.
  std::string table() const;
  // The same as JSON, for scripts (the simulator's ~tick_profile_path, run_scenario's
  // tick_profile.json): {"ticks": N, "rows": [{"name", "count", "median_ms", "p90_ms",
  // "p99_ms", "mean_ms", "last", "last_s"}, ...]}.
  std::string json() const;

 private:
  static Row summarise(const std::string& name, std::vector<float> v);
  std::vector<std::string> order_;
  std::map<std::string, std::vector<float>> lat_, phases_;
  std::vector<std::string> phase_order_;
  std::map<std::string, std::size_t> last_;
  std::map<std::string, double> last_total_;
  std::map<std::string, bool> in_;  // arrived in the current tick
  std::vector<float> wait_, wake_;
  double tick_start_ = 0, last_arrival_ = 0;
  std::string last_name_;
  bool open_ = false;
  std::size_t ticks_ = 0;
};

}  // namespace hrov_sim
