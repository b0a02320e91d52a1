# An injected fault (hrov_sim/faults.h). On /sim/faults/inject: a request (event empty), checked
# like a scenario's `faults:` entry. On /sim/faults (recorded in the bag): its marks, event
# start / end at the simulation time they happened, or refused with the reason in detail.
Header header
string event          # start, end, refused; empty in a request
string kind           # stopped, weakened, reversed, dropout, invalid, stuck, bias, drift, outliers, loss
string target         # a thruster name (hrov_common thruster layout), dvl, depth, ahrs, usbl, link
float64 start_s       # simulation time; a request's start in the past starts now
float64 duration_s    # s; ignored when permanent
bool permanent
float64 value         # the kind's parameter: fraction, bias_m, rate_deg_s or magnitude_m (0: default)
float64 probability   # outliers: fraction of the fixes; loss: the link's loss rate (0: default 1)
string detail
