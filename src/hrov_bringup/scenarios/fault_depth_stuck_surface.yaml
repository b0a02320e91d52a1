# Issue 19: fault_depth_stuck answered "surface" instead of left holding. The depth sensor
# sticks at 15 s in the descent; the navigation finds it (depth from the integrated DVL heave
# speed from then on), the stopping alert proposes hold, hand-over or surface, and the operator
# answers surface: the mode machine is surfacing (the mode is kept) and the references selection
# takes the depth reference to 0 at 0.25 m/s (refsel.yaml surface_rate_m_s), logged.
description: >
  AUV-T waypoint 30 m north at 15 m from 2 m; the depth sensor sticks at 15 s; surface.
world: open_water
operator_script: fault_depth_stuck_surface_operator.yaml
initial: {north: 5.0, east: 0.0, depth: 2.0, yaw_deg: 0.0, mode: AUV-T}
faults:
  - {kind: stuck, target: depth, start_s: 15.0, permanent: true}
max_sim_time_s: 120
max_wall_time_s: 300
criteria:
  - {name: fault_marked, kind: fault_marks, expected: 1}
  - {name: detection_delay_s, kind: detection_delay, fault: {kind: stuck, target: depth}, detect: depth_stuck,
     bound: 5.0}
  - {name: false_alarms, kind: false_alarms, bound: 0}
  - {name: alert_raised, kind: alert_raised, contains: "depth_stuck depth"}
  - {name: surfaced_s, kind: surfaced, bound: 45.0, max_rate: 0.45}
  - {name: mode_sequence, kind: mode_sequence, expected: [AUV-T]}
  - {name: operator_script, kind: script_status, expected: done}
