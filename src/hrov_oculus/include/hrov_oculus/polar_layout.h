// Resamples an Oculus ping into the polar layout the sonar detector reads (hrov_sonar
// README "Raw image convention", thesis section 6.1 / eq. 6.5): `width` columns, column c at
// bearing (c - width/2) * fov / width (column 0 = -fov/2, + to starboard), `height` rows, row
// d at range d * max_range / height (row 0 = range 0); mono8.
//
// The Oculus image has its own geometry: row i at range i * range_resolution, beams at the
// bearings of its bearing table (not quite evenly spaced). Each output pixel is interpolated
// linearly between the two nearest rows and the two nearest beams; pixels outside the
// sonar's aperture or beyond its range are 0 (no echo). 16-bit data is scaled by 1/256.
#pragma once

#include <cstdint>
#include <vector>

#include "hrov_oculus/protocol.h"

namespace hrov_oculus {

struct DetectorLayout {
  int width = 512;                      // beams (columns), [16, 4096]
  int height = 512;                     // range bins (rows), [16, 8192]
  double max_range_m = 60;              // R of eq. 6.5, (0, 200]
  double fov_rad = 1.0471975511965976;  // (0, pi]
  void validate() const;                // throws std::invalid_argument naming the field
  double rangeResolution() const { return max_range_m / height; }
  double bearingOfColumn(int c) const { return (c - width / 2.0) * fov_rad / width; }
};

class PolarResampler {
 public:
  explicit PolarResampler(const DetectorLayout& layout);
  // `out` becomes height x width, row-major. The interpolation tables are rebuilt only when
  // the ping's geometry (beams, bearings, ranges, resolution) changes.
  void resample(const Ping& ping, std::vector<uint8_t>& out);
  const DetectorLayout& layout() const { return layout_; }

 private:
  struct Tap {
    int i0 = -1;
    float w1 = 0;
  };  // value = (1 - w1) v[i0] + w1 v[i0 + 1]; i0 < 0: outside
  void rebuild(const Ping& ping);
  DetectorLayout layout_;
  std::vector<Tap> cols_, rows_;
  std::vector<double> bearings_;
  int n_ranges_ = -1;
  double res_ = -1;
};

}  // namespace hrov_oculus
