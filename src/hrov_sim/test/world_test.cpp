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
      "name: t\ntargets: [{name: a, north: 1, east: 2, depth: 3}, {name: a, north: 1, east: 2, depth: 3}]\n",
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
