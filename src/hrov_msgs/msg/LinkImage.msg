# A compressed image received over the acoustic link (hrov_comms topside gateway), as sent:
# decode with `rosrun hrov_comms vq_codec decode` / `debt_codec decode`.
Header header
uint8 SONAR_VQ=0
uint8 CAMERA_DEBT=1
uint8 kind
uint32 bits                  # payload bits (VQ streams are not byte aligned)
uint8[] data
uint32 sequence              # frame sequence number
uint16 ratio                 # camera: compression ratio requested (1:ratio), 0 for sonar
bool roi                     # camera: ROI coding was on
