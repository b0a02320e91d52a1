# Gateway schema of the acoustic virtual tether: config/schema.yaml (exactly Tables A.1-A.3)
# plus EXTENSION groups the gateways need to carry the operator interface of the wired link
# over the acoustic link (hrov_comms/README.md "Gateways"). The extensions are appended at the
# end of each direction, so the Table groups keep their header bits; a frame costs one header
# bit per extension group. hrov_codec report --schema config/gateway_schema.yaml prints them.
# Virtual-tether field schema: thesis Appendix A, Tables A.1 (group order), A.2 and A.3.
#
# Each direction lists its groups in Table A.1 order (top to bottom); that order is also
# the order of the bits of the burst-frame header bitmask (thesis section 4.3, Fig. 4.5).
# A field is quantised with the fixed-length encoding of section 4.3:
#   bits = max(1, ceil(log2(round((upper - lower) / resolution) + 1)))
# Keys of a field:
#   name        snake_case Data Type of Tables A.2/A.3 (`value` for single-field groups)
#   lower/upper limits, in the units of the tables (metres, m/s, degrees, deg/s, pixels)
#   resolution  scale division of the tables (same unit)
#   wrap        optional, default false: the field is a full circle (upper - lower is one
#               period), values outside are wrapped into range instead of clamped.
#               Set for yaw, yaw_ref and longitude (a longitude of 181 deg is -179 deg).
#               Latitude, roll and pitch (+-90 deg) are not circles: they are clamped.
# A group with `payload` is variable length (Table A.1: "fixed-length encoding not applied"):
#   unit         bits | bytes: unit of the length field and of the data
#   length_bits  width of the length field, counted in `unit`
#   ascii        optional, default false: every byte must be 7-bit ASCII
#   codebook     optional, default false: the data depends on the shared VQ codebook, so
#                the frame carries the codebook id when this group is present
# Its `fields` (if any) are sent with the fixed-length groups; its data after them.
schema_version: 1

operator_to_vehicle:
  - group: support_ship_position        # Table A.2 "ASV's State": 51 bits
    fields:
      - {name: latitude,  lower: -90,  upper: 90,  resolution: 0.00001}
      - {name: longitude, lower: -180, upper: 180, resolution: 0.00001, wrap: true}
  - group: joystick_commands            # Table A.2 "ROV Commands": 78 bits
    fields:
      - {name: surge_ref,    lower: -0.5,   upper: 0.5,   resolution: 0.001}  # m/s
      - {name: sway_ref,     lower: -0.5,   upper: 0.5,   resolution: 0.001}  # m/s
      - {name: heave_ref,    lower: -0.5,   upper: 0.5,   resolution: 0.001}  # m/s
      - {name: yaw_rate_ref, lower: -32.0,  upper: 32.0,  resolution: 0.01}   # deg/s
      - {name: yaw_ref,      lower: -180.0, upper: 180.0, resolution: 0.001, wrap: true}  # deg
      - {name: depth_ref,    lower: 0.0,    upper: 50.0,  resolution: 0.001}  # m
  - group: waypoint_target              # 50 bits; UTM metres
    fields:
      # Table A.2 prints the easting limits swapped (upper 491000, lower 493000); read as
      # [491000, 493000] like Table A.3.
      - {name: northing, lower: 4290000, upper: 4310000, resolution: 0.001}
      - {name: easting,  lower: 491000,  upper: 493000,  resolution: 0.0001}
  - group: debt_compression_ratio       # 7 bits
    fields:
      - {name: value, lower: 0, upper: 100, resolution: 1}
  - group: roi_flag                     # 1 bit
    fields:
      - {name: value, lower: 0, upper: 1, resolution: 1}
  - group: roi_shift                    # 7 bits
    fields:
      - {name: value, lower: 0, upper: 100, resolution: 1}
  - group: roi_coordinates              # 38 bits; camera pixels (768 x 492)
    fields:
      - {name: x0, lower: 0, upper: 768, resolution: 1}
      - {name: y0, lower: 0, upper: 492, resolution: 1}
      - {name: x1, lower: 0, upper: 768, resolution: 1}
      - {name: y1, lower: 0, upper: 492, resolution: 1}
  - group: operational_mode_flag        # 2 bits
    fields:
      - {name: value, lower: 1, upper: 4, resolution: 1}
  - group: sonar_or_camera_flag         # 1 bit
    fields:
      - {name: value, lower: 0, upper: 1, resolution: 1}
  - group: obstacle_avoidance_flag      # 1 bit
    fields:
      - {name: value, lower: 0, upper: 1, resolution: 1}
  - group: obstacle_emergency_response  # 1 bit
    fields:
      - {name: value, lower: 0, upper: 1, resolution: 1}
      # Extension (issue 19), 1 bit, only in answer frames: 1 = the answer is "surface"
      # (offered by the vehicle's fault alerts; value is then 0).
      - {name: surface, lower: 0, upper: 1, resolution: 1}
  - group: mission_file                 # ASCII text, up to 65535 bytes
    payload: {unit: bytes, length_bits: 16, ascii: true}
  # ---- extensions (not in Table A.2) -------------------------------------------------
  - group: joystick_valid               # 6 bits: which joystick references are valid
    fields:                             # bit 0 surge, 1 sway, 2 heave, 3 yaw_rate, 4 yaw, 5 depth
      - {name: value, lower: 0, upper: 63, resolution: 1}
  - group: waypoint_params              # 29 bits: the rest of a waypoint task
    fields:
      - {name: depth,       lower: 0, upper: 50, resolution: 0.01}   # m
      - {name: depth_valid, lower: 0, upper: 1,  resolution: 1}      # 0: keep the current depth
      - {name: speed,       lower: 0, upper: 2,  resolution: 0.01}   # m/s
      - {name: radius,      lower: 0, upper: 10, resolution: 0.1}    # m
  - group: task_command                 # 1 bit: abort the running task
    fields:
      - {name: value, lower: 1, upper: 1, resolution: 1}
  - group: dof_mask                     # 4 bits, co-control (issue 21): the operator's DOF, sent
    fields:                             # with operational_mode_flag; bit 0 surge, 1 sway,
      - {name: value, lower: 0, upper: 15, resolution: 1}   # 2 heave/depth, 3 yaw (OperationalMode.DOF_*)

