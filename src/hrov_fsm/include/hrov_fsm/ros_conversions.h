// Conversions between hrov_msgs and the ROS-free hrov_fsm types (ROS-side header).
#pragma once
#include <hrov_msgs/Alert.h>
#include <hrov_msgs/References.h>

#include "hrov_fsm/mode_machine.h"
#include "hrov_fsm/reference_selection.h"

namespace hrov_fsm {

inline RefSet fromMsg(const hrov_msgs::References& m) {
  RefSet r;
  r.surge = {m.surge, m.surge_valid != 0};
  r.sway = {m.sway, m.sway_valid != 0};
  r.heave = {m.heave, m.heave_valid != 0};
  r.depth = {m.depth, m.depth_valid != 0};
  r.yaw = {m.yaw, m.yaw_valid != 0};
  r.yaw_rate = {m.yaw_rate, m.yaw_rate_valid != 0};
  r.stamp = m.header.stamp.toSec();
  return r;
}

inline void toMsg(const RefSet& r, hrov_msgs::References& m) {
  m.surge = r.surge.value;
  m.surge_valid = r.surge.valid;
  m.sway = r.sway.value;
  m.sway_valid = r.sway.valid;
  m.heave = r.heave.value;
  m.heave_valid = r.heave.valid;
  m.depth = r.depth.value;
  m.depth_valid = r.depth.valid;
  m.yaw = r.yaw.value;
  m.yaw_valid = r.yaw.valid;
  m.yaw_rate = r.yaw_rate.value;
  m.yaw_rate_valid = r.yaw_rate.valid;
  m.source_stamp.fromSec(std::max(0.0, r.stamp));
}

inline Alert fromMsg(const hrov_msgs::Alert& m) {
  Alert a;
  a.type = static_cast<AlertType>(m.type <= 3 ? m.type : 0);
  a.text = m.text;
  a.options = m.options;
  a.stops_vehicle = m.stops_vehicle;
  a.value = m.value;
  return a;
}

inline hrov_msgs::Alert toMsg(const Alert& a) {
  hrov_msgs::Alert m;
  m.header.stamp.fromSec(a.time);
  m.id = a.id;
  m.type = static_cast<uint8_t>(a.type);
  m.text = a.text;
  m.options = a.options;
  m.stops_vehicle = a.stops_vehicle;
  m.value = a.value;
  return m;
}

}  // namespace hrov_fsm
