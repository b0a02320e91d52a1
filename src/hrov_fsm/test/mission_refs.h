// Shared by the references selection's gtests: the mission's references of a survey leg.
#pragma once

#include "hrov_fsm/reference_selection.h"

namespace hrov_fsm_test {

/// Mission references stamped t: surge 0.5 m/s, yaw 1 rad, depth 10 m, all valid.
inline hrov_fsm::RefSet mission(double t) {
  hrov_fsm::RefSet r;
  r.surge = {0.5, true};
  r.yaw = {1.0, true};
  r.depth = {10.0, true};
  r.stamp = t;
  return r;
}

}  // namespace hrov_fsm_test
