# hrov_sim/PerceptionNodelet (loaded by hrov_sonar/launch/perception.launch). Every key: meaning, unit, default.
lockstep_participant: perception  # name acknowledged on /sim/step_ack ("" = not a lockstep participant)
defer_ping_ack: true        # ping ticks are acknowledged by the detection nodelet after it published
sonar:
  enabled: true             # render the forward-looking sonar
  ping_rate_hz: 2.0         # pings per second of simulation time; <= c / (2 R) = 12.5 Hz at 60 m (section 6.1)
  beams: 512                # raw image width (one column per beam, 1 deg x 10 deg beams over 60 deg)
  rows: 512                 # raw image height h: row d <-> range d R / h (eq. 6.5)
  max_range_m: 60.0         # R [m]
  rays_per_beam: 11         # rays across the 15 deg elevation fan
  mount_tilt_deg: 0.0       # downward tilt of the sonar axis [deg]. 0 (horizontal, the plane phi = 0 of eq. 6.2):
                            # with the simulator's default 7 deg the seabed fills the fan from ~20 m at 5-7 m
                            # altitude and its speckle gives false obstacles (measured, hrov_sonar/README.md)
  mount_frd_m: [0.22, 0.0, 0.12]  # sonar origin in the body frame (FRD) [m], front underside
  display: true             # also publish the 600 x 504 fan (only when someone subscribes)
camera:
  enabled: false            # render the bow camera (768 x 492); off unless a scenario needs it
  rate_hz: 1.0              # frames per second of simulation time
  phase_s: 0.0              # simulation time of the first frame [s]
  modes: []                 # render only in these modes, e.g. [ROV-T, ROV-UNT]; [] = every mode
  width: 768
  height: 492
markers:
  period_s: 1.0             # republish /sim/world_markers (only when the world has moving obstacles) [s sim]
