#include "clearway/road/scene_tiles.hpp"

namespace cw::road {

std::vector<Tile> build_scene_tiles(const RoadNetwork& net, const SceneOptions& o) {
  std::vector<Tile> tiles;
  const RoadSurface surface = build_road_surface(net, o.surface);
  split_into_tiles(surface.road, TileKind::road, o.tile_size, tiles);
  split_into_tiles(surface.shoulder, TileKind::shoulder, o.tile_size, tiles);
  split_into_tiles(surface.junction, TileKind::junction, o.tile_size, tiles);
  split_into_tiles(surface.guardrail, TileKind::guardrail, o.tile_size, tiles);
  if (o.terrain_enabled) {
    const Heightfield field = build_heightfield(net, o.terrain);
    terrain_tiles(field, o.terrain, o.tile_size, o.terrain_levels, tiles);
  }
  return tiles;
}

}  // namespace cw::road
