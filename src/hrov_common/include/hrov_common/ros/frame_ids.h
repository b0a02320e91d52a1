// Frame ids as parameters with REP-105 defaults (issue 16), read by every nodelet that stamps
// or looks up a frame. Keys (private parameters): map_frame, map_ned_frame, odom_frame,
// base_frame, base_frd_frame, sonar_frame, camera_frame. The *_ned / *_frd frames are the
// marine frames of hrov_common/frames.h (REP-105 with the mavros/FAROL NED extension).
#pragma once

#include <string>

#include "hrov_common/ros/param_loader.h"

namespace hrov {

struct FrameIds {
  std::string map = "map";                 // world-fixed, ENU (REP-105)
  std::string map_ned = "map_ned";         // world-fixed, NED: where References and NavState live
  std::string odom = "odom";               // continuous, ENU (REP-105)
  std::string base = "base_link";          // body, FLU (REP-103)
  std::string base_frd = "base_link_frd";  // body, FRD (thesis section 2.1)
  std::string sonar = "sonar_link";        // forward-looking sonar head
  std::string camera = "camera_link";      // camera

  // Reads the keys above (each defaulting to today's name); an empty name is an error.
  static FrameIds load(ParamLoader& p) {
    FrameIds f;
    f.map = read(p, "map_frame", f.map);
    f.map_ned = read(p, "map_ned_frame", f.map_ned);
    f.odom = read(p, "odom_frame", f.odom);
    f.base = read(p, "base_frame", f.base);
    f.base_frd = read(p, "base_frd_frame", f.base_frd);
    f.sonar = read(p, "sonar_frame", f.sonar);
    f.camera = read(p, "camera_frame", f.camera);
    return f;
  }

 private:
  static std::string read(ParamLoader& p, const std::string& key, const std::string& def) {
    std::string v = p.text(key, def);
    if (v.empty()) p.fail("~" + key + " is empty (a frame id is required)");
    return v;
  }
};

}  // namespace hrov
