# Scenario 2 (thesis section 7.3.2, Fig. 7.8-7.12): virtual tether at a wreck.
description: >
  Untethered from the start: AUV-UNT lawnmower survey over the wreck with USBL-aided
  navigation, the mission file sent to the vehicle over the emulated acoustic modem link; a
  switch to ROV-UNT for a close-up of the wreck driven by scripted joystick input carried by
  the link (re-published at 10 Hz on the vehicle); back to AUV-UNT and a waypoint towards the
  support ship. Every operator command goes through /topside/cmd/* and the acoustic gateways;
  the vehicle sends its state, task state and VQ-coded sonar images about every 3 s.
world: wreck_site
operator_script: virtual_tether_operator.yaml
initial: {north: 0.0, east: 0.0, depth: 3.0, yaw_deg: 0.0, mode: AUV-UNT}
launch_args: {acoustic: true}
record_topics: [/topside/cmd/mission, /hrov/control/mission, /topside/cmd/waypoint, /hrov/control/waypoint,
                /topside/cmd/mode_request, /hrov/mode_request, /topside/cmd/joystick, /topside/cmd/image_request,
                /hrov/comms/image_request, /topside/link/image, /topside/mode, /topside/task_status,
                /hrov/sonar/closest_distance]
max_sim_time_s: 1200
max_wall_time_s: 900
criteria:
  - {name: mode_sequence, kind: mode_sequence, expected: [AUV-UNT, ROV-UNT, AUV-UNT]}
  - {name: frames_within_budget, kind: frames_within_budget}
  - {name: frames_rejected, kind: frames_rejected, bound: 0}
  - {name: mission_latency_s, kind: command_latency, command: mission, bound: 8.0}
  - {name: waypoint_latency_s, kind: command_latency, command: waypoint, bound: 8.0}
  - {name: mode_request_latency_s, kind: command_latency, command: mode_request, bound: 8.0}
  # Measured 1.4-1.45 s in most runs, 5.45 s once (a fresh-clone make test): at rtf 0 a change
  # of the scripted operator can miss a topside frame when its process lags the simulation.
  - {name: joystick_latency_s, kind: joystick_latency, bound: 6.5}
  - {name: survey_cross_track_rms_m, kind: task_cross_track_rms, task: survey, bound: 1.5, skip_s: 60}
  - {name: waypoints_reached_m, kind: waypoint_error, bound: 1.5}
  - {name: operator_script, kind: script_status, expected: done}
