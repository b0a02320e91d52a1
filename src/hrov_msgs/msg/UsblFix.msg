# A USBL fix of the vehicle measured from the support ship (stamp = time of measurement).
Header header                # frame_id: map_ned
float64 range                # m, slant range
float64 bearing              # rad, NED azimuth from the ship
float64 elevation            # rad, depression angle below the horizontal
float64 north                # position derived from range/bearing/elevation, m
float64 east
float64 depth
