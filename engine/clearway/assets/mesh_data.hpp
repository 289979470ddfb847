// CPU-side triangle meshes, the form every asset path (glTF, generators, LOD) produces and the Device
// uploads.
#pragma once

#include <cstdint>
#include <vector>

#include "clearway/gfx/vertex.hpp"
#include "clearway/math/aabb.hpp"

namespace cw::assets {

struct MeshData {
  std::vector<gfx::Vertex> vertices;
  std::vector<std::uint32_t> indices;  // three per triangle, counter-clockwise seen from outside

  std::uint32_t triangles() const { return static_cast<std::uint32_t>(indices.size() / 3); }
  math::Aabb bounds() const;
  // Appends `other` (vertices and re-based indices).
  void append(const MeshData& other);
};

// Procedural primitives, in metres, centred on the origin.
MeshData make_box(const glm::vec3& half_extent);
// A w × d rectangle in the xz plane facing +y, with UVs spanning [0, uv_repeat].
MeshData make_ground_quad(float width, float depth, float uv_repeat = 1.0f);
// A w × h rectangle in the xy plane facing +z.
MeshData make_wall_quad(float width, float height);
// A UV sphere: `segments` around y, `rings` from pole to pole; 2·segments·(rings − 1) triangles.
MeshData make_uv_sphere(float radius, std::uint32_t segments, std::uint32_t rings);

}  // namespace cw::assets
