# Operator request for the images sent over the link (thesis 7.1.4 / 7.2.1, Fig. 7.2):
# which source, the DEBT compression ratio, the region of interest and its ROI shift.
Header header
uint8 SONAR=0
uint8 CAMERA=1
uint8 source                 # SONAR or CAMERA
float64 compression_ratio    # requested compression ratio (original size / compressed size), > 1
bool roi_enabled             # false: no ROI, the x0..y1 fields are ignored
uint16 x0                    # ROI corners in image pixel coordinates (column, row), x0 < x1, y0 < y1
uint16 y0
uint16 x1
uint16 y1
uint8 roi_shift              # DEBT ROI shift: how much less the ROI is distorted than the rest
