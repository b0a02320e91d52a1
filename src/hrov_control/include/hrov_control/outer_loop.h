// Outer loops (thesis section 2.8): waypoint go-to and path following along lines and arcs
// with a virtual target, giving surge, yaw and depth references to the inner loops.
//
// Path-following law: line-of-sight guidance towards a virtual target that moves along the
// path (Breivik & Fossen's LOS with the along-track virtual-target dynamics of Lapierre et
// al.). With e = R(psi_p)^T (p - p_t) = [s1, y1] the along/cross-track errors in the path's
// Serret-Frenet frame at the target:
//   target speed   s_dot = max(0, U cos(chi - psi_p) + k_s s1)
//   course         chi_d = psi_p + atan(-y1 / Delta)
//   heading ref    psi_d = chi_d - beta,   beta = atan2(v, u) (sideslip, low-passed)
// Chosen because it needs only heading and speed references (what FAROL's inner loops take),
// converges from any start, has one intuitive gain (the look-ahead Delta), and the virtual
// target waits for the vehicle when it is slowed or paused, so a paused task resumes where it
// stopped.
#pragma once
#include <Eigen/Dense>
#include <string>

#include "hrov_control/mission.h"

namespace hrov_control {

struct OuterLoopParams {
  double lookahead_m = 4.0;        // Delta
  double k_along = 0.3;            // k_s, 1/s
  double sideslip_filter_s = 5.0;  // time constant of the beta low-pass
  double min_speed_for_sideslip = 0.15;
  double slow_down_distance_m = 4.0;  // waypoints: speed ramps down inside this distance
  double min_approach_speed = 0.1;
  double depth_tolerance_m = 0.5;  // waypoints with a depth: reached within this
  void validate() const;
};

struct Kinematics {
  Eigen::Vector2d pos = Eigen::Vector2d::Zero();  // north, east
  double depth = 0, yaw = 0, u = 0, v = 0;
};

struct OuterOutput {
  bool valid = false;  // false when idle, paused or done: no mission references
  double surge = 0, yaw = 0, depth = 0;
  bool depth_valid = false;
  Eigen::Vector2d target = Eigen::Vector2d::Zero();  // waypoint or virtual target
  double cross_track = 0, along_track = 0, distance = 0;
  size_t section = 0;
};

class OuterLoop {
 public:
  enum class State { kIdle, kRunning, kPaused, kDone, kAborted };
  explicit OuterLoop(const OuterLoopParams& p = OuterLoopParams());

  void start(const Mission& m, double current_depth);
  void pause() {
    if (state_ == State::kRunning) state_ = State::kPaused;
  }
  void resume() {
    if (state_ == State::kPaused) state_ = State::kRunning;
  }
  void abort() {
    if (state_ == State::kRunning || state_ == State::kPaused) state_ = State::kAborted;
  }
  State state() const { return state_; }
  const Mission& mission() const { return mission_; }
  size_t section() const { return idx_; }
  bool isWaypointTask() const;

  OuterOutput update(const Kinematics& k, double dt);

 private:
  OuterOutput followPath(const Kinematics& k, double dt);
  OuterOutput goTo(const Kinematics& k);
  double depthOf(const Section& s) const { return std::isnan(s.depth) ? start_depth_ : s.depth; }
  void advance();

  OuterLoopParams p_;
  Mission mission_;
  State state_ = State::kIdle;
  size_t idx_ = 0;
  double s_ = 0.0;  // virtual target arc length on the current section
  bool s_init_ = false;
  double beta_ = 0.0;
  double start_depth_ = 0.0;
  double hold_yaw_ = 0.0;
  bool hold_yaw_set_ = false;
};

const char* toString(OuterLoop::State s);

}  // namespace hrov_control
