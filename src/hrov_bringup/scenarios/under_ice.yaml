# Comprehensive case study (thesis section 7.3.5, Fig. 7.26-7.36): the under-ice mission and
# the default `make demo` scenario. Every capability runs at once: the ANCF tether, the
# acoustic virtual tether (VQ sonar / DEBT camera images), the sonar and camera simulators,
# obstacle detection with the OctoMap, and obstacle avoidance.
description: >
  AUV-T at 5 m, 30 m south of the origin of under_ice, the support ship 30 m further south.
  A waypoint leads north through the ice blocks (avoidance on: BK-fuzzy, reactive, gradual)
  towards the arc-shaped iceberg. Near it the operator switches to ROV-T for close-up imaging
  (DEBT camera images, then VQ sonar images) and dives to 25 m. Back in AUV-T a line leads
  north under the iceberg; the 100 m cable cannot follow: the body-x cable force exceeds
  50 N, the emergency stops the vehicle, the operator disconnects (AUV-T -> AUV-UNT) and the
  mission goes on over the virtual tether beyond the iceberg, where the operator switches to
  ROV-UNT to image the outer face with the camera and back to AUV-UNT for a last waypoint;
  the iceberg is then within 10 m: the obstacle emergency asks over the acoustic link and the
  operator lets the task continue.
world: under_ice
operator_script: under_ice_operator.yaml
initial: {north: -30.0, east: 0.0, depth: 5.0, yaw_deg: 0.0, mode: AUV-T}
# The camera renders in the remote modes only, one frame per vehicle acoustic frame (3 s),
# half a period before it (frames at 3k s, camera at 1.5 + 3k s).
launch_args: {tether: true, acoustic: true, perception: true, avoidance: true, camera: true,
              camera_rate_hz: 0.3333333333, camera_phase_s: 1.5, camera_modes: '[ROV-T, ROV-UNT]'}
record_topics: [/sim/external_wrench, /hrov/tether/state, /hrov/tether/shape, /hrov/fsm/alert_request,
                /hrov/alert_response, /topside/cmd/alert_response, /hrov/avoidance/status, /hrov/sonar/obstacles, /hrov/refs/avoidance,
                /hrov/sonar/closest_distance, /topside/cmd/mission, /hrov/control/mission,
                /topside/cmd/waypoint, /hrov/control/waypoint, /topside/cmd/mode_request,
                /hrov/mode_request, /topside/cmd/joystick, /topside/cmd/image_request,
                /hrov/comms/image_request, /topside/link/image, /topside/mode, /topside/task_status]
# Console screenshots (besides those at every mode change and alert): a camera image of the
# inner face in ROV-T (Fig. 7.36), a sonar image during the dive (Fig. 7.35) and a camera image
# of the outer face in ROV-UNT over the acoustic link.
snapshot_times: [150.0, 240.0, 560.0]
max_sim_time_s: 1200
max_wall_time_s: 900
criteria:
  - {name: mode_sequence, kind: mode_sequence, expected: [AUV-T, ROV-T, AUV-T, AUV-UNT, ROV-UNT, AUV-UNT]}
  - {name: min_true_distance_m, kind: min_obstacle_distance, bound: 1.0, world: under_ice}
  # Back in AUV-UNT after the outer-face close-up the iceberg is within 10 m: the obstacle
  # emergency (6.3.4) fires over the acoustic link and the operator lets the task continue.
  - {name: obstacle_emergencies, kind: emergencies, expected: 1}
  - {name: emergency_fired, kind: tether_emergency_fired, threshold_N: 50.0}
  - {name: force_zero_after_disconnect, kind: tether_force_zero_after_disconnect}
  - {name: avoidance_used, kind: method_time, methods: [bk_fuzzy, reactive, gradual], min_total_s: 10.0}
  - {name: frames_within_budget, kind: frames_within_budget}
  - {name: frames_rejected, kind: frames_rejected, bound: 0}
  - {name: camera_images, kind: images_received, source: camera, min_count: 20}
  - {name: sonar_images, kind: images_received, source: sonar, min_count: 20}
  - {name: operator_script, kind: script_status, expected: done}
