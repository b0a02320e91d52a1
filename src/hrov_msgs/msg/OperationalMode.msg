# Operational mode of the HROV (thesis ch. 3). Values as Table A.2's operational mode flag.
Header header
uint8 AUV_UNT=1
uint8 ROV_UNT=2
uint8 AUV_T=3
uint8 ROV_T=4
uint8 mode
string name                  # AUV-UNT, ROV-UNT, AUV-T, ROV-T
bool stopped                 # the vehicle is held by a stop (pending alert)
uint32 pending_alert         # id of the alert waiting for an answer, 0 if none
