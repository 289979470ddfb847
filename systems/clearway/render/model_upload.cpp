#include "clearway/render/model_upload.hpp"

#include <algorithm>
#include <cstdlib>
#include <glm/geometric.hpp>

namespace cw::render {

std::filesystem::path default_lod_cache_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "clearway" / "lod";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "clearway" / "lod";
  return std::filesystem::path(".cache") / "clearway" / "lod";
}

Result<std::uint32_t> upload_model(gfx::Device& device, Renderer& renderer, const assets::Model& model,
                                   const UploadOptions& options, std::uint32_t* lod_cache_hits) {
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
  const std::filesystem::path cache = options.cache_dir.empty() ? default_lod_cache_dir() : options.cache_dir;
  // Every primitive of the nodes reachable from the roots, parents first, with its LOD chain.
  struct Part {
    const assets::ModelPrimitive* prim;
    glm::mat4 world;
    std::uint32_t material;
    float scale;             // the node's largest axis scale: it scales the part's deviations
    assets::LodChain chain;  // empty: too small to simplify, level 0 at every level
  };
  std::vector<Part> parts;
  math::Aabb bounds;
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
      Part part{&prim,
                node.world,
                prim.material >= 0 ? materials[static_cast<std::size_t>(prim.material)] : 0,
                std::max({glm::length(glm::vec3(node.world[0])), glm::length(glm::vec3(node.world[1])),
                          glm::length(glm::vec3(node.world[2]))}),
                {}};
      if (options.lod && prim.mesh.triangles() >= 64) {
        bool hit = false;
        Status st = assets::lod_chain_cached(prim.mesh, options.lod_options, cache, part.chain, hit);
        if (!st) return st;
        if (hit && lod_cache_hits) ++*lod_cache_hits;
      }
      bounds.grow(math::transform(prim.mesh.bounds(), node.world));
      parts.push_back(std::move(part));
    }
  }
  if (parts.empty()) {
    return Status(Errc::bad_format, model.source + ": the model has no meshes under its root nodes");
  }
  // The model's level l allows the deviation the largest part (most triangles: a vehicle's body) has
  // at its level l. Every part takes the coarsest of its own levels within that deviation, so small parts
  // (tyres, rims: few triangles, curved, with fixed boundaries) do not hold the whole model at a finer
  // level, and the body does not drag them coarser than the allowed deviation.
  std::size_t largest = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].prim->mesh.triangles() > parts[largest].prim->mesh.triangles()) largest = i;
  }
  std::vector<float> allowed_m(levels, 0.0f);
  if (const Part& big = parts[largest]; big.chain.levels.size() == levels) {
    for (std::size_t l = 0; l < levels; ++l) allowed_m[l] = big.chain.error_m[l] * big.scale;
  }
  RenderModel out;
  out.lods.resize(levels);
  out.lod_error_m.assign(levels, 0.0f);
  out.bounds = bounds;
  for (const Part& part : parts) {
    std::vector<gfx::MeshId> uploaded(std::max<std::size_t>(1, part.chain.levels.size()));
    for (std::size_t l = 0; l < levels; ++l) {
      std::size_t k = 0;  // the part's level for the model's level l
      for (std::size_t c = 1; c < part.chain.levels.size(); ++c) {
        if (part.chain.error_m[c] * part.scale <= allowed_m[l]) k = c;
      }
      if (!uploaded[k].valid()) {
        const assets::MeshData& mesh = part.chain.levels.empty() ? part.prim->mesh : part.chain.levels[k];
        uploaded[k] = device.create_mesh(mesh.vertices, mesh.indices);
        if (!uploaded[k].valid()) return Status(Errc::bad_format, model.source + ": " + device.last_error());
      }
      out.lods[l].push_back(RenderPart{uploaded[k], part.material, part.world});
      if (k > 0) out.lod_error_m[l] = std::max(out.lod_error_m[l], part.chain.error_m[k] * part.scale);
    }
  }
  for (std::size_t l = 1; l < levels; ++l)
    out.lod_error_m[l] = std::max(out.lod_error_m[l], out.lod_error_m[l - 1]);
  return renderer.add_model(std::move(out));
}

}  // namespace cw::render
