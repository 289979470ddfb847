// The renderer: draws the visible Renderables of a World from its active camera.
//
// A model is a list of parts (mesh, material, transform relative to the entity) per LOD level. Per frame
// the renderer gathers every entity with scene::Transform + Renderable whose scene::Visibility (if any)
// says visible, picks each one's LOD level from its projected size (with hysteresis), expands the level's
// parts, sorts them by (material, mesh), uploads one Instance per part into a dynamic buffer and issues
// one instanced draw per (material, mesh) run. Entities without a Visibility component are drawn:
// until a visibility system runs, everything is visible. The same batches also drive the object-id pass
// (render_ids), which the oracle and the error metrics of DESIGN.md §5 read back as pixel counts.
//
// Positions are doubles; model matrices are built relative to the camera in double and only then
// converted to float (camera-relative rendering), so precision does not degrade far from the origin.
// Steady-state frames do not allocate: the gather and instance arrays keep their capacity.
#pragma once

#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <span>
#include <string>
#include <vector>

#include "clearway/assets/lod.hpp"
#include "clearway/ecs/entity.hpp"
#include "clearway/ecs/error.hpp"
#include "clearway/gfx/device.hpp"
#include "clearway/gfx/handle.hpp"
#include "clearway/math/aabb.hpp"
#include "clearway/render/shading.hpp"

namespace cw::ecs {
class World;
}
namespace cw::scene {
struct Transform;
}

namespace cw::render {

struct Renderable;

struct Material {
  glm::vec4 base_colour{1.0f};  // multiplies the texture, in display space
  gfx::TextureId texture;       // optional
  bool tinted = true;           // whether Renderable::tint applies (paint: yes; glass, tyres, lights: no)
};

struct RenderPart {
  gfx::MeshId mesh;
  std::uint32_t material = 0;
  glm::mat4 local{1.0f};  // part → entity (e.g. a wheel node's transform)
};

struct RenderModel {
  std::vector<std::vector<RenderPart>> lods;  // lods[0] is the full-detail level; at least one
  math::Aabb bounds;                          // entity space, over all parts of level 0 (derived if empty)
  std::vector<std::uint32_t> lod_triangles;   // per level, filled by add_model
  // Per level, the largest deviation (m, entity space) of any part from its level 0, non-decreasing
  // (assets::LodChain::error_m). Empty when unknown: the level is then chosen by projected size.
  std::vector<float> lod_error_m;
};

struct Lighting {
  glm::vec3 sky{0.62f, 0.75f, 0.90f};            // clear colour and fog colour
  glm::vec3 sun_direction{0.35f, 0.85f, 0.40f};  // towards the sun; normalised on use
  glm::vec3 sun_colour{0.75f, 0.72f, 0.66f};
  glm::vec3 ambient{0.32f, 0.34f, 0.38f};
  double fog_distance_m = 0.0;  // distance where fog hides everything (< 1/255 left); 0 = no fog
};

// What the camera sees this frame, in camera-relative terms.
struct CameraView {
  glm::dvec3 eye{0.0};       // world position, m
  glm::mat4 view_rot{1.0f};  // world → camera rotation only (no translation)
  glm::mat4 proj{1.0f};
  glm::mat4 view_proj{1.0f};  // proj · view_rot: applied to camera-relative positions
  float near_m = 0.1f, far_m = 3000.0f;
  int width = 0, height = 0;  // px
};

// The projection of every camera: reversed-Z with clip depth in [0, 1] (gl_context.hpp).
glm::mat4 reversed_z_perspective(float fov_y_rad, float aspect, float near_m, float far_m);
// The orthographic projection of a centred half_w × half_h (m) window with the same depth convention:
// clip depth 1 at the near plane, 0 at the far one.
glm::mat4 reversed_z_ortho(float half_w, float half_h, float near_m, float far_m);

struct RenderStats {
  std::uint32_t drawn_objects = 0;  // entities
  std::uint32_t drawn_parts = 0;    // instances submitted
  std::uint64_t drawn_triangles = 0;
  std::uint32_t draw_calls = 0;
};

class Renderer {
 public:
  explicit Renderer(gfx::Device& device) : device_(device) {}
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Builds the programs. Errc::unavailable, naming the shader, on failure.
  Status init();

  std::uint32_t add_material(const Material& material);
  // Registers a model and returns its id for Renderable::model. Model 0 is reserved (draws nothing).
  std::uint32_t add_model(RenderModel model);
  // A one-part, one-level model.
  std::uint32_t add_mesh(gfx::MeshId mesh, std::uint32_t material);
  const RenderModel* model(std::uint32_t id) const { return id < models_.size() ? &models_[id] : nullptr; }
  // LOD selection by projected error (models with RenderModel::lod_error_m) or else by projected size;
  // `lod_enabled = false` always draws level 0.
  assets::LodSelector& lod_selector() { return lod_; }
  void set_lod_enabled(bool on) { lod_enabled_ = on; }
  // While frozen, LOD levels are chosen but the per-entity hysteresis state is not updated, so an
  // off-the-clock pass (a ground-truth frame) does not change what the next real frame draws.
  void set_lod_frozen(bool frozen) { lod_frozen_ = frozen; }
  // Selects this frame's LOD level of every renderable (scene::Transform + Renderable) from `view`,
  // visible or not, and keeps it as the entity's hysteresis state. A frame calls it once before it
  // draws (render() with clear does); drawing the same view again picks the same levels, because the
  // selection from a level it chose is that level. So an entity's level depends on the camera's path
  // alone, never on which frames a culler drew it in, and the reference frame of DESIGN.md §5 uses
  // the scene's own LOD rule. Does nothing while frozen.
  void select_lods(ecs::World& world, const CameraView& view);
  // What the latest render() drew.
  const RenderStats& last_stats() const { return last_stats_; }
  Lighting& lighting() { return lighting_; }
  // Every variant is built by init(); switching costs nothing.
  void set_shading(Shading s) { shading_ = s; }
  Shading shading() const { return shading_; }

