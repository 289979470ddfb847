// Everything static that a road network puts into a scene, as tiles with bounds: road and shoulder
// surfaces, guardrails and terrain (surface.hpp, terrain.hpp, tiles.hpp). The caller turns each tile into
// a static entity: Transform.position = tile.origin, the mesh uploaded as is, and tile.bounds for culling.
#pragma once

#include <vector>

#include "clearway/road/surface.hpp"
#include "clearway/road/terrain.hpp"
#include "clearway/road/tiles.hpp"

namespace cw::road {

struct SceneOptions {
  SurfaceOptions surface;
  TerrainOptions terrain;
  bool terrain_enabled = true;
  double tile_size = 128.0;  // m
  // Coarser levels per terrain tile (terrain_tiles): 3 gives steps of 2, 4 and 8 grid spacings, 8–32 m at
  // the default 4 m, which a far tile's screen-space error allows and a near one's does not.
  int terrain_levels = 3;
};

std::vector<Tile> build_scene_tiles(const RoadNetwork& net, const SceneOptions& options = {});

}  // namespace cw::road
