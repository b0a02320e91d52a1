# Operator script of dynamic_obstacle_emergency (format: hrov_operator/script.py).
name: dynamic_obstacle_emergency
answers:
  # The obstacle emergency (section 6.3.4): accept the switch to ROV mode (same tether state).
  - {type: obstacle_emergency, option: switch_to_rov, delay_s: 3.0}
  - {type: proximity, option: acknowledge, delay_s: 1.0}
steps:
  - {at: 1.0, do: note, text: "dynamic_obstacle_emergency: line to the goal, a ship will cross"}
  - do: mission_text
    name: transit
    text: |
      SPEED 0.5
      DEPTH 20
      LINE 36 0 150 0
  - {wait_for: {event: alert, type: obstacle_emergency}, timeout_s: 300}
  - {wait_for: {event: mode, mode: ROV-T}, timeout_s: 60}
  - {after: 2.0, do: note, text: "ROV-T: driving around the stopped ship's west end"}
  # Around the west end of the ship (it lies across the path, east -8 .. 16 at north 66 .. 74).
  - do: joystick
    rate_hz: 5
    profile:
      - {duration: 6, yaw_rate_deg_s: -15}
      - {duration: 4}
      - {duration: 40, surge: 0.5}
      - {duration: 6, yaw_rate_deg_s: 15}
      - {duration: 4}
      - {duration: 45, surge: 0.5}
  - {after: 2.0, do: mode, mode: AUV-T}
  - {wait_for: {event: task_done, name: transit}, timeout_s: 600}
  - {after: 2.0, do: end}
