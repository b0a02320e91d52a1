#include "hrov_sim/faults.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "hrov_common/angles.h"
#include "hrov_common/limits.h"

namespace hrov_sim {
namespace {
namespace L = hrov::limits;

const std::vector<std::string> kThrusterKinds{"stopped", "weakened", "reversed"};
const std::vector<std::string> kSensors{"dvl", "depth", "ahrs", "usbl", "link"};

std::string line(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : "";
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

void bound(const std::string& what, double v, double lo, double hi, const std::string& unit,
           bool lo_open = false) {
  const std::string e = L::rangeError(what, v, lo, hi, unit, lo_open);
  if (!e.empty()) throw FaultError(e);
}

}  // namespace

std::vector<std::string> faultKindsFor(const std::string& target,
                                       const std::vector<std::string>& thrusters) {
  if (std::find(thrusters.begin(), thrusters.end(), target) != thrusters.end())
    return kThrusterKinds;
  if (target == "dvl") return {"dropout", "invalid"};
  if (target == "depth") return {"stuck", "bias"};
  if (target == "ahrs") return {"drift"};
  if (target == "usbl") return {"outliers", "dropout"};
  if (target == "link") return {"loss"};
  return {};
}

std::string Fault::describe() const {
  std::ostringstream os;
  os << kind << " " << target;
  if (kind == "weakened") os << " to " << fraction;
  if (kind == "bias") os << " " << bias_m << " m";
  if (kind == "drift") os << " " << rate_deg_s << " deg/s";
  if (kind == "outliers") os << " " << magnitude_m << " m, p " << probability;
  if (kind == "loss") os << " rate " << probability;
  os << " at " << start_s << " s, ";
  if (permanent())
    os << "permanent";
  else
    os << "for " << duration_s << " s";
  return os.str();
}

void Fault::validate(const std::vector<std::string>& thrusters, const std::string& what) const {
  const std::vector<std::string> kinds = faultKindsFor(target, thrusters);
  if (kinds.empty())
    throw FaultError(what + ".target = '" + target + "' is not a thruster (" + join(thrusters) +
                     ") or a sensor (" + join(kSensors) + ")");
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end())
    throw FaultError(what + ".kind = '" + kind + "' does not apply to " + target +
                     " (kinds: " + join(kinds) + ")");
  bound(what + ".start_s", start_s, 0.0, L::kMaxDurationS, "s");
  if (!permanent()) bound(what + ".duration_s", duration_s, 0.0, L::kMaxDurationS, "s", true);
  if (kind == "weakened")
    bound(what + ".fraction", fraction, 0.0, 1.0, "(thrust fraction; 0 = stopped)");
  if (kind == "weakened" && !(fraction < 1.0))
    throw FaultError(what + ".fraction = 1 is no fault (must be < 1)");
  if (kind == "bias") {
    bound(what + ".bias_m", bias_m, -L::kDepthRatingM, L::kDepthRatingM, "m (depth rating)");
    if (bias_m == 0.0) throw FaultError(what + ".bias_m = 0 is no fault");
  }
  if (kind == "drift") {
    bound(what + ".rate_deg_s", rate_deg_s, -10.0, 10.0, "deg/s");
    if (rate_deg_s == 0.0) throw FaultError(what + ".rate_deg_s = 0 is no fault");
  }
  if (kind == "outliers") {
    bound(what + ".magnitude_m", magnitude_m, 20.0, 1000.0, "m (an outlier is 20 m or more)");
    bound(what + ".probability", probability, 0.0, 1.0, "(fraction of the fixes)", true);
  }
  if (kind == "loss")
    bound(what + ".probability", probability, 0.0, 1.0, "(packet loss rate; 1 = blackout)", true);
}

std::vector<Fault> parseFaults(const YAML::Node& list, const std::vector<std::string>& thrusters) {
  std::vector<Fault> out;
  if (!list || list.IsNull()) return out;
  if (!list.IsSequence())
    throw FaultError("faults: must be a list of {kind, target, start_s, ...}" + line(list));
  const std::set<std::string> keys{"kind",        "target",     "start_s", "duration_s",
                                   "permanent",   "fraction",   "bias_m",  "rate_deg_s",
                                   "magnitude_m", "probability"};
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    const std::string what = "faults[" + std::to_string(i) + "]";
    if (!n.IsMap())
      throw FaultError(what + ": expected a mapping {kind, target, start_s, ...}" + line(n));
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (!keys.count(k)) throw FaultError(what + ": unknown key '" + k + "'" + line(kv.first));
      if (!seen.insert(k).second)
        throw FaultError(what + ": duplicate key '" + k + "'" + line(kv.first));
    }
    Fault f;
    // The node of the key that a problem is about, for its line (reset: = would assign into it).
    YAML::Node at;
    at.reset(n);
    try {
      for (const char* k : {"kind", "target", "start_s"})
        if (!n[k]) throw FaultError(what + ": missing key '" + std::string(k) + "'");
      at.reset(n["kind"]);
      f.kind = n["kind"].as<std::string>();
      at.reset(n["target"]);
      f.target = n["target"].as<std::string>();
      const bool has_dur = static_cast<bool>(n["duration_s"]);
      const bool perm = n["permanent"] && n["permanent"].as<bool>();
      if (has_dur == perm)
        throw FaultError(what + ": give exactly one of duration_s and permanent: true");
      for (const char* k : {"start_s", "duration_s", "fraction", "bias_m", "rate_deg_s",
                            "magnitude_m", "probability"}) {
        if (!n[k]) continue;
        at.reset(n[k]);
        double v;
        try {
          v = n[k].as<double>();
        } catch (const YAML::Exception&) {
          throw FaultError(what + "." + k + " = '" + n[k].Scalar() + "' is not a number");
        }
        if (std::string(k) == "start_s")
          f.start_s = v;
        else if (std::string(k) == "duration_s")
          f.duration_s = v;
        else if (std::string(k) == "fraction")
          f.fraction = v;
        else if (std::string(k) == "bias_m")
          f.bias_m = v;
        else if (std::string(k) == "rate_deg_s")
          f.rate_deg_s = v;
        else if (std::string(k) == "magnitude_m")
          f.magnitude_m = v;
        else
          f.probability = v;
      }
      at.reset(n);
      f.validate(thrusters, what);
    } catch (const FaultError& e) {
      // The line of the key named in the message when there is one, else the entry's.
      std::string msg = e.what();
      const std::string pre = what + ".";
      YAML::Node where;
      where.reset(n);
      if (msg.compare(0, pre.size(), pre) == 0) {
        const std::string key =
            msg.substr(pre.size(), msg.find_first_of(" :", pre.size()) - pre.size());
        if (n[key]) where.reset(n[key]);
      } else if (!at.is(n)) {
        where.reset(at);
      }
      throw FaultError(msg + line(where));
    } catch (const YAML::Exception& e) {
      throw FaultError(what + ": " + e.msg + line(at));
    }
    out.push_back(f);
  }
  return out;
}

