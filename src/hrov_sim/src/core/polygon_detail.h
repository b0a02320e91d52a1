// Crossing-number point-in-polygon test shared by the ray caster (raycast.cpp: prism caps,
// the occupancy grid) and the camera renderers (camera_sim.cpp, camera_sim_previous.cpp: caps
// of the prisms that Scene keeps whole). Inline so that the renderers' hot loops keep it
// inlined; one arithmetic for all, so the camera and the sonar agree on every cap. Internal to
// hrov_sim_core.
#pragma once
#include <Eigen/Dense>
#include <cstddef>
#include <vector>

namespace hrov_sim {
namespace detail {

inline bool pointInPolygon(const std::vector<Eigen::Vector2d>& poly, double x, double y) {
  bool inside = false;
  const std::size_t m = poly.size();
  for (std::size_t i = 0, j = m - 1; i < m; j = i++) {
    const Eigen::Vector2d &a = poly[j], &b = poly[i];
    if ((a.y() > y) != (b.y() > y) && x < a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      inside = !inside;
  }
  return inside;
}

}  // namespace detail
}  // namespace hrov_sim
