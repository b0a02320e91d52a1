#include "hrov_fsm/reference_selection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hrov_common/angles.h"

namespace hrov_fsm {

const char* sourceName(Source s) {
  switch (s) {
    case Source::kMission:
      return "mission";
    case Source::kJoystick:
      return "joystick";
    case Source::kAvoidance:
      return "avoidance";
    case Source::kStop:
      return "stop";
    case Source::kSurface:
      return "surface";
    case Source::kNone:
    default:
      return "none";
  }
}

bool ReferenceSelector::submit(Source s, const RefSet& r, std::string* why) {
  RefSet* stored = nullptr;
  switch (s) {
    case Source::kMission:
      stored = &mission_;
      break;
    case Source::kJoystick:
      stored = &joystick_;
      break;
    case Source::kAvoidance:
      stored = &avoidance_;
      break;
    default:
      return reject(s,
                    std::string("references from source '") + sourceName(s) + "' are not accepted",
                    why, false);
  }
  if (!std::isfinite(r.stamp)) return reject(s, "stamp is not finite", why);
  // Each DOF on its own: a bad one keeps the stored value (and its stamp, so it ages out
  // alone); the good ones are taken.
  std::string err;
  RefSet c = *stored;
  auto take = [&](Dof& dst, const Dof& d, const char* name, double lo, double hi) {
    if (!d.valid) {
      dst = Dof();
      return;
    }
    std::string e;
    if (!std::isfinite(d.value))
      e = std::string(name) + " is not finite";
    else if (d.value < lo || d.value > hi)
      e = std::string(name) + " = " + std::to_string(d.value) + " outside [" + std::to_string(lo) +
          ", " + std::to_string(hi) + "]";
    if (!e.empty()) {
      err += (err.empty() ? "" : "; ") + e;
      return;
    }
    dst = {d.value, true, r.stamp};
  };
  take(c.surge, r.surge, "surge", -lim_.max_surge, lim_.max_surge);
  take(c.sway, r.sway, "sway", -lim_.max_sway, lim_.max_sway);
  take(c.heave, r.heave, "heave", -lim_.max_heave, lim_.max_heave);
  take(c.depth, r.depth, "depth", 0.0, lim_.max_depth);
  take(c.yaw, r.yaw, "yaw", -2 * hrov::kPi, 2 * hrov::kPi);
  take(c.yaw_rate, r.yaw_rate, "yaw_rate", -lim_.max_yaw_rate, lim_.max_yaw_rate);
  if (c.yaw.valid) c.yaw.value = hrov::wrapPi(c.yaw.value);
  c.stamp = r.stamp;
  *stored = c;
  if (!err.empty()) return reject(s, err + " (rejected; the set's other DOFs taken)", why);
  return true;
}

bool ReferenceSelector::reject(Source s, const std::string& err, std::string* why, bool prefix) {
  ++rejected_;
  last_rejection_ = prefix ? std::string(sourceName(s)) + ": " + err : err;
  if (why) *why = last_rejection_;
  return false;
}

bool ReferenceSelector::submitAt(double now, Source s, const RefSet& r, std::string* why) {
  if (r.any() && std::isfinite(now) && std::isfinite(r.stamp) &&
      r.stamp > now + lim_.max_future_s) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "stamp %.3f s is %.3f s in the future (now %.3f s, max_future_stamp_s %.3f s)",
                  r.stamp, r.stamp - now, now, lim_.max_future_s);
    return reject(s, buf, why);
  }
  return submit(s, r, why);
}

void ReferenceSelector::setMode(Mode m, bool stopped, uint8_t dof_mask) {
  mode_ = m;
  stopped_ = stopped;
  mask_ = static_cast<uint8_t>(dof_mask & kDofAll);
}

void ReferenceSelector::setSurfacing(bool on) {
  if (on && !surfacing_) surface_started_ = false;
  surfacing_ = on;
  if (!on) surface_ref_ = std::numeric_limits<double>::quiet_NaN();
}

