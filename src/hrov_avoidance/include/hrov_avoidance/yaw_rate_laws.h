// Scalar yaw-rate laws of the avoidance (thesis eqs. (6.15)-(6.21)). Degrees per second, as
// the thesis states them; the Avoider converts to rad/s. Signs follow NED/FRD: a positive yaw
// rate turns the bow to starboard (right); bearings are positive to starboard.
#ifndef HROV_AVOIDANCE_YAW_RATE_LAWS_H
#define HROV_AVOIDANCE_YAW_RATE_LAWS_H

#include <vector>

namespace hrov_avoidance {

// Thesis eq. (6.15): the yaw-rate reference of section s (1-based) from the table
// (default [-4, -3, -2, -1, 0, 1, 2, 3, 4] deg/s, S1 = left ... S9 = right).
double sectionYawRateDegS(int section, const std::vector<double>& table_deg_s);

// Thesis eqs. (6.17) and (6.20), unbounded obstacles: -magnitude if psi_target <= 0,
// +magnitude if psi_target > 0 (magnitude 3 deg/s in the BK zone, 6 deg/s in the reactive one).
double unboundedYawRateDegS(double target_bearing_rad, double magnitude_deg_s);

// Thesis eq. (6.18) with the saturation stated below it: phi = min(gain / d, saturation).
// d = 0 gives the saturation. Throws std::invalid_argument for d < 0 or non-finite input.
double potentialFieldDegS(double distance_m, double gain, double saturation_deg_s);

// Thesis eq. (6.19): -phi if the obstacle is on the right, +phi if on the left (turn away).
// Left/right follows (6.6): the centroid is "left" if it lies left of the image centre line
// (bearing < 0), "right" otherwise (bearing >= 0, so an obstacle dead ahead counts as right
// and the vehicle turns to port).
double reactiveYawRateDegS(double obstacle_bearing_rad, double distance_m, double gain,
                           double saturation_deg_s);

// Thesis eq. (6.21): 0 while dt <= hold_s, then +-rate toward the target (- if the target
// is on the left, + on the right, 0 if dead ahead). With hold_s = 0 and rate 2 deg/s this
// is the gradual manoeuvre after a BK-fuzzy avoidance ("psi_d +- 2", printed "+- 2%").
double gradualYawRateDegS(double dt_s, double hold_s, double target_bearing_rad, double rate_deg_s);

}  // namespace hrov_avoidance

#endif  // HROV_AVOIDANCE_YAW_RATE_LAWS_H
