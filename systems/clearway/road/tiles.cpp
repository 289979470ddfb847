#include "clearway/road/tiles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cw::road {

const char* to_string(TileKind kind) {
  switch (kind) {
    case TileKind::road:
      return "road";
    case TileKind::shoulder:
      return "shoulder";
    case TileKind::junction:
      return "junction";
    case TileKind::guardrail:
      return "guardrail";
    case TileKind::terrain:
      return "terrain";
  }
  return "?";
}

void split_into_tiles(const WorldMesh& mesh, TileKind kind, double tile_size, std::vector<Tile>& out) {
  const std::size_t tris = mesh.triangles();
  if (tris == 0 || !(tile_size > 0)) return;
  struct Entry {
    std::int64_t ix, iz;
    std::uint32_t tri;
  };
  std::vector<Entry> order(tris);
  for (std::size_t t = 0; t < tris; ++t) {
    const glm::dvec3 c = (mesh.positions[mesh.indices[3 * t]] + mesh.positions[mesh.indices[3 * t + 1]] +
                          mesh.positions[mesh.indices[3 * t + 2]]) /
                         3.0;
    order[t] = {static_cast<std::int64_t>(std::floor(c.x / tile_size)),
                static_cast<std::int64_t>(std::floor(c.z / tile_size)), static_cast<std::uint32_t>(t)};
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const Entry& a, const Entry& b) { return a.iz != b.iz ? a.iz < b.iz : a.ix < b.ix; });
  // remap[v] is v's index in the current tile, valid when stamp[v] is the current tile number.
  std::vector<std::uint32_t> remap(mesh.positions.size(), 0), stamp(mesh.positions.size(), 0);
  std::uint32_t tile_no = 0;
  for (std::size_t b = 0; b < order.size();) {
    std::size_t e = b;
    while (e < order.size() && order[e].ix == order[b].ix && order[e].iz == order[b].iz) ++e;
    ++tile_no;
    Tile tile;
    tile.kind = kind;
    tile.ix = static_cast<int>(order[b].ix);
    tile.iz = static_cast<int>(order[b].iz);
    tile.origin = {(static_cast<double>(order[b].ix) + 0.5) * tile_size, 0.0,
                   (static_cast<double>(order[b].iz) + 0.5) * tile_size};
    for (std::size_t k = b; k < e; ++k) {
      for (int c = 0; c < 3; ++c) {
        const std::uint32_t v = mesh.indices[3 * order[k].tri + static_cast<std::uint32_t>(c)];
        if (stamp[v] != tile_no) {
          stamp[v] = tile_no;
          remap[v] = static_cast<std::uint32_t>(tile.mesh.vertices.size());
          gfx::Vertex vx = mesh.vertices[v];
          const glm::dvec3 local = mesh.positions[v] - tile.origin;
          vx.position[0] = static_cast<float>(local.x);
          vx.position[1] = static_cast<float>(local.y);
          vx.position[2] = static_cast<float>(local.z);
          tile.mesh.vertices.push_back(vx);
          tile.bounds.grow(glm::vec3(mesh.positions[v]));
        }
        tile.mesh.indices.push_back(remap[v]);
      }
    }
    out.push_back(std::move(tile));
    b = e;
  }
}

}  // namespace cw::road
