// Watch of the mode machine by the vehicle side (issue 14: a SIGKILLed hrov_fsm left /hrov/mode
// without a publisher while the simulator and control kept going on the last mode). Not in the
// thesis, whose mode machine (ch. 3) and references selection (Fig. 7.1) assume both run: an
// addition in the spirit of its stop-and-ask alerts (the vehicle stops, the operator is told).
//
// hrov_fsm publishes a heartbeat at a fixed wall-clock period (/hrov/fsm/heartbeat). The
// references selection (the gate in front of the inner loops, a process of its own with
// use_nodelets:=false) feeds each heartbeat to beat() and calls check() periodically. Once a
// first heartbeat has been seen, a gap longer than timeout_s means the mode machine is gone
// (killed, crashed or hung): check() reports kLost once, the selection holds the vehicle (STOP)
// and raises the alert. A later heartbeat makes check() report kRecovered once.
//
// Wall clock, not simulated time: at rtf 0 simulated time may run many times faster than a
// loaded machine schedules the fsm's process, and a sim-time heartbeat would then stop the
// vehicle for nothing. Before the first heartbeat nothing is reported (the nodes start in any
// order and a nodelet manager may take seconds to load the fsm).
#pragma once

namespace hrov_fsm {

class ModeWatch {
 public:
  enum class Change { kNone, kLost, kRecovered };
  // Throws std::invalid_argument unless 0 < timeout_s <= 60.
  explicit ModeWatch(double timeout_s);
  void beat(double now);
  Change check(double now);
  bool lost() const { return lost_; }
  bool seen() const { return seen_; }
  // Age of the last heartbeat at now (infinite before the first one).
  double age(double now) const;
  double timeout() const { return timeout_; }

 private:
  double timeout_;
  double last_ = 0;
  bool seen_ = false, lost_ = false, recovered_ = false;
};

}  // namespace hrov_fsm
