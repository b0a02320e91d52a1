// Parameters of hrov_nav/NavNodelet (see hrov_nav/ros/options.h). NavParams::validate()
// checks the rest when the nodelet builds the filter.
#include "hrov_nav/ros/options.h"

#include "hrov_common/angles.h"
#include "hrov_common/limits.h"

namespace hrov_nav {

namespace lim = hrov::limits;

NavOptions readNavOptions(hrov::ParamLoader& p) {
  NavOptions o;
  NavParams& f = o.filter;
  // Process and measurement noise (1 sigma): bounded by what the vehicle can do (a velocity
  // noise beyond its top speed, a USBL sigma beyond the operating area mean nothing).
  f.dvl_sigma_m_s =
      p.number("dvl_sigma_m_s", f.dvl_sigma_m_s, 0.0, lim::kVehicleMaxSpeedMS, "m/s", true);
  f.no_dvl_sigma_m_s =
      p.number("no_dvl_sigma_m_s", f.no_dvl_sigma_m_s, 0.0, lim::kVehicleMaxSpeedMS, "m/s", true);
  f.usbl_sigma_m = p.number("usbl_sigma_m", f.usbl_sigma_m, 0.0, lim::kAreaHalfWidthM, "m", true);
  f.usbl_gate_sigma = p.number("usbl_gate_sigma", f.usbl_gate_sigma, 0.0, 1000.0, "sigma", true);
  f.dvl_timeout_s = p.number("dvl_timeout_s", f.dvl_timeout_s, 0.0, 3600.0, "s", true);
  f.initial_sigma_m =
      p.number("initial_sigma_m", f.initial_sigma_m, 0.0, lim::kAreaHalfWidthM, "m", true);
  // Fault detection (issue 19, nav_filter.h, consistency.h).
  f.usbl_timeout_s =
      p.number("usbl_timeout_s", f.usbl_timeout_s, 0.0, lim::kMaxDurationS, "s", true);
  f.depth_check_window_s =
      p.number("depth_check/window_s", f.depth_check_window_s, 0.0, 3600.0, "s", true);
  f.depth_check_bound_m =
      p.number("depth_check/bound_m", f.depth_check_bound_m, 0.0, lim::kDepthRatingM, "m", true);
  f.depth_stuck_band_m = p.number("depth_check/stuck_band_m", f.depth_stuck_band_m, 0.0, 10.0, "m");
  f.depth_frozen_s = p.number("depth_check/frozen_s", f.depth_frozen_s, 0.0, 3600.0, "s (0 = off)");
  f.depth_substitute = p.flag("depth_check/substitute", f.depth_substitute);
  f.heading_check_window_s =
      p.number("heading_check/window_s", f.heading_check_window_s, 0.0, 3600.0, "s", true);
  f.heading_check_bound_rad =
      p.number("heading_check/bound_rad", f.heading_check_bound_rad, 0.0, hrov::kPi, "rad", true);
  f.heading_substitute = p.flag("heading_check/substitute", f.heading_substitute);
  o.use_ground_truth = p.flag("use_ground_truth", false);
  o.publish_tf = p.flag("publish_tf", true);
  const bool has_n = p.has("initial/north_m"), has_e = p.has("initial/east_m");
  o.initial_north_m = p.number("initial/north_m", 0.0, -lim::kAreaHalfWidthM, lim::kAreaHalfWidthM,
                               "m (operating area)");
  o.initial_east_m = p.number("initial/east_m", 0.0, -lim::kAreaHalfWidthM, lim::kAreaHalfWidthM,
                              "m (operating area)");
  if (has_n != has_e)
    p.fail("~initial/north_m and ~initial/east_m go together (one of them is missing)");
  o.have_initial = has_n && has_e;
  o.frames = hrov::FrameIds::load(p);
  return o;
}

}  // namespace hrov_nav