namespace {
bool provides(const RefSet& r, int g) {
  switch (g) {
    case 0:
      return r.surge.valid;
    case 1:
      return r.sway.valid;
    case 2:
      return r.heave.valid || r.depth.valid;
    default:
      return r.yaw.valid || r.yaw_rate.valid;
  }
}
void copyGroup(const RefSet& from, int g, RefSet& to) {
  switch (g) {
    case 0:
      to.surge = from.surge;
      break;
    case 1:
      to.sway = from.sway;
      break;
    case 2:
      to.heave = from.heave;
      to.depth = from.depth;
      break;
    default:
      to.yaw = from.yaw;
      to.yaw_rate = from.yaw_rate;
      break;
  }
}
}  // namespace

RefSet ReferenceSelector::usableSet(const RefSet& r, double now, uint8_t* stale) const {
  RefSet u = r;
  for (Dof* d : {&u.surge, &u.sway, &u.heave, &u.depth, &u.yaw, &u.yaw_rate})
    if (d->valid && !usable(*d, now)) d->valid = false;
  if (stale) {
    *stale = 0;
    for (int g = 0; g < kDofCount; ++g)
      if (provides(r, g) && !provides(u, g)) *stale |= static_cast<uint8_t>(1u << g);
  }
  return u;
}

void ReferenceSelector::hold(int g, const NavSample& nav, bool station, RefSet& out) {
  switch (g) {
    case 0:
    case 1: {
      double v = 0.0;
      if (station && std::isfinite(hold_north_) && std::isfinite(hold_east_) &&
          std::isfinite(nav.north) && std::isfinite(nav.east)) {
        // Station keeping: NED speed towards the held point, saturated, in body axes.
        double vn = lim_.hold_gain * (hold_north_ - nav.north),
               ve = lim_.hold_gain * (hold_east_ - nav.east);
        const double n = std::hypot(vn, ve);
        if (n > lim_.hold_max_speed) {
          vn *= lim_.hold_max_speed / n;
          ve *= lim_.hold_max_speed / n;
        }
        const double c = std::cos(nav.yaw), s = std::sin(nav.yaw);
        v = g == 0 ? c * vn + s * ve : -s * vn + c * ve;
      }
      (g == 0 ? out.surge : out.sway) = {v, true};
      break;
    }
    case 2:
      out.heave = Dof();
      out.depth = {hold_depth_, std::isfinite(hold_depth_)};
      break;
    default:
      out.yaw_rate = Dof();
      out.yaw = {hold_yaw_, std::isfinite(hold_yaw_)};
      break;
  }
}

