# One obstacle detected in a forward-looking sonar image (thesis section 6.2.3, hrov_sonar).
float64 centroid_row      # px, range sample of the centroid (row 0 = range 0)
float64 centroid_col      # px, beam of the centroid (column 0 = -fov/2)
int32 area_px             # region area, px (> min_obstacle_area_px)
int32 min_col             # bounding box columns (inclusive), px
int32 max_col
float64 distance_m        # eq. (6.5) at the region's near edge on the centroid bearing (hrov_sonar README "Obstacle position"), m
float64 bearing_rad       # azimuth of the centroid in the sonar frame, + to starboard
float64 bearing_min_rad   # azimuth of the bounding box's port edge (min_col)
float64 bearing_max_rad   # azimuth of the bounding box's starboard edge (max_col + 1)
uint8 SIDE_LEFT=0
uint8 SIDE_RIGHT=1
uint8 side                # eq. (6.6)
float64 north             # eq. (6.4): position in {I} (NED, map_ned), m
float64 east
float64 depth
