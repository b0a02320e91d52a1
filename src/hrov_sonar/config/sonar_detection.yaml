# hrov_sonar parameters (thesis section 6.2 / 7.1.3, thesis_tables.yaml section_6_2_detection).
# Every key: meaning, unit, default. Loaded by the hrov_sonar nodelet (to be written).
detection:
  power_law_exponent: 1.3    # r of eq. (6.3) y = c x^r, skimage adjust_gamma "gamma" [-]. See README: the
                             # thesis text "c = 1.3, r = 0.1" saturates the image; we use r = 1.3, c = 0.1.
  power_law_gain: 0.1        # c of eq. (6.3), skimage adjust_gamma "gain" [-]
  n20_area_px: 20            # regions with fewer pixels count in N20 (section 6.2.1) [px]
  n20_max_count: 30          # improved Otsu walks on while N20 > this (Fig. 6.4) [-]
  min_obstacle_area_px: 10   # obstacles are regions with more pixels than this (section 6.2.3) [px]
  max_threshold_steps: 255   # bound on the improved-Otsu walk; beyond it the frame is reported as failed [-]
  n20_search_budget: 1.0     # work cap of the early-exit N20 search, pixel visits per image pixel (speed only,
                             # the result is the same; 0 = exact one-pass counts only; README "Worst case") [-]
  # Robust options for real sonar (issue 18; README "Robust options"). All off: the thesis pipeline exactly.
  range_gain_normalization: false  # scale each range row so its level matches the image's median row level [-]
  range_gain_percentile: 50  # a row's level: this percentile of its grey levels over the beams, [1, 99] [%]
  range_gain_max: 8.0        # the row gain is clamped to [1/max, max], [1, 100] [-]
  speckle_filter: none       # before the power law: none, median, or lee (Lee filter for multiplicative speckle)
  speckle_window_px: 3       # odd window of the speckle filter, [3, 15] [px]
  lee_noise_cv: 0.5          # Lee: coefficient of variation of the speckle (1/sqrt(looks)), (0, 2] [-]
  min_persistence_pings: 1   # report an obstacle only once seen in this many consecutive pings, [1, 50]; 1 = off [-]
  persistence_gate_px: 3     # how far (px, square window) a region may move between pings and still match, [0, 50]
  # Region contrast test after the threshold (issue 18; README "Robust options"): none = off (thesis).
  region_contrast: none      # none, annulus (mean of a ring around the region) or range_row (median of its rows)
  region_min_snr_db: 1.5     # keep a region whose mean level / background >= this, 10 log10, [-20, 40] [dB]
  region_min_peak_level: 0   # and whose brightest pixel >= this raw level, [0, 255]; 0 = no bound [-]
  region_guard_px: 2         # annulus: gap between the region and its ring, [0, 20] [px]
  region_ring_px: 4          # annulus: ring width, [1, 30] [px]
  # Learned region classifier after the contrast test (issue 18; README "Region classifier";
  # include/hrov_sonar/region_classifier.h): no trees = off (thesis). A region is kept when
  # score = bias + sum over the trees of its leaf value >= min_score (log-odds). Fitted values
  # for the ARIS watertank frames: config/sonar_detection_aris.yaml (scripts/fit_region_classifier.py).
  region_classifier_trees: []      # list of trees {feature, threshold, left, right, value}: five lists of
                                   # 1..255 nodes; node i is a leaf if feature[i] = -1 (score += value[i],
                                   # [-100, 100]), else goes to left[i] if x[feature[i]] <= threshold[i]
                                   # (finite), right[i] otherwise (children in (i, nodes - 1]); feature
                                   # index [0, 11] of RegionFeature; at most 500 trees [-]
  region_classifier_bias: 0.0      # score offset, [-100, 100] [log-odds]
  region_classifier_min_score: 0.0 # keep a region whose score >= this, [-100, 100] [log-odds]
sonar:
  max_range_m: 60.0          # R of eq. (6.5) (section 6.1) [m]
  fov_deg: 60.0              # horizontal field of view, column 0 = -fov/2 (section 6.1) [deg]
  mount_offset_frd_m: [0.0, 0.0, 0.0]  # sonar origin in the body frame {B} (FRD) [m]; set per vehicle
  mount_rpy_deg: [0.0, 0.0, 0.0]       # mount rotation {B} <- {S}, Z-Y-X [deg]
octomap:
  resolution_m: 0.5          # voxel edge [m]
  prob_hit: 0.7              # P(occupied | hit) [-]
  prob_miss: 0.4             # P(occupied | miss) [-]
  clamping_min: 0.12         # lower clamping probability [-]
  clamping_max: 0.97         # upper clamping probability [-]
  occupancy_threshold: 0.5   # occupied if P > this [-]
  clear_empty_beams: true    # clear beams without a hit up to max range
  clear_beam_stride: 1       # clear every n-th empty beam (1 = all) [-]
