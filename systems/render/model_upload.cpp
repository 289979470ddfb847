#include "render/model_upload.hpp"

#include <algorithm>
#include <cstdlib>

namespace cw::render {

std::filesystem::path default_lod_cache_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "clearway" / "lod";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "clearway" / "lod";
  return std::filesystem::path(".cache") / "clearway" / "lod";
}

std::uint32_t upload_model(gfx::Device& device, Renderer& renderer, const assets::Model& model,
                           const UploadOptions& options, std::string& error, std::uint32_t* lod_cache_hits) {
  std::vector<gfx::TextureId> textures(model.images.size());
  for (std::size_t i = 0; i < model.images.size(); ++i) {
    const assets::ModelImage& img = model.images[i];
    if (img.rgba.empty()) continue;
    gfx::TextureDesc d;
    d.width = img.width;
    d.height = img.height;
    d.rgba = img.rgba.data();
    textures[i] = device.create_texture(d);
  }
  std::vector<std::uint32_t> materials(model.materials.size());
  for (std::size_t i = 0; i < model.materials.size(); ++i) {
    const assets::ModelMaterial& m = model.materials[i];
    Material mat;
    mat.base_colour = m.base_colour;
    if (m.base_colour_image >= 0) mat.texture = textures[static_cast<std::size_t>(m.base_colour_image)];
    mat.tinted = options.tinted_materials.empty() ||
                 std::find(options.tinted_materials.begin(), options.tinted_materials.end(), m.name) !=
                     options.tinted_materials.end();
    materials[i] = renderer.add_material(mat);
  }
  const std::size_t levels = options.lod ? options.lod_options.ratios.size() + 1 : 1;
  RenderModel out;
  out.lods.resize(levels);
  const std::filesystem::path cache = options.cache_dir.empty() ? default_lod_cache_dir() : options.cache_dir;
  // Nodes reachable from the roots, parents first.
  std::vector<int> stack(model.roots.rbegin(), model.roots.rend());
  std::vector<bool> seen(model.nodes.size(), false);
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    if (n < 0 || static_cast<std::size_t>(n) >= model.nodes.size() || seen[static_cast<std::size_t>(n)])
      continue;
    seen[static_cast<std::size_t>(n)] = true;
    const assets::ModelNode& node = model.nodes[static_cast<std::size_t>(n)];
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
    if (node.mesh < 0) continue;
    for (const assets::ModelPrimitive& prim : model.meshes[static_cast<std::size_t>(node.mesh)].primitives) {
      const std::uint32_t material =
          prim.material >= 0 ? materials[static_cast<std::size_t>(prim.material)] : 0;
      // Primitives too small to simplify are uploaded once and shared by every level.
      assets::LodChain chain;
      const bool simplify = options.lod && prim.mesh.triangles() >= 64;
      if (simplify) {
        bool hit = false;
        if (!assets::lod_chain_cached(prim.mesh, options.lod_options, cache, chain, hit, error)) return 0;
        if (hit && lod_cache_hits) ++*lod_cache_hits;
      }
      gfx::MeshId shared;
      for (std::size_t l = 0; l < levels; ++l) {
        gfx::MeshId id = shared;
        if (!id.valid()) {
          const assets::MeshData& mesh =
              simplify ? chain.levels[std::min(l, chain.levels.size() - 1)] : prim.mesh;
          id = device.create_mesh(mesh.vertices, mesh.indices);
          if (!id.valid()) {
            error = model.source + ": " + device.last_error();
            return 0;
          }
          if (!simplify) shared = id;
        }
        out.lods[l].push_back(RenderPart{id, material, node.world});
      }
      out.bounds.grow(math::transform(prim.mesh.bounds(), node.world));
    }
  }
  if (out.lods[0].empty()) {
    error = model.source + ": the model has no meshes under its root nodes";
    return 0;
  }
  return renderer.add_model(std::move(out));
}

}  // namespace cw::render
