# Fault injection on the virtual tether (thesis section 7.3.2): a 10 s modem blackout
# (hrov_comms/config/acoustic_blackout.yaml: [30, 40] s) while the operator drives the vehicle
# in ROV-UNT with the joystick. The vehicle re-publishes the last references it received for
# 5 s, then stops re-publishing; the references selection then selects STOP and the vehicle
# stops. After the blackout the frames get through again and the joystick takes over.
description: >
  ROV-UNT at 5 m, surge 0.3 m/s on the joystick for 50 s over the acoustic link; the modem
  hears nothing from 30 s to 40 s.
world: wreck_site
operator_script: virtual_tether_blackout_operator.yaml
initial: {north: 0.0, east: 0.0, depth: 5.0, yaw_deg: 0.0, mode: ROV-UNT}
launch_args: {acoustic: true, acoustic_config: acoustic_blackout}
record_topics: [/topside/cmd/joystick, /topside/mode, /topside/cmd/mode_request, /hrov/mode_request]
max_sim_time_s: 200
max_wall_time_s: 300
criteria:
  - {name: stops_after_link_loss, kind: link_loss_stop, window: [30.0, 40.0], timeout_s: 5.0, stop_speed_m_s: 0.1}
  - {name: link_recovers_s, kind: link_recovery, window: [30.0, 40.0], bound: 7.0}
  - {name: frames_within_budget, kind: frames_within_budget}
  - {name: frames_rejected, kind: frames_rejected, bound: 0}
  - {name: mode_sequence, kind: mode_sequence, expected: [ROV-UNT]}
  - {name: operator_script, kind: script_status, expected: done}
