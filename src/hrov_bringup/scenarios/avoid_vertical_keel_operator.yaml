# Operator script of avoid_vertical_keel (format: hrov_operator/script.py).
name: avoid_vertical_keel
answers:
  - {type: obstacle_emergency, option: continue, delay_s: 2.0}
  - {type: proximity, option: acknowledge, delay_s: 1.0}
steps:
  - {at: 5.0, do: note, text: "avoid_vertical_keel: waypoint behind the ice wall, vertical avoidance on"}
  - {do: waypoint, name: goal, north: 130.0, east: 0.0, depth: 6.0, speed: 0.5, radius: 2.0}
  - {wait_for: {event: task_done, name: goal}, timeout_s: 1100}
  - {after: 2.0, do: end}