  // The view of the world's active camera (Camera + ActiveCamera + scene::Transform) for a target of
  // width × height px. False when the world has no active camera.
  bool camera_view(ecs::World& world, int width, int height, CameraView& out) const;

  // Draws the visible renderables into the bound target. With `clear` (the default) the frame begins here
  // (select_lods and begin_frame); without it, the frame begun earlier goes on: depth laid down by
  // draw_depth() is kept, and the shading pass (depth test GEQUAL, reversed-Z) only shades what survives it.
  RenderStats render(ecs::World& world, const CameraView& view, bool clear = true);
  // The same, for the renderables in `visible` only (a visibility system's list): no walk over every
  // renderable and no Visibility lookup. The draw order is the list's within each material and mesh.
  RenderStats render(ecs::World& world, const CameraView& view, std::span<const ecs::Entity> visible,
                     bool clear);

  // Clears colour (to the sky) and depth of the bound target: the start of a frame drawn in passes. It
  // also fixes the frame's camera and lighting for every shading pass until the next begin_frame, so
  // change lighting() before it.
  void begin_frame(const CameraView& view);

  // Depth-only draw of `entities` (colour writes off), for occlusion culling: visible objects fill the
  // depth buffer while the queries run. Uses the same vertex shader as the shading pass, and the vertex
  // shader's gl_Position is invariant, so the later shading pass lands on exactly the same depths.
  RenderStats draw_depth(ecs::World& world, const CameraView& view, std::span<const ecs::Entity> entities);

  // Shades `entities` now (full lighting and fog) and marks them drawn for this frame, so that a later
  // render() this frame skips them. A culling traversal uses it to draw the visible set front to back as
  // it finds it: later occlusion queries test against its depth, and nothing is drawn twice.
  RenderStats draw_shaded(ecs::World& world, const CameraView& view, std::span<const ecs::Entity> entities);

  // Object-id pass into an r32ui target: each drawn entity writes index + 1 (0 is background), then the
  // target is read back and `pixels_per_id[i + 1]` counts the pixels of entity index i. Draws what
  // render() would draw, unless `all` is set, in which case Visibility is ignored (the oracle's view).
  bool render_ids(ecs::World& world, const CameraView& view, gfx::TargetId target, bool all,
                  std::vector<std::uint32_t>& pixels_per_id);
  // The id image of the latest render_ids(), top row first (entity index + 1 per pixel, 0 = none).
  const std::vector<std::uint32_t>& last_id_image() const { return id_pixels_; }

 private:
  struct Item {
    std::uint64_t key;  // material << 32 | mesh id: draws sort into runs of one state
    gfx::MeshId mesh;
    std::uint32_t material;
    gfx::Instance instance;
  };
  std::uint32_t lod_for(ecs::Entity e, const RenderModel& m, const glm::vec3& rel, float scale,
                        const CameraView& view);
  void gather(ecs::World& world, const CameraView& view, bool all, bool skip_shaded = false);
  void append(ecs::Entity e, const scene::Transform& t, const Renderable& r, const CameraView& view);
  void sort_items();
  RenderStats submit(bool ids);

  gfx::Device& device_;
  struct ShadeLocations {
    int view_proj = -1, base_colour = -1, texture = -1, sun_dir = -1, sun_colour = -1, ambient = -1, sky = -1,
        fog_density = -1, tinted = -1;
  };
  struct ShadeProgram {
    gfx::ProgramId program;
    ShadeLocations loc;
  };
  const ShadeProgram& shade(bool textured) const {
    return shade_[static_cast<int>(shading_)][textured ? 1 : 0];
  }

  gfx::ProgramId ids_;
  ShadeProgram shade_[2][2];  // by Shading, then untextured / textured
  Shading shading_ = Shading::per_vertex;
  gfx::BufferId instances_;
  std::vector<Material> materials_;
  std::vector<RenderModel> models_;
  std::vector<std::uint8_t> lod_state_;  // last level per entity index (hysteresis needs it)
  assets::LodSelector lod_;
  bool lod_enabled_ = true;
  std::uint32_t drawn_entities_ = 0;
  std::vector<Item> items_;
  std::vector<gfx::Instance> upload_;
  Lighting lighting_;
  RenderStats last_stats_;
  int ids_view_proj_ = -1;
  std::vector<std::uint32_t> id_pixels_;
  bool lod_frozen_ = false;
  std::uint32_t frame_ = 1;                         // counts begin_frame() calls
  std::vector<std::uint32_t> shaded_;               // by entity index: the frame draw_shaded last drew it in
  RenderStats frame_stats_;                         // draw_shaded batches since begin_frame()
  void set_frame_uniforms(const CameraView& view);  // camera and lighting of the shading programs
  RenderStats finish_frame();  // the shading pass of what render() gathered, and the frame's stats
  // Items of `entities` (sorted for batching), leaving out those draw_shaded drew this frame when asked.
  void gather_list(ecs::World& world, const CameraView& view, std::span<const ecs::Entity> entities,
                   bool skip_shaded);
};

// Registers the render system (phase render) that draws the world through `renderer` into the bound
// target of `width` × `height` px. Pass clear = false when a visibility system already began the frame
// and laid depth (visibility::add_visibility_system). With `visible` it shades that list (a culler's
// visible_list(), filled before the render phase) instead of walking every renderable.
ecs::Status add_render_system(ecs::World& world, Renderer& renderer, int width, int height, bool clear = true,
                              const std::vector<ecs::Entity>* visible = nullptr);

}  // namespace cw::render