vehicle_to_operator:
  - group: hrov_state                   # Table A.3 "HROV's State": 174 bits
    fields:
      - {name: northing, lower: 4290000, upper: 4310000, resolution: 0.001}   # m
      - {name: easting,  lower: 491000,  upper: 493000,  resolution: 0.0001}  # m
      - {name: surge,    lower: -0.5,    upper: 0.5,     resolution: 0.001}   # m/s
      - {name: sway,     lower: -0.5,    upper: 0.5,     resolution: 0.001}   # m/s
      - {name: heave,    lower: -0.5,    upper: 0.5,     resolution: 0.001}   # m/s
      - {name: yaw_rate, lower: -32.0,   upper: 32.0,    resolution: 0.01}    # deg/s
      - {name: roll,     lower: -90.0,   upper: 90.0,    resolution: 0.01}    # deg
      - {name: pitch,    lower: -90.0,   upper: 90.0,    resolution: 0.01}    # deg
      - {name: yaw,      lower: -180.0,  upper: 180.0,   resolution: 0.001, wrap: true}  # deg
      - {name: depth,    lower: 0.0,     upper: 50.0,    resolution: 0.001}   # m
      - {name: altitude, lower: 0.0,     upper: 50.0,    resolution: 0.001}   # m
  - group: emergency_request            # 1 bit (a single value: its presence is the alarm)
    fields:
      - {name: value, lower: 1, upper: 1, resolution: 1}
      # Extension (issue 19), 1 bit, only in the frames that carry the alarm: 1 when the
      # pending alert is a fault alert that also offers "surface" (the Table's alarm offers
      # switch to ROV or continue only), so the operator can answer it over this link.
      - {name: surface_offered, lower: 0, upper: 1, resolution: 1}
  - group: obstacle_distance            # 13 bits; m
    fields:
      - {name: value, lower: 0, upper: 60, resolution: 0.01}
  - group: obstacle_proximity_alert     # 1 bit (a single value)
    fields:
      - {name: value, lower: 1, upper: 1, resolution: 1}
  - group: mode_transition_confirmation # 1 bit
    fields:
      - {name: value, lower: 0, upper: 1, resolution: 1}
  - group: task_flag                    # 1 bit
    fields:
      - {name: value, lower: 0, upper: 1, resolution: 1}
  - group: image                        # sonar (VQ, section 4.2.2) or camera (DEBT, 4.2.1)
    fields:
      # Extension of Table A.1: which codec produced the data, so a frame decodes on its
      # own even right after the operator toggled sonar_or_camera_flag.
      - {name: kind, lower: 0, upper: 1, resolution: 1}   # 0 = sonar VQ, 1 = camera DEBT
    payload: {unit: bits, length_bits: 24, codebook: true}
  # ---- extensions (not in Table A.3) -------------------------------------------------
  - group: vehicle_mode                 # 7 bits: the vehicle's mode, whether an alert holds it
    fields:                             # and the co-control DOF mask
      - {name: mode,    lower: 1, upper: 4, resolution: 1}   # OperationalMode constants
      - {name: stopped, lower: 0, upper: 1, resolution: 1}
      - {name: dof_mask, lower: 0, upper: 15, resolution: 1} # OperationalMode.DOF_* (issue 21)
  - group: task_state                   # 23 bits: progress of the task (Table A.3 only has the flag)
    fields:
      - {name: state,    lower: 0, upper: 7,    resolution: 1}   # TaskStatus STATE_*
      - {name: section,  lower: 0, upper: 1023, resolution: 1}
      - {name: sections, lower: 0, upper: 1023, resolution: 1}
