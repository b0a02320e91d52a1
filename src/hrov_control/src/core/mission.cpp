#include "hrov_control/mission.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "hrov_common/angles.h"
#include "hrov_common/limits.h"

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

MissionError::MissionError(const std::vector<std::string>& errs, size_t total)
    : std::runtime_error([&] {
        const size_t n = std::max(total, errs.size());
        std::string m =
            "mission rejected (" + std::to_string(n) + " error" + (n == 1 ? "" : "s") + "):";
        for (const auto& e : errs) m += "\n  " + e;
        if (n > errs.size()) m += "\n  ... and " + std::to_string(n - errs.size()) + " more";
        return m;
      }()),
      errors(errs),
      total_errors(std::max(total, errs.size())) {}

std::string checkLimits(const MissionLimits& lim) {
  namespace L = hrov::limits;
  std::string e = L::rangeError("mission/max_speed_m_s", lim.max_speed, 0.0, L::kVehicleMaxSpeedMS,
                                "m/s (vehicle top speed)", true);
  if (e.empty())
    e = L::rangeError("mission/max_depth_m", lim.max_depth, 0.0, L::kDepthRatingM,
                      "m (depth rating)", true);
  return e;
}

std::string checkWaypoint(double north, double east, double depth, double speed, double radius,
                          const MissionLimits& lim) {
  namespace L = hrov::limits;
  std::string e =
      L::rangeError("north", north, -L::kAreaHalfWidthM, L::kAreaHalfWidthM, "m (operating area)");
  if (e.empty())
    e = L::rangeError("east", east, -L::kAreaHalfWidthM, L::kAreaHalfWidthM, "m (operating area)");
  if (e.empty() && !std::isnan(depth))
    e = L::rangeError("depth", depth, 0.0, lim.max_depth, "m (NaN keeps the depth)");
  if (e.empty()) e = L::rangeError("speed", speed, 0.0, lim.max_speed, "m/s", true);
  if (e.empty())
    e = L::rangeError("radius", radius, L::kMinArrivalRadiusM, L::kMaxArrivalRadiusM, "m");
  return e;
}

