# Variant of under_ice (thesis section 7.3.5) in which the dive under the iceberg is decided by
# the vertical avoidance (issue 21), not scripted by the operator.
description: >
  AUV-T at 5 m, 30 m south of the origin of under_ice: one waypoint 85 m north at 5 m, beyond
  the arc-shaped iceberg (surface to 15 m, 10 m thick). The thesis's methods steer through the
  ice blocks; at the iceberg every section is blocked, over is the surface and around is far:
  the avoidance decides to pass under, probes down until the fan sees free water, passes under
  the keel and the mission's 5 m resumes beyond it. No tether (the 100 m cable of under_ice
  cannot follow under the iceberg).
world: under_ice
operator_script: under_ice_vertical_operator.yaml
initial: {north: -30.0, east: 0.0, depth: 5.0, yaw_deg: 0.0, mode: AUV-T}
launch_args: {perception: true, avoidance: true, avoidance_vertical: true}
record_topics: [/hrov/avoidance/status, /hrov/sonar/obstacles, /hrov/refs/avoidance, /hrov/fsm/alert_request, /hrov/avoidance/vertical]
max_sim_time_s: 1500
max_wall_time_s: 1800
criteria:
  - {name: goal_reached, kind: goal_reached, target: [85.0, 0.0], radius_m: 2.5}
  - {name: min_true_distance_m, kind: min_obstacle_distance, bound: 1.0, world: under_ice}
  - {name: vertical_used, kind: method_time, methods: [vertical_under], min_total_s: 30.0, require: [vertical_under]}
  - {name: emergencies, kind: emergencies, bound: 0}
  - {name: operator_script, kind: script_status, expected: done}
