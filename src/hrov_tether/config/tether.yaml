# hrov_tether: ANCF tether cable parameters (thesis Table 5.1, section 7.1.5). SI units, NED.
cable:
  length_m: 100.0                 # L, Table 5.1
  diameter_m: 0.004               # d_c, Table 5.1
  density_kg_m3: 1273.0           # rho_c, Table 5.1
  youngs_modulus_Pa: 0.16e9       # E, Table 5.1
  area_m2: 1.2566e-5              # A, Table 5.1
  area_moment_m4: 6.0e-9          # I, Table 5.1
  breaking_strain: 0.10           # ours: the cable's reach is length_m * (1 + this) = 110 m; a
                                  # vehicle farther from the ship end is refused
  end_condition: pinned           # ours: end positions held, slopes free (MoorDyn, catenary);
                                  # clamped = the thesis's (5.22), slopes held too (README "Accuracy")
  axial_strain: engineering       # ours: tension EA (|r_x| - 1); green = the thesis's (5.3)
                                  # eps11 = (r_x.r_x - 1)/2, +3 % tension at 2 % stretch
  drag_law: thesis                # thesis (default): (5.6)-(5.12), C_d(Re_n) and f_t, f_n(eta);
                                  # constant_coefficients: MoorDyn's law (ours, for comparing
                                  # the two codes with the same physics, README "Downstream"):
                                  # f = -1/2 rho_w d (cd_normal |v_n| v_n + cd_axial pi |v_t| v_t)
  cd_normal: 1.235                # [0, 10] -, MoorDyn's Cd (constant_coefficients only); default
                                  # = C_d(Re_n at 0.2 m/s) f_n(pi/2), the perpendicular mapping
  cd_axial: 0.01183               # [0, 10] -, MoorDyn's CdAx on the perimeter pi d
                                  # (constant_coefficients only); default C_d(30) f_t(0) / pi
  elements: 6                     # gradient-deficient ANCF beams, section 5.1
  element_grading: 16.0           # leg / end element length (ours): 2 m end elements resolve the
                                  # clamps of (5.22) (TetherParams, README "Accuracy")
  sag_refinement: 2.0             # leg / central element length (ours): the slack cable's sag /
                                  # drag-bent turn at mid-span; 1 = plain geometric grading with
                                  # longest/shortest = element_grading (1, 1 = the thesis's equal
                                  # elements). Defaults: 2, 32, 16, 16, 32, 2 m
  adaptive_mesh: true             # ours (default): place the nodes by the static shape at start-up
                                  # (solved on adaptive_reference_elements equal elements, then
                                  # the n_e nodes equidistribute arc length and turning) and move
                                  # them as the shape changes; false = the fixed graded mesh above
                                  # (README "Adaptive mesh"). Downstream slack in the current:
                                  # +82/+75 % -> -0.6/+0.8 % of the converged model; start-up
                                  # ~3-5x longer
  adaptive_reference_elements: 24 # [2, 200] equal elements of the reference solve
  adaptive_turn_share: 0.5        # [0, 0.95] share of the nodes placed by the tangent's turning
  adaptive_min_element_m: 2.0     # (0, L/n_e] m shortest element (explicit-step stability at dt)
  adaptive_check_period_s: 0.05   # [0, 3600] s run-time mesh check, 0 = mesh fixed after start-up
  adaptive_remesh_ratio: 1.1      # (1, 100] start moving the nodes when the worst element carries
                                  # this times the indicator share it had when placed (hysteresis)
  adaptive_max_node_move_m: 0.02  # (0, L] m per node and check: small moves, small strain artefacts
environment:
  water_density_kg_m3: 1023.0     # rho_w, section 5.2.2
  gravity_m_s2: 9.81
  inflow_m_s: [0.0, 0.2, 0.0]     # U in NED, section 7.1.5
  kinematic_viscosity_m2_s: 9.1e-7  # nu; the thesis's "0.0091" is cm^2/s
  added_mass_coefficient: 1.0     # C_a, section 7.1.5
integration:
  dt_s: 0.001                     # RK2 step, section 7.1.2 (vehicle step / 20)
  axial_damping_s: 2.0e-4         # Kelvin-Voigt damping (ours): stabilises RK2 on axial modes
  mass_refresh_steps: 10          # added-mass matrix re-factorised every N sub-steps (ours)
  reynolds_floor: 30.0            # lower bound of Re_n in C_d (ours), bounds tangential drag
vehicle:
  attachment_body_m: [-0.228, 0.0, 0.0]  # r_c, FRD, section 7.1.5
ship:
  slope: [0.0, 1.0, 0.0]          # r_x at the ship end, (5.22)
emergency:
  threshold_N: 50.0               # |Fx_body| above which the alert fires, section 5.5.1
  rearm_fraction: 0.8             # after dismiss/ROV: re-arm once |Fx| < 0.8 * threshold...
  rearm_hold_s: 5.0               # ...for this long (ours, hysteresis)
startup:                          # how the cable gets to rest at t = 0 (no start transient)
  method: relax                   # relax: pseudo-dynamic relaxation under the static forces, then
                                  # Newton (~0.4 s); static: Newton continuation in U (3-20 s here)
  max_relax_time_s: 300.0         # pseudo-time limit of the relaxation, s
  relax_damping_1_s: 0.4          # mass-proportional damping of the relaxation, 1/s
  rest_velocity_m_s: 1.0e-3       # at rest below this max |e_dot|; then Newton polishes
node:                             # TetherNodelet (hrov_tether/launch/tether.launch)
  shape_period_s: 0.5             # cable shape on /hrov/tether/{shape,marker} every 0.5 s (2 Hz)
  shape_points_per_element: 10    # samples per ANCF element in the published shape
  inflow_source: config           # config: environment.inflow_m_s (thesis); sim: the simulator's
                                  # mean current (/sim/current/mean_ned_m_s)
  ship_depth_m: 0.0               # NED z of the ship end (support_ship of the world file)
  alert_timeout_s: 5.0            # no /hrov/alerts echo within this: the alert was refused, re-arm
  emergency_source: measured      # input of the emergency: measured (the cable force at the vehicle,
                                  # a load cell) or estimated (/hrov/tether/force_estimate of
                                  # ForceObserverNodelet, no load cell; launch force_observer.launch)
