# Status of the autonomous task run by the outer loops. Over the acoustic link
# (/topside/task_status while untethered) only state and section travel: the float fields are NaN.
Header header
uint8 TYPE_NONE=0
uint8 TYPE_WAYPOINT=1
uint8 TYPE_PATH=2
uint8 STATE_IDLE=0
uint8 STATE_RUNNING=1
uint8 STATE_PAUSED=2
uint8 STATE_DONE=3
uint8 STATE_ABORTED=4
uint8 type
uint8 state
string name
uint32 section               # index of the current path section (0-based)
uint32 sections
float64 target_north         # waypoint or virtual target, m
float64 target_east
float64 target_depth
float64 distance_to_target   # m (horizontal)
float64 cross_track_error    # m, positive to starboard of the path
float64 along_track_error    # m, vehicle ahead (+) / behind (-) the virtual target
