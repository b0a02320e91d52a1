# Vertical obstacle avoidance under a keel (issue 21; beyond the thesis, section 8.1).
description: >
  AUV-T at 6 m in ice_wall: a waypoint 130 m north behind a 300 m long ice wall hanging from
  the surface to 18 m. Every section of the fan is blocked; going around is 150 m to a side,
  over is the surface: the vertical avoidance decides to pass under, closes to 20 m, probes
  down in 1 m steps until the fan sees free water, passes under the keel and the mission's
  6 m resumes 20 m beyond the face.
world: ice_wall
operator_script: avoid_vertical_keel_operator.yaml
initial: {north: 0.0, east: 0.0, depth: 6.0, yaw_deg: 0.0, mode: AUV-T}
launch_args: {perception: true, avoidance: true, avoidance_vertical: true}
record_topics: [/hrov/avoidance/status, /hrov/sonar/obstacles, /hrov/refs/avoidance, /hrov/fsm/alert_request, /hrov/avoidance/vertical]
max_sim_time_s: 1200
max_wall_time_s: 1800
criteria:
  - {name: goal_reached, kind: goal_reached, target: goal, radius_m: 2.5, world: ice_wall}
  - {name: min_true_distance_m, kind: min_obstacle_distance, bound: 2.0, world: ice_wall}
  - {name: vertical_used, kind: method_time, methods: [vertical_under], min_total_s: 30.0, require: [vertical_under]}
  - {name: emergencies, kind: emergencies, bound: 0}
  - {name: operator_script, kind: script_status, expected: done}