std::vector<Fault> loadFaultsFromFile(const std::string& path,
                                      const std::vector<std::string>& thrusters) {
  std::string text;
  const std::string err = L::readFileBounded(path, L::kMaxInputFileBytes, &text);
  if (!err.empty()) throw FaultError(path + ": " + err);
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FaultError(path + ": YAML syntax error: " + e.what());
  }
  if (!doc.IsMap()) return {};
  try {
    return parseFaults(doc["faults"], thrusters);
  } catch (const FaultError& e) {
    throw FaultError(path + ": " + e.what());
  }
}

FaultInjector::FaultInjector(std::vector<Fault> faults, const std::vector<std::string>& thrusters,
                             unsigned seed)
    : thrusters_(thrusters), rng_(seed) {
  for (size_t i = 0; i < faults.size(); ++i)
    faults[i].validate(thrusters_, "faults[" + std::to_string(i) + "]");
  for (Fault& f : faults) add(f, 0.0);
}

void FaultInjector::add(Fault f, double now) {
  f.validate(thrusters_, "fault");
  if (f.start_s < now) f.start_s = now;
  faults_.push_back(f);
  started_.push_back(0);
  ended_.push_back(0);
  stuck_value_.push_back(std::nan(""));
}

bool FaultInjector::active(double t, const char* target, const char* kind,
                           const Fault** which) const {
  for (const Fault& f : faults_)
    if (f.target == target && f.kind == kind && f.activeAt(t)) {
      if (which) *which = &f;
      return true;
    }
  return false;
}

