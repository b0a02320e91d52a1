# Obstacles of one sonar ping (hrov_sonar detection nodelet). header.stamp = ping time,
# header.frame_id = sonar_link (image quantities); north/east/depth are in map_ned.
Header header
string status                  # detector status: ok, empty_image, uniform_image, threshold_search_failed, ...
int32 threshold                # final improved-Otsu level (-1 if none)
int32 n20                      # N20 at the final level
float64 max_range_m            # R of eq. (6.5)
float64 fov_rad                # horizontal field of view
float64 closest_distance_m     # min distance_m, +inf when no obstacle
# Navigation pose used for the localisation (eq. 6.4), NED, at the ping time.
float64 nav_north
float64 nav_east
float64 nav_depth
float64 nav_yaw
SonarObstacle[] obstacles      # sorted by increasing distance_m
