#include "hrov_control/mission.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include "hrov_common/angles.h"

namespace hrov_control {
namespace {

double sweep(const Section& s) {
  const Eigen::Vector2d a = s.start - s.center, b = s.end - s.center;
  const double a0 = std::atan2(a.y(), a.x()), a1 = std::atan2(b.y(), b.x());
  // In NED seen from above, atan2(east, north) grows clockwise.
  double d = s.clockwise ? a1 - a0 : a0 - a1;
  while (d <= 1e-9) d += 2 * hrov::kPi;
  while (d > 2 * hrov::kPi + 1e-9) d -= 2 * hrov::kPi;
  return d;
}

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
  return s;
}

}  // namespace

double Section::length() const {
  switch (kind) {
    case Kind::kArc:
      return (start - center).norm() * sweep(*this);
    case Kind::kWaypoint:
      return 0.0;
    case Kind::kLine:
    default:
      return (end - start).norm();
  }
}

Eigen::Vector2d Section::point(double s) const {
  if (kind == Kind::kWaypoint) return end;
  if (kind == Kind::kLine) {
    const double l = length();
    return l > 0 ? Eigen::Vector2d(start + (end - start) * (s / l)) : start;
  }
  const Eigen::Vector2d a = start - center;
  const double r = a.norm();
  const double th = std::atan2(a.y(), a.x()) + (clockwise ? 1 : -1) * s / r;
  return center + r * Eigen::Vector2d(std::cos(th), std::sin(th));
}

double Section::heading(double s) const {
  if (kind == Kind::kLine || kind == Kind::kWaypoint) {
    const Eigen::Vector2d d = end - start;
    return std::atan2(d.y(), d.x());
  }
  const Eigen::Vector2d p = point(s) - center;
  const double th = std::atan2(p.y(), p.x());
  return hrov::wrapPi(th + (clockwise ? 0.5 : -0.5) * hrov::kPi);
}

double Section::project(const Eigen::Vector2d& p) const {
  const double l = length();
  if (kind == Kind::kWaypoint || l <= 0) return 0.0;
  if (kind == Kind::kLine) return hrov::clamp((p - start).dot(end - start) / l, 0.0, l);
  const Eigen::Vector2d a = start - center, q = p - center;
  const double r = a.norm();
  double d = std::atan2(q.y(), q.x()) - std::atan2(a.y(), a.x());
  if (!clockwise) d = -d;
  while (d < 0) d += 2 * hrov::kPi;
  while (d >= 2 * hrov::kPi) d -= 2 * hrov::kPi;
  const double sw = sweep(*this);
  if (d > sw) d = (d - sw < 2 * hrov::kPi - d) ? sw : 0.0;  // outside the arc: nearest end
  return d * r;
}

MissionError::MissionError(const std::vector<std::string>& errs)
    : std::runtime_error([&] {
        std::string m = "mission rejected (" + std::to_string(errs.size()) + " error" + (errs.size() == 1 ? "" : "s") + "):";
        for (const auto& e : errs) m += "\n  " + e;
        return m;
      }()),
      errors(errs) {}

