// World format extensions: shipped worlds, new keys refused when malformed, prism / mesh /
// seabed grid geometry, moving obstacles.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "hrov_common/angles.h"
#include "hrov_sim/mesh.h"
#include "hrov_sim/raycast.h"
#include "hrov_sim/world.h"

using namespace hrov_sim;

namespace {
std::string worldPath(const std::string& name) {
  return std::string(HROV_SIM_WORLDS_DIR) + "/" + name + ".yaml";
}
}  // namespace

TEST(ShippedWorlds, EveryWorldLoads) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(HROV_SIM_WORLDS_DIR)) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    World w;
    ASSERT_NO_THROW(w = World::loadFile(e.path().string()));
    EXPECT_EQ(w.name, e.path().stem().string());
    // open_water is the obstacle-free area of the tether scenarios; every other world has
    // something to see.
    if (w.name != "open_water") {
      EXPECT_FALSE(w.obstacles.empty() && w.moving_obstacles.empty());
    }
    ++n;
  }
  EXPECT_EQ(n, 8);
  for (const char* name : {"wreck_site", "ship_field", "lawnmower_ships", "dynamic_ship",
                           "under_ice", "open_water", "ice_wall", "low_wreck"})
    EXPECT_TRUE(std::filesystem::exists(worldPath(name))) << name;
}

TEST(ShippedWorlds, ContentMatchesTheirPurpose) {
  const World wreck = World::loadFile(worldPath("wreck_site"));
  ASSERT_NE(wreck.target("wreck"), nullptr);
  EXPECT_NEAR(wreck.seabed_depth, 30, 1e-9);
  const Eigen::Vector3d tw = wreck.target("wreck")->position_ned;
  std::string closest;
  const double dw = wreck.closestObstacleDistance(tw, &closest);
  EXPECT_GT(dw, 1.0);  // beside the wreck, not inside it
  EXPECT_LT(dw, 6.0);
  EXPECT_EQ(closest.rfind("wreck", 0), 0u) << closest;
  bool mesh = false;
  for (const auto& o : wreck.obstacles) mesh |= o.type == Obstacle::Type::kMesh;
  EXPECT_TRUE(mesh);

  // ship_field: every pair of ship hulls at least 15 m apart, all between start and goal.
  const World sf = World::loadFile(worldPath("ship_field"));
  ASSERT_GE(sf.obstacles.size(), 4u);
  for (size_t i = 0; i < sf.obstacles.size(); ++i)
    for (size_t j = 0; j < sf.obstacles.size(); ++j) {
      if (i == j) continue;
      const Obstacle& a = sf.obstacles[i];
      const Obstacle& b = sf.obstacles[j];
      ASSERT_EQ(a.type, Obstacle::Type::kPrism);
      for (const auto& v : a.polygon_ne)
        EXPECT_GE(b.distance({v.x(), v.y(), 0.5 * (b.top_depth + b.bottom_depth)}), 15.0)
            << a.name << " " << b.name;
    }
  for (const auto& o : sf.obstacles) {
    EXPECT_GT(o.center_ned.x(), 10);
    EXPECT_LT(o.center_ned.x(), 200);
  }

  // dynamic_ship: out of the sonar's reach at the start, stopped across the path at the end.
  const World ds = World::loadFile(worldPath("dynamic_ship"));
  ASSERT_EQ(ds.moving_obstacles.size(), 1u);
  const MovingObstacle& m = ds.moving_obstacles[0];
  EXPECT_GT(m.obstacleAt(0).distance({0, 0, 20}), 60.0 + 5.0);
  const MovingPose end = m.poseAt(1000);
  EXPECT_FALSE(end.moving);
  EXPECT_LT(m.obstacleAt(1000).distance({70, 0, 20}), 0.0);  // blocks the line east = 0

  const World ice = World::loadFile(worldPath("under_ice"));
  const Obstacle* berg = nullptr;
  for (const auto& o : ice.obstacles)
    if (o.name == "iceberg") berg = &o;
  ASSERT_NE(berg, nullptr);
  EXPECT_EQ(berg->type, Obstacle::Type::kPrism);
  EXPECT_NEAR(berg->top_depth, 0, 1e-9);
  EXPECT_NEAR(berg->bottom_depth, 15, 1e-9);
  EXPECT_GE(ice.obstacles.size(), 10u);
}

