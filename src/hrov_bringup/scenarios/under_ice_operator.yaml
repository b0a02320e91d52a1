# Operator script of under_ice (format: hrov_operator/script.py). Tethered, the wired link
# carries the commands; after the disconnect everything goes through /topside/cmd/* and the
# acoustic gateways (a frame each way about every 3 s).
name: under_ice
answers:
  - {type: tether_force, option: disconnect, delay_s: 5}
  - {type: proximity, option: acknowledge, delay_s: 1.0}
  # The obstacle emergency (6.3.4): fires once, in AUV-UNT next to the outer face of the
  # iceberg after the close-up; the operator lets the task go on (over the acoustic link).
  - {type: obstacle_emergency, option: continue, delay_s: 2.0}
steps:
  - {at: 2.0, do: note, text: "under_ice: AUV-T approach of the iceberg through the ice blocks"}
  - {do: image_request, source: sonar}
  - {do: waypoint, name: approach, north: 2.0, east: 0.0, depth: 5.0, speed: 0.5, radius: 2.0}
  - {wait_for: {event: task_done, name: approach}, timeout_s: 400}
  # Close-up imaging of the inner face in ROV-T: camera (DEBT, ROI on the centre), then sonar.
  - {after: 2.0, do: mode, mode: ROV-T}
  - {wait_for: {event: mode, mode: ROV-T}, timeout_s: 30}
  - {do: image_request, source: camera, compression_ratio: 300, roi: [256, 148, 512, 344], roi_shift: 4}
  - {do: note, text: "ROV-T: close-up of the inner face of the iceberg (camera)"}
  - do: joystick
    rate_hz: 5
    profile:
      - {duration: 45, surge: 0.4}
      - {duration: 8}
      - {duration: 12, yaw_rate_deg_s: 8}
      - {duration: 12, yaw_rate_deg_s: -8}
      - {duration: 6}
  - {do: image_request, source: sonar}
  - {do: note, text: "ROV-T: diving below the keel of the iceberg"}
  - do: joystick
    rate_hz: 5
    profile:
      - {duration: 68, heave: 0.3}
      - {duration: 6}
  - {after: 1.0, do: mode, mode: AUV-T}
  - {wait_for: {event: mode, mode: AUV-T}, timeout_s: 30}
  - do: mission_text
    name: under_berg
    text: |
      # under the iceberg at 25 m and out beyond its outer face
      SPEED 0.5
      DEPTH 25
      RADIUS 2
      LINE 20 0 85 0
  # The cable becomes taut on the way: the tension emergency (answered above: disconnect).
  - {wait_for: {event: alert, type: tether_force}, timeout_s: 400}
  - {wait_for: {event: mode, mode: AUV-UNT}, timeout_s: 60}
  - {do: note, text: "AUV-UNT: mission goes on over the virtual tether"}
  - {wait_for: {event: task_done, name: under_berg}, timeout_s: 500}
  - {after: 2.0, do: mode, mode: ROV-UNT}
  - {wait_for: {event: mode, mode: ROV-UNT}, timeout_s: 60}
  - {do: image_request, source: camera, compression_ratio: 500}
  # Outer face of the iceberg (30 m back) over the acoustic link: turn back, rise to 8 m,
  # approach to about 10 m (the camera sees little further).
  - do: joystick
    rate_hz: 5
    profile:
      - {duration: 18, yaw_rate_deg_s: 10}
      - {duration: 57, heave: -0.3}
      - {duration: 60, surge: 0.35}
      - {duration: 12}
  - {after: 2.0, do: note, text: "ROV-UNT: outer face imaged"}
  - {do: image_request, source: sonar}
  - {do: mode, mode: AUV-UNT}
  - {wait_for: {event: mode, mode: AUV-UNT}, timeout_s: 60}
  - {do: waypoint, name: recovery, north: 85.0, east: 25.0, depth: 8.0, speed: 0.5, radius: 2.0}
  - {wait_for: {event: task_done, name: recovery}, timeout_s: 400}
  - {after: 4.0, do: end}
