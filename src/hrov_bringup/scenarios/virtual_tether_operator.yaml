# Operator script of the virtual tether mission (hrov_operator/script.py documents the format).
# Everything goes through /topside/cmd/* and the acoustic gateways (3 s frames each way).
name: virtual_tether
steps:
  # At 3 s: the mission then goes in the topside frame at 4.5 s (frames at 1.5 + 3k s); an
  # action close before a frame time would make the latency depend on the operator's jitter.
  - {at: 3.0, do: note, text: "virtual tether mission: AUV-UNT at 3 m, acoustic link only"}
  # The mission file travels in the operator frame's mission_file group (7-bit ASCII).
  # Transit to the survey start, then a lawnmower over the wreck at 15 m (2 m above the mast).
  - do: mission_text
    name: survey
    text: |
      # wreck survey (wreck_site): lawnmower over the hull at 15 m
      SPEED 0.6
      DEPTH 15
      RADIUS 1.5
      LINE 0 0 36 22
      LAWNMOWER 36 22 0 40 9 3 RIGHT
  - {wait_for: {event: task_done, name: survey}, timeout_s: 900}
  - {after: 2.0, do: mode, mode: ROV-UNT}
  # Close-up of the wreck with the joystick (surge/sway/heave m/s, yaw rate deg/s); the
  # topside sends the latest references in every frame, the vehicle re-publishes them at 10 Hz.
  - do: joystick
    rate_hz: 5
    profile:
      - {duration: 18, yaw_rate_deg_s: 10}
      - {duration: 24, surge: 0.3}
      - {duration: 12, sway: 0.15}
      - {duration: 9, yaw_rate_deg_s: -10}
      - {duration: 15, surge: 0.2}
      - {duration: 6}
  - {after: 2.0, do: note, text: "close-up of the wreck done"}
  - {do: mode, mode: AUV-UNT}
  - {do: waypoint, name: towards_ship, north: 45.0, east: 20.0, depth: 10.0, speed: 0.6, radius: 1.0}
  - {wait_for: {event: task_done, name: towards_ship}, timeout_s: 400}
  - {after: 4.0, do: end}
