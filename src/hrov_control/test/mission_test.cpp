#include <gtest/gtest.h>

#include <dirent.h>
#include <cmath>
#include <string>
#include <vector>

#include "hrov_common/angles.h"
#include "hrov_control/mission.h"
#include "hrov_control/outer_loop.h"

using namespace hrov_control;

TEST(Mission, ParsesGoodFile) {
  Mission m = parseMission(R"(
# test mission
SPEED 0.3
DEPTH 10
LINE 0 0 20 0
ARC 20 5 20 10 CW      # half circle to the east
LINE 20 10 0 10
RADIUS 2
WAYPOINT -5 5
)");
  ASSERT_EQ(m.sections.size(), 4u);
  EXPECT_NEAR(m.sections[0].length(), 20.0, 1e-12);
  EXPECT_NEAR(m.sections[1].length(), hrov::kPi * 5, 1e-9);
  EXPECT_NEAR(hrov::angleDiff(m.sections[1].heading(0), 0.0), 0.0, 1e-9);  // tangent to the line
  EXPECT_NEAR(m.sections[2].speed, 0.3, 1e-12);
  EXPECT_NEAR(m.sections[2].depth, 10, 1e-12);
  EXPECT_EQ(m.sections[3].kind, Section::Kind::kWaypoint);
  EXPECT_NEAR(m.sections[3].radius, 2, 1e-12);
  EXPECT_EQ(m.sections[2].line, 7);  // the raw string starts with a newline
}

TEST(Mission, ArcGeometry) {
  Mission m = parseMission("LINE 0 0 10 0\nARC 10 5 10 10 CW\n");
  const Section& a = m.sections[1];
  // Start heading north (0), tangent continuity with the line.
  EXPECT_NEAR(hrov::angleDiff(a.heading(0), 0.0), 0.0, 1e-9);
  const double l = a.length();
  EXPECT_TRUE(a.point(l / 2).isApprox(Eigen::Vector2d(15, 5), 1e-9));
  EXPECT_NEAR(hrov::angleDiff(a.heading(l), hrov::kPi), 0.0, 1e-9);
  EXPECT_NEAR(a.project({16, 5}), l / 2, 1e-9);
}

TEST(Mission, LawnmowerExpands) {
  Mission m = parseMission("LAWNMOWER 0 0 0 30 10 3 RIGHT\n");
  ASSERT_EQ(m.sections.size(), 5u);  // 3 legs + 2 turns
  EXPECT_TRUE(m.sections[4].end.isApprox(Eigen::Vector2d(30, 20), 1e-9));
  EXPECT_TRUE(m.sections[1].clockwise);
  EXPECT_FALSE(m.sections[3].clockwise);
}

