// Static scene geometry in tiles of bounded size, so that culling can skip whole tiles.
//
// Meshes are built in double precision in the engine frame (+y up, network.hpp `to_engine`) as a
// WorldMesh, then cut into square tiles in the x–z plane by triangle centroid. Each tile's vertices are
// relative to its `origin` (float precision stays sub-millimetre however far the tile is from the world
// origin; the entity's Transform.position is the origin), and `bounds` is the tile's box in world
// coordinates (engine frame). Triangles keep their counter-clockwise winding seen from outside.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "clearway/assets/mesh_data.hpp"
#include "clearway/math/aabb.hpp"

namespace cw::road {

enum class TileKind : std::uint8_t {
  road,       // driving lanes (and other lanes traffic uses): the lane-marking texture applies
  shoulder,   // shoulders, borders, parking, medians, sidewalks and the like: plain paving
  junction,   // the floor of a junction: plain paving under all its connecting roads
  guardrail,  // beams along the outer road edges
  terrain,    // the heightfield
};
const char* to_string(TileKind kind);

// A mesh in world coordinates (engine frame, m) before tiling; `vertices[i].position` is ignored.
struct WorldMesh {
  std::vector<glm::dvec3> positions;
  std::vector<gfx::Vertex> vertices;  // normal and uv
  std::vector<std::uint32_t> indices;
  void add_vertex(const glm::dvec3& p, const glm::vec3& n, float u, float v) {
    positions.push_back(p);
    vertices.push_back(gfx::Vertex{{0, 0, 0}, {n.x, n.y, n.z}, {u, v}});
  }
  std::size_t triangles() const { return indices.size() / 3; }
};

struct Tile {
  assets::MeshData mesh;  // positions relative to `origin`
  math::Aabb bounds;      // world (engine frame)
  TileKind kind = TileKind::road;
  glm::dvec3 origin{0.0};  // world (engine frame): the tile's centre on the x–z grid, y = 0
  int ix = 0, iz = 0;  // the tile's cell: x ∈ [ix·size, (ix+1)·size), likewise z (terrain: its centre's)
  // Coarser levels of detail, terrain only (terrain.hpp, terrain_tiles): coarser[l − 1] samples the
  // heightfield at every 2^l-th grid point, and coarser_error_m[l − 1] is its largest vertical deviation
  // from `mesh`, in m, non-decreasing. Empty for the other kinds.
  std::vector<assets::MeshData> coarser;
  std::vector<float> coarser_error_m;
};

// Cuts `mesh` into tiles of `tile_size` m (triangles go to the tile holding their centroid, so a tile's
// bounds exceed its cell by at most one triangle) and appends them to `out`, ordered by cell.
void split_into_tiles(const WorldMesh& mesh, TileKind kind, double tile_size, std::vector<Tile>& out);

}  // namespace cw::road
