# Obstacle avoidance during path following (thesis section 7.3.4, Fig. 7.22-7.23).
description: >
  AUV-T at 29 m in lawnmower_ships: a three-leg lawnmower (150 m legs, 30 m apart) through
  ship hulls (27-35 m deep, seabed 35 m). Hulls lie across each leg; the avoidance methods
  steer around them and the line-of-sight guidance brings the vehicle back onto the path,
  whose virtual target waits for it.
world: lawnmower_ships
operator_script: avoid_path_following_operator.yaml
initial: {north: 15.0, east: -40.0, depth: 29.0, yaw_deg: 0.0, mode: AUV-T}
launch_args: {perception: true, avoidance: true}
record_topics: [/hrov/avoidance/status, /hrov/sonar/obstacles, /hrov/refs/avoidance, /hrov/fsm/alert_request]
max_sim_time_s: 3300
max_wall_time_s: 1200
criteria:
  # The path task ends when its virtual target reaches the end (the operator script waits for it);
  # after the last gradual manoeuvre the vehicle was 14.0 m off (seed 1).
  - {name: path_end_reached, kind: goal_reached, target: [170.0, 20.0], radius_m: 20.0}
  - {name: min_true_distance_m, kind: min_obstacle_distance, bound: 1.0, world: lawnmower_ships}
  - {name: avoidance_used, kind: method_time, methods: [bk_fuzzy, reactive, unbounded, gradual], min_total_s: 10.0}
  - {name: emergencies, kind: emergencies, bound: 0}
  - {name: operator_script, kind: script_status, expected: done}
