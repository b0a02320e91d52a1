# hrov_avoidance parameters (thesis section 6.3). Loaded by
# hrov_avoidance::paramsFromYamlFile(); every key is optional (defaults shown), unknown keys
# are an error. Thesis values come from thesis_tables.yaml (section_6_3_avoidance,
# section_6_1_sonar); the "our choice" keys are where the thesis is silent.
avoidance:
  # --- sonar (section 6.1) ---
  fov_deg: 60                    # horizontal field of view of the FLS [deg]
  sonar_range_m: 60              # maximum range of the FLS [m]
  # --- thesis section 6.3 ---
  sections: 9                    # S1 (port) .. S9 (starboard), S5 = heading (Fig. 6.6)
  bk_decision_range_m: 40        # BK-fuzzy decisions only with an obstacle this close [m]
  reactive_range_m: 20           # potential field below this distance [m] (6.3.2)
  emergency_range_m: 10          # emergency in autonomous modes [m] (6.3.4)
  proximity_alert_range_m: 10    # proximity alert in ROV modes [m] (section 3.2)
  bk_yaw_rate_deg_s: [-4, -3, -2, -1, 0, 1, 2, 3, 4]  # per chosen section (6.15) [deg/s]
  bk_unbounded_yaw_rate_deg_s: 3         # unbounded obstacle, BK zone (6.17) [deg/s]
  reactive_gain: 120                     # Gain of phi = Gain / d (6.18) [deg/s * m]
  reactive_saturation_deg_s: 20          # saturation of phi [deg/s]
  reactive_unbounded_yaw_rate_deg_s: 6   # unbounded obstacle, reactive zone (6.20) [deg/s]
  gradual_near_yaw_rate_deg_s: 1         # gradual turn after a near obstacle (6.21) [deg/s]
  gradual_far_yaw_rate_deg_s: 2          # gradual turn after a BK avoidance [deg/s]
  avoidance_surge_m_s: 0.3               # surge reference throughout avoidance [m/s]
  bk_membership_decimals: 3      # rounding of R (6.10): 3 reproduces alpha = 0.986; -1 exact
  # --- our choices ---
  gradual_hold_s_per_m: 1.0      # hold time per metre of the last distance (6.21) [s/m]
  gradual_align_tolerance_deg: 2.0   # gradual manoeuvre ends when |target bearing| < this [deg]
  safety_range_m: 60             # obstacles up to this range mark sections (Table 6.1) [m]
  outside_fov_direct: false      # true: (6.16) literally (S1/S9 without the BK relation)
  veto_range_m: 20               # occupancy veto of the gradual turn: query range [m]
  veto_sector_margin_deg: 10     # sector from the bow to target bearing + this [deg]
  veto_sector_max_deg: 120       # sector capped at this angle from the bow [deg]
  near_turn_latch: true          # keep the first reactive / unbounded turn direction for the encounter
                                 #   (the signs of (6.19) and (6.17)/(6.20) flip with a wide hull ahead)
  emergency_corridor: true       # emergency (6.3.4): while the reactive method is steering clear, only
                                 #   obstacles within 10 m AND in the corridor ahead count; otherwise (an
                                 #   obstacle emerging within 10 m) any (false: always any, the literal reading)
  emergency_corridor_half_width_m: 2.5  # vehicle half-width 0.29 + 10 deg heading error at 10 m
                                 #   1.74 + sonar/navigation error 0.5 [m]
  emergency_reactive_memory_s: 30  # "steering clear" = the reactive method acted within this [s]
                                 #   (gradual hold <= 20 s + first 10 deg of the 1 deg/s turn back)
  emergency_rearm:               # emergency fires once; re-arms when the closest obstacle in the corridor
    margin_m: 2.0                #   stayed beyond 10 m + margin_m [m]
    hold_s: 5.0                  #   for hold_s seconds [s]
    rearm_when_fov_empty: false  #   (true: an empty detection list re-arms at once)
    min_interval_s: 0.0          #   minimum time between two emergencies [s]
  proximity_rearm:               # ROV-mode proximity alert, same rule
    margin_m: 2.0
    hold_s: 5.0
    rearm_when_fov_empty: false
    min_interval_s: 10.0
  # --- vertical avoidance: over, under or around (beyond the thesis, issue 21; vertical.h) ---
  # Off here: the thesis's horizontal avoidance alone (every existing scenario). On in
  # config/avoidance_vertical.yaml (sim.launch avoidance_vertical:=true).
  vertical:
    enabled: false
    aperture_deg: 15             # full vertical aperture of the FLS (+-7.5 deg, section 6.1) [deg]
    corridor_half_width_m: 2.5   # detections reaching into +-this ahead block the way [m]
    lookahead_m: 40              # ... within this range [m]
    keel_margin_m: 3.0           # clearance below a keel / ice and above a wreck [m]
    seabed_margin_m: 3.0         # least altitude (altimeter) [m]
    min_depth_m: 1.0             # shallowest passage depth [m]
    max_depth_m: 100.0           # deepest passage depth, <= the 100 m depth rating [m]
    step_m: 1.0                  # heave probing step [m]
    depth_tolerance_m: 0.5       # a probe depth is reached within this [m]
    clear_confirm_s: 3.0         # the fan must see the corridor free this long [s]
    vertical_cost_per_m: 2.0     # metres of detour one metre of depth change costs [-]
    around_unknown_penalty_m: 60 # added to around when the obstacle reaches the fan's edge [m]
    pass_beyond_m: 20            # keep the passage depth this far past the face seen [m]
    pass_surge_m_s: 0.3          # surge while passing and closing to the standoff [m/s]
    standoff_m: 20               # probing closes to this range first [m]
    layer_half_height_m: 1.0     # OctoMap voxels within this of the depth form its layer [m]