std::vector<ThrusterFaultState> FaultInjector::thrusterStates(double t) const {
  std::vector<ThrusterFaultState> s(thrusters_.size());
  for (const Fault& f : faults_) {
    if (!f.activeAt(t)) continue;
    const auto it = std::find(thrusters_.begin(), thrusters_.end(), f.target);
    if (it == thrusters_.end()) continue;
    ThrusterFaultState& x = s[static_cast<size_t>(it - thrusters_.begin())];
    if (f.kind == "stopped") x.stalled = true;
    if (f.kind == "weakened") x.thrust_gain = std::min(x.thrust_gain, f.fraction);
    if (f.kind == "reversed") x.reversed = true;
  }
  return s;
}

bool FaultInjector::dvlDropped(double t) const { return active(t, "dvl", "dropout"); }

void FaultInjector::applyDvl(double t, DvlMeasurement& m) const {
  if (active(t, "dvl", "invalid")) {
    m.valid = false;
    m.altitude = std::nan("");
  }
}

void FaultInjector::applyDepth(double t, double& depth) {
  for (size_t i = 0; i < faults_.size(); ++i) {
    const Fault& f = faults_[i];
    if (f.target != "depth") continue;
    if (f.kind == "stuck") {
      if (!f.activeAt(t)) continue;
      if (std::isnan(stuck_value_[i])) stuck_value_[i] = last_depth_;
      depth = stuck_value_[i];
      return;  // a stuck sensor repeats its value whatever else happens
    }
  }
  for (const Fault& f : faults_)
    if (f.target == "depth" && f.kind == "bias" && f.activeAt(t)) depth += f.bias_m;
  last_depth_ = depth;
}

void FaultInjector::applyAhrs(double t, AhrsMeasurement& m) const {
  double off = 0.0;
  for (const Fault& f : faults_)
    if (f.target == "ahrs" && f.kind == "drift" && f.activeAt(t))
      off += f.rate_deg_s * hrov::kDegToRad * (t - f.start_s);
  if (off != 0.0) m.yaw = hrov::wrapPi(m.yaw + off);
}

void FaultInjector::applyUsbl(const std::vector<UsblMeasurement>& in, const Eigen::Vector3d& ship,
                              std::vector<UsblMeasurement>& out) {
  out.clear();
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (UsblMeasurement m : in) {
    if (active(m.stamp, "usbl", "dropout")) continue;  // the fix taken then never arrives
    const Fault* f = nullptr;
    if (active(m.stamp, "usbl", "outliers", &f) && uni(rng_) < f->probability) {
      // A multipath or mis-detected reply: the position jumps magnitude_m in a random
      // horizontal direction; range, bearing and elevation are those of the jumped position.
      const double a = 2.0 * hrov::kPi * uni(rng_);
      m.position_ned += f->magnitude_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
      const Eigen::Vector3d d = m.position_ned - ship;
      m.range = d.norm();
      m.bearing = std::atan2(d.y(), d.x());
      m.elevation = std::atan2(d.z(), std::hypot(d.x(), d.y()));
    }
    out.push_back(m);
  }
}

std::vector<FaultMark> FaultInjector::marks(double t) {
  std::vector<FaultMark> out;
  for (size_t i = 0; i < faults_.size(); ++i) {
    const Fault& f = faults_[i];
    if (!started_[i] && t + 1e-9 >= f.start_s) {
      started_[i] = 1;
      out.push_back({f.start_s, true, f});
    }
    if (started_[i] && !ended_[i] && !f.permanent() && t + 1e-9 >= f.end()) {
      ended_[i] = 1;
      out.push_back({f.end(), false, f});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const FaultMark& a, const FaultMark& b) { return a.t < b.t; });
  return out;
}

}  // namespace hrov_sim
