# Issue 19: a weakened thruster without RPM feedback. At 45 s t3_rear_starboard gives 40 % of its
# thrust for good (a fouled propeller: it turns at the commanded RPM, so the ESC telemetry looks
# healthy and the RPM monitor cannot see it). The speed loops' integrators make up the lost
# thrust; what is left is the residual between the motion the chapter 2 model predicts for the
# commanded thrust and the navigation (hrov_tether ForceObserver + thruster_residual.h).
# A constant thrust loss cannot be told from a constant disturbance (a current, a pull): the fit
# needs the thrusters' forces to vary within its 20 s window, in more than the surge direction
# (surge alone leaves one combination of the four horizontal thrusters unknown). A lawnmower at
# one speed with 8 m turns varies them by 0.2-0.5 N RMS only; this survey changes speed on every
# leg (0.25-0.6 m/s: the drag, so each thruster's force, changes by 1-3 N) and joins its 8 m legs
# by tight half circles (radius 2 m at 0.5 m/s: 0.25 rad/s, the yaw and sway rows). The alert
# proposes to continue or hand over; answered continue, the survey goes on.
description: >
  AUV-T survey at 6 m: eight 8 m legs 4 m apart at 0.25-0.6 m/s joined by 2 m half circles;
  t3_rear_starboard weakened to 40 % at 45 s; found from the model residual.
world: open_water
operator_script: fault_thruster_weak_operator.yaml
initial: {north: 20.0, east: -5.0, depth: 6.0, yaw_deg: 0.0, mode: AUV-T}
launch_args: {force_observer: true}
faults:
  - {kind: weakened, target: t3_rear_starboard, start_s: 45.0, permanent: true, fraction: 0.4}
record_topics: [/hrov/tether/force_estimate]
max_sim_time_s: 400
max_wall_time_s: 900
criteria:
  - {name: fault_marked, kind: fault_marks, expected: 1}
  - {name: detection_delay_s, kind: detection_delay, fault: {kind: weakened, target: t3_rear_starboard},
     detect: thruster_weak, target: t3_rear_starboard, bound: 90.0}
  - {name: false_alarms, kind: false_alarms, bound: 0}
  - {name: alert_raised, kind: alert_raised, contains: "thruster_weak t3_rear_starboard"}
  - {name: path_cross_track_rms_m, kind: cross_track_rms, bound: 1.0, skip_s: 10}
  - {name: mode_sequence, kind: mode_sequence, expected: [AUV-T]}
  - {name: operator_script, kind: script_status, expected: done}
