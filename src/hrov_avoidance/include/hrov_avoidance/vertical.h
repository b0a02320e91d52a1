// Vertical obstacle avoidance: over, under or around (issue 21; thesis section 8.1 future work,
// beyond the thesis's horizontal methods of section 6.3). ROS-free.
//
// Seeing in depth. The thesis's forward-looking sonar is a single fan, 60 deg wide and +-7.5 deg
// high (section 6.1; hrov_sim SonarConfig fov_elevation_deg = 15). It has no elevation
// resolution: an echo at range r came from anywhere within depth +- r tan(7.5 deg) of the sonar
// (+-5.3 m at 40 m, +-1.3 m at 10 m), and the detector and the OctoMap place it on the sonar's
// plane (hrov_sonar obstacle_map.h). So the fan cannot see
//   - the keel of an ice wall or the top of a wreck outside that band (a wall filling the fan
//     tells only that its extent is at least r tan(7.5 deg) either side of the vehicle's depth);
//   - anything above or below the vehicle (an overhang, the ice it passes under, the seabed
//     under a wreck), nor the thickness of what it passes under or over;
//   - the far side of a wide wall beyond the 60 deg fan.
// We perceive vertical structure by deliberate heave scanning plus the OctoMap's memory: when
// the horizontal way is blocked, the vehicle stops, heaves in steps towards the chosen side and
// lets the fan look again at each depth (each ping at a new depth clears or marks that depth's
// layer of the OctoMap). The passage depth is reached when the fan sees the corridor ahead free
// at that depth: the obstacle then ends at least r tan(7.5 deg) above (under) or below (over)
// the vehicle, r being its range; the vehicle goes keel_margin_m beyond that less what the
// aperture already guarantees. A second, vertically scanning sonar would tell the keel depth at
// once; a single fan does not, hence the probing (cheaper than pitching the whole vehicle, which
// the BlueROV2 Heavy's depth controller keeps level). The obstacle's thickness is unknown: the
// vehicle keeps the passage depth for pass_beyond_m past the face it saw before the mission's
// depth resumes (the altimeter keeps seabed_margin_m, the depth limits hold throughout).
//
// Decision (once per encounter, when the horizontal methods have no free section: every
// section of Table 6.1 blocked within the BK decision range; BK-fuzzy, reactive and gradual
// keep acting whenever a section is free):
//   around: 2 (sqrt(r^2 + (y + w)^2) - r) with y the lateral extent of the remembered obstacle
//           (OctoMap voxels near the vehicle's depth, ahead within lookahead_m) on its shorter
//           side, w = corridor_half_width_m, plus around_unknown_penalty_m when the obstacle
//           reaches the edge of the field of view on that side (it may go on);
//   under / over: vertical_cost_per_m * 2 dz (down or up and back), dz = r tan(aperture / 2)
//           + keel_margin_m the least change the fan allows; infeasible beyond min_depth_m /
//           max_depth_m or closer than seabed_margin_m to the seabed (altitude + depth).
// The cheapest feasible option wins; ties go to around (the horizontal methods). A vertical
// option that reaches a limit while probing is given up for the rest of the encounter and the
// horizontal methods take over.
#ifndef HROV_AVOIDANCE_VERTICAL_H
#define HROV_AVOIDANCE_VERTICAL_H

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hrov_avoidance {

struct Obstacle;

struct VerticalParams {
  bool enabled = false;                    // off: the thesis's horizontal avoidance only
  double aperture_deg = 15.0;              // full vertical aperture of the FLS (+-7.5 deg)
  double corridor_half_width_m = 2.5;      // what counts as "ahead" (as the emergency corridor)
  double lookahead_m = 40.0;               // detections / voxels ahead within this block the way
  double keel_margin_m = 3.0;              // clearance below a keel / ice, above a wreck
  double seabed_margin_m = 3.0;            // least altitude above the seabed
  double min_depth_m = 1.0;                // shallowest passage depth
  double max_depth_m = 100.0;              // deepest passage depth (hrov::kDepthRatingM)
  double step_m = 1.0;                     // heave probing step
  double depth_tolerance_m = 0.5;          // depth reached within this
  double clear_confirm_s = 3.0;            // the fan must see the corridor free this long
  double vertical_cost_per_m = 2.0;        // metres of detour one metre of depth change costs
  double around_unknown_penalty_m = 60.0;  // obstacle's edge not seen on that side
  double pass_beyond_m = 20.0;             // keep the passage depth this far past the face
  double pass_surge_m_s = 0.3;             // surge while passing (and closing to the standoff)
  double standoff_m = 20.0;          // probing closes to this range first (a thinner fan band)
  double layer_half_height_m = 1.0;  // voxels within this of the depth count as its layer
  // Throws std::invalid_argument naming the field, its value and its bound.
  void validate() const;
};

enum class VerticalDecision { kNone, kAround, kUnder, kOver };
enum class VerticalPhase { kIdle, kHeave, kPass };
const char* verticalDecisionName(VerticalDecision d);  // "none", "around", "under", "over"
const char* verticalPhaseName(VerticalPhase p);        // "idle", "heave", "pass"

struct VerticalInput {
  double time_s = 0.0;
  double north = 0.0, east = 0.0, depth = 0.0, yaw = 0.0;      // NED pose, rad
  double altitude = std::numeric_limits<double>::quiet_NaN();  // above the seabed, NaN unknown
  double target_bearing_rad = 0.0;                             // FRD, from the bow
  bool horizontally_blocked = false;  // every section blocked within the decision range
  bool encounter = false;             // an obstacle within the decision range
  double closest_m = std::numeric_limits<double>::infinity();
  double fov_rad = 60.0 * 3.14159265358979323846 / 180.0;  // horizontal field of view
  const std::vector<Obstacle>* obstacles = nullptr;        // current detections (relative)
  const std::vector<Eigen::Vector3d>* voxels = nullptr;    // OctoMap occupied voxels, NED
};

struct VerticalOutput {
  bool active = false;  // the vertical manoeuvre overrides surge, heading and depth
  VerticalDecision decision = VerticalDecision::kNone;  // of the current encounter
  VerticalPhase phase = VerticalPhase::kIdle;
  bool decided = false;  // the decision was taken on this update
  double depth_ref_m = 0.0, surge_ref_m_s = 0.0, yaw_ref_rad = 0.0;
  double cost_around = std::numeric_limits<double>::infinity();
  double cost_under = std::numeric_limits<double>::infinity();
  double cost_over = std::numeric_limits<double>::infinity();
  double ahead_m = std::numeric_limits<double>::infinity();   // closest detection in the corridor
  double range_m = std::numeric_limits<double>::quiet_NaN();  // obstacle range (decision, probe)
  // Vertical clearance the fan proves between the passage depth and the obstacle's edge (below
  // a keel, above a deck): r tan(aperture / 2) at the depth where the way was seen free, plus
  // the heave beyond it; NaN until the way is seen free (heave) and when idle.
  double clearance_m = std::numeric_limits<double>::quiet_NaN();
  std::string note;  // why (decision, probe step, limit reached, pass done)
};

// The vertical decision as one line of JSON for the operator (hrov/avoidance/vertical, a
// std_msgs/String the wired link relays to /topside/avoidance/vertical; the console shows it and
// logs each change): {"t", "decision", "phase", "active", "decided", "cost_around",
// "cost_under", "cost_over", "range_m", "depth_ref_m", "clearance_m", "note"}; a cost that is
// +inf (infeasible) and a NaN (unknown) are null.
std::string verticalReportJson(const VerticalOutput& out, double time_s);

class VerticalAvoider {
 public:
  explicit VerticalAvoider(const VerticalParams& p = VerticalParams());
  VerticalOutput update(const VerticalInput& in);
  void reset();
  const VerticalParams& params() const { return p_; }
  // Costs of the three options for an obstacle filling the fan at range r (header comment);
  // exposed for tests. +inf: infeasible.
  void costs(const VerticalInput& in, double r, VerticalOutput& out) const;

 private:
  double aheadDistance(const VerticalInput& in) const;
  VerticalParams p_;
  VerticalDecision decision_ = VerticalDecision::kNone;
  VerticalPhase phase_ = VerticalPhase::kIdle;
  bool under_failed_ = false, over_failed_ = false;
  double goal_depth_ = 0.0, hold_yaw_ = 0.0, obstacle_range_ = 0.0;
  double clear_since_ = -1.0, quiet_since_ = -1.0;
  double pass_n_ = 0.0, pass_e_ = 0.0, pass_length_ = 0.0;
  double clearance_ = std::numeric_limits<double>::quiet_NaN();
  double last_cost_around_ = 0.0, last_cost_under_ = 0.0, last_cost_over_ = 0.0;
};

}  // namespace hrov_avoidance

#endif  // HROV_AVOIDANCE_VERTICAL_H
