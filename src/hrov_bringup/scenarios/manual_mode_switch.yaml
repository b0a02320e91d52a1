# Scenario 1 (thesis section 7.3.1, Fig. 7.6-7.7): manual mode switch at a wreck.
description: >
  AUV-T at 3 m; descend to 24 m on the way to a wreck; switch to ROV-T and explore the wreck
  with scripted joystick input; back to AUV-T, return to the start and ascend to 3 m.
  The cable stays connected throughout; obstacle avoidance is off.
world: wreck_site                # hrov_sim/worlds/NAME.yaml, or a path
operator_script: manual_mode_switch_operator.yaml
initial: {north: 0.0, east: 0.0, depth: 3.0, yaw_deg: 0.0, mode: AUV-T}
max_sim_time_s: 1500             # the run fails beyond this
max_wall_time_s: 900
criteria:                        # evaluated from the bag by hrov_bringup.metrics
  - {name: waypoints_reached_m, kind: waypoint_error, bound: 1.0}
  - {name: depth_hold_error_m, kind: depth_hold, bound: 0.3}
  - {name: mode_sequence, kind: mode_sequence, expected: [AUV-T, ROV-T, AUV-T]}
  - {name: operator_script, kind: script_status, expected: done}