TEST(WorldFormat, NewKeysRefusedNamingTheKey) {
  struct Case {
    const char* yaml;
    const char* key;
  };
  const Case cases[] = {
      {"name: t\nobstacles: [{name: p, type: prism, points: [[0,0],[1,0]], top_depth: 0, "
       "bottom_depth: 1}]\n",
       "points"},
      {"name: t\nobstacles: [{name: p, type: prism, points: [[0,0],[1,0],[0,1]], top_depth: 3, "
       "bottom_depth: 1}]\n",
       "bottom_depth"},
      {"name: t\nobstacles: [{name: p, type: prism, points: [[0,0],[3,3],[3,0],[0,1]], top_depth: "
       "0, bottom_depth: 1}]\n",
       "intersects itself"},
      {"name: t\nobstacles: [{name: p, type: prism, points: [[0,0],[1,0],[0,1]], bottom_depth: "
       "1}]\n",
       "top_depth"},
      {"name: t\nobstacles: [{name: p, type: prism, points: [[0,0],[1,0],[0,1]], top_depth: 0, "
       "bottom_depth: 1, radius: 2}]\n",
       "radius"},
      {"name: t\nobstacles: [{name: p, type: prism, points: [[0,0],[1,x],[0,1]], top_depth: 0, "
       "bottom_depth: 1}]\n",
       "points[1][1]"},
      {"name: t\nobstacles: [{name: m, type: mesh, position: [0,0,0]}]\n", "file"},
      {"name: t\nobstacles: [{name: m, type: mesh, file: /nonexistent/x.obj, position: [0,0,0]}]\n",
       "file"},
      {"name: t\nobstacles: [{name: m, type: mesh, file: /nonexistent/x.obj, position: [0,0,0], "
       "scale: -1}]\n",
       "scale"},
      {"name: t\nobstacles: [{name: b, type: box, center: [0,0,0], size: [1,1,1], reflectivity: "
       "1.5}]\n",
       "reflectivity"},
      {"name: t\nobstacles: [{name: b, type: box, center: [0,0,0], size: [1,1,1], color: [1, 2, "
       "0]}]\n",
       "color"},
      {"name: t\nmoving_obstacles: [{name: s, shape: {type: sphere, radius: 1}, waypoints: "
       "[[0,0,0]]}]\n",
       "speed_m_s"},
      {"name: t\nmoving_obstacles: [{name: s, shape: {type: sphere, radius: 1}, waypoints: "
       "[[0,0,0]], speed_m_s: -1}]\n",
       "speed_m_s"},
      {"name: t\nmoving_obstacles: [{name: s, shape: {type: sphere, radius: 1}, waypoints: "
       "[[0,0,0], [1,1]], speed_m_s: 1}]\n",
       "waypoints[1]"},
      {"name: t\nmoving_obstacles: [{name: s, shape: {type: sphere, radius: 1}, waypoints: "
       "[[0,0,0]], speed_m_s: 1, at_end: "
       "bounce}]\n",
       "at_end"},
      {"name: t\nmoving_obstacles: [{name: s, shape: {type: sphere, radius: 1}, waypoints: "
       "[[0,0,0]], speed_m_s: 1, "
       "start_time_s: -2}]\n",
       "start_time_s"},
      {"name: t\nmoving_obstacles: [{name: s, shape: {type: cone}, waypoints: [[0,0,0]], "
       "speed_m_s: 1}]\n",
       "shape.type"},
      {"name: t\nmoving_obstacles: [{name: s, waypoints: [[0,0,0]], speed_m_s: 1}]\n", "shape"},
      {"name: t\nmoving_obstacles: [{name: s, shape: {type: sphere, radius: 1}, waypoints: "
       "[[0,0,0]], speed_m_s: 1, "
       "yaw_mode: spin}]\n",
       "yaw_mode"},
      {"name: t\nseabed: {grid: {origin: [0, 0], cell_m: 1, depths: [[10, 10], [10]]}}\n",
       "depths[1]"},
      {"name: t\nseabed: {grid: {origin: [0, 0], cell_m: 1, depths: [[10, 10], [10, -1]]}}\n",
       "depths[1][1]"},
      {"name: t\nseabed: {grid: {origin: [0, 0], cell_m: 0, depths: [[10, 10], [10, 10]]}}\n",
       "cell_m"},
      {"name: t\nseabed: {grid: {cell_m: 1, depths: [[10, 10], [10, 10]]}}\n", "origin"},
      {"name: t\nseabed: {depth_m: 30, scatterer_density: 2}\n", "scatterer_density"},
      {"name: t\nseabed: {depth_m: 30, reflectivity: -0.1}\n", "reflectivity"},
      {"name: t\nobstacles: [{name: a, type: sphere, center: [0,0,0], radius: "
       "1}]\nmoving_obstacles: [{name: a, shape: "
       "{type: sphere, radius: 1}, waypoints: [[0,0,0]], speed_m_s: 1}]\n",
       "duplicate"},
      {"[1, 2, 3]\n", "mapping"},
  };
  for (const Case& c : cases) {
    try {
      World::loadString(c.yaml);
      ADD_FAILURE() << "accepted: " << c.yaml;
    } catch (const WorldError& e) {
      EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos)
          << e.what() << " -- expected '" << c.key << "'";
    }
  }
  try {
    World::loadString(
        "name: t\nmoving_obstacles:\n  - name: s\n    shape: {type: sphere, radius: 1}\n"
        "    waypoints: [[0, 0, 0]]\n    speed_m_s: fast\n");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("line 6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("speed_m_s"), std::string::npos) << e.what();
  }
}

