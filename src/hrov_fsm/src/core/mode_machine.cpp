#include "hrov_fsm/mode_machine.h"

#include <algorithm>
#include <cctype>

namespace hrov_fsm {

const char* modeName(Mode m) {
  switch (m) {
    case Mode::kAuvUnt:
      return "AUV-UNT";
    case Mode::kRovUnt:
      return "ROV-UNT";
    case Mode::kAuvT:
      return "AUV-T";
    case Mode::kRovT:
      return "ROV-T";
  }
  return "?";
}

std::optional<Mode> modeFromName(const std::string& s) {
  std::string u;
  for (char c : s)
    u += c == '_' ? '-' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (Mode m : {Mode::kAuvUnt, Mode::kRovUnt, Mode::kAuvT, Mode::kRovT})
    if (u == modeName(m)) return m;
  return std::nullopt;
}

std::optional<Mode> modeFromValue(int v) {
  if (v >= 1 && v <= 4) return static_cast<Mode>(v);
  return std::nullopt;
}

Mode makeMode(bool autonomous, bool tethered) {
  return autonomous ? (tethered ? Mode::kAuvT : Mode::kAuvUnt)
                    : (tethered ? Mode::kRovT : Mode::kRovUnt);
}

const char* dofName(int i) {
  static const char* names[kDofCount] = {"surge", "sway", "vertical", "yaw"};
  return i >= 0 && i < kDofCount ? names[i] : "?";
}

std::string maskName(uint8_t mask) {
  if (mask == 0) return "none";
  std::string s;
  for (int i = 0; i < kDofCount; ++i)
    if (mask & (1u << i)) s += (s.empty() ? "" : "+") + std::string(dofName(i));
  if (mask & ~kDofAll)
    s += (s.empty() ? "" : "+") + std::string("bits ") + std::to_string(mask & ~kDofAll);
  return s;
}

std::optional<uint8_t> maskFromName(const std::string& s, std::string* why) {
  std::string u;
  for (char c : s) u += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (u == "none" || u.empty()) return uint8_t{0};
  if (u == "all") return kDofAll;
  uint8_t m = 0;
  size_t start = 0;
  while (start <= u.size()) {
    const size_t end = u.find_first_of("+,", start);
    std::string tok = u.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (tok == "heave" || tok == "depth") tok = "vertical";
    int bit = -1;
    for (int i = 0; i < kDofCount; ++i)
      if (tok == dofName(i)) bit = i;
    if (bit < 0) {
      if (why)
        *why = "unknown DOF '" + tok + "' in mask '" + s +
               "' (surge, sway, heave/depth, yaw, none, all)";
      return std::nullopt;
    }
    m |= static_cast<uint8_t>(1u << bit);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return m;
}

std::string modeLabel(Mode m, uint8_t mask) {
  if (mask != 0 && isAutonomous(m)) return isTethered(m) ? "CO-T" : "CO-UNT";
  return modeName(m);
}

std::string checkMask(Mode m, int mask) {
  if (mask < 0 || mask > kDofAll)
    return "DOF mask " + std::to_string(mask) + " outside [0, " + std::to_string(kDofAll) + "]";
  if (mask != 0 && !isAutonomous(m))
    return std::string("a DOF mask (") + maskName(static_cast<uint8_t>(mask)) +
           ") applies only to the AUV modes (co-control); " + modeName(m) +
           " gives every DOF to the operator";
  return "";
}

namespace {
// Autonomy level of a state: ROV (0) < co-control (1) < AUV (2).
int level(Mode m, uint8_t mask) { return isAutonomous(m) ? (mask ? 1 : 2) : 0; }
std::string label(Mode m, uint8_t mask) {
  const std::string l = modeLabel(m, mask);
  return mask ? l + " [" + maskName(mask) + "]" : l;
}
}  // namespace

ModeMachine::ModeMachine(Mode initial, const ModeMachineConfig& cfg, Logger log)
    : mode_(initial), cfg_(cfg), log_(std::move(log)) {}

Outcome ModeMachine::refused(const std::string& reason) const {
  Outcome o;
  o.mode = mode_;
  o.dof_mask = mask_;
  o.reason = reason;
  return o;
}

bool ModeMachine::stoppingAlert() const {
  return std::any_of(pending_.begin(), pending_.end(),
                     [](const Alert& a) { return a.stops_vehicle; });
}

bool ModeMachine::stopped() const { return surfacing_ || stoppingAlert(); }

void ModeMachine::endSurfacing(double t, const std::string& why) {
  if (!surfacing_) return;
  surfacing_ = false;
  log(t, "MODE", "surfacing ended (" + why + ")");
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

std::optional<ModeMachine::State> ModeMachine::effectOf(const std::string& option) const {
  // disconnect keeps the operator's DOF (CO-T -> CO-UNT); switch_to_rov gives them all.
  if (option == "disconnect") return State{makeMode(isAutonomous(mode_), false), mask_};
  if (option == "switch_to_rov") return State{makeMode(false, isTethered(mode_)), 0};
  return std::nullopt;  // dismiss / continue / acknowledge: no mode change
}

Outcome ModeMachine::apply(State target, double t, const std::string& why) {
  const State from{mode_, mask_};
  if (target == from) return refused("already in " + label(mode_, mask_));
  const std::string bad_mask = checkMask(target.mode, target.mask);
  if (!bad_mask.empty()) return refused(bad_mask);
  const bool aut_change = level(target.mode, target.mask) != level(mode_, mask_);
  const bool mask_change = target.mask != mask_;
  const bool teth_change = isTethered(target.mode) != isTethered(mode_);
  if ((aut_change || mask_change) && teth_change)
    return refused(label(mode_, mask_) + " -> " + label(target.mode, target.mask) + " changes " +
                   (aut_change ? "autonomy" : "the DOF mask") +
                   " and tether at once; request one change at a time");
  if (teth_change && isTethered(target.mode) && cable_released_ && !cfg_.allow_reconnect)
    return refused("the cable was released and cannot be reconnected underwater");
  mode_ = target.mode;
  mask_ = target.mask;
  if (teth_change && !isTethered(target.mode)) cable_released_ = true;
  Outcome o;
  o.accepted = true;
  o.mode = mode_;
  o.dof_mask = mask_;
  log(t, "MODE", label(from.mode, from.mask) + " -> " + label(mode_, mask_) + " (" + why + ")");
  return o;
}

Outcome ModeMachine::request(Mode target, double t, const std::string& who, int dof_mask) {
  const std::string what =
      "mode request " + (dof_mask >= 0 && dof_mask <= kDofAll
                             ? label(target, static_cast<uint8_t>(dof_mask))
                             : std::string(modeName(target)) + " mask " + std::to_string(dof_mask));
  const std::string bad_mask = checkMask(target, dof_mask);
  if (!bad_mask.empty()) {
    log(t, "OPERATOR", what + " refused: " + bad_mask);
    return refused(bad_mask);
  }
  const State st{target, static_cast<uint8_t>(dof_mask)};
  if (!pending_.empty()) {
    // A mode request equal to the effect of an option of a pending alert answers it.
    for (const Alert& a : pending_)
      for (const std::string& opt : a.options) {
        const auto eff = effectOf(opt);
        if (eff && *eff == st) return answer(a.id, opt, t);
      }
    if (stoppingAlert()) {
      const Outcome o =
          refused("alert " + std::to_string(pending_.front().id) + " is pending: answer it first");
      log(t, "OPERATOR", what + " refused: " + o.reason);
      return o;
    }
  }
  if (surfacing_ && st == State{mode_, mask_}) {  // the current mode asked again: resume it
    endSurfacing(t, who + ": resume " + label(mode_, mask_));
    Outcome o;
    o.accepted = true;
    o.mode = mode_;
    o.dof_mask = mask_;
    return o;
  }
  Outcome o = apply(st, t, who);
  if (!o.accepted) log(t, "OPERATOR", what + " refused: " + o.reason);
  if (o.accepted) endSurfacing(t, who + ": " + label(mode_, mask_));
  return o;
}

uint32_t ModeMachine::raise(Alert a, double t, std::string* reason) {
  auto refuse = [&](const std::string& r) {
    if (reason) *reason = r;
    log(t, "ALARM", "alert refused: " + r);
    return 0u;
  };
  if (a.type == AlertType::kTetherForce && !isTethered(mode_))
    return refuse("tether alert while untethered");
  if (a.type == AlertType::kObstacleEmergency && !isAutonomous(mode_))
    return refuse("obstacle emergency outside an autonomous mode (a proximity alert applies)");
  if (a.options.empty()) a.options = defaultOptions(a.type, mode_);
  for (const std::string& opt : a.options) {
    const auto eff = effectOf(opt);
    if (opt != "dismiss" && opt != "continue" && opt != "acknowledge" && opt != "surface" && !eff)
      return refuse("unknown option '" + opt + "'");
    if (eff && *eff == State{mode_, mask_})
      return refuse("option '" + opt + "' does not apply in " + modeName(mode_));
  }
  // One pending alert per type: a second one of the same type is not stacked.
  for (const Alert& p : pending_)
    if (p.type == a.type)
      return refuse("an alert of the same type (" + std::to_string(p.id) + ") is pending");
  a.id = next_id_++;
  a.time = t;
  pending_.push_back(a);
  std::string opts;
  for (const auto& o : a.options) opts += (opts.empty() ? "" : "/") + o;
  log(t, "ALARM",
      "alert " + std::to_string(a.id) + ": " + a.text +
          (a.stops_vehicle ? " - vehicle stopped" : "") + " [" + opts + "]");
  if (reason) reason->clear();
  return a.id;
}

Outcome ModeMachine::answer(uint32_t id, const std::string& option, double t) {
  Outcome o = refused("");
  auto it =
      std::find_if(pending_.begin(), pending_.end(), [&](const Alert& a) { return a.id == id; });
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
    o.dof_mask = mask_;
  }
  log(t, "OPERATOR", "alert " + std::to_string(id) + " answered: " + option);
  const bool surface = option == "surface";  // `option` may be an element of the erased alert
  pending_.erase(it);
  if (surface && !surfacing_) {
    surfacing_ = true;
    log(t, "MODE",
        std::string("surfacing in ") + label(mode_, mask_) + " (alert " + std::to_string(id) +
            "): depth reference to 0 at the ascent rate; the next mode request ends it");
  }
  return o;
}

}  // namespace hrov_fsm
