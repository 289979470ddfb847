// glTF 2.0 models (.gltf with .bin and images, or .glb) through tinygltf, checked before use.
//
// Loaded: indexed triangle meshes (positions, normals, UVs; normals generated where missing), triangle
// strips and fans converted to lists, base-colour factor and texture, and the node hierarchy with its
// transforms (names kept, so a vehicle definition can name its wheel nodes). glTF is +y up in metres;
// `scale` and `up` adapt other sources, applied above the root nodes.
//
// Every accessor is bounds-checked against its buffer view and buffer, indices against the vertex count,
// and positions for NaN and infinity. Anything wrong ends the load with an error that names the file and
// the element ("ToyCar.gltf: mesh 'Body' primitive 0: accessor 3 reads past the end of buffer 0"), never
// a crash or a partial model.
#pragma once

#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "clearway/assets/mesh_data.hpp"
#include "clearway/math/aabb.hpp"
#include "clearway/platform/status.hpp"

namespace cw::assets {

enum class UpAxis : std::uint8_t { y, z };

struct GltfOptions {
  float scale = 1.0f;       // multiplies every position (a file in centimetres wants 0.01)
  UpAxis up = UpAxis::y;    // z: the source is z-up and is rotated −90° about x into +y-up
  bool load_images = true;  // decode textures (off for geometry-only tools)
};

struct ModelPrimitive {
  MeshData mesh;
  int material = -1;  // index into Model::materials, or -1
};

struct ModelMesh {
  std::string name;
  std::vector<ModelPrimitive> primitives;
  math::Aabb bounds;  // in the mesh's own space
  std::uint32_t triangles() const;
};

struct ModelMaterial {
  std::string name;
  glm::vec4 base_colour{1.0f};
  int base_colour_image = -1;  // index into Model::images, or -1
  bool double_sided = false;
};

struct ModelImage {
  std::string name;
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // top row first
};

struct ModelNode {
  std::string name;
  int parent = -1;
  std::vector<int> children;
  int mesh = -1;
  glm::mat4 local{1.0f};  // relative to the parent
  glm::mat4 world{1.0f};  // model space, after scale and up-axis conversion
  math::Aabb bounds;      // model space: this node's mesh and all of its descendants
};

struct Model {
  std::string source;
  std::vector<ModelMesh> meshes;
  std::vector<ModelMaterial> materials;
  std::vector<ModelImage> images;
  std::vector<ModelNode> nodes;
  std::vector<int> roots;
  math::Aabb bounds;  // model space, over all nodes with meshes

  int find_node(std::string_view name) const;  // -1 when absent
  std::uint32_t triangles() const;             // over all meshes drawn by nodes
};

// Writes `model` as a binary .glb: meshes (positions with bounds, normals, UVs, u32 indices), materials
// (base-colour factor; textures are not written), and the node tree with each node's local matrix.
// Failures name the file: Errc::bad_value for an empty primitive, Errc::bad_file when it cannot be written.
Status write_glb(const std::string& path, const Model& model);

// Loads `path` (.gltf or .glb by extension). On failure leaves `out` empty and returns a message that
// begins with the file name: Errc::bad_file when there is no such file, Errc::bad_value for a bad
// options.scale, Errc::bad_format for content that is not a valid model.
Status load_gltf(const std::string& path, const GltfOptions& options, Model& out);

// Drops the triangles of `model` that face away from `eye` (model space). From a fixed eye, GL's
// back-face culling (the sign of a triangle's projected area, which is the sign of n·(eye − p) for the
// triangle's winding normal n) always discards them, so a frame drawn from that eye is unchanged; they are
// only no longer transformed and clipped every frame. Kept: triangles within a rounding margin of
// edge-on, meshes drawn by several nodes, and a primitive that would lose every triangle.
void keep_faces_towards(Model& model, const glm::vec3& eye);

}  // namespace cw::assets