Mission parseMission(const std::string& text, const std::string& name, const MissionLimits& lim) {
  Mission m;
  m.name = name;
  std::vector<std::string> errs;
  std::istringstream in(text);
  std::string raw;
  int ln = 0;
  double speed = 0.5, depth = std::numeric_limits<double>::quiet_NaN(), radius = 1.0;
  bool have_prev_path = false;  // the previous section is a LINE or ARC
  Eigen::Vector2d prev_end = Eigen::Vector2d::Zero();
  while (std::getline(in, raw)) {
    ++ln;
    const std::string lns = "line " + std::to_string(ln) + ": ";
    std::string line = raw.substr(0, raw.find('#'));
    std::istringstream ls(line);
    std::vector<std::string> tok;
    for (std::string t; ls >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    const std::string kw = upper(tok[0]);
    // Numeric arguments; the trailing word arguments are handled per keyword.
    auto nums = [&](size_t count, std::vector<double>& out) -> bool {
      out.clear();
      for (size_t i = 1; i <= count; ++i) {
        try {
          size_t pos = 0;
          const double v = std::stod(tok[i], &pos);
          if (pos != tok[i].size()) throw std::invalid_argument("trailing");
          if (!std::isfinite(v)) {
            errs.push_back(lns + kw + " argument " + std::to_string(i) + " is not finite");
            return false;
          }
          out.push_back(v);
        } catch (const std::exception&) {
          errs.push_back(lns + kw + " argument " + std::to_string(i) + " '" + tok[i] + "' is not a number");
          return false;
        }
      }
      return true;
    };
    auto arity = [&](size_t n) {
      if (tok.size() != n + 1) {
        errs.push_back(lns + kw + " takes " + std::to_string(n) + " arguments, got " + std::to_string(tok.size() - 1));
        return false;
      }
      return true;
    };
    std::vector<double> v;
    auto addPath = [&](Section s) {
      s.speed = speed;
      s.depth = depth;
      s.radius = radius;
      s.line = ln;
      if (have_prev_path && (s.start - prev_end).norm() > 0.5) {
        std::ostringstream os;
        os << lns << kw << " starts at (" << s.start.x() << ", " << s.start.y() << ") but the previous section ends at ("
           << prev_end.x() << ", " << prev_end.y() << ")";
        errs.push_back(os.str());
      }
      if (s.length() < 0.1) errs.push_back(lns + kw + " has (near) zero length");
      m.sections.push_back(s);
      prev_end = s.end;
      have_prev_path = true;
    };
    if (kw == "SPEED") {
      if (arity(1) && nums(1, v)) {
        if (v[0] <= 0 || v[0] > lim.max_speed)
          errs.push_back(lns + "SPEED must be in (0, " + std::to_string(lim.max_speed) + "] m/s");
        else
          speed = v[0];
      }
    } else if (kw == "DEPTH") {
      if (arity(1) && nums(1, v)) {
        if (v[0] < 0 || v[0] > lim.max_depth)
          errs.push_back(lns + "DEPTH must be in [0, " + std::to_string(lim.max_depth) + "] m");
        else
          depth = v[0];
      }
    } else if (kw == "RADIUS") {
      if (arity(1) && nums(1, v)) {
        if (v[0] <= 0) errs.push_back(lns + "RADIUS must be > 0");
        else radius = v[0];
      }
    } else if (kw == "WAYPOINT") {
      if (arity(2) && nums(2, v)) {
        Section s;
        s.kind = Section::Kind::kWaypoint;
        s.start = s.end = {v[0], v[1]};
        s.speed = speed;
        s.depth = depth;
        s.radius = radius;
        s.line = ln;
        m.sections.push_back(s);
        have_prev_path = false;
      }
    } else if (kw == "LINE") {
      if (arity(4) && nums(4, v)) {
        Section s;
        s.kind = Section::Kind::kLine;
        s.start = {v[0], v[1]};
        s.end = {v[2], v[3]};
        addPath(s);
      }
    } else if (kw == "ARC") {
      if (arity(5) && nums(4, v)) {
        const std::string dir = upper(tok[5]);
        if (dir != "CW" && dir != "CCW") {
          errs.push_back(lns + "ARC direction must be CW or CCW, got '" + tok[5] + "'");
        } else if (!have_prev_path) {
          errs.push_back(lns + "ARC must follow a LINE or ARC (it starts at the previous end point)");
        } else {
          Section s;
          s.kind = Section::Kind::kArc;
          s.start = prev_end;
          s.center = {v[0], v[1]};
          s.end = {v[2], v[3]};
          s.clockwise = dir == "CW";
          const double r0 = (s.start - s.center).norm(), r1 = (s.end - s.center).norm();
          if (r0 < 0.5) errs.push_back(lns + "ARC radius is below 0.5 m");
          else if (std::abs(r0 - r1) > std::max(0.1, 0.01 * r0)) {
            std::ostringstream os;
            os << lns << "ARC end point is " << r1 << " m from the centre but the start is " << r0 << " m";
            errs.push_back(os.str());
          }
          addPath(s);
        }
      }
    } else if (kw == "LAWNMOWER") {
      if (arity(7) && nums(6, v)) {
        const std::string side = upper(tok[7]);
        const double legs_d = v[5];
        if (side != "LEFT" && side != "RIGHT") errs.push_back(lns + "LAWNMOWER side must be LEFT or RIGHT");
        else if (v[3] <= 0 || v[4] <= 0) errs.push_back(lns + "LAWNMOWER leg and spacing must be > 0");
        else if (legs_d < 1 || legs_d > 100 || legs_d != std::floor(legs_d)) errs.push_back(lns + "LAWNMOWER legs must be an integer in [1, 100]");
        else {
          const double h = v[2] * hrov::kDegToRad;
          Eigen::Vector2d d(std::cos(h), std::sin(h));
          const Eigen::Vector2d starboard(-std::sin(h), std::cos(h));
          const Eigen::Vector2d side_v = side == "RIGHT" ? starboard : Eigen::Vector2d(-starboard);
          Eigen::Vector2d p(v[0], v[1]);
          bool turn_cw = side == "RIGHT";
          const int legs = static_cast<int>(legs_d);
          for (int i = 0; i < legs; ++i) {
            Section l;
            l.kind = Section::Kind::kLine;
            l.start = p;
            l.end = p + v[3] * d;
            addPath(l);
            p = l.end;
            if (i + 1 < legs) {
              Section a;
              a.kind = Section::Kind::kArc;
              a.start = p;
              a.center = p + 0.5 * v[4] * side_v;
              a.end = p + v[4] * side_v;
              a.clockwise = turn_cw;
              addPath(a);
              p = a.end;
              d = -d;
              turn_cw = !turn_cw;
            }
          }
        }
      }
    } else {
      errs.push_back(lns + "unknown command '" + tok[0] + "' (SPEED, DEPTH, RADIUS, WAYPOINT, LINE, ARC, LAWNMOWER)");
    }
  }
  if (errs.empty() && m.sections.empty()) errs.push_back("the mission has no WAYPOINT, LINE, ARC or LAWNMOWER");
  if (!errs.empty()) throw MissionError(errs);
  return m;
}

Mission loadMissionFile(const std::string& path, const MissionLimits& limits) {
  std::ifstream f(path);
  if (!f) throw MissionError({"cannot read mission file '" + path + "'"});
  std::stringstream ss;
  ss << f.rdbuf();
  std::string name = path.substr(path.find_last_of('/') + 1);
  return parseMission(ss.str(), name, limits);
}

}  // namespace hrov_control