TEST(WorldFormat, SeabedGridPrismAndMeshGeometry) {
  const std::string dir = std::filesystem::temp_directory_path() / "hrov_sim_world_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream o(dir + "/cube.obj");
    o << "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
         "f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n";
  }
  {
    std::ofstream o(dir + "/tri.stl");
    o << "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex "
         "0 1 0\n"
         "  endloop\n endfacet\nendsolid t\n";
  }
  {
    std::ofstream o(dir + "/w.yaml");
    o << "name: geo\n"
         "seabed: {grid: {origin: [0, 0], cell_m: 10, depths: [[20, 30], [40, 50]]}}\n"
         "obstacles:\n"
         "  - {name: l, type: prism, points: [[0,0],[10,0],[10,2],[2,2],[2,10],[0,10]], top_depth: "
         "5, bottom_depth: 9}\n"
         "  - {name: cube, type: mesh, file: cube.obj, position: [50, 0, 10], yaw_deg: 45, scale: "
         "2}\n"
         "  - {name: tri, type: mesh, file: tri.stl, position: [0, 50, 10]}\n";
  }
  const World w = World::loadFile(dir + "/w.yaml");
  EXPECT_NEAR(w.seabed_depth, 50, 1e-9);  // default: deepest grid value
  EXPECT_NEAR(w.seabedDepthAt(0, 0), 20, 1e-9);
  EXPECT_NEAR(w.seabedDepthAt(5, 5), 35, 1e-9);
  EXPECT_NEAR(w.seabedDepthAt(10, 0), 40, 1e-9);
  EXPECT_NEAR(w.seabedDepthAt(100, 100), 50, 1e-9);  // clamped outside
  const Obstacle& l = w.obstacles[0];
  EXPECT_NEAR(l.distance({5, 5, 7}), 3.0, 1e-9);   // in the notch of the L, 3 m from both arms
  EXPECT_NEAR(l.distance({1, 1, 7}), -1.0, 1e-9);  // inside
  EXPECT_NEAR(l.distance({1, 5, 3}), 2.0, 1e-9);   // above the top
  const Obstacle& cube = w.obstacles[1];
  ASSERT_TRUE(cube.mesh);
  EXPECT_EQ(cube.mesh->triangles().size(), 12u);
  EXPECT_NEAR(cube.distance({50, 0, 15}), 3.0, 1e-9);  // 2 m half size, 5 m below centre
  EXPECT_NEAR(cube.distance({50 + 5, 0, 10}), 5 - 2 * std::sqrt(2.0),
              1e-9);  // corner towards north at 45 deg
  ASSERT_TRUE(w.obstacles[2].mesh);
  EXPECT_EQ(w.obstacles[2].mesh->triangles().size(), 1u);

  // Ray casting: prism wall, mesh, grid seabed.
  const Scene s(w, 0.0);
  RayHit h;
  ASSERT_TRUE(s.intersect({5, 5, 7}, {-1, 0, 0}, 100, &h));
  EXPECT_EQ(h.object, 0);
  EXPECT_NEAR(h.t, 3.0, 1e-9);
  EXPECT_NEAR(h.normal.x(), 1.0, 1e-9);
  ASSERT_TRUE(
      s.intersect({40, 0.1, 10}, {1, 0, 0}, 100, &h));  // near the vertical edge facing south
  EXPECT_EQ(h.object, 1);
  EXPECT_NEAR(h.t, 10 - 2 * std::sqrt(2.0) + 0.1, 1e-9);
  ASSERT_TRUE(s.intersect({5, 5, 10}, {0, 0, 1}, 100, &h));
  EXPECT_EQ(h.object, RayHit::kSeabed);
  EXPECT_NEAR(h.t, 25.0, 1e-3);
}

