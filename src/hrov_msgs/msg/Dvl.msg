# Doppler velocity log: bottom-track velocity in {B} and altitude.
Header header                # frame_id: base_link_frd
float64 u
float64 v
float64 w
float64 altitude             # m, NaN when no bottom lock
bool valid
