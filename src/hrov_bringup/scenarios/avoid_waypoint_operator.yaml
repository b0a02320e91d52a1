# Operator script of avoid_waypoint (format: hrov_operator/script.py).
name: avoid_waypoint
# No emergency is expected; should one fire, the operator lets the task go on (the emergencies
# criterion counts it).
answers:
  - {type: obstacle_emergency, option: continue, delay_s: 2.0}
  - {type: proximity, option: acknowledge, delay_s: 1.0}
steps:
  - {at: 5.0, do: note, text: "avoid_waypoint: waypoint to the goal through the ship field, avoidance on"}
  - {do: waypoint, name: goal, north: 200.0, east: 0.0, depth: 23.0, speed: 0.5, radius: 2.0}
  - {wait_for: {event: task_done, name: goal}, timeout_s: 1400}
  - {after: 2.0, do: end}
