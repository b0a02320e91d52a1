// Consistency of a measured quantity with the integral of its measured rate over a sliding
// window (issue 19): depth against the DVL's heave speed, heading against the AHRS yaw rate.
// Over the last window_s seconds the residual is
//     r = (m(t) - m(t - W)) - integral of rate over [t - W, t]   (trapezoidal)
// A healthy sensor pair keeps |r| at its noise (depth: 0.03 m for 2 cm depth noise; heading:
// 0.01 rad); a stuck sensor (no change while the rate says otherwise), a step or a drift make
// it grow. Stuck is told from a step by the spread of the measurements in the window (a stuck
// sensor repeats its value: it has stayed within stuck_band of its latest value for a quarter
// of the window or more). ROS-free.
#pragma once
#include <deque>

namespace hrov_nav {

class RateConsistency {
 public:
  enum class Verdict { kOk, kStuck, kInconsistent };
  // window_s > 0, bound > 0 (|r| beyond it is a fault), stuck_band >= 0 (repeats within it =
  // stuck); angle: the measurement is an angle (differences wrapped to (-pi, pi]).
  RateConsistency(double window_s, double bound, double stuck_band, bool angle);
  // A sample; rate_valid false (no DVL) restarts the window.
  void add(double t, double measured, double rate, bool rate_valid);
  bool full() const { return full_; }
  double residual() const { return residual_; }
  double constantFor() const { return constant_s_; }  // s the latest value has repeated
  Verdict verdict() const;
  // m(t - W) + integral of the rate since: the value the rate predicts now.
  double predicted() const;
  void reset();

 private:
  struct Sample {
    double t, m, integral;
  };
  double window_s_, bound_, stuck_band_;
  bool angle_;
  std::deque<Sample> s_;
  double last_rate_ = 0.0;
  bool full_ = false;
  double residual_ = 0.0, constant_s_ = 0.0;
};

}  // namespace hrov_nav
