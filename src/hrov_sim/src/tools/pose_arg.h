// The --pose N,E,D,YAW_DEG argument shared by the offline render tools.
#pragma once
#include <cmath>
#include <sstream>
#include <string>

#include "hrov_common/angles.h"
#include "hrov_sim/sonar_sim.h"

namespace hrov_sim {

// Parses "N,E,D,YAW_DEG" (NED metres, degrees); false on a malformed or non-finite pose.
inline bool parsePoseArg(const std::string& s, VehiclePose* p) {
  std::stringstream ss(s);
  double v[4];
  char c1 = 0, c2 = 0, c3 = 0;
  if (!(ss >> v[0] >> c1 >> v[1] >> c2 >> v[2] >> c3 >> v[3]) || c1 != ',' || c2 != ',' ||
      c3 != ',')
    return false;
  p->position_ned = {v[0], v[1], v[2]};
  p->yaw = v[3] * hrov::kDegToRad;
  return p->position_ned.allFinite() && std::isfinite(p->yaw);
}

}  // namespace hrov_sim
