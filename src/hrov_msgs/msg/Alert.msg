# An alert raised on the vehicle; when stops_vehicle the vehicle is held until answered.
Header header
uint8 TYPE_OTHER=0
uint8 TYPE_TETHER_FORCE=1
uint8 TYPE_OBSTACLE_EMERGENCY=2
uint8 TYPE_PROXIMITY=3
uint32 id                    # 0 in a request; assigned by hrov_fsm
uint8 type
string text
string[] options             # e.g. disconnect, switch_to_rov, dismiss, continue
bool stops_vehicle
float64 value                # the measured quantity that raised it (N, m, ...)
