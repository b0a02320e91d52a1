# hrov_tether/ForceObserverNodelet: the sensorless tether-force estimate (issue 15, thesis section
# 8.1). Vehicle side: the vehicle's own model, not the simulator's. Every number is bounds-checked
# at start-up (a value out of range stops the nodelet naming the key, its value and the bounds).
vehicle:                    # the vehicle's model, Table 2.2 and section 2.5 (as sim.yaml vehicle:)
  mass_kg: 11.5
  iz_kg_m2: 0.245
  x_udot_kg: -27.08
  y_vdot_kg: -25.95
  z_wdot_kg: -29.91
  n_rdot_kg_m2: -1.00       # printed +1.00 in Table 2.2: read as a sign typo (hrov_sim README)
  x_u_kg_s: -1.17
  y_v_kg_s: -1.17
  z_w_kg_s: -1.11
  n_r_kg_m_s: -0.5
  x_uu_kg_m: -46.27
  y_vv_kg_m: -46.27
  z_ww_kg_m: -50.28
  n_rr_kg_m: -1.0
  net_weight_n: -0.5        # the vehicle's trim (weight minus buoyancy), N
  linear_model: false       # true: eq. (2.20)
thrusters:                  # section 2.7, as the thrust allocation assumes (control.yaml)
  k_forward_n_rpm2: 3.97e-6 # [1e-9, 1e-3]
  k_reverse_n_rpm2: 3.09e-6 # [1e-9, 1e-3]
  max_rpm: 3600.0           # [1, 1e5]
  time_constant_s: 0.1      # first-order RPM lag, s, [0, 10]
observer:                   # EKF with disturbance states (force_observer.h); order surge, sway, heave, yaw
  velocity_measurement_sigma: [0.01, 0.01, 0.01, 0.002]  # m/s, rad/s: navigation velocity noise (DVL, gyro), (0, 10]
  velocity_process_noise: [1.0e-6, 1.0e-6, 1.0e-6, 1.0e-6]  # (m/s)^2/s: model error, (0, 1e3]
  disturbance_process_noise: [20.0, 20.0, 20.0, 2.0]  # N^2/s ((N m)^2/s): how fast a tether force changes, (0, 1e8];
                            # measured in tether_emergency (README): 200 -> Fx RMS error 2.27 N, 50 N crossing
                            # 3.1 s early; 50 -> 1.40 N, 1.6 s; 20 -> 1.04 N, 0.5 s (the disconnection step
                            # is followed within 0.15 s with each)
  initial_disturbance_sigma: [50.0, 50.0, 50.0, 10.0]    # N, N m, (0, 1e5]
  thrust_substep_s: 0.01    # sub-step of the thruster lag within a tick, s, [1e-4, 0.1]
  max_gap_s: 1.0            # a longer gap between navigation samples restarts the estimate, s, [0.01, 1]
thruster_residual:          # a weakened thruster without RPM feedback (issue 19, thruster_residual.h)
  enabled: true             # publish thruster_weak detections on /hrov/faults/detections
  window_s: 20.0            # sliding window of the fit, s, [1, 600]
  eval_period_s: 0.5        # s
  min_loss: 0.3             # report a thruster that gives <= 70 % of the modelled thrust, [0.05, 0.99]
  max_loss: 1.3             # a fitted loss above this is no thruster's, [min_loss, 3]
  min_excitation_n: 1.0     # RMS variation of the thruster's force over the window, N
  min_explained: 0.5        # of the window's residual variance the joint fit explains
  max_other_loss: 0.15      # every other thruster's fitted |loss| at most this, [0, min_loss]
  min_z: 5.0                # the loss over its standard error
  min_condition: 1.0e-3     # smallest / largest eigenvalue of the normal equations (excitation)
  hold_s: 2.0               # suspected this long before it is flagged, s
  sigma_surge_n: 2.0        # weights of the residual: N, N, N m
  sigma_sway_n: 2.0
  sigma_yaw_n_m: 0.5
