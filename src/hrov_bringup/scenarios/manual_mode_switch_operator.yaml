# Operator script of the manual mode switch mission (hrov_operator/script.py documents the format).
name: manual_mode_switch
steps:
  - {at: 2.0, do: note, text: "manual mode switch mission: start in AUV-T at 3 m"}
  # Descend to 24 m on the way to the wreck (the depth loop acts while transiting).
  - {do: waypoint, name: wreck, north: 52.0, east: 30.0, depth: 24.0, speed: 0.5, radius: 0.8}
  - {wait_for: {event: task_done, name: wreck}, timeout_s: 600}
  - {after: 3.0, do: mode, mode: ROV-T}
  # Close-up exploration of the wreck with the joystick (surge/sway/heave m/s, yaw rate deg/s).
  - do: joystick
    rate_hz: 5
    profile:
      - {duration: 15, surge: 0.3}
      - {duration: 9, yaw_rate_deg_s: 10}
      - {duration: 20, surge: 0.25, sway: 0.05}
      - {duration: 8, heave: 0.1}
      - {duration: 12, sway: -0.2}
      - {duration: 9, yaw_rate_deg_s: -10}
      - {duration: 15, surge: 0.2, heave: -0.1}
      - {duration: 18, yaw_rate_deg_s: 10}
      - {duration: 10, surge: 0.3}
  - {after: 2.0, do: note, text: "close-up imaging done"}
  - {do: mode, mode: AUV-T}
  - {do: waypoint, name: home, north: 0.0, east: 0.0, depth: 24.0, speed: 0.5, radius: 0.8}
  - {wait_for: {event: task_done, name: home}, timeout_s: 600}
  - {do: waypoint, name: ascend, north: 0.0, east: 0.0, depth: 3.0, speed: 0.3, radius: 0.8}
  - {wait_for: {event: task_done, name: ascend}, timeout_s: 300}
  - {after: 2.0, do: end}
