# Obstacle avoidance on the way to a waypoint (thesis section 7.3.4, Fig. 7.20-7.21).
description: >
  AUV-T at 23 m in ship_field: a waypoint 200 m north with six ship hulls (21-30 m deep) in
  between. The forward-looking sonar and the detector run at 2 Hz; the BK-product fuzzy
  method, the reactive potential field and the gradual manoeuvre steer around the hulls
  while the waypoint task runs. No emergency expected (gaps >= 15 m).
world: ship_field
operator_script: avoid_waypoint_operator.yaml
initial: {north: 0.0, east: 0.0, depth: 23.0, yaw_deg: 0.0, mode: AUV-T}
launch_args: {perception: true, avoidance: true}
record_topics: [/hrov/avoidance/status, /hrov/sonar/obstacles, /hrov/refs/avoidance, /hrov/fsm/alert_request]
max_sim_time_s: 1500
max_wall_time_s: 600
criteria:
  - {name: goal_reached, kind: goal_reached, target: goal, radius_m: 2.5, world: ship_field}
  - {name: min_true_distance_m, kind: min_obstacle_distance, bound: 1.0, world: ship_field}
  - {name: avoidance_used, kind: method_time, methods: [bk_fuzzy, reactive, gradual], min_total_s: 10.0}
  - {name: emergencies, kind: emergencies, bound: 0}
  - {name: operator_script, kind: script_status, expected: done}