TEST(MovingObstacles, PoseAtTime) {
  const World w = World::loadString(
      "name: m\n"
      "moving_obstacles:\n"
      "  - {name: a, shape: {type: box, size: [4, 2, 2]}, waypoints: [[0, 0, 5], [10, 0, 5], [10, "
      "10, 5]],"
      " speed_m_s: 2, start_time_s: 1}\n"
      "  - {name: b, shape: {type: sphere, radius: 1}, waypoints: [[0, 0, 5], [10, 0, 5]], "
      "speed_m_s: 1, at_end: loop}\n"
      "  - {name: c, shape: {type: sphere, radius: 1}, waypoints: [[0, 0, 5], [10, 0, 5]], "
      "speed_m_s: 1, at_end: reverse}\n"
      "  - {name: d, shape: {type: prism, points: [[-1,-1],[1,-1],[1,1],[-1,1]], top_depth: -1, "
      "bottom_depth: 1},"
      " waypoints: [[0, 0, 5], [0, 10, 5]], speed_m_s: 1, yaw_mode: fixed, yaw_deg: 45}\n");
  const MovingObstacle& a = w.moving_obstacles[0];
  MovingPose p = a.poseAt(0.0);
  EXPECT_TRUE(p.position_ned.isApprox(Eigen::Vector3d(0, 0, 5)));
  EXPECT_FALSE(p.moving);
  p = a.poseAt(3.0);
  EXPECT_TRUE(p.position_ned.isApprox(Eigen::Vector3d(4, 0, 5))) << p.position_ned.transpose();
  EXPECT_TRUE(p.moving);
  EXPECT_NEAR(p.yaw, 0, 1e-12);
  EXPECT_TRUE(p.velocity_ned.isApprox(Eigen::Vector3d(2, 0, 0)));
  p = a.poseAt(8.5);  // 15 m along: 5 m up the second leg, heading east
  EXPECT_TRUE(p.position_ned.isApprox(Eigen::Vector3d(10, 5, 5))) << p.position_ned.transpose();
  EXPECT_NEAR(p.yaw, hrov::kPi / 2, 1e-12);
  p = a.poseAt(100);
  EXPECT_TRUE(p.position_ned.isApprox(Eigen::Vector3d(10, 10, 5)));
  EXPECT_FALSE(p.moving);
  EXPECT_NEAR(p.velocity_ned.norm(), 0, 1e-12);
  // The box follows its heading: at t = 8.5 its 4 m length lies along east.
  const Obstacle oa = a.obstacleAt(8.5);
  EXPECT_NEAR(oa.distance({10, 5 + 3, 5}), 1.0, 1e-9);
  EXPECT_NEAR(oa.distance({10 + 2, 5, 5}), 1.0, 1e-9);
  // Loop closes back to the start: path 20 m; t = 25 -> 5 m along the first leg again.
  EXPECT_NEAR(w.moving_obstacles[1].pathLength(), 20, 1e-12);
  EXPECT_TRUE(w.moving_obstacles[1].poseAt(25).position_ned.isApprox(Eigen::Vector3d(5, 0, 5)));
  EXPECT_TRUE(w.moving_obstacles[1].poseAt(15).position_ned.isApprox(
      Eigen::Vector3d(5, 0, 5)));  // closing leg
  // Reverse: t = 13 -> 7 m on the way back, heading south.
  p = w.moving_obstacles[2].poseAt(13);
  EXPECT_TRUE(p.position_ned.isApprox(Eigen::Vector3d(7, 0, 5))) << p.position_ned.transpose();
  EXPECT_NEAR(std::abs(p.yaw), hrov::kPi, 1e-12);
  // Fixed yaw prism, translated along east.
  const Obstacle od = w.moving_obstacles[3].obstacleAt(4);
  EXPECT_NEAR(od.distance({0, 4, 5}), -1.0, 1e-9);
  EXPECT_NEAR(od.distance({std::sqrt(2.0) + 1, 4, 5}), 1.0,
              1e-9);  // the square rotated 45 deg: corner north
  EXPECT_NEAR(od.distance({0, 4, 7}), 1.0, 1e-9);
  // World queries at a time.
  std::string name;
  EXPECT_NEAR(w.closestObstacleDistanceAt({10, 10, 8}, 100, &name), 2.0, 1e-9);
  EXPECT_EQ(name, "a");
  EXPECT_EQ(w.obstaclesAt(0).size(), 4u);
  EXPECT_TRUE(std::isinf(w.closestObstacleDistance({0, 0, 0})));  // static only: none
}

