# A Doppler velocity log's full velocity report (hrov_ardusub's DVL-A50 driver); the stack's
# filter reads hrov_msgs/Dvl, this carries what the device says about its quality.
Header header                # frame_id: base_link_frd; stamp: time of validity
float64 vx                   # m/s, NaN when not valid
float64 vy
float64 vz
float64 fom                  # figure of merit, m/s
float64[9] covariance        # row-major, (m/s)^2
float64 altitude             # m, NaN when no bottom lock
bool valid
int32 status                 # the device's status (0 = normal)
