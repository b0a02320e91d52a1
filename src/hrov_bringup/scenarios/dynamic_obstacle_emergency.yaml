# Obstacle emergency with a moving ship (thesis section 7.3.4, Fig. 7.24-7.25).
description: >
  AUV-T at 20 m in dynamic_ship, following a line north to the goal. A ship coming from
  120 m to port (out of sonar range) crosses ahead and stops across the path less than 10 m
  in front of the vehicle: the obstacle emergency stops the vehicle and asks the operator to
  switch to ROV mode. The scripted operator accepts (ROV-T), drives around the ship's west end
  with the joystick and returns to AUV-T; the path task resumes and reaches its end.
world: dynamic_ship
operator_script: dynamic_obstacle_emergency_operator.yaml
initial: {north: 36.0, east: 0.0, depth: 20.0, yaw_deg: 0.0, mode: AUV-T}
launch_args: {perception: true, avoidance: true}
record_topics: [/hrov/avoidance/status, /hrov/sonar/obstacles, /hrov/refs/avoidance, /hrov/fsm/alert_request]
max_sim_time_s: 900
max_wall_time_s: 600
criteria:
  - {name: path_end_reached, kind: goal_reached, target: goal, radius_m: 3.0, world: dynamic_ship}
  - {name: min_true_distance_m, kind: min_obstacle_distance, bound: 1.0, world: dynamic_ship}
  - {name: emergencies, kind: emergencies, expected: 1}
  - {name: mode_sequence, kind: mode_sequence, expected: [AUV-T, ROV-T, AUV-T]}
  - {name: operator_script, kind: script_status, expected: done}
