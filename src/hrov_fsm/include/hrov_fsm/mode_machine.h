// The operational-mode state machine of thesis chapter 3 (Fig. 3.1) and the generic
// "stop and ask the operator" mechanism used by the tether (section 5.5) and obstacle
// (section 6.3.4) emergencies.
//
// Rules (section 3.2):
//  - four modes: AUV-UNT, ROV-UNT, AUV-T, ROV-T; the operator picks the initial one;
//  - the operator switches autonomy (AUV <-> ROV) at any time; the tether state is kept;
//  - connecting / disconnecting the cable changes only T/UNT; a request that would change
//    autonomy and tether state at once is refused (two steps, so nothing is half-applied);
//  - a released cable cannot be reconnected underwater unless allow_reconnect is set;
//  - an alert that stops the vehicle holds it until the operator answers with one of the
//    alert's options; a mode request equal to an option's effect answers the alert, any other
//    mode request is refused while the alert is pending.
//
// Co-control (issue 21, thesis section 8.1 future work: "remote control of certain DOF
// alongside autonomous control"). It is a flag on the AUV modes, not two new modes: the
// operator's DOF mask (DofMask) is part of the state, and CO-T / CO-UNT are the names of
// AUV-T / AUV-UNT with a non-empty mask. Why a flag:
//  - the thesis machine (section 3.2, Fig. 3.1) is the product autonomy x tether; co-control
//    changes only how much autonomy there is, so it is a third autonomy level between ROV
//    (every DOF the operator's) and AUV (none), and the tether axis and its rules apply
//    unchanged: the cable stays connected across a switch, a released cable stays released,
//    and a request changing the level and the tether at once is refused as for the four;
//  - the vehicle is autonomous in the thesis's sense (the mission or a hold drives the DOF
//    outside the mask, obstacle avoidance runs), so everything keyed on isAutonomous() stays
//    right: the obstacle emergency applies (section 6.3.4, options switch_to_rov/continue),
//    the tether alert offers switch_to_rov (section 5.5.2);
//  - Table A.2's operational mode flag keeps its range [1, 4] (2 bits), and every consumer of
//    the mode value (wired link, avoidance, tether, console, metrics) keeps working; the mask
//    travels as a field of its own (4 bits, hrov_comms schema);
//  - a mask on ROV modes would be meaningless (they give every DOF to the operator), so a
//    mask is refused there; two encodings of one state cannot arise.
// Alert options: switch_to_rov clears the mask (ROV); disconnect keeps it (CO-T -> CO-UNT).
//
// Surfacing (issue 19, thesis 8.1: "the transitions among the operational modes" as the way out
// of a fault). "surface" is an answer of an alert, not a mode: the mode (autonomy, tether, mask)
// is kept, and the machine is `surfacing` until the operator's next accepted mode request
// (asking for the current mode resumes it). While surfacing the vehicle is stopped (stopped()
// is true: every source is overridden) and the references selection takes the depth reference
// to 0 at its ascent rate (reference_selection.h); other mode requests are not refused.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace hrov_fsm {

enum class Mode : uint8_t { kAuvUnt = 1, kRovUnt = 2, kAuvT = 3, kRovT = 4 };

const char* modeName(Mode m);                            // "AUV-UNT", ...
std::optional<Mode> modeFromName(const std::string& s);  // accepts AUV-UNT / AUV_UNT / auv-unt
std::optional<Mode> modeFromValue(int v);
inline bool isAutonomous(Mode m) { return m == Mode::kAuvUnt || m == Mode::kAuvT; }
inline bool isTethered(Mode m) { return m == Mode::kAuvT || m == Mode::kRovT; }
Mode makeMode(bool autonomous, bool tethered);

// The operator's degrees of freedom in co-control. heave and depth are one vertical DOF,
// yaw and yaw rate one heading DOF.
enum DofBit : uint8_t { kDofSurge = 1, kDofSway = 2, kDofVertical = 4, kDofYaw = 8 };
constexpr uint8_t kDofAll = kDofSurge | kDofSway | kDofVertical | kDofYaw;
constexpr int kDofCount = 4;
const char* dofName(int i);          // "surge", "sway", "vertical", "yaw"
std::string maskName(uint8_t mask);  // "surge+yaw", "none"
// Parses "yaw", "surge+yaw", "surge,sway", "none", "all"; empty optional on an unknown name.
std::optional<uint8_t> maskFromName(const std::string& s, std::string* why = nullptr);
// "CO-T" / "CO-UNT" for an AUV mode with a mask, else modeName(m).
std::string modeLabel(Mode m, uint8_t mask);
// Empty when (m, mask) is a state of the machine, else why not (mask > 15, mask on ROV).
std::string checkMask(Mode m, int mask);

enum class AlertType : uint8_t {
  kOther = 0,
  kTetherForce = 1,
  kObstacleEmergency = 2,
  kProximity = 3
};

struct Alert {
  uint32_t id = 0;
  AlertType type = AlertType::kOther;
  std::string text;
  std::vector<std::string> options;  // disconnect, switch_to_rov, dismiss, continue, acknowledge
  bool stops_vehicle = false;
  double value = 0.0;
  double time = 0.0;
};

struct Outcome {
  bool accepted = false;
  std::string reason;    // why refused
  Mode mode;             // mode after the call
  uint8_t dof_mask = 0;  // operator's DOF after the call (co-control)
};

struct ModeMachineConfig {
  bool allow_reconnect = false;
};

class ModeMachine {
 public:
  using Logger =
      std::function<void(double t, const std::string& category, const std::string& text)>;

  ModeMachine(Mode initial, const ModeMachineConfig& cfg = ModeMachineConfig(),
              Logger log = nullptr);

  Mode mode() const { return mode_; }
  uint8_t dofMask() const { return mask_; }
  bool coControl() const { return mask_ != 0; }
  bool stopped() const;  // an alert that stops the vehicle is pending, or surfacing
  bool surfacing() const { return surfacing_; }
  const std::vector<Alert>& pending() const { return pending_; }

  // Operator request (from the console or the scripted operator).
  // dof_mask: the operator's DOF (co-control), only in the AUV modes; 0 for plain AUV/ROV.
  Outcome request(Mode target, double t, const std::string& who = "operator", int dof_mask = 0);
  // Raises an alert; returns its id, or 0 when refused (reason filled): e.g. a tether alert
  // while untethered, or an option that does not apply in the current mode.
  uint32_t raise(Alert a, double t, std::string* reason = nullptr);
  // The operator's answer; applies the option's effect through the same rules as request().
  Outcome answer(uint32_t id, const std::string& option, double t);

  // Options of each alert type in the current mode (appendix B).
  static std::vector<std::string> defaultOptions(AlertType type, Mode m);

 private:
  struct State {
    Mode mode;
    uint8_t mask;
    bool operator==(const State& o) const { return mode == o.mode && mask == o.mask; }
  };
  Outcome apply(State target, double t, const std::string& why);
  Outcome refused(const std::string& reason) const;
  void log(double t, const std::string& cat, const std::string& text) const {
    if (log_) log_(t, cat, text);
  }
  std::optional<State> effectOf(const std::string& option) const;
  bool stoppingAlert() const;
  void endSurfacing(double t, const std::string& why);

  Mode mode_;
  uint8_t mask_ = 0;
  ModeMachineConfig cfg_;
  Logger log_;
  bool cable_released_ = false;
  bool surfacing_ = false;
  std::vector<Alert> pending_;
  uint32_t next_id_ = 1;
};

}  // namespace hrov_fsm
