# hrov_sonar detection parameters for the simulated BlueROV2 Heavy (format: config/sonar_detection.yaml).
# The mount matches config/perception_sim.yaml's sonar (offset, horizontal: tilt 0), so the
# projection plane of eq. (6.2) (phi = 0) is horizontal at the sonar's depth.
detection:
  power_law_exponent: 1.3
  power_law_gain: 0.1
  n20_area_px: 20
  n20_max_count: 30
  min_obstacle_area_px: 19   # obstacles >= 20 px (thesis: > 10). Regions < 20 px are what N20 counts as specks;
                             # simulated seabed speckle reaches 11-19 px (measured, README), ships are larger
  max_threshold_steps: 255
  n20_search_budget: 1.0     # work cap of the early-exit N20 search, pixel visits per image pixel (speed only,
                             # the result is the same; 0 = exact one-pass counts only; README "Worst case") [-]
sonar:
  max_range_m: 60.0
  fov_deg: 60.0
  mount_offset_frd_m: [0.22, 0.0, 0.12]
  mount_rpy_deg: [0.0, 0.0, 0.0]
octomap:
  resolution_m: 0.5
  prob_hit: 0.7
  prob_miss: 0.4
  clamping_min: 0.12
  clamping_max: 0.97
  occupancy_threshold: 0.5
  clear_empty_beams: true
  clear_beam_stride: 4      # clear every 4th empty beam (speed; the hit beams are all cleared)
