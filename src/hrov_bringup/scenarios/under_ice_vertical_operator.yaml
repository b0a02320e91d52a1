# Operator script of under_ice_vertical (format: hrov_operator/script.py): one waypoint; the
# dive under the iceberg is the avoidance's decision.
name: under_ice_vertical
answers:
  - {type: obstacle_emergency, option: continue, delay_s: 2.0}
  - {type: proximity, option: acknowledge, delay_s: 1.0}
steps:
  - {at: 2.0, do: note, text: "under_ice_vertical: waypoint beyond the iceberg at 5 m, vertical avoidance on"}
  - {do: waypoint, name: beyond, north: 85.0, east: 0.0, depth: 5.0, speed: 0.5, radius: 2.0}
  - {wait_for: {event: task_done, name: beyond}, timeout_s: 1400}
  - {after: 2.0, do: end}