TEST(Mission, RejectsBadFilesWithLineNumbers) {
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"LINE 0 0 10\n", "line 1: LINE takes 4 arguments"},
      {"SPEED 0.3\nLINE 0 0 x 1\n", "line 2: LINE argument 3 (n2) 'x' is not a number"},
      {"LINE 0 0 10 0\nLINE 12 0 20 0\n", "line 2: LINE starts at (12, 0)"},
      {"FLY 1 2\n", "line 1: unknown command 'FLY'"},
      {"SPEED -1\nWAYPOINT 1 1\n", "line 1: SPEED speed_m_s = -1 is outside (0, 1] m/s"},
      {"DEPTH nan\nWAYPOINT 1 1\n", "line 1: DEPTH depth_m = nan is not finite"},
      {"LINE 0 0 10 0\nARC 10 5 10 12 CW\n", "line 2: ARC end point"},
      {"ARC 10 5 10 10 CW\n", "line 1: ARC must follow"},
      {"# nothing\n", "no WAYPOINT"},
      {"LINE 0 0 10 0\nARC 10 5 10 10 UP\n", "line 2: ARC direction"},
  };
  for (const Case& c : cases) {
    try {
      parseMission(c.text);
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const MissionError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
  // Every error is reported, not only the first.
  try {
    parseMission("FLY\nLINE 1\nSPEED 9\n");
    FAIL();
  } catch (const MissionError& e) {
    EXPECT_EQ(e.errors.size(), 3u);
  }
}

// Finite but absurd numbers (issue 14): each is refused with the field, its value and the
// bound, and no inf/NaN length can come out of the derived geometry.
TEST(Mission, RejectsAbsurdNumbersNamingTheField) {
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"LINE 0 0 1e308 0\n",
       "line 1: LINE n2 = 1e+308 is outside [-5000, 5000] m (operating area)"},
      {"LINE 0 0 1e999 0\n", "line 1: LINE n2 '1e999' is out of the range of a number"},
      {"LAWNMOWER 0 0 0 1e308 1e308 3 LEFT\n",
       "line 1: LAWNMOWER leg_m = 1e+308 is outside (0, 10000]"},
      {"LAWNMOWER 4900 0 0 200 10 2 LEFT\n", "line 1: LAWNMOWER reaches 5100 m from the origin"},
      {"LAWNMOWER 0 0 0 9000 9000 2 LEFT\n", "outside the operating area"},
      {"LAWNMOWER 0 0 1e9 10 10 2 LEFT\n",
       "line 1: LAWNMOWER heading_deg = 1e+09 is outside [-360, 360] deg"},
      {"LAWNMOWER 0 0 0 10 10 2.5 LEFT\n", "line 1: LAWNMOWER legs = 2.5 is not an integer"},
      {"LAWNMOWER 0 0 0 10 10 1e9 LEFT\n", "line 1: LAWNMOWER legs = 1e+09 is outside [1, 100]"},
      {"RADIUS 1e308\nWAYPOINT 1 1\n", "line 1: RADIUS radius_m = 1e+308 is outside [0.1, 100] m"},
      {"RADIUS 0.01\nWAYPOINT 1 1\n", "line 1: RADIUS radius_m = 0.01 is outside [0.1, 100] m"},
      {"WAYPOINT 1e308 1e308\n", "line 1: WAYPOINT north = 1e+308 is outside [-5000, 5000]"},
      {"WAYPOINT 0 -inf\n", "line 1: WAYPOINT east = -inf is not finite"},
      {"DEPTH 1e308\nWAYPOINT 1 1\n", "line 1: DEPTH depth_m = 1e+308 is outside [0, 100] m"},
      {"SPEED 1e308\nWAYPOINT 1 1\n", "line 1: SPEED speed_m_s = 1e+308 is outside (0, 1] m/s"},
      {"LINE 0 0 10 0\nARC 10 4000 4010 4000 CW\n", "line 2: ARC reaches 8000 m from the origin"},
      {"LINE 0 0 10 0\nARC 1e300 0 10 10 CW\n", "line 2: ARC nc = 1e+300 is outside"},
  };
  for (const Case& c : cases) {
    try {
      const Mission m = parseMission(c.text);
      double len = 0;
      for (const auto& s : m.sections) len += s.length();
      ADD_FAILURE() << "accepted (" << len << " m): " << c.text;
    } catch (const MissionError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
      EXPECT_EQ(e.errors.size(), 1u) << e.what();  // the one bad field, not every rule
    }
  }
  // The derived path length is bounded too: 100 legs of 9 km each.
  try {
    parseMission("LAWNMOWER -4500 -4500 0 9000 90 100 RIGHT\n");
    ADD_FAILURE() << "a 900 km lawnmower was accepted";
  } catch (const MissionError& e) {
    EXPECT_NE(std::string(e.what()).find("path length = "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is outside [0, 50000] m"), std::string::npos) << e.what();
  }
  // Limits above the vehicle's are themselves refused.
  MissionLimits lim;
  lim.max_depth = 1e308;
  EXPECT_THROW(parseMission("WAYPOINT 1 1\n", "m", lim), MissionError);
  EXPECT_NE(checkLimits(lim).find("mission/max_depth_m = 1e+308 is outside (0, 100]"),
            std::string::npos);
}

TEST(Mission, WaypointCheckNamesTheField) {
  const MissionLimits lim;
  EXPECT_EQ(checkWaypoint(10, 20, 5, 0.5, 1, lim), "");
  EXPECT_EQ(checkWaypoint(10, 20, std::nan(""), 0.5, 1, lim), "");  // keep the depth
  EXPECT_EQ(checkWaypoint(1e308, 1e308, 5, 0.5, 1, lim),
            "north = 1e+308 is outside [-5000, 5000] m (operating area)");
  EXPECT_EQ(checkWaypoint(0, 0, 5, 0.5, 1e308, lim), "radius = 1e+308 is outside [0.1, 100] m");
  EXPECT_EQ(checkWaypoint(0, 0, 500, 0.5, 1, lim),
            "depth = 500 is outside [0, 100] m (NaN keeps the depth)");
  EXPECT_EQ(checkWaypoint(0, 0, 5, std::nan(""), 1, lim), "speed = nan is not finite");
  EXPECT_EQ(checkWaypoint(0, 0, 5, 0.0, 1, lim), "speed = 0 is outside (0, 1] m/s");
}

// A huge mission is refused by size, and a file with many errors reports 20 and counts the rest.
TEST(Mission, CapsSizeAndErrorCount) {
  std::string big;
  for (int i = 0; i < 3000; ++i) big += "FLY 1 2\n";
  try {
    parseMission(big);
    FAIL();
  } catch (const MissionError& e) {
    EXPECT_EQ(e.errors.size(), 20u);
    EXPECT_EQ(e.total_errors, 3000u);
    EXPECT_NE(std::string(e.what()).find("... and 2980 more"), std::string::npos);
  }
  const std::string huge(2 * 1024 * 1024, '#');
  try {
    parseMission(huge, "huge");
    FAIL();
  } catch (const MissionError& e) {
    EXPECT_NE(std::string(e.what()).find("'huge' is larger than 1048576 bytes"), std::string::npos)
        << e.what();
  }
  // /dev/zero is refused after reading at most the cap.
  EXPECT_THROW(loadMissionFile("/dev/zero"), MissionError);
}

// Kinematic closed loop (first-order yaw response): the LOS law converges onto a line and
// tracks an arc.
TEST(OuterLoop, PathFollowingConvergesKinematic) {
  Mission m = parseMission("SPEED 0.5\nLINE 0 0 60 0\nARC 60 10 60 20 CW\nLINE 60 20 0 20\n");
  OuterLoop ol;
  ol.start(m, 5.0);
  Kinematics k;
  k.pos = {-5, 8};  // off the path
  k.yaw = 1.0;
  const double dt = 0.05;
  double max_late_cte = 0;
  for (int i = 0; i < 20000 && ol.state() == OuterLoop::State::kRunning; ++i) {
    OuterOutput o = ol.update(k, dt);
    if (!o.valid) continue;
    k.yaw += hrov::clamp(hrov::angleDiff(o.yaw, k.yaw), -0.3 * dt, 0.3 * dt) * 1.0;
    k.u = o.surge;
    k.pos += dt * k.u * Eigen::Vector2d(std::cos(k.yaw), std::sin(k.yaw));
    if (i * dt > 80) max_late_cte = std::max(max_late_cte, std::abs(o.cross_track));
  }
  EXPECT_EQ(ol.state(), OuterLoop::State::kDone);
  EXPECT_LT(max_late_cte, 1.0);
  EXPECT_LT((k.pos - Eigen::Vector2d(0, 20)).norm(), 2.0);
}

TEST(OuterLoop, WaypointArrivesAndPauses) {
  Mission m = parseMission("RADIUS 1\nWAYPOINT 20 10\n");
  OuterLoop ol;
  ol.start(m, 3.0);
  Kinematics k;
  const double dt = 0.05;
  int i = 0;
  for (; i < 10000 && ol.state() != OuterLoop::State::kDone; ++i) {
    if (i == 100) ol.pause();
    if (i == 200) ol.resume();
    OuterOutput o = ol.update(k, dt);
    if (i > 100 && i < 200) {
      EXPECT_FALSE(o.valid);
      continue;
    }
    if (!o.valid) continue;
    EXPECT_NEAR(o.depth, 3.0, 1e-12);
    k.yaw += hrov::clamp(hrov::angleDiff(o.yaw, k.yaw), -0.5 * dt, 0.5 * dt);
    k.pos += dt * o.surge * Eigen::Vector2d(std::cos(k.yaw), std::sin(k.yaw));
  }
  EXPECT_EQ(ol.state(), OuterLoop::State::kDone);
  EXPECT_LT((k.pos - Eigen::Vector2d(20, 10)).norm(), 1.0);
}

#ifdef HROV_CONTROL_MISSIONS_DIR
// Every example mission shipped in missions/ parses and has sections.
TEST(Mission, ShippedExamplesParse) {
  std::vector<std::string> files;
  if (DIR* d = opendir(HROV_CONTROL_MISSIONS_DIR)) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 8 && n.substr(n.size() - 8) == ".mission") files.push_back(n);
    }
    closedir(d);
  }
  ASSERT_FALSE(files.empty()) << "no *.mission in " << HROV_CONTROL_MISSIONS_DIR;
  for (const auto& f : files) {
    const Mission m = loadMissionFile(std::string(HROV_CONTROL_MISSIONS_DIR) + "/" + f);
    EXPECT_FALSE(m.sections.empty()) << f;
  }
}
#endif
