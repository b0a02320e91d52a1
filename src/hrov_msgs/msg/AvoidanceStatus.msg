# Status of the obstacle avoidance (hrov_avoidance nodelet, thesis section 6.3). One per tick.
Header header
string method                  # none, bk_fuzzy, reactive, unbounded, gradual, emergency
bool enabled                   # operator flag (/hrov/avoidance/enable)
bool autonomous                # vehicle in AUV-UNT / AUV-T
bool active                    # avoidance references published (override the mission)
int32 section                  # chosen BK section 1..9 (0 otherwise)
float64 yaw_rate_ref           # rad/s, FRD (+ to starboard); 0 when inactive
bool yaw_ref_valid             # gradual manoeuvre: hold this heading
float64 yaw_ref                # rad, NED
float64 surge_ref              # m/s
float64 closest_distance_m     # closest detected obstacle (+inf when none)
float64 target_bearing_rad     # bearing of the current target from the bow
bool unbounded                 # all sections blocked
bool gradual_holding           # gradual manoeuvre holding the heading (or vetoed)
bool vetoed                    # gradual turn vetoed by the OctoMap occupancy query
float64 alpha                  # BK alpha cut (NaN when BK did not run)
int32[] safety                 # Table 6.1 levels (BK only)
int32[] remoteness             # Table 6.2 levels (BK only)
bool emergency_request         # the emergency fired on this tick
bool emergency_pending         # waiting for the operator's answer
bool emergency_armed
bool proximity_alert           # the ROV-mode proximity alert fired on this tick
int32 num_obstacles            # obstacles used (from the last ping)
