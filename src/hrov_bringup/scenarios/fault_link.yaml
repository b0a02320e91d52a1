# Issue 19: the link as a fault kind. The vehicle surveys a line in AUV-UNT with the acoustic
# virtual tether as its only link to the operator. At 30 s the modem link's loss rate goes to 1
# for 40 s (as virtual_tether_blackout's modem config does, but injected as a fault: marked on
# /sim/faults, applied by the modem emulator). The vehicle finds it from what it hears: no
# operator frame (one every 3 s) for link_silence_s = 15 s (hrov_comms/link_watch.h). In an
# autonomous mode the task goes on (non-stopping alert, "continue or surface"); the alert
# reaches the operator when the link is back. Over the acoustic link an alert travels as the
# 1-bit emergency request of Table A.2 and its answer as the 1-bit response (switch to ROV or
# continue): "surface" cannot be answered over this link yet (fault_depth_stuck_surface answers
# it over the cable). The operator answers continue and the line is finished.
description: >
  AUV-UNT line at 8 m over the acoustic link; the link loses every packet from 30 s to 70 s;
  the operator answers the link alert with continue.
world: open_water
operator_script: fault_link_operator.yaml
initial: {north: 0.0, east: 0.0, depth: 8.0, yaw_deg: 0.0, mode: AUV-UNT}
launch_args: {acoustic: true}
faults:
  - {kind: loss, target: link, start_s: 30.0, duration_s: 40.0, probability: 1.0}
record_topics: [/topside/cmd/mission, /hrov/control/mission, /topside/cmd/alert_response, /hrov/alert_response,
                /topside/alerts, /topside/mode]
max_sim_time_s: 220
max_wall_time_s: 400
criteria:
  - {name: fault_marked, kind: fault_marks, expected: 1}
  - {name: detection_delay_s, kind: detection_delay, fault: {kind: loss, target: link}, detect: link_silent,
     bound: 16.0}
  - {name: false_alarms, kind: false_alarms, bound: 0}
  - {name: alert_raised, kind: alert_raised, contains: "link_silent acoustic"}
  - {name: line_cross_track_rms_m, kind: task_cross_track_rms, task: line, bound: 1.0, skip_s: 10}
  - {name: mode_sequence, kind: mode_sequence, expected: [AUV-UNT]}
  - {name: operator_script, kind: script_status, expected: done}
