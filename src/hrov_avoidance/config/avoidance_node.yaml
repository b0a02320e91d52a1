# hrov_avoidance/AvoidanceNodelet ROS parameters (launch/avoidance.launch). The method's
# parameters are in config/avoidance.yaml (config_file).
enabled: true               # initial operator flag; /hrov/avoidance/enable (std_msgs/Bool) changes it
lockstep_participant: avoidance  # acknowledges every tick on /sim/step_ack ("" = none)
control_period_s: 0.05      # control tick [s]: sonar data stamped before tick - period/2 are used
obstacle_timeout_s: 1.5     # obstacles of a ping older than this are dropped (no sonar) [s sim]
require_task: true          # avoid only while a task (waypoint / path) is running or paused
use_occupancy_veto: true    # veto the gradual turn with the OctoMap's occupied voxels
max_obstacle_range_m: 45.0  # detections farther than this are ignored [m]: beyond the 40 m decision range,
                            # the simulated far field holds seabed speckle (hrov_sonar/README.md)
veto_half_height_m: 3.0     # voxels within this of the vehicle depth count for the veto [m]
veto_min_range_m: 1.0       # voxels closer than this are ignored by the veto [m]
alert_ack_timeout_s: 0.5    # after an alert request, ack the tick at the FSM's mode update or after this [s wall]
emergency_confirm_timeout_s: 2.0  # emergency not raised by the FSM within this: treated as declined [s sim]
nav_wait_s: 0.5             # a tick waits at most this for its navigation state (stamped >= the tick) [s wall]
nav_stale_s: 1.0            # newest navigation state older than this behind the tick: a dropout, no wait [s sim]
