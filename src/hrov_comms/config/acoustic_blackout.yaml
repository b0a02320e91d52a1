# Fault injection for the virtual tether (tests/scenarios/test_virtual_tether_blackout.py,
# scenario hrov_bringup/scenarios/virtual_tether_blackout.yaml): a 10 s modem blackout
# (nothing arrives either way; packets on the air then are lost and retried) while the
# vehicle is driven by the joystick in ROV-UNT. Loaded on top of acoustic.yaml by
# launch/acoustic.launch (config:=acoustic_blackout).
modem:
  blackouts_s: [[30.0, 40.0]]     # [start, end] simulation seconds
