# Attitude and rates, Euler angles of {B} w.r.t. {I} (thesis eq. 2.2).
Header header                # frame_id: base_link_frd
float64 roll
float64 pitch
float64 yaw
float64 p
float64 q
float64 r