TEST(Mesh, ParsersRefuseBadInput) {
  EXPECT_THROW(TriangleMesh::parseObj("v 0 0 0\nv 1 0 0\nf 1 2 3\n", Eigen::Vector3d::Ones(), "x"),
               MeshError);
  EXPECT_THROW(TriangleMesh::parseObj("v 0 0\n", Eigen::Vector3d::Ones(), "x"), MeshError);
  EXPECT_THROW(TriangleMesh::parseObj("# nothing\n", Eigen::Vector3d::Ones(), "x"), MeshError);
  EXPECT_THROW(TriangleMesh::parseStl("garbage", Eigen::Vector3d::Ones(), "x"), MeshError);
  const TriangleMesh q = TriangleMesh::parseObj(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1/1 2/2/2 3/3/3 -1\n", Eigen::Vector3d::Ones(), "x");
  EXPECT_EQ(q.triangles().size(), 2u);
  double t;
  Eigen::Vector3d n;
  ASSERT_TRUE(q.intersect({0.5, 0.5, -3}, {0, 0, 1}, 0, 10, &t, &n));
  EXPECT_NEAR(t, 3, 1e-12);
  EXPECT_NEAR(n.z(), -1, 1e-12);
  EXPECT_FALSE(q.intersect({1.5, 0.5, -3}, {0, 0, 1}, 0, 10, &t, &n));
}
