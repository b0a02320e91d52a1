# hrov_sonar/DetectionNodelet ROS parameters (loaded by launch/perception.launch).
lockstep_participant: perception  # acknowledges the ping ticks (with the simulator's defer_ping_ack); "" = none
nav_wait_s: 0.5             # wall time to wait for the navigation state of a ping before using the latest [s]
nav_buffer_s: 2.0           # navigation states kept for the closest-stamp lookup [s sim]
max_nav_age_s: 0.25         # a ping farther than this from every buffered state is not localised [s]
cloud_every_n_pings: 1      # publish /hrov/sonar/octomap_points every n pings (the avoidance veto uses it)
octomap_markers_period_s: 2.0  # /hrov/sonar/octomap_markers period [s sim]; 0 = never
octomap_marker_tile_m: 10.0    # tile side of the markers [m]: only changed tiles are republished; [resolution, 1000]
octomap_save_path: ""  # default file of the save_octomap service: absolute (relative ones are refused); "": the request must give one
octomap:
  enabled: true
