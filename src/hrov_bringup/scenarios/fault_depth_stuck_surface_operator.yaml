# Operator script of fault_depth_stuck_surface (hrov_operator/script.py documents the format).
# The depth alert is answered "surface".
name: fault_depth_stuck_surface
answers:
  - {type: other, option: surface, delay_s: 1.0}
steps:
  - {at: 1.0, do: note, text: "depth sensor stuck from 15 s during the descent; answered surface"}
  - {do: waypoint, name: deep, north: 35.0, east: 0.0, depth: 15.0, speed: 0.3, radius: 1.0}
  - {wait_for: {event: alert, type: other}, timeout_s: 100}
  - {wait_for: {event: time, value: 75}, timeout_s: 100}
  - {do: end}
