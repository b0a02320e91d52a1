#include "hrov_sim/tick_profile.h"

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "hrov_common/json_text.h"

namespace hrov_sim {

void TickProfile::beginTick(double wall_s) {
  tick_start_ = wall_s;
  last_arrival_ = wall_s;
  last_name_.clear();
  for (auto& kv : in_) kv.second = false;
  open_ = true;
}

void TickProfile::arrived(const std::string& name, double wall_s) {
  if (!open_) return;
  auto it = in_.find(name);
  if (it == in_.end()) {
    order_.push_back(name);
    it = in_.emplace(name, false).first;
  }
  if (it->second) return;
  it->second = true;
  lat_[name].push_back(static_cast<float>(wall_s - tick_start_));
  if (wall_s >= last_arrival_) {
    last_arrival_ = wall_s;
    last_name_ = name;
  }
}

void TickProfile::endWait(double wall_s) {
  if (!open_) return;
  open_ = false;
  ++ticks_;
  wait_.push_back(static_cast<float>(wall_s - tick_start_));
  wake_.push_back(static_cast<float>(wall_s - last_arrival_));
  if (!last_name_.empty()) {
    ++last_[last_name_];
    last_total_[last_name_] += wall_s - tick_start_;
  }
}

void TickProfile::phase(const std::string& name, double seconds) {
  auto it = phases_.find(name);
  if (it == phases_.end()) {
    phase_order_.push_back(name);
    it = phases_.emplace(name, std::vector<float>()).first;
  }
  it->second.push_back(static_cast<float>(seconds));
}

TickProfile::Row TickProfile::summarise(const std::string& name, std::vector<float> v) {
  Row r;
  r.name = name;
  r.count = v.size();
  if (v.empty()) return r;
  std::sort(v.begin(), v.end());
  const auto q = [&](double p) {
    return static_cast<double>(v[std::min(v.size() - 1, static_cast<std::size_t>(p * v.size()))]);
  };
  r.median_s = q(0.5);
  r.p90_s = q(0.9);
  r.p99_s = q(0.99);
  r.mean_s = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  return r;
}

std::vector<TickProfile::Row> TickProfile::rows() const {
  std::vector<Row> out;
  for (const std::string& n : order_) {
    Row r = summarise(n, lat_.at(n));
    const auto l = last_.find(n);
    r.last = l == last_.end() ? 0 : l->second;
    r.last_total_s = r.last ? last_total_.at(n) : 0.0;
    out.push_back(r);
  }
  out.push_back(summarise("wait", wait_));
  out.push_back(summarise("wake", wake_));
  for (const std::string& n : phase_order_) out.push_back(summarise(n, phases_.at(n)));
  return out;
}

std::string TickProfile::table() const {
  std::string s;
  char line[192];
  std::snprintf(line, sizeof line, "%-28s %7s %8s %8s %8s %8s %7s %8s\n", "(wall ms per tick)",
                "count", "median", "p90", "p99", "mean", "last", "last s");
  s += line;
  for (const Row& r : rows()) {
    std::snprintf(line, sizeof line, "%-28s %7zu %8.3f %8.3f %8.3f %8.3f %7zu %8.2f\n",
                  r.name.c_str(), r.count, 1e3 * r.median_s, 1e3 * r.p90_s, 1e3 * r.p99_s,
                  1e3 * r.mean_s, r.last, r.last_total_s);
    s += line;
  }
  return s;
}

std::string TickProfile::json() const {
  std::string s = "{\"ticks\": " + std::to_string(ticks_) + ", \"rows\": [";
  char buf[256];
  bool first = true;
  for (const Row& r : rows()) {
    // Participants' names come from the launch: escaped.
    s += std::string(first ? "" : ", ") + "{\"name\": \"" + hrov::jsonEscape(r.name) + "\", ";
    std::snprintf(buf, sizeof buf,
                  "\"count\": %zu, \"median_ms\": %.4f, \"p90_ms\": %.4f, \"p99_ms\": %.4f, "
                  "\"mean_ms\": %.4f, \"last\": %zu, \"last_s\": %.4f}",
                  r.count, 1e3 * r.median_s, 1e3 * r.p90_s, 1e3 * r.p99_s, 1e3 * r.mean_s, r.last,
                  r.last_total_s);
    s += buf;
    first = false;
  }
  return s + "]}\n";
}

}  // namespace hrov_sim
