# Vertical obstacle avoidance over a low wreck (issue 21; beyond the thesis, section 8.1).
description: >
  AUV-T at 40 m in low_wreck: a waypoint 130 m north behind an 80 m long wreck lying across
  the path on the 48 m seabed, its deck at 36 m. Every section of the fan is blocked; under is
  the seabed (altitude margin 3 m) and around is 40 m to a side and unseen: the vertical
  avoidance decides to pass over, probes up until the fan sees free water, passes over the deck
  and the mission's 40 m resumes 20 m beyond the face.
world: low_wreck
operator_script: avoid_vertical_over_operator.yaml
initial: {north: 0.0, east: 0.0, depth: 40.0, yaw_deg: 0.0, mode: AUV-T}
launch_args: {perception: true, avoidance: true, avoidance_vertical: true}
record_topics: [/hrov/avoidance/status, /hrov/sonar/obstacles, /hrov/refs/avoidance, /hrov/fsm/alert_request, /hrov/avoidance/vertical]
max_sim_time_s: 1200
max_wall_time_s: 1800
criteria:
  - {name: goal_reached, kind: goal_reached, target: goal, radius_m: 2.5, world: low_wreck}
  - {name: min_true_distance_m, kind: min_obstacle_distance, bound: 2.0, world: low_wreck}
  - {name: vertical_used, kind: method_time, methods: [vertical_over], min_total_s: 30.0, require: [vertical_over]}
  - {name: emergencies, kind: emergencies, bound: 0}
  - {name: operator_script, kind: script_status, expected: done}
