# One virtual-tether frame on the acoustic link (hrov_comms gateways), seen by one end.
# Published on /hrov/comms/link_stats (vehicle end) and /topside/link/stats (topside end).
Header header                # stamp: when it happened (simulation time)
uint8 OPERATOR_TO_VEHICLE=0
uint8 VEHICLE_TO_OPERATOR=1
uint8 direction              # of the frame
uint8 SENT=0                 # handed to the modem
uint8 RECEIVED=1             # accepted by the decoder
uint8 REJECTED=2             # refused by the decoder (reason)
uint8 DELIVERED=3            # every packet of the frame acknowledged by the remote modem
uint8 FAILED=4               # a packet of the frame was not delivered (reason)
uint8 event
bool instant                 # sent as an instant message (<= 64 bytes) instead of burst data
uint32 sequence              # frame sequence number (0 if not authenticated)
uint32 frame_bytes           # whole frame, overhead included
uint32 body_bits             # header bitmask + groups, before padding
uint32 budget_bytes          # budget the frame had to fit in (0: none)
uint32 packets               # modem packets (fragments) of the frame
string[] groups              # groups present, schema order
uint32[] group_bits          # bits of each group in the body
string reason                # REJECTED / FAILED: why
float64 airtime_s            # SENT: airtime of the frame at the modem's rates
