# hrov_fsm/RefSelNodelet — references selection (Fig. 7.1).
max_surge_m_s: 1.5          # references beyond these limits are rejected (not clamped)
max_sway_m_s: 1.5
max_heave_m_s: 1.0
max_depth_m: 100.0
max_yaw_rate_rad_s: 1.0
source_timeout_s: 1.0       # a source silent for longer is no longer selected, s
mode_heartbeat_timeout_s: 2.0   # no hrov_fsm heartbeat for longer (wall clock): hold the vehicle (STOP) and alert, s
max_future_stamp_s: 5.0         # references stamped further ahead of their arrival are rejected (counted), s
surface_rate_m_s: 0.25          # ascent rate of the depth reference after an alert answered 'surface' (issue 19), m/s, (0, max_heave_m_s]
