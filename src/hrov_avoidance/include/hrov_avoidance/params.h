// Parameters of the avoidance. Defaults are the thesis values (thesis_tables.yaml,
// section_6_3_avoidance and section_6_1_sonar); the rest are our choices, documented here
// and in config/avoidance.yaml.
#ifndef HROV_AVOIDANCE_PARAMS_H
#define HROV_AVOIDANCE_PARAMS_H

#include <string>
#include <vector>

#include "hrov_avoidance/rearm_latch.h"
#include "hrov_avoidance/vertical.h"

namespace hrov_avoidance {

struct AvoidanceParams {
  // --- sonar (section 6.1) ---
  double fov_deg = 60.0;        // horizontal field of view of the FLS
  double sonar_range_m = 60.0;  // maximum range of the FLS
  // --- thesis section 6.3 ---
  int sections = 9;                     // sections S1..S9 (6.3.1)
  double bk_decision_range_m = 40;      // BK-fuzzy decisions only when an obstacle is this close
  double reactive_range_m = 20;         // potential field below this (6.3.2)
  double emergency_range_m = 10;        // emergency in autonomous modes (6.3.4)
  double proximity_alert_range_m = 10;  // proximity alert in ROV modes (section 3.2)
  std::vector<double> bk_yaw_rate_deg_s{-4, -3, -2, -1, 0, 1, 2, 3, 4};  // (6.15)
  double bk_unbounded_yaw_rate_deg_s = 3;                                // (6.17)
  double reactive_gain = 120;                    // Gain of (6.18) [deg/s * m]
  double reactive_saturation_deg_s = 20;         // saturation of (6.18)
  double reactive_unbounded_yaw_rate_deg_s = 6;  // (6.20)
  double gradual_near_yaw_rate_deg_s = 1;        // (6.21)
  double gradual_far_yaw_rate_deg_s = 2;         // text after (6.21)
  double avoidance_surge_m_s = 0.3;              // surge throughout avoidance (6.3.3)
  // Decimals of the memberships in R (6.10); 3 reproduces the thesis's worked example
  // (alpha = 0.986), -1 keeps exact memberships (see bk_fuzzy.h).
  int bk_membership_decimals = 3;

  // --- our choices where the thesis is silent ---
  // (6.21) holds for "dt <= d_Obstacle": seconds per metre of the distance at which the near
  // obstacle was last seen (1 s/m reads the thesis literally).
  double gradual_hold_s_per_m = 1.0;
  // The gradual manoeuvre ends (mission references resume) once |target bearing| is below
  // this, or the target crossed the bow.
  double gradual_align_tolerance_deg = 2.0;
  // Obstacles up to this distance mark their sections in Table 6.1 (and count for the
  // unbounded test); the 40 m limit only decides WHEN a decision is taken.
  double safety_range_m = 60.0;
  // (6.16) read literally: with the target outside the field of view, output S1/S9 directly
  // without the BK relation. Default false: (6.16) gives the target's section for the
  // remoteness property and the BK method still picks a safe section (which is S1/S9 itself
  // whenever that section is favourable).
  bool outside_fov_direct = false;
  // Occupancy veto of the gradual turn: before turning toward the target, ask whether an
  // occupied cell lies within veto_range_m in the sector from the bow to the target bearing
  // extended by veto_sector_margin_deg, capped at veto_sector_max_deg from the bow.
  double veto_range_m = 20.0;
  double veto_sector_margin_deg = 10.0;
  double veto_sector_max_deg = 120.0;
  // Near-zone turn latch (our addition; avoider.h, "Turn latch"): keep the first turn direction
  // of the reactive / unbounded methods for the rest of the encounter, so that the signs of
  // (6.19) and (6.17)/(6.20), which flip from ping to ping with a wide hull ahead, do not make
  // the vehicle weave. The magnitudes stay the thesis's laws.
  bool near_turn_latch = true;
  // Obstacle emergency (6.3.4) restricted to obstacles that threaten the vehicle (our reading;
  // avoider.h, "Emergency corridor"): within emergency_range_m, and, while the reactive method
  // is steering clear (it acted within the last emergency_reactive_memory_s), overlapping the
  // corridor ahead of half-width emergency_corridor_half_width_m (vehicle half-width 0.29 m +
  // 10 deg of heading error at 10 m (1.74 m) + 0.5 m of sonar/navigation error = 2.5 m). The
  // memory covers the gradual manoeuvre's hold after a near obstacle (at most 20 s: 1 s/m at the
  // 20 m reactive range) and the first 10 deg of its 1 deg/s turn back (10 s), when a hull just
  // passed shows again at the edge of the field of view. false: any obstacle within
  // emergency_range_m, at any bearing (the thesis's sentence read literally).
  bool emergency_corridor = true;
  double emergency_corridor_half_width_m = 2.5;
  double emergency_reactive_memory_s = 30.0;
  // Re-arm rules (see rearm_latch.h).
  RearmRule emergency_rearm{2.0, 5.0, false, 0.0};
  RearmRule proximity_rearm{2.0, 5.0, false, 10.0};
  // Vertical avoidance (over / under / around, vertical.h; beyond the thesis, issue 21). Off by
  // default: the thesis's horizontal avoidance alone. YAML: a nested map "vertical".
  VerticalParams vertical;

  // Throws std::invalid_argument with a message naming the offending key and what is wrong.
  void validate() const;
};

// Loads parameters from YAML text/file. Keys are those of the struct (same names as
// thesis_tables.yaml section_6_3_avoidance); a mapping may be nested under a top-level key
// "section_6_3_avoidance" or "avoidance". Missing keys keep their defaults; unknown keys are
// an error (catches typos); the result is validated. Re-arm rules are nested mappings
// emergency_rearm: {margin_m, hold_s, rearm_when_fov_empty, min_interval_s}; vertical: {enabled,
// aperture_deg, ...} (the fields of VerticalParams).
// The thesis file's "worked_example" key is accepted and ignored.
AvoidanceParams paramsFromYamlString(const std::string& yaml_text);
AvoidanceParams paramsFromYamlFile(const std::string& path);

}  // namespace hrov_avoidance

#endif  // HROV_AVOIDANCE_PARAMS_H
