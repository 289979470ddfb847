// Turns an assets::Model (loaded from glTF or generated) into a renderer model: every primitive of every
// node under a root becomes a part with that node's model-space transform; materials and base-colour
// textures are registered with the renderer. With LOD on, each primitive's quadric LOD chain (cached on
// disk, assets/lod.hpp) supplies the coarser levels. The model's level l allows the deviation its
// largest part has at its own level l, and every part draws the coarsest of its levels within that
// deviation; RenderModel::lod_error_m records what each level deviates, for selection by projected error.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "clearway/assets/gltf.hpp"
#include "clearway/assets/lod.hpp"
#include "clearway/gfx/device.hpp"
#include "clearway/render/renderer.hpp"

namespace cw::render {

struct UploadOptions {
  bool lod = true;
  assets::LodOptions lod_options;
  std::filesystem::path cache_dir;  // empty: default_lod_cache_dir()
  // Names of the materials that take the instance tint (a vehicle's "paint"); empty: all of them.
  std::vector<std::string> tinted_materials;
};

// $XDG_CACHE_HOME/clearway/lod, else $HOME/.cache/clearway/lod, else ./.cache/clearway/lod.
std::filesystem::path default_lod_cache_dir();

// Returns the model id; fails with bad_format for a model without meshes or with a mesh the device
// refuses, or as the LOD cache does. `lod_cache_hits` counts primitives whose chain came from the cache.
Result<std::uint32_t> upload_model(gfx::Device& device, Renderer& renderer, const assets::Model& model,
                                   const UploadOptions& options, std::uint32_t* lod_cache_hits = nullptr);

}  // namespace cw::render
