// Parameters of hrov_fsm's nodelets (see hrov_fsm/ros/options.h).
#include "hrov_fsm/ros/options.h"

#include <cstdio>

#include "hrov_common/limits.h"

namespace hrov_fsm {

namespace lim = hrov::limits;

FsmOptions readFsmOptions(hrov::ParamLoader& p) {
  FsmOptions o;
  const std::string initial = p.text("initial_mode", "AUV-T");
  if (const auto m = modeFromName(initial)) {
    o.initial_mode = *m;
  } else {
    p.fail("~initial_mode = '" + initial + "' is not one of AUV-UNT, ROV-UNT, AUV-T, ROV-T");
  }
  o.logbook_path = p.text("logbook_path", "");
  // A released cable cannot be reconnected underwater (thesis ch. 3) unless this is set.
  o.machine.allow_reconnect = p.flag("allow_reconnect", false);
  o.heartbeat_period_s =
      p.number("heartbeat_period_s", o.heartbeat_period_s, 0.01, 10.0, "s (wall clock)");
  // The lockstep participants (hrov_sim ~lockstep_participants) whose acknowledgement of tick t
  // the mode machine waits for before acknowledging t itself (FsmNodelet::tryAck).
  o.lockstep_after = p.texts("lockstep_after", {});
  for (const std::string& n : o.lockstep_after)
    if (n.empty()) p.fail("~lockstep_after: an empty name (nobody acknowledges under it)");
  return o;
}

RefSelOptions readRefSelOptions(hrov::ParamLoader& p) {
  RefSelOptions o;
  RefLimits& l = o.limits;
  // References beyond these are rejected (not clamped): at most what the vehicle can do.
  l.max_surge = p.number("max_surge_m_s", l.max_surge, 0.0, lim::kVehicleMaxSpeedMS,
                         "m/s (vehicle top speed)", true);
  l.max_sway = p.number("max_sway_m_s", l.max_sway, 0.0, lim::kVehicleMaxSpeedMS,
                        "m/s (vehicle top speed)", true);
  l.max_heave = p.number("max_heave_m_s", l.max_heave, 0.0, lim::kVehicleMaxSpeedMS,
                         "m/s (vehicle top speed)", true);
  l.max_depth =
      p.number("max_depth_m", l.max_depth, 0.0, lim::kDepthRatingM, "m (depth rating)", true);
  l.max_yaw_rate = p.number("max_yaw_rate_rad_s", l.max_yaw_rate, 0.0, 10.0, "rad/s", true);
  l.timeout_s = p.number("source_timeout_s", l.timeout_s, 0.0, 60.0, "s", true);
  l.max_future_s = p.number("max_future_stamp_s", l.max_future_s, 0.0, 60.0, "s", true);
  if (l.max_future_s < l.timeout_s)
    p.fail("~max_future_stamp_s = " + std::to_string(l.max_future_s) +
           " is below ~source_timeout_s = " + std::to_string(l.timeout_s) + " s");
  // Ascent rate of the depth reference after an alert answered 'surface' (issue 19): a heave
  // reference the vehicle can follow, so at most max_heave_m_s.
  l.surface_rate = p.number("surface_rate_m_s", l.surface_rate, 0.0, lim::kVehicleMaxSpeedMS,
                            "m/s (vehicle top speed)", true);
  if (l.surface_rate > l.max_heave) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "~surface_rate_m_s = %g is above ~max_heave_m_s = %g m/s",
                  l.surface_rate, l.max_heave);
    p.fail(buf);
  }
  o.mode_heartbeat_timeout_s = p.number("mode_heartbeat_timeout_s", o.mode_heartbeat_timeout_s, 0.0,
                                        60.0, "s (wall clock)", true);
  o.frames = hrov::FrameIds::load(p);
  return o;
}

}  // namespace hrov_fsm
