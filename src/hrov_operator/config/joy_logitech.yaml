# Joystick -> references mapping of hrov_operator joy_teleop (Logitech F310/F710, XInput mode).
# Every key is optional (these are the defaults); unknown keys are refused.
deadman_button: 4        # button index that must be held to drive (4 = LB); null = no dead-man
deadzone: 0.1            # |axis| <= deadzone counts as 0; beyond, rescaled to reach 1 at full stick
rate_hz: 10.0            # how often references are sent while the dead-man is held
stale_s: 0.5             # no sensor_msgs/Joy for this long = joystick lost: send zero once, then stop
axes:                    # reference = scale * axis (axes as sensor_msgs/Joy: stick forward / left = +1)
  surge:    {axis: 1, scale: 0.5}        # left stick up/down      -> surge, m/s (+ ahead)
  sway:     {axis: 0, scale: -0.5}       # left stick left/right   -> sway, m/s (+ starboard, FRD)
  heave:    {axis: 4, scale: -0.3}       # right stick up/down     -> heave, m/s (+ down)
  yaw_rate: {axis: 3, scale: -0.5236}    # right stick left/right  -> yaw rate, rad/s (+ clockwise from above; 30 deg/s)
# Outputs are clamped to Table A.2: |surge|, |sway|, |heave| <= 0.5 m/s, |yaw rate| <= 32 deg/s.