Mission parseMission(const std::string& text, const std::string& name, const MissionLimits& lim) {
  Mission m;
  m.name = name;
  namespace L = hrov::limits;
  // Collects the first kMaxReportedErrors errors and counts the rest.
  struct Errors {
    std::vector<std::string> list;
    size_t total = 0;
    void push_back(const std::string& e) {
      if (list.size() < static_cast<size_t>(L::kMaxReportedErrors)) list.push_back(e);
      ++total;
    }
    bool empty() const { return total == 0; }
  } errs;
  if (const std::string e = checkLimits(lim); !e.empty()) throw MissionError({"limits: " + e});
  if (text.size() > static_cast<size_t>(L::kMaxInputFileBytes))
    throw MissionError({"'" + name + "' is larger than " +
                        std::to_string(static_cast<size_t>(L::kMaxInputFileBytes)) +
                        " bytes (hrov_common/limits.h kMaxInputFileBytes)"});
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
    // Numeric arguments, each named and bounded; the trailing word arguments are handled
    // per keyword. Stops at the first bad one (the error names it, its value and bound).
    struct Arg {
      const char* name;
      double lo, hi;
      const char* unit;
      bool lo_open;
    };
    auto nums = [&](const std::vector<Arg>& args, std::vector<double>& out) -> bool {
      out.clear();
      for (size_t i = 1; i <= args.size(); ++i) {
        const Arg& a = args[i - 1];
        double v;
        try {
          size_t pos = 0;
          v = std::stod(tok[i], &pos);
          if (pos != tok[i].size()) throw std::invalid_argument("trailing");
        } catch (const std::out_of_range&) {
          errs.push_back(lns + kw + " " + a.name + " '" + tok[i] +
                         "' is out of the range of a number");
          return false;
        } catch (const std::exception&) {
          errs.push_back(lns + kw + " argument " + std::to_string(i) + " (" + a.name + ") '" +
                         tok[i] + "' is not a number");
          return false;
        }
        const std::string e = L::rangeError(a.name, v, a.lo, a.hi, a.unit, a.lo_open);
        if (!e.empty()) {
          errs.push_back(lns + kw + " " + e);
          return false;
        }
        out.push_back(v);
      }
      return true;
    };
    const double A = L::kAreaHalfWidthM;
    auto pos = [A](const char* name) { return Arg{name, -A, A, "m (operating area)", false}; };
    auto arity = [&](size_t n) {
      if (tok.size() != n + 1) {
        errs.push_back(lns + kw + " takes " + std::to_string(n) + " arguments, got " +
                       std::to_string(tok.size() - 1));
        return false;
      }
      return true;
    };
    std::vector<double> v;
    bool area_reported = false;
    auto addPath = [&](Section s) {
      s.speed = speed;
      s.depth = depth;
      s.radius = radius;
      s.line = ln;
      if (have_prev_path && (s.start - prev_end).norm() > 0.5) {
        std::ostringstream os;
        os << lns << kw << " starts at (" << s.start.x() << ", " << s.start.y()
           << ") but the previous section ends at (" << prev_end.x() << ", " << prev_end.y() << ")";
        errs.push_back(os.str());
      }
      if (s.length() < 0.1) errs.push_back(lns + kw + " has (near) zero length");
      // Derived geometry (an ARC's far side, a LAWNMOWER's legs) stays in the operating area.
      const Eigen::Vector2d far =
          s.kind == Section::Kind::kArc
              ? Eigen::Vector2d(s.center.cwiseAbs() +
                                Eigen::Vector2d::Constant((s.start - s.center).norm()))
              : Eigen::Vector2d(s.end.cwiseAbs());
      if (!(far.maxCoeff() <= A) && !area_reported) {
        area_reported = true;  // once per command (a LAWNMOWER has many sections)
        std::ostringstream os;
        os << lns << kw << " reaches " << far.maxCoeff()
           << " m from the origin, outside the operating area of +-" << A << " m";
        errs.push_back(os.str());
      }
      m.sections.push_back(s);
      prev_end = s.end;
      have_prev_path = true;
    };
    if (kw == "SPEED") {
      if (arity(1) && nums({{"speed_m_s", 0.0, lim.max_speed, "m/s", true}}, v)) speed = v[0];
    } else if (kw == "DEPTH") {
      if (arity(1) && nums({{"depth_m", 0.0, lim.max_depth, "m", false}}, v)) depth = v[0];
    } else if (kw == "RADIUS") {
      if (arity(1) &&
          nums({{"radius_m", L::kMinArrivalRadiusM, L::kMaxArrivalRadiusM, "m", false}}, v))
        radius = v[0];
    } else if (kw == "WAYPOINT") {
      if (arity(2) && nums({pos("north"), pos("east")}, v)) {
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
      if (arity(4) && nums({pos("n1"), pos("e1"), pos("n2"), pos("e2")}, v)) {
        Section s;
        s.kind = Section::Kind::kLine;
        s.start = {v[0], v[1]};
        s.end = {v[2], v[3]};
        addPath(s);
      }
    } else if (kw == "ARC") {
      if (arity(5) && nums({pos("nc"), pos("ec"), pos("n2"), pos("e2")}, v)) {
        const std::string dir = upper(tok[5]);
        if (dir != "CW" && dir != "CCW") {
          errs.push_back(lns + "ARC direction must be CW or CCW, got '" + tok[5] + "'");
        } else if (!have_prev_path) {
          errs.push_back(lns +
                         "ARC must follow a LINE or ARC (it starts at the previous end point)");
        } else {
          Section s;
          s.kind = Section::Kind::kArc;
          s.start = prev_end;
          s.center = {v[0], v[1]};
          s.end = {v[2], v[3]};
          s.clockwise = dir == "CW";
          const double r0 = (s.start - s.center).norm(), r1 = (s.end - s.center).norm();
          if (r0 < 0.5)
            errs.push_back(lns + "ARC radius is below 0.5 m");
          else if (std::abs(r0 - r1) > std::max(0.1, 0.01 * r0)) {
            std::ostringstream os;
            os << lns << "ARC end point is " << r1 << " m from the centre but the start is " << r0
               << " m";
            errs.push_back(os.str());
          }
          addPath(s);
        }
      }
    } else if (kw == "LAWNMOWER") {
      if (arity(7) && nums({pos("n0"),
                            pos("e0"),
                            {"heading_deg", -360.0, 360.0, "deg", false},
                            {"leg_m", 0.0, 2 * A, "m (operating area)", true},
                            {"spacing_m", 0.0, 2 * A, "m (operating area)", true},
                            {"legs", 1.0, 100.0, "", false}},
                           v)) {
        const std::string side = upper(tok[7]);
        const double legs_d = v[5];
        if (side != "LEFT" && side != "RIGHT")
          errs.push_back(lns + "LAWNMOWER side must be LEFT or RIGHT, got '" + tok[7] + "'");
        else if (legs_d != std::floor(legs_d))
          errs.push_back(lns + "LAWNMOWER legs = " + tok[6] + " is not an integer");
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
      errs.push_back(lns + "unknown command '" + tok[0] +
                     "' (SPEED, DEPTH, RADIUS, WAYPOINT, LINE, ARC, LAWNMOWER)");
    }
  }
  if (errs.empty() && m.sections.empty())
    errs.push_back("the mission has no WAYPOINT, LINE, ARC or LAWNMOWER");
  if (errs.empty()) {
    double len = 0;
    for (const Section& s : m.sections) len += s.length();
    if (const std::string e = L::rangeError("path length", len, 0.0, L::kMaxPathLengthM, "m");
        !e.empty())
      errs.push_back(e);
  }
  if (!errs.empty()) throw MissionError(errs.list, errs.total);
  return m;
}

Mission loadMissionFile(const std::string& path, const MissionLimits& limits) {
  std::string text;
  const std::string e =
      hrov::limits::readFileBounded(path, hrov::limits::kMaxInputFileBytes, &text);
  if (!e.empty()) throw MissionError({"mission file '" + path + "' " + e});
  std::string name = path.substr(path.find_last_of('/') + 1);
  return parseMission(text, name, limits);
}

}  // namespace hrov_control