Selected ReferenceSelector::select(double now, const NavSample& nav) {
  Selected out;
  out.mask = isAutonomous(mode_) ? mask_ : 0;
  std::array<Source, kDofCount>& src = out.dof_source;
  src.fill(Source::kNone);
  RefSet refs;
  double stamp = now;
  bool stop_all = stopped_ || surfacing_;
  uint8_t stale = 0;  // groups whose source is fresh but whose stored value is not: held
  if (!stop_all && isAutonomous(mode_)) {
    // The autonomous composite: avoidance's DOFs over the mission's (Fig. 7.1).
    uint8_t st_m = 0, st_a = 0;
    const RefSet m = usableSet(mission_, now, &st_m), a = usableSet(avoidance_, now, &st_a);
    RefSet aut;
    std::array<Source, kDofCount> aut_src{};
    aut_src.fill(Source::kNone);
    Source aut_source = Source::kNone;
    if (a.any()) {
      aut_source = Source::kAvoidance;
      aut = m;  // the mission's usable DOFs (none when it is stale)
      // Avoidance DOFs take precedence; a yaw-rate command replaces the mission's heading.
      if (a.surge.valid) aut.surge = a.surge;
      if (a.sway.valid) aut.sway = a.sway;
      if (a.heave.valid) aut.heave = a.heave;
      if (a.depth.valid) aut.depth = a.depth;
      if (a.yaw_rate.valid) {
        aut.yaw_rate = a.yaw_rate;
        aut.yaw.valid = false;
      }
      if (a.yaw.valid) {
        aut.yaw = a.yaw;
        aut.yaw_rate.valid = false;
      }
      aut.stamp = a.stamp;
      for (int g = 0; g < kDofCount; ++g)
        aut_src[g] = provides(a, g)   ? Source::kAvoidance
                     : provides(m, g) ? Source::kMission
                                      : Source::kNone;
      stale = static_cast<uint8_t>(st_a | (st_m & ~st_a));
      for (int g = 0; g < kDofCount; ++g)
        if (aut_src[g] != Source::kNone) stale &= static_cast<uint8_t>(~(1u << g));
    } else if (m.any()) {
      aut_source = Source::kMission;
      aut = m;
      for (int g = 0; g < kDofCount; ++g)
        aut_src[g] = provides(m, g) ? Source::kMission : Source::kNone;
      stale = st_m;
    }
    if (out.mask == 0) {  // AUV: as Fig. 7.1
      if (aut_source == Source::kNone) {
        stop_all = true;
      } else {
        out.source = aut_source;
        refs = aut;
        stamp = aut.stamp;
        src = aut_src;
      }
    } else {  // co-control: per DOF, the operator's from the joystick, the others autonomous
      const RefSet j = usableSet(joystick_, now);
      bool used = false;
      stamp = std::numeric_limits<double>::infinity();
      stale = 0;  // every group without a source is held below
      for (int g = 0; g < kDofCount; ++g) {
        const bool op = out.mask & (1u << g);
        if (op && a.any() && provides(a, g))
          out.avoidance_conflict |= static_cast<uint8_t>(1u << g);
        const RefSet* from =
            op ? (provides(j, g) ? &j : nullptr) : (aut_src[g] != Source::kNone ? &aut : nullptr);
        if (!from) {
          src[g] = Source::kStop;
          continue;
        }
        copyGroup(*from, g, refs);
        src[g] = op ? Source::kJoystick : aut_src[g];
        stamp = std::min(stamp, from->stamp);
        used = true;
      }
      if (!used) stamp = now;
      auto uses = [&](Source s) {
        for (int g = 0; g < kDofCount; ++g)
          if (src[g] == s) return true;
        return false;
      };
      out.source = uses(Source::kAvoidance)  ? Source::kAvoidance
                   : uses(Source::kMission)  ? Source::kMission
                   : uses(Source::kJoystick) ? Source::kJoystick
                                             : Source::kStop;
    }
  } else if (!stop_all) {  // ROV: the joystick while fresh (its DOFs as it gives them)
    const RefSet j = usableSet(joystick_, now, &stale);
    if (j.any()) {
      out.source = Source::kJoystick;
      refs = j;
      stamp = j.stamp;
      for (int g = 0; g < kDofCount; ++g)
        src[g] = provides(j, g) ? Source::kJoystick : Source::kNone;
    } else {
      stop_all = true;
    }
  }
  if (stop_all) {
    out.source = Source::kStop;
    src.fill(Source::kStop);
    refs = RefSet();
    stamp = now;
  }
  for (int g = 0; g < kDofCount; ++g)
    if (stale & (1u << g)) src[g] = Source::kStop;
  // Holds: capture the state when a DOF's hold begins (station: when the first horizontal
  // DOF's does), then fill every held DOF.
  auto held = [](const std::array<Source, kDofCount>& a, int g) { return a[g] == Source::kStop; };
  if ((held(src, 0) || held(src, 1)) && !(held(last_, 0) || held(last_, 1))) {
    hold_north_ = nav.north;
    hold_east_ = nav.east;
  }
  if (held(src, 2) && !held(last_, 2)) hold_depth_ = nav.depth;
  if (held(src, 3) && !held(last_, 3)) hold_yaw_ = nav.yaw;
  const bool station = out.mask != 0 && !stop_all;
  for (int g = 0; g < kDofCount; ++g)
    if (held(src, g)) hold(g, nav, station, refs);
  if (surfacing_) {
    if (!surface_started_) {
      surface_started_ = true;
      surface_from_ = std::isfinite(nav.depth) ? std::max(0.0, nav.depth) : 0.0;
      surface_t0_ = now;
    }
    surface_ref_ =
        std::max(0.0, surface_from_ - lim_.surface_rate * std::max(0.0, now - surface_t0_));
    refs.heave = Dof();
    refs.depth = {surface_ref_, true};
    out.source = Source::kSurface;
    src[2] = Source::kSurface;
  }
  refs.stamp = stamp;
  out.refs = refs;
  last_ = src;
  return out;
}

}  // namespace hrov_fsm
