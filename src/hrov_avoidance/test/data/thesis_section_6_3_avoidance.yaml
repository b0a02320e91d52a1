# Copied verbatim from the spec file thesis_tables.yaml (section_6_3_avoidance) so that the
# test checking the Params defaults against the thesis runs without the spec directory.
section_6_3_avoidance:
  sections: 9
  bk_decision_range_m: 40
  reactive_range_m: 20
  emergency_range_m: 10
  proximity_alert_range_m: 10
  bk_yaw_rate_deg_s: [-4, -3, -2, -1, 0, 1, 2, 3, 4]
  bk_unbounded_yaw_rate_deg_s: 3
  reactive_gain: 120
  reactive_saturation_deg_s: 20
  reactive_unbounded_yaw_rate_deg_s: 6
  gradual_near_yaw_rate_deg_s: 1
  gradual_far_yaw_rate_deg_s: 2
  avoidance_surge_m_s: 0.3
  worked_example:             # (6.10)-(6.14)
    safety_levels: [4, 4, 4, 2, 1, 2, 4, 4, 2]
    remoteness_levels: [1, 2, 3, 4, 3, 2, 1, 1, 1]
    alpha: 0.986
    chosen_section: 4
