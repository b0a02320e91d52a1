// The SERVOn_FUNCTION switch to RC passthrough, as a state machine independent of the link:
// it emits PARAM_REQUEST_READ / PARAM_SET requests and is fed the PARAM_VALUE answers.
//
//   ReadingOriginals: every parameter (the ones to change and the read-only ones such as
//     MOT_n_DIRECTION) is read; a value the validator refuses fails the switch.
//   Setting: the originals are saved to the state file first (so a killed process can be
//     undone by the next start), then each change is sent and confirmed by a PARAM_VALUE with
//     the target value; re-sent every retry_s, at most max_tries times.
//   Active: every change confirmed; only now may the motors be driven.
//   Restoring -> Restored: the originals are set back and confirmed; the state file is removed.
//   Failed: the reason says which parameter, what was expected and what came (or nothing).
// A state file left by a killed run holds the true originals: they replace what is read.
#pragma once
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hrov_ardusub {

struct ParamSpec {
  std::string name;
  std::optional<float> target;  // none: read only
};

struct ParamRequest {
  enum class Kind { Read, Set } kind;
  std::string name;
  float value = 0;  // for Set
};

class ParamSwitch {
 public:
  enum class State { Idle, ReadingOriginals, Setting, Active, Restoring, Restored, Failed };
  // Returns an error text when the original value is not acceptable, empty when fine.
  using Validator = std::function<std::string(const std::string& name, float value)>;

  ParamSwitch(std::vector<ParamSpec> specs, std::string state_file, Validator validator,
              double retry_s = 0.5, int max_tries = 6);

  void start(double now);
  void restore(double now);  // from Active, Setting or Failed
  void onParamValue(const std::string& name, float value, double now);
  void tick(double now);  // retries and time-outs
  std::vector<ParamRequest> takeRequests();

  State state() const { return state_; }
  const std::string& failure() const { return failure_; }
  // The value read (or, for a switched parameter, the original), once known.
  std::optional<float> original(const std::string& name) const;
  bool recoveredFromStateFile() const { return recovered_; }
  static const char* stateName(State s);

 private:
  struct Entry {
    ParamSpec spec;
    std::optional<float> original;
    bool done = false;  // read / confirmed in the current phase
    int tries = 0;
    double last_sent = -1e9;
  };
  void enter(State s, double now);
  void sendPending(double now, bool force);
  void fail(const std::string& why);
  bool phaseDone() const;
  float wanted(const Entry& e) const;  // the value the current phase waits for
  void saveStateFile() const;
  std::map<std::string, float> loadStateFile() const;

  std::vector<Entry> entries_;
  std::string state_file_;
  Validator validator_;
  double retry_s_;
  int max_tries_;
  State state_ = State::Idle;
  std::string failure_;
  std::vector<ParamRequest> out_;
  bool recovered_ = false;
  std::map<std::string, float> recovered_values_;
};

}  // namespace hrov_ardusub
