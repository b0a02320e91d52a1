#include "hrov_fsm/mode_machine.h"

#include <algorithm>
#include <cctype>

namespace hrov_fsm {

const char* modeName(Mode m) {
  switch (m) {
    case Mode::kAuvUnt: return "AUV-UNT";
    case Mode::kRovUnt: return "ROV-UNT";
    case Mode::kAuvT: return "AUV-T";
    case Mode::kRovT: return "ROV-T";
  }
  return "?";
}

std::optional<Mode> modeFromName(const std::string& s) {
  std::string u;
  for (char c : s) u += c == '_' ? '-' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (Mode m : {Mode::kAuvUnt, Mode::kRovUnt, Mode::kAuvT, Mode::kRovT})
    if (u == modeName(m)) return m;
  return std::nullopt;
}

std::optional<Mode> modeFromValue(int v) {
  if (v >= 1 && v <= 4) return static_cast<Mode>(v);
  return std::nullopt;
}

Mode makeMode(bool autonomous, bool tethered) {
  return autonomous ? (tethered ? Mode::kAuvT : Mode::kAuvUnt) : (tethered ? Mode::kRovT : Mode::kRovUnt);
}

ModeMachine::ModeMachine(Mode initial, const ModeMachineConfig& cfg, Logger log)
    : mode_(initial), cfg_(cfg), log_(std::move(log)) {}

bool ModeMachine::stopped() const {
  return std::any_of(pending_.begin(), pending_.end(), [](const Alert& a) { return a.stops_vehicle; });
}

std::vector<std::string> ModeMachine::defaultOptions(AlertType type, Mode m) {
  switch (type) {
    case AlertType::kTetherForce:  // section 5.5.2 / Fig. B.2
      if (isAutonomous(m)) return {"disconnect", "switch_to_rov", "dismiss"};
      return {"disconnect", "dismiss"};
    case AlertType::kObstacleEmergency:  // section 6.3.4 / Fig. B.1
      return {"switch_to_rov", "continue"};
    case AlertType::kProximity:  // section 3.2
      return {"acknowledge"};
    case AlertType::kOther:
    default:
      return {"acknowledge"};
  }
}

std::optional<Mode> ModeMachine::effectOf(const std::string& option) const {
  if (option == "disconnect") return makeMode(isAutonomous(mode_), false);
  if (option == "switch_to_rov") return makeMode(false, isTethered(mode_));
  return std::nullopt;  // dismiss / continue / acknowledge: no mode change
}

Outcome ModeMachine::apply(Mode target, double t, const std::string& why) {
  Outcome o;
  o.mode = mode_;
  if (target == mode_) {
    o.reason = std::string("already in ") + modeName(mode_);
    return o;
  }
  const bool aut_change = isAutonomous(target) != isAutonomous(mode_);
  const bool teth_change = isTethered(target) != isTethered(mode_);
  if (aut_change && teth_change) {
    o.reason = std::string(modeName(mode_)) + " -> " + modeName(target) +
               " changes autonomy and tether at once; request one change at a time";
    return o;
  }
  if (teth_change && isTethered(target) && cable_released_ && !cfg_.allow_reconnect) {
    o.reason = "the cable was released and cannot be reconnected underwater";
    return o;
  }
  const Mode from = mode_;
  mode_ = target;
  if (teth_change && !isTethered(target)) cable_released_ = true;
  o.accepted = true;
  o.mode = mode_;
  log(t, "MODE", std::string(modeName(from)) + " -> " + modeName(mode_) + " (" + why + ")");
  return o;
}

Outcome ModeMachine::request(Mode target, double t, const std::string& who) {
  if (!pending_.empty()) {
    // A mode request equal to the effect of an option of a pending alert answers it.
    for (const Alert& a : pending_)
      for (const std::string& opt : a.options) {
        const auto eff = effectOf(opt);
        if (eff && *eff == target) return answer(a.id, opt, t);
      }
    if (stopped()) {
      Outcome o;
      o.mode = mode_;
      o.reason = "alert " + std::to_string(pending_.front().id) + " is pending: answer it first";
      log(t, "OPERATOR", std::string("mode request ") + modeName(target) + " refused: " + o.reason);
      return o;
    }
  }
  Outcome o = apply(target, t, who);
  if (!o.accepted) log(t, "OPERATOR", std::string("mode request ") + modeName(target) + " refused: " + o.reason);
  return o;
}

uint32_t ModeMachine::raise(Alert a, double t, std::string* reason) {
  auto refuse = [&](const std::string& r) {
    if (reason) *reason = r;
    log(t, "ALARM", "alert refused: " + r);
    return 0u;
  };
  if (a.type == AlertType::kTetherForce && !isTethered(mode_)) return refuse("tether alert while untethered");
  if (a.type == AlertType::kObstacleEmergency && !isAutonomous(mode_))
    return refuse("obstacle emergency outside an autonomous mode (a proximity alert applies)");
  if (a.options.empty()) a.options = defaultOptions(a.type, mode_);
  for (const std::string& opt : a.options) {
    const auto eff = effectOf(opt);
    if (opt != "dismiss" && opt != "continue" && opt != "acknowledge" && !eff) return refuse("unknown option '" + opt + "'");
    if (eff && *eff == mode_) return refuse("option '" + opt + "' does not apply in " + modeName(mode_));
  }
  // One pending alert per type: a second one of the same type is not stacked.
  for (const Alert& p : pending_)
    if (p.type == a.type) return refuse("an alert of the same type (" + std::to_string(p.id) + ") is pending");
  a.id = next_id_++;
  a.time = t;
  pending_.push_back(a);
  std::string opts;
  for (const auto& o : a.options) opts += (opts.empty() ? "" : "/") + o;
  log(t, "ALARM", "alert " + std::to_string(a.id) + ": " + a.text + (a.stops_vehicle ? " - vehicle stopped" : "") +
                      " [" + opts + "]");
  if (reason) reason->clear();
  return a.id;
}

Outcome ModeMachine::answer(uint32_t id, const std::string& option, double t) {
  Outcome o;
  o.mode = mode_;
  auto it = std::find_if(pending_.begin(), pending_.end(), [&](const Alert& a) { return a.id == id; });
  if (it == pending_.end()) {
    o.reason = "no pending alert " + std::to_string(id);
    return o;
  }
  if (std::find(it->options.begin(), it->options.end(), option) == it->options.end()) {
    o.reason = "'" + option + "' is not an option of alert " + std::to_string(id);
    return o;
  }
  const auto eff = effectOf(option);
  if (eff) {
    o = apply(*eff, t, "alert " + std::to_string(id) + ": " + option);
    if (!o.accepted) return o;  // the alert stays pending: nothing half-applied
  } else {
    o.accepted = true;
    o.mode = mode_;
  }
  log(t, "OPERATOR", "alert " + std::to_string(id) + " answered: " + option);
  pending_.erase(it);
  return o;
}

}  // namespace hrov_fsm
