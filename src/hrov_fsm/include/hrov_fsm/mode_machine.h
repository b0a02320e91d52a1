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
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace hrov_fsm {

enum class Mode : uint8_t { kAuvUnt = 1, kRovUnt = 2, kAuvT = 3, kRovT = 4 };

const char* modeName(Mode m);                       // "AUV-UNT", ...
std::optional<Mode> modeFromName(const std::string& s);  // accepts AUV-UNT / AUV_UNT / auv-unt
std::optional<Mode> modeFromValue(int v);
inline bool isAutonomous(Mode m) { return m == Mode::kAuvUnt || m == Mode::kAuvT; }
inline bool isTethered(Mode m) { return m == Mode::kAuvT || m == Mode::kRovT; }
Mode makeMode(bool autonomous, bool tethered);

enum class AlertType : uint8_t { kOther = 0, kTetherForce = 1, kObstacleEmergency = 2, kProximity = 3 };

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
  std::string reason;  // why refused
  Mode mode;           // mode after the call
};

struct ModeMachineConfig {
  bool allow_reconnect = false;
};

class ModeMachine {
 public:
  using Logger = std::function<void(double t, const std::string& category, const std::string& text)>;

  ModeMachine(Mode initial, const ModeMachineConfig& cfg = ModeMachineConfig(), Logger log = nullptr);

  Mode mode() const { return mode_; }
  bool stopped() const;  // an alert that stops the vehicle is pending
  const std::vector<Alert>& pending() const { return pending_; }

  // Operator request (from the console or the scripted operator).
  Outcome request(Mode target, double t, const std::string& who = "operator");
  // Raises an alert; returns its id, or 0 when refused (reason filled): e.g. a tether alert
  // while untethered, or an option that does not apply in the current mode.
  uint32_t raise(Alert a, double t, std::string* reason = nullptr);
  // The operator's answer; applies the option's effect through the same rules as request().
  Outcome answer(uint32_t id, const std::string& option, double t);

  // Options of each alert type in the current mode (appendix B).
  static std::vector<std::string> defaultOptions(AlertType type, Mode m);

 private:
  Outcome apply(Mode target, double t, const std::string& why);
  void log(double t, const std::string& cat, const std::string& text) const {
    if (log_) log_(t, cat, text);
  }
  std::optional<Mode> effectOf(const std::string& option) const;

  Mode mode_;
  ModeMachineConfig cfg_;
  Logger log_;
  bool cable_released_ = false;
  std::vector<Alert> pending_;
  uint32_t next_id_ = 1;
};

}  // namespace hrov_fsm
