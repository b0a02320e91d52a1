# hrov_nav/NavNodelet — navigation filter.
dvl_sigma_m_s: 0.02         # process noise while the DVL has bottom lock, m/s
no_dvl_sigma_m_s: 0.3       # process noise during DVL dropouts, m/s
usbl_sigma_m: 1.0           # USBL horizontal position noise (1 sigma), m
usbl_gate_sigma: 5.0        # fixes beyond this many sigmas are rejected
dvl_timeout_s: 1.0          # DVL data older than this counts as a dropout, s
initial_sigma_m: 2.0        # uncertainty of the initial (surface GPS) position, m
use_ground_truth: false     # debugging: pass /sim/ground_truth through
publish_tf: true
