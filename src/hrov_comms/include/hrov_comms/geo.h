// Mapping between the simulator's local NED frame and the absolute coordinates of the
// virtual-tether schema (Tables A.2/A.3): northing/easting "UTM-like" in
// [4290000, 4310000] x [491000, 493000] m, the ship as latitude/longitude.
//
// Origin (documented choice): local NED (0, 0) is northing 4300000 m, easting 492000 m, which
// is the middle of the table ranges, so the local frame may span +-10 km north and +-1 km
// east before the codec clamps. In UTM zone 29N that point is about 38.8468 N, 9.0921 W
// (off Lisbon); latitude/longitude are obtained with a local flat-earth approximation
// around it (metres per degree at the origin's latitude), good to centimetres over the few
// kilometres of a mission.
#pragma once
#include <cmath>

namespace hrov_comms {

struct GeoOrigin {
  double northing_m = 4300000.0;
  double easting_m = 492000.0;
  double latitude_deg = 38.8468;
  double longitude_deg = -9.0921;

  double northing(double north_m) const { return northing_m + north_m; }
  double easting(double east_m) const { return easting_m + east_m; }
  double north(double northing_v) const { return northing_v - northing_m; }
  double east(double easting_v) const { return easting_v - easting_m; }

  // WGS-84 metres per degree at the origin's latitude.
  double metresPerDegLat() const {
    const double p = latitude_deg * M_PI / 180.0;
    return 111132.92 - 559.82 * std::cos(2 * p) + 1.175 * std::cos(4 * p);
  }
  double metresPerDegLon() const {
    const double p = latitude_deg * M_PI / 180.0;
    return 111412.84 * std::cos(p) - 93.5 * std::cos(3 * p);
  }
  double latitude(double north_m) const { return latitude_deg + north_m / metresPerDegLat(); }
  double longitude(double east_m) const { return longitude_deg + east_m / metresPerDegLon(); }
  double northFromLatitude(double lat) const { return (lat - latitude_deg) * metresPerDegLat(); }
  double eastFromLongitude(double lon) const { return (lon - longitude_deg) * metresPerDegLon(); }
};

}  // namespace hrov_comms
