// MapTiles: folding the changes of every update (by tile id, an empty tile deleting) gives
// back exactly the points of that update, as RViz and the headless snapshots rebuild the map
// from /hrov/sonar/octomap_markers; an unchanged map sends nothing, a change in one tile
// sends that tile only.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <stdexcept>
#include <vector>

#include "hrov_sonar/map_tiles.h"

using hrov_sonar::MapTiles;

namespace {

std::vector<Eigen::Vector3d> sorted(std::vector<Eigen::Vector3d> v) {
  std::sort(v.begin(), v.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  return v;
}

void fold(std::map<int, std::vector<Eigen::Vector3d>>& view,
          const std::vector<MapTiles::Tile>& changes) {
  for (const auto& t : changes) {
    if (t.points.empty())
      view.erase(t.id);
    else
      view[t.id] = t.points;
  }
}

std::vector<Eigen::Vector3d> flatten(const std::map<int, std::vector<Eigen::Vector3d>>& view) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& kv : view) out.insert(out.end(), kv.second.begin(), kv.second.end());
  return out;
}

}  // namespace

TEST(MapTiles, FoldedChangesAreTheMapAtEveryUpdate) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-60.0, 60.0), z(-30.0, 0.0);
  std::vector<Eigen::Vector3d> map;
  MapTiles tiles(10.0);
  std::map<int, std::vector<Eigen::Vector3d>> view;
  std::size_t sent = 0, total = 0;
  for (int step = 0; step < 200; ++step) {
    // a survey: voxels appear near a moving point, a few disappear anywhere
    const double cx = -50.0 + step * 0.5, cy = 10.0 * std::sin(step * 0.05);
    for (int k = 0; k < 20; ++k) map.emplace_back(cx + xy(rng) / 10.0, cy + xy(rng) / 10.0, z(rng));
    if (step % 7 == 0 && !map.empty())
      map.erase(map.begin() + static_cast<long>(rng() % map.size()));
    if (step == 150)
      map.erase(std::remove_if(map.begin(), map.end(),
                               [](const Eigen::Vector3d& p) { return p.x() < -20; }),
                map.end());  // whole tiles emptied
    const auto changes = tiles.update(map);
    fold(view, changes);
    ASSERT_EQ(sorted(flatten(view)), sorted(map)) << "step " << step;
    std::map<int, std::vector<Eigen::Vector3d>> late;
    fold(late, tiles.all());
    ASSERT_EQ(sorted(flatten(late)), sorted(map)) << "late subscriber, step " << step;
    for (const auto& c : changes) sent += c.points.size();
    total += map.size();
  }
  // only the changes travel: far less than the whole map every time
  EXPECT_LT(sent, total / 4) << sent << " points sent for " << total << " in full maps";
}

TEST(MapTiles, UnchangedSendsNothingAndOneTileOnlyItself) {
  MapTiles tiles(10.0);
  const std::vector<Eigen::Vector3d> a{{1, 1, -5}, {15, 1, -5}, {-3, -25, -7}};
  auto first = tiles.update(a);
  ASSERT_EQ(first.size(), 3u);
  EXPECT_EQ(first[0].id + first[1].id + first[2].id, 0 + 1 + 2);
  EXPECT_TRUE(tiles.update(a).empty());
  std::vector<Eigen::Vector3d> b = a;
  b.emplace_back(16, 2, -5);
  const auto one = tiles.update(b);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].points.size(), 2u);
  b.erase(b.begin());  // the tile of (1, 1) empties
  const auto del = tiles.update(b);
  ASSERT_EQ(del.size(), 1u);
  EXPECT_TRUE(del[0].points.empty());
  EXPECT_EQ(tiles.all().size(), 2u);
}

TEST(MapTiles, RejectsBadInput) {
  EXPECT_THROW(MapTiles(0.0), std::invalid_argument);
  EXPECT_THROW(MapTiles(-1.0), std::invalid_argument);
  EXPECT_THROW(MapTiles(std::nan("")), std::invalid_argument);
  MapTiles tiles(5.0);
  tiles.update({{1, 1, 1}});
  EXPECT_THROW(tiles.update({{std::nan(""), 0, 0}}), std::invalid_argument);
  EXPECT_EQ(tiles.all().size(), 1u);  // state unchanged
  EXPECT_TRUE(tiles.update({{1, 1, 1}}).empty());
}
