#include <gtest/gtest.h>

#include "hrov_sim/world.h"

using namespace hrov_sim;

TEST(World, ParsesGoodFile) {
  World w = World::loadString(R"(
name: t
seabed: {depth_m: 30}
support_ship: {north: 1, east: 2}
targets: [{name: wreck, north: 60, east: 40, depth: 27}]
obstacles:
  - {name: hull, type: box, center: [60, 40, 27], size: [20, 6, 5], yaw_deg: 90}
  - {name: rock, type: sphere, center: [0, 0, 10], radius: 2}
  - {name: pile, type: cylinder, center: [10, 0, 20], radius: 1, height: 10}
)");
  EXPECT_EQ(w.name, "t");
  EXPECT_DOUBLE_EQ(w.seabed_depth, 30);
  ASSERT_NE(w.target("wreck"), nullptr);
  EXPECT_DOUBLE_EQ(w.target("wreck")->position_ned.x(), 60);
  ASSERT_EQ(w.obstacles.size(), 3u);
  // Box of length 20 along yaw 90 deg (east): 10 m east of the centre is its end face.
  EXPECT_NEAR(w.obstacles[0].distance({60, 55, 27}), 5.0, 1e-9);
  EXPECT_NEAR(w.obstacles[0].distance({65, 40, 27}), 2.0, 1e-9);
  EXPECT_NEAR(w.obstacles[1].distance({0, 5, 10}), 3.0, 1e-9);
  EXPECT_NEAR(w.obstacles[2].distance({10, 3, 20}), 2.0, 1e-9);
  std::string name;
  EXPECT_NEAR(w.closestObstacleDistance({0, 5, 10}, &name), 3.0, 1e-9);
  EXPECT_EQ(name, "rock");
}

TEST(World, RefusesMalformedFiles) {
  const char* bad[] = {
      "name: t\nseabed: {depth_m: -3}\n",
      "name: t\nseabed: {depht_m: 3}\n",
      "name: t\nbogus: 1\n",
      "seabed: {depth_m: 3}\n",
      "name: t\nobstacles: [{name: a, type: cone, center: [0,0,0]}]\n",
      "name: t\nobstacles: [{name: a, type: box, center: [0,0], size: [1,1,1]}]\n",
      "name: t\nobstacles: [{name: a, type: sphere, center: [0,0,0], radius: .nan}]\n",
      "name: t\ntargets: [{name: a, north: 1, east: 2, depth: 3}, {name: a, north: 1, east: 2, "
      "depth: 3}]\n",
      "name: [unclosed\n",
  };
  for (const char* y : bad) EXPECT_THROW(World::loadString(y), WorldError) << y;
  try {
    World::loadString("name: t\nobstacles:\n  - {name: a, type: cone, center: [0,0,0]}\n");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cone"), std::string::npos) << e.what();
  }
  EXPECT_THROW(World::loadFile("/nonexistent/world.yaml"), WorldError);
}

// Finite but absurd numbers (issue 14): each names the key, its value, the bound and the line.
TEST(World, RefusesAbsurdNumbersNamingTheKey) {
  struct Case {
    const char* yaml;
    const char* expect;
  };
  const Case cases[] = {
      {"name: t\nobstacles: [{name: a, type: sphere, center: [0, 0, 10], radius: 1.0e+308}]\n",
       "obstacles[0].radius = 1e+308 is outside (0, 1000] m (line 2)"},
      {"name: t\nobstacles: [{name: a, type: box, center: [0, 0, 10], size: [1, 1.0e+308, 1]}]\n",
       "obstacles[0].size[1] = 1e+308 is outside (0, 1000] m"},
      {"name: t\nobstacles: [{name: a, type: box, center: [1.0e+308, 0, 10], size: [1, 1, 1]}]\n",
       "obstacles[0].center[0] (north) = 1e+308 is outside [-5000, 5000] m (operating area)"},
      {"name: t\nobstacles: [{name: a, type: cylinder, center: [0, 0, 1.0e+9], radius: 1, height: "
       "1}]\n",
       "obstacles[0].center[2] (depth) = 1e+09 is outside [-100, 1000] m (world depths)"},
      {"name: t\nseabed: {depth_m: 1.0e+308}\n",
       "seabed.depth_m = 1e+308 is outside (0, 1000] m (world depths)"},
      {"name: t\nseabed: {grid: {origin: [0, 0], cell_m: 1.0e+300, depths: [[1, 2], [3, 4]]}}\n",
       "seabed.grid.cell_m = 1e+300 is outside (0, 1000] m"},
      {"name: t\nseabed: {grid: {origin: [0, 0], cell_m: 900, depths: [[1, 2, 3, 4, 5, 6, 7], [3, "
       "4, 5, 6, 7, 8, 9]]}}\n",
       "seabed.grid east end (origin + columns x cell_m) = 5400 is outside [-5000, 5000]"},
      {"name: t\nseabed: {grid: {origin: [0, 0], cell_m: 1, depths: [[1, 2], [3, 1.0e+308]]}}\n",
       "seabed.grid.depths[1][1] = 1e+308 is outside (0, 1000] m"},
      {"name: t\nsupport_ship: {north: 1.0e+308, east: 0}\n",
       "support_ship.north = 1e+308 is outside [-5000, 5000]"},
      {"name: t\ntargets: [{name: a, north: 0, east: 0, depth: -1.0e+308}]\n",
       "targets[0].depth = -1e+308 is outside [-100, 1000]"},
      {"name: t\nobstacles: [{name: a, type: prism, points: [[0, 0], [1.0e+308, 0], [0, 1]], "
       "top_depth: 0, "
       "bottom_depth: 1}]\n",
       "obstacles[0].points[1][0] (north) = 1e+308 is outside"},
      {"name: t\nobstacles: [{name: a, type: box, center: [0, 0, 1], size: [1, 1, 1], yaw_deg: "
       "1.0e+300}]\n",
       "obstacles[0].yaw_deg = 1e+300 is outside [-360, 360] deg"},
      {"name: t\nmoving_obstacles: [{name: s, shape: {type: sphere, radius: 1}, waypoints: [[0, 0, "
       "0]], "
       "speed_m_s: 1.0e+308}]\n",
       "moving_obstacles[0].speed_m_s = 1e+308 is outside (0, 20] m/s"},
      {"name: t\nmoving_obstacles: [{name: s, shape: {type: sphere, radius: 1}, waypoints: [[0, 0, "
       "0]], "
       "speed_m_s: 1, start_time_s: 1.0e+308}]\n",
       "moving_obstacles[0].start_time_s = 1e+308 is outside [0, 86400] s"},
      // Duplicate keys: yaml-cpp would keep the first silently.
      {"name: t\nseabed: {depth_m: 30}\nseabed: {depth_m: 40}\n",
       "world: duplicate key 'seabed' (line 3), first at line 2"},
      {"name: t\nobstacles:\n  - {name: a, type: sphere, center: [0, 0, 1], radius: 1, radius: "
       "2}\n",
       "obstacles[0]: duplicate key 'radius' (line 3)"},
  };
  for (const Case& c : cases) {
    try {
      World::loadString(c.yaml);
      ADD_FAILURE() << "accepted: " << c.yaml;
    } catch (const WorldError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
  // A device or a huge file is refused by size without reading it all.
  try {
    World::loadFile("/dev/zero");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("is larger than 1048576 bytes"), std::string::npos)
        << e.what();
  }
}
