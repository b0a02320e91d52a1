#include "hrov_ardusub/param_switch.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hrov_ardusub {
namespace {

std::string fmt(float v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

bool same(float a, float b) { return std::abs(a - b) <= 1e-4f * std::max(1.0f, std::abs(b)); }

}  // namespace

ParamSwitch::ParamSwitch(std::vector<ParamSpec> specs, std::string state_file, Validator validator,
                         double retry_s, int max_tries)
    : state_file_(std::move(state_file)),
      validator_(std::move(validator)),
      retry_s_(retry_s),
      max_tries_(max_tries) {
  if (specs.empty()) throw std::invalid_argument("param switch: no parameters");
  if (!(retry_s > 0 && retry_s <= 10))
    throw std::invalid_argument("param switch: retry_s = " + fmt(retry_s) + " is outside (0, 10]");
  if (max_tries < 1 || max_tries > 100)
    throw std::invalid_argument("param switch: max_tries = " + std::to_string(max_tries) +
                                " is outside [1, 100]");
  for (auto& s : specs) {
    if (s.name.empty() || s.name.size() > 16)
      throw std::invalid_argument("param switch: parameter name '" + s.name +
                                  "' must have 1..16 characters");
    entries_.push_back(Entry{std::move(s), std::nullopt, false, 0, -1e9});
  }
}

const char* ParamSwitch::stateName(State s) {
  switch (s) {
    case State::Idle:
      return "idle";
    case State::ReadingOriginals:
      return "reading originals";
    case State::Setting:
      return "setting";
    case State::Active:
      return "active";
    case State::Restoring:
      return "restoring";
    case State::Restored:
      return "restored";
    case State::Failed:
      return "failed";
  }
  return "?";
}

void ParamSwitch::start(double now) {
  if (state_ != State::Idle) return;
  recovered_values_ = loadStateFile();
  recovered_ = !recovered_values_.empty();
  enter(State::ReadingOriginals, now);
}

void ParamSwitch::restore(double now) {
  if (state_ == State::Restoring || state_ == State::Restored || state_ == State::Idle) return;
  // Only what was (possibly) changed needs restoring: known originals of switched parameters.
  bool any = false;
  for (const auto& e : entries_) any = any || (e.spec.target && e.original);
  if (!any) {
    state_ = State::Restored;
    return;
  }
  failure_.clear();
  enter(State::Restoring, now);
}

void ParamSwitch::enter(State s, double now) {
  state_ = s;
  for (auto& e : entries_) {
    e.done = false;
    e.tries = 0;
    e.last_sent = -1e9;
    if (s == State::Setting && !e.spec.target) e.done = true;
    if (s == State::Restoring && !(e.spec.target && e.original)) e.done = true;
  }
  if (s == State::Setting) saveStateFile();
  sendPending(now, true);
}

float ParamSwitch::wanted(const Entry& e) const {
  return state_ == State::Setting ? *e.spec.target : *e.original;
}

void ParamSwitch::sendPending(double now, bool force) {
  for (auto& e : entries_) {
    if (e.done) continue;
    if (!force && now - e.last_sent < retry_s_) continue;
    if (e.tries >= max_tries_) {
      const std::string what = state_ == State::ReadingOriginals
                                   ? "no PARAM_VALUE for " + e.spec.name
                                   : e.spec.name + " = " + fmt(wanted(e)) + " not confirmed";
      fail(what + " after " + std::to_string(max_tries_) + " tries, " +
           fmt(static_cast<float>(max_tries_ * retry_s_)) + " s");
      return;
    }
    ++e.tries;
    e.last_sent = now;
    if (state_ == State::ReadingOriginals)
      out_.push_back({ParamRequest::Kind::Read, e.spec.name, 0});
    else
      out_.push_back({ParamRequest::Kind::Set, e.spec.name, wanted(e)});
  }
}

void ParamSwitch::fail(const std::string& why) {
  const State was = state_;
  state_ = State::Failed;
  failure_ = std::string(was == State::Restoring ? "restoring the parameters: "
                                                 : "switching to passthrough: ") +
             why;
}

bool ParamSwitch::phaseDone() const {
  for (const auto& e : entries_)
    if (!e.done) return false;
  return true;
}

void ParamSwitch::onParamValue(const std::string& name, float value, double now) {
  for (auto& e : entries_) {
    if (e.spec.name != name || e.done) continue;
    if (state_ == State::ReadingOriginals) {
      auto rec = recovered_values_.find(name);
      if (e.spec.target && rec != recovered_values_.end()) {
        e.original = rec->second;  // a killed run's switch: the state file has the truth
      } else {
        if (validator_) {
          const std::string err = validator_(name, value);
          if (!err.empty()) {
            fail(err);
            return;
          }
        }
        e.original = value;
      }
      e.done = true;
    } else if (state_ == State::Setting || state_ == State::Restoring) {
      if (same(value, wanted(e))) e.done = true;
      // An answer with another value: the autopilot refused or has not applied it yet; the
      // retry re-sends until max_tries, then the switch fails naming the value seen.
      else if (e.tries >= max_tries_) {
        fail(name + " = " + fmt(wanted(e)) + " was answered with " + fmt(value));
        return;
      }
    }
  }
  if (!phaseDone()) return;
  if (state_ == State::ReadingOriginals)
    enter(State::Setting, now);
  else if (state_ == State::Setting)
    state_ = State::Active;
  else if (state_ == State::Restoring) {
    state_ = State::Restored;
    if (!state_file_.empty()) std::remove(state_file_.c_str());
  }
}

void ParamSwitch::tick(double now) {
  if (state_ == State::ReadingOriginals || state_ == State::Setting || state_ == State::Restoring)
    sendPending(now, false);
}

std::vector<ParamRequest> ParamSwitch::takeRequests() {
  std::vector<ParamRequest> r;
  r.swap(out_);
  return r;
}

std::optional<float> ParamSwitch::original(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.spec.name == name) return e.original;
  return std::nullopt;
}

void ParamSwitch::saveStateFile() const {
  if (state_file_.empty()) return;
  const std::filesystem::path dir = std::filesystem::path(state_file_).parent_path();
  std::error_code ec;
  if (!dir.empty())
    std::filesystem::create_directories(dir, ec);  // e.g. ~/.hrov on a fresh computer
  if (ec)
    throw std::runtime_error("param switch: cannot create " + dir.string() +
                             " for the state file: " + ec.message());
  const std::string tmp = state_file_ + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("param switch: cannot write the state file " + tmp);
    f << "# ArduSub parameters before hrov_ardusub switched them (restored at the next start)\n";
    for (const auto& e : entries_)
      if (e.spec.target && e.original) f << e.spec.name << " " << *e.original << "\n";
    if (!f) throw std::runtime_error("param switch: cannot write the state file " + tmp);
  }
  if (std::rename(tmp.c_str(), state_file_.c_str()) != 0)
    throw std::runtime_error("param switch: cannot rename " + tmp + " to " + state_file_);
}

std::map<std::string, float> ParamSwitch::loadStateFile() const {
  std::map<std::string, float> m;
  if (state_file_.empty()) return m;
  std::ifstream f(state_file_);
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    std::string name;
    float v;
    if (!(is >> name >> v) || !std::isfinite(v))
      throw std::runtime_error("param switch: state file " + state_file_ + " line " +
                               std::to_string(n) + " is not 'NAME VALUE': '" + line + "'");
    m[name] = v;
  }
  return m;
}

}  // namespace hrov_ardusub
