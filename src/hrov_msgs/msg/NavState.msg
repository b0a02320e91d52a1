# Vehicle state in the thesis's frames: position in {I} (NED, map_ned), velocities in {B} (FRD).
Header header              # frame_id: map_ned; stamp: time of the estimate
float64 north              # m
float64 east               # m
float64 depth              # m, positive down (z of NED)
float64 altitude           # m above the seabed; NaN when unknown
float64 roll               # rad
float64 pitch              # rad
float64 yaw                # rad, from north towards east, in (-pi, pi]
float64 u                  # surge speed, m/s
float64 v                  # sway speed, m/s
float64 w                  # heave speed, m/s (positive down)
float64 p                  # roll rate, rad/s
float64 q                  # pitch rate, rad/s
float64 r                  # yaw rate, rad/s
