#include "hrov_sonar/map_tiles.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hrov_sonar {

MapTiles::MapTiles(double tile_m) : tile_m_(tile_m) {
  if (!(std::isfinite(tile_m) && tile_m > 0.0))
    throw std::invalid_argument("MapTiles: tile side " + std::to_string(tile_m) +
                                " m must be finite and > 0");
}

std::vector<MapTiles::Tile> MapTiles::update(const std::vector<Eigen::Vector3d>& points) {
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<Eigen::Vector3d>> now;
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("MapTiles::update: a point is not finite");
    now[{static_cast<std::int64_t>(std::floor(p.x() / tile_m_)),
         static_cast<std::int64_t>(std::floor(p.y() / tile_m_))}]
        .push_back(p);
  }
  for (const auto& kv : tiles_)
    if (!kv.second.points.empty()) now[kv.first];  // present before, absent now: emptied
  std::vector<Tile> changed;
  for (auto& kv : now) {
    auto it = tiles_.find(kv.first);
    if (it == tiles_.end()) {
      it = tiles_.emplace(kv.first, Tile()).first;
      it->second.id = next_id_++;
    } else if (it->second.points == kv.second) {
      continue;
    }
    it->second.points = std::move(kv.second);
    changed.push_back(it->second);
  }
  return changed;
}

std::vector<MapTiles::Tile> MapTiles::all() const {
  std::vector<Tile> out;
  for (const auto& kv : tiles_)
    if (!kv.second.points.empty()) out.push_back(kv.second);
  return out;
}

}  // namespace hrov_sonar
