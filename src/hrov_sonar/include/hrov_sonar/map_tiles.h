// The OctoMap's occupied voxels split into square tiles of the horizontal plane, with the
// tiles that changed since the previous update: what the ROS layer publishes as one marker
// per tile on /hrov/sonar/octomap_markers, so that only the changes are sent (a survey
// changes the tiles under the sonar fan, not the whole map; issue 14: the whole map every
// 2 s was 81 % of the demo's bag). Plain C++ (no ROS), tested in test/map_tiles_test.cpp.
#ifndef HROV_SONAR_MAP_TILES_H
#define HROV_SONAR_MAP_TILES_H

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace hrov_sonar {

class MapTiles {
 public:
  /// tile_m: side of a tile [m], finite and > 0 (std::invalid_argument otherwise).
  explicit MapTiles(double tile_m);

  struct Tile {
    int id = 0;                           ///< stable per tile, 0, 1, 2, ... in order of appearance
    std::vector<Eigen::Vector3d> points;  ///< the tile's voxel centres; empty: the tile emptied
  };

  /// The tiles whose points differ from the previous update (an emptied tile with no points),
  /// in tile order. `points` are grouped by tile x = floor(p.x / tile_m), y = floor(p.y / tile_m),
  /// keeping their order within a tile; non-finite points throw std::invalid_argument and
  /// leave the state unchanged.
  std::vector<Tile> update(const std::vector<Eigen::Vector3d>& points);
  /// Every non-empty tile as of the last update (for a subscriber that connects late).
  std::vector<Tile> all() const;

 private:
  double tile_m_;
  int next_id_ = 0;
  std::map<std::pair<std::int64_t, std::int64_t>, Tile> tiles_;
};

}  // namespace hrov_sonar

#endif  // HROV_SONAR_MAP_TILES_H
