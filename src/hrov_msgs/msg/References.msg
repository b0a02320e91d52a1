# References for the inner loops, one per degree of freedom, each with its validity flag.
# A loop runs only on a valid reference younger than its timeout (hrov_control).
Header header
uint8 SOURCE_NONE=0
uint8 SOURCE_MISSION=1       # outer loops (waypoint, path following)
uint8 SOURCE_JOYSTICK=2      # operator
uint8 SOURCE_AVOIDANCE=3     # obstacle avoidance
uint8 SOURCE_STOP=4          # stop/hold (emergencies, no source)
uint8 source
time source_stamp          # when the source produced these references (selected refs only;
                           # header.stamp is then the control tick)
float64 surge                # m/s
bool surge_valid
float64 sway                 # m/s
bool sway_valid
float64 heave                # m/s, positive down
bool heave_valid
float64 depth                # m
bool depth_valid
float64 yaw                  # rad (NED heading)
bool yaw_valid
float64 yaw_rate             # rad/s
bool yaw_rate_valid
