#include <gtest/gtest.h>

#include <cmath>
#include <dirent.h>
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
  struct Case { const char* text; const char* expect; };
  const Case cases[] = {
      {"LINE 0 0 10\n", "line 1: LINE takes 4 arguments"},
      {"SPEED 0.3\nLINE 0 0 x 1\n", "line 2: LINE argument 3 'x' is not a number"},
      {"LINE 0 0 10 0\nLINE 12 0 20 0\n", "line 2: LINE starts at (12, 0)"},
      {"FLY 1 2\n", "line 1: unknown command 'FLY'"},
      {"SPEED -1\nWAYPOINT 1 1\n", "line 1: SPEED must be in"},
      {"DEPTH nan\nWAYPOINT 1 1\n", "line 1: DEPTH argument 1 is not finite"},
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
