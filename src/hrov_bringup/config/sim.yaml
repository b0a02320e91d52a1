# hrov_sim/SimNodelet — the BlueROV2 Heavy simulator (every key: meaning, unit, default).
physics_dt_s: 0.01          # RK4 step, s (>= 100 Hz required)
control_period_s: 0.05      # one control tick: sensors out, thruster command back (lockstep), s
cmd_timeout_s: 0.5          # ESC failsafe: older thruster commands stop the thrusters, s
lockstep: true              # wait for the vehicle's thruster command of each tick (repeatable runs)
lockstep_timeout_s: 2.0     # wall-clock wait per tick before going on without a command, s
lockstep_give_up_misses: 15 # this many timeouts in a row: log who is missing and shut down (0 = never)
lockstep_wrench_participant: tether  # its ack of tick t counts once its sim/external_wrench stamped t is in ("" = none)
startup_timeout_s: 30.0     # wall-clock wait for the vehicle side at start-up, s
startup_settle_s: 1.0       # then wall time for processes outside the manager to connect before t = 0, s [0, 60]
                            # (run_scenario: 0, its scripted operator holds t = 0 until it is connected)
# tick_profile_path (set by sim.launch, arg tick_profile): absolute path of a JSON file written at
# the end of a lockstep run with where each tick's wall time went ("" = the log only)
vehicle:                    # thesis Table 2.2 and section 2.5
  mass_kg: 11.5
  iz_kg_m2: 0.245
  x_udot_kg: -27.08
  y_vdot_kg: -25.95
  z_wdot_kg: -29.91
  n_rdot_kg_m2: -1.00       # printed +1.00 in Table 2.2: read as a sign typo (see README)
  x_u_kg_s: -1.17
  y_v_kg_s: -1.17
  z_w_kg_s: -1.11
  n_r_kg_m_s: -0.5
  x_uu_kg_m: -46.27
  y_vv_kg_m: -46.27
  z_ww_kg_m: -50.28
  n_rr_kg_m: -1.0
  net_weight_n: -0.5        # weight minus buoyancy g_w of eq. (2.16), N (negative: rises)
  linear_model: false       # true: eq. (2.20) instead of eq. (2.18)
thrusters:                  # T200-like thrust curve, thrust = k rpm |rpm|
  k_forward_n_rpm2: 3.97e-6
  k_reverse_n_rpm2: 3.09e-6
  max_rpm: 3600.0
  time_constant_s: 0.1      # first-order RPM dynamics, s
current:
  mean_ned_m_s: [0.0, 0.0, 0.0]   # constant ocean current in NED, m/s
  gm_sigma_m_s: 0.0               # std dev of the Gauss-Markov part, m/s
  gm_time_constant_s: 60.0
noise:                      # sensor noise (1 sigma) and USBL timing
  dvl_sigma_m_s: 0.01
  ahrs_yaw_sigma_rad: 0.005
  ahrs_rate_sigma_rad_s: 0.002
  depth_sigma_m: 0.02
  altimeter_sigma_m: 0.05
  usbl_period_s: 1.0
  usbl_range_sigma_m: 0.1
  usbl_bearing_sigma_rad: 0.005
  usbl_elevation_sigma_rad: 0.005
  usbl_processing_latency_s: 0.3   # plus the two-way travel time, s
