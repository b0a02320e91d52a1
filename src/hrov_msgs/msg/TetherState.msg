# State of the tether cable at the vehicle (hrov_tether), once per control tick.
Header header                    # stamp: the tick; frame_id: base_link_frd
bool connected                   # false once disconnected: every force below is exactly 0
geometry_msgs/Vector3 force_body # N, cable force on the vehicle in {B} (FRD), eq. (5.23)
geometry_msgs/Vector3 moment_body # N m, r_c x F_c in {B}, eq. (5.24)
geometry_msgs/Vector3 force_ned  # N, the same force in {I} (NED), T_c
float64 tension                  # N, |F_c| at the vehicle end
float64 ship_tension             # N, |force| at the ship end
float64 lowest_depth             # m, deepest point of the cable (NED z)
float64 span                     # m, straight distance from the ship end to the attachment point
string detector_state            # tension emergency detector: armed, alerting, rearming, inactive
