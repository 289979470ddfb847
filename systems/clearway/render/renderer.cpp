#include "clearway/render/renderer.hpp"

#include <algorithm>
#include <array>
#include <span>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "clearway/ecs/world.hpp"
#include "clearway/render/components.hpp"
#include "clearway/scene/components.hpp"

namespace cw::embedded {
extern const char* const scene_vert;
extern const char* const scene_frag;
extern const char* const ids_frag;
}  // namespace cw::embedded

namespace cw::render {

Renderer::~Renderer() {
  for (auto& by_texture : shade_)
    for (ShadeProgram& p : by_texture) device_.destroy(p.program);
  device_.destroy(ids_);
  device_.destroy(instances_);
}

const char* to_string(Shading s) {
  return s == Shading::per_pixel ? "pixel" : "vertex";
}

bool parse_shading(const std::string& text, Shading& out) {
  if (text == "vertex") {
    out = Shading::per_vertex;
  } else if (text == "pixel") {
    out = Shading::per_pixel;
  } else {
    return false;
  }
  return true;
}

namespace {

// `src` with `defines` (lines of #define) after its #version line (GLSL requires #version first).
std::string with_defines(const char* src, const std::string& defines) {
  std::string s(src);
  const std::size_t eol = s.find('\n');
  const std::size_t at = eol == std::string::npos ? s.size() : eol + 1;
  return s.insert(at, defines);
}

}  // namespace

Status Renderer::init() {
  for (int lighting = 0; lighting < 2; ++lighting) {
    for (int textured = 0; textured < 2; ++textured) {
      const bool per_pixel = lighting == static_cast<int>(Shading::per_pixel);
      const std::string defines = std::string(per_pixel ? "#define CW_PIXEL_LIGHTING\n" : "") +
                                  (textured ? "#define CW_TEXTURED\n" : "");
      const std::string name = std::string("scene (") + (per_pixel ? "per-pixel" : "per-vertex") +
                               " lighting" + (textured ? ", textured)" : ")");
      const std::string vert = with_defines(embedded::scene_vert, defines);
      const std::string frag = with_defines(embedded::scene_frag, defines);
      ShadeProgram& p = shade_[lighting][textured];
      p.program = device_.create_program(name.c_str(), vert.c_str(), frag.c_str());
      if (!p.program.valid()) return Status(Errc::unavailable, device_.last_error());
      p.loc.view_proj = device_.uniform(p.program, "u_view_proj");
      p.loc.base_colour = device_.uniform(p.program, "u_base_colour");
      p.loc.texture = device_.uniform(p.program, "u_texture");
      p.loc.sun_dir = device_.uniform(p.program, "u_sun_dir");
      p.loc.sun_colour = device_.uniform(p.program, "u_sun_colour");
      p.loc.ambient = device_.uniform(p.program, "u_ambient");
      p.loc.sky = device_.uniform(p.program, "u_sky");
      p.loc.fog_density = device_.uniform(p.program, "u_fog_density");
      p.loc.tinted = device_.uniform(p.program, "u_tinted");
      if (p.loc.texture >= 0) device_.set_uniform(p.program, p.loc.texture, 0);
    }
  }
  ids_ = device_.create_program("ids", embedded::scene_vert, embedded::ids_frag);
  if (!ids_.valid()) return Status(Errc::unavailable, device_.last_error());
  ids_view_proj_ = device_.uniform(ids_, "u_view_proj");
  instances_ = device_.create_buffer(64 * sizeof(gfx::Instance), nullptr, true);
  materials_.push_back(Material{});                             // material 0: plain white
  models_.push_back(RenderModel{{{}}, math::Aabb{}, {0}, {}});  // model 0: nothing
  return Status::ok();
}

glm::mat4 reversed_z_perspective(float fov_y_rad, float aspect, float near_m, float far_m) {
  // Right-handed, looking down −z, clip z in [0, w] with z_ndc = 1 at the near plane and 0 at the far:
  // z_clip = (n / (f − n))·z_eye + f·n / (f − n), w_clip = −z_eye.
  const float f = 1.0f / std::tan(0.5f * fov_y_rad);
  glm::mat4 p(0.0f);
  p[0][0] = f / aspect;
  p[1][1] = f;
  p[2][2] = near_m / (far_m - near_m);
  p[2][3] = -1.0f;
  p[3][2] = far_m * near_m / (far_m - near_m);
  return p;
}

glm::mat4 reversed_z_ortho(float half_w, float half_h, float near_m, float far_m) {
  // glm's zero-to-one orthographic box maps z_eye = −n → 0 and −f → 1; z' = 1 − z reverses it.
  glm::mat4 flip(1.0f);
  flip[2][2] = -1.0f;
  flip[3][2] = 1.0f;
  return flip * glm::orthoRH_ZO(-half_w, half_w, -half_h, half_h, near_m, far_m);
}

std::uint32_t Renderer::add_model(RenderModel model) {
  if (model.lods.empty()) model.lods.emplace_back();
  model.lod_triangles.clear();
  if (model.bounds.empty()) {  // derive it from level 0's parts
    for (const RenderPart& p : model.lods[0])
      model.bounds.grow(math::transform(device_.mesh_info(p.mesh).bounds, p.local));
  }
  for (const auto& level : model.lods) {
    std::uint32_t tris = 0;
    for (const RenderPart& p : level) tris += device_.mesh_info(p.mesh).indices / 3;
    model.lod_triangles.push_back(tris);
  }
  models_.push_back(std::move(model));
  return static_cast<std::uint32_t>(models_.size() - 1);
}

std::uint32_t Renderer::add_mesh(gfx::MeshId mesh, std::uint32_t material) {
  RenderModel m;
  m.lods.push_back({RenderPart{mesh, material, glm::mat4(1.0f)}});
  return add_model(std::move(m));
}

std::uint32_t Renderer::lod_for(ecs::Entity e, const RenderModel& m, const glm::vec3& rel, float scale,
                                const CameraView& view) {
  if (!lod_enabled_ || m.lods.size() < 2 || m.bounds.empty()) return 0;
  const std::uint32_t i = e.index();
  if (i >= lod_state_.size()) lod_state_.resize(i + 1, 0);
  const float radius = 0.5f * glm::length(m.bounds.extent()) * scale;
  const float distance = glm::length(rel + m.bounds.centre() * scale);
  std::uint32_t level = 0;
  if (m.lod_error_m.size() == m.lods.size()) {
    // A deviation of e m at distance d projects to e·f/d px, f = (h/2)/tan(fov/2) = proj[1][1]·h/2 the
    // focal length in pixels; d is taken to the nearest point of the bounding sphere, so no part of the
    // object is charged less than its worst case.
    const float focal_px = 0.5f * view.proj[1][1] * static_cast<float>(view.height);
    const float nearest = std::max(distance - radius, std::max(view.near_m, 1e-3f));
    std::array<float, 16> error_px{};
    const std::size_t n = std::min(m.lod_error_m.size(), error_px.size());
    for (std::size_t l = 0; l < n; ++l) error_px[l] = m.lod_error_m[l] * scale * focal_px / nearest;
    level = lod_.select_by_error(lod_state_[i], std::span<const float>(error_px.data(), n));
  } else {
    const float fov = 2.0f * std::atan(1.0f / view.proj[1][1]);
    level = lod_.select(lod_state_[i], assets::projected_diameter_px(radius, distance, fov, view.height));
  }
  level = std::min<std::uint32_t>(level, static_cast<std::uint32_t>(m.lods.size() - 1));
  if (!lod_frozen_) lod_state_[i] = static_cast<std::uint8_t>(level);
  return level;
}

std::uint32_t Renderer::add_material(const Material& material) {
  materials_.push_back(material);
  return static_cast<std::uint32_t>(materials_.size() - 1);
}

bool Renderer::camera_view(ecs::World& world, int width, int height, CameraView& out) const {
  bool found = false;
  world.view<scene::Transform, Camera, ActiveCamera>().each(
      [&](const scene::Transform& t, const Camera& c, ActiveCamera&) {
        if (found) return;
        found = true;
        out.eye = t.position;
        out.view_rot = glm::mat4_cast(glm::conjugate(t.rotation));
        const float aspect = static_cast<float>(width) / static_cast<float>(height);
        out.proj = reversed_z_perspective(glm::radians(c.fov_y_deg), aspect, c.near_m, c.far_m);
        out.view_proj = out.proj * out.view_rot;
        out.near_m = c.near_m;
        out.far_m = c.far_m;
        out.width = width;
        out.height = height;
      });
  return found;
}

void Renderer::append(ecs::Entity e, const scene::Transform& t, const Renderable& r, const CameraView& view) {
  const RenderModel& model = r.model < models_.size() ? models_[r.model] : models_[0];
  // Camera-relative translation computed in double, then rounded once to float.
  const glm::vec3 rel(t.position - view.eye);
  const glm::mat4 entity =
      glm::scale(glm::translate(glm::mat4(1.0f), rel) * glm::mat4_cast(t.rotation), t.scale);
  const std::uint32_t level = lod_for(e, model, rel, std::max({t.scale.x, t.scale.y, t.scale.z}), view);
  for (const RenderPart& part : model.lods[level]) {
    Item item;
    item.mesh = part.mesh;
    item.material = part.material < materials_.size() ? part.material : 0;
    item.key = (static_cast<std::uint64_t>(item.material) << 32) | part.mesh.id;
    const glm::mat4 m = entity * part.local;
    std::copy(&m[0][0], &m[0][0] + 16, item.instance.model);
    item.instance.colour[0] = r.tint.r;
    item.instance.colour[1] = r.tint.g;
    item.instance.colour[2] = r.tint.b;
    item.instance.colour[3] = r.tint.a;
    item.instance.id = e.index() + 1;
    item.instance.pad[0] = item.instance.pad[1] = item.instance.pad[2] = 0;
    items_.push_back(item);
  }
  ++drawn_entities_;
}

void Renderer::gather(ecs::World& world, const CameraView& view, bool all, bool skip_shaded) {
  items_.clear();
  drawn_entities_ = 0;
  world.view<scene::Transform, Renderable>().each(
      [&](ecs::Entity e, const scene::Transform& t, const Renderable& r) {
        if (!all) {
          if (const scene::Visibility* v = world.try_get<scene::Visibility>(e); v && !v->visible) return;
          // Already shaded this frame by draw_shaded (during a culling traversal).
          if (skip_shaded && e.index() < shaded_.size() && shaded_[e.index()] == frame_) return;
        }
        append(e, t, r, view);
      });
  sort_items();
}

void Renderer::sort_items() {
  // Stable on equal keys, and entity order is deterministic, so draw order is reproducible.
  std::stable_sort(items_.begin(), items_.end(), [](const Item& a, const Item& b) { return a.key < b.key; });
}

void Renderer::begin_frame(const CameraView& view) {
  device_.clear(glm::vec4(lighting_.sky, 1.0f), true, true);
  ++frame_;
  frame_stats_ = RenderStats{};
  set_frame_uniforms(view);
}

void Renderer::set_frame_uniforms(const CameraView& view) {
  // Once per frame rather than per shading batch: a culling traversal shades many batches per frame.
  // rho = sqrt(ln 255) / d puts the 1/255 point of exp(-(rho d)^2) at the fog distance.
  const double d = lighting_.fog_distance_m;
  const float rho = d > 0.0 ? static_cast<float>(std::sqrt(std::log(255.0)) / d) : 0.0f;
  // Every variant, not only the current shading's, so set_shading() may change it at any time.
  const glm::vec3 sun = glm::normalize(lighting_.sun_direction);
  for (const auto& by_texture : shade_) {
    for (const ShadeProgram& p : by_texture) {
      device_.set_uniform(p.program, p.loc.view_proj, view.view_proj);
      device_.set_uniform(p.program, p.loc.sun_dir, sun);
      device_.set_uniform(p.program, p.loc.sun_colour, lighting_.sun_colour);
      device_.set_uniform(p.program, p.loc.ambient, lighting_.ambient);
      device_.set_uniform(p.program, p.loc.sky, lighting_.sky);
      device_.set_uniform(p.program, p.loc.fog_density, rho);
    }
  }
}

RenderStats Renderer::draw_shaded(ecs::World& world, const CameraView& view,
                                  std::span<const ecs::Entity> entities) {
  items_.clear();
  drawn_entities_ = 0;
  for (ecs::Entity e : entities) {
    const scene::Transform* t = world.try_get<scene::Transform>(e);
    const Renderable* r = world.try_get<Renderable>(e);
    if (!t || !r) continue;
    if (e.index() >= shaded_.size()) shaded_.resize(e.index() + 1, 0);
    if (shaded_[e.index()] == frame_) continue;
    shaded_[e.index()] = frame_;
    append(e, *t, *r, view);
  }
  sort_items();
  device_.set_state(true, true, true, true);  // submit() binds each material's program
  const RenderStats s = submit(false);
  frame_stats_.drawn_objects += s.drawn_objects;
  frame_stats_.drawn_parts += s.drawn_parts;
  frame_stats_.drawn_triangles += s.drawn_triangles;
  frame_stats_.draw_calls += s.draw_calls;
  return s;
}

void Renderer::gather_list(ecs::World& world, const CameraView& view, std::span<const ecs::Entity> entities,
                           bool skip_shaded) {
  items_.clear();
  drawn_entities_ = 0;
  for (const ecs::Entity e : entities) {
    // Already shaded this frame by draw_shaded (during a culling traversal).
    if (skip_shaded && e.index() < shaded_.size() && shaded_[e.index()] == frame_) continue;
    const scene::Transform* t = world.try_get<scene::Transform>(e);
    const Renderable* r = world.try_get<Renderable>(e);
    if (t && r) append(e, *t, *r, view);
  }
  sort_items();
}

RenderStats Renderer::draw_depth(ecs::World& world, const CameraView& view,
                                 std::span<const ecs::Entity> entities) {
  gather_list(world, view, entities, false);
  device_.set_state(false, true, true, true);
  device_.use_program(ids_);  // same vertex shader as the shading pass (invariant gl_Position)
  device_.set_uniform(ids_, ids_view_proj_, view.view_proj);
  const RenderStats s = submit(true);
  device_.set_state(true, true, true, true);
  return s;
}

RenderStats Renderer::submit(bool ids) {
  RenderStats stats;
  upload_.resize(items_.size());
  for (std::size_t i = 0; i < items_.size(); ++i) upload_[i] = items_[i].instance;
  if (!upload_.empty()) {
    device_.reserve_buffer(instances_, upload_.size() * sizeof(gfx::Instance));
    device_.update_buffer(instances_, 0, upload_.size() * sizeof(gfx::Instance), upload_.data());
  }
  std::uint32_t bound_material = 0xFFFFFFFFu;
  for (std::size_t begin = 0; begin < items_.size();) {
    std::size_t end = begin + 1;
    while (end < items_.size() && items_[end].key == items_[begin].key) ++end;
    const Item& first = items_[begin];
    if (!ids && first.material != bound_material) {
      const Material& m = materials_[first.material];
      const bool textured = device_.bind_texture(0, m.texture);
      const ShadeProgram& p = shade(textured);
      device_.use_program(p.program);
      device_.set_uniform(p.program, p.loc.base_colour, m.base_colour);
      device_.set_uniform(p.program, p.loc.tinted, m.tinted ? 1.0f : 0.0f);
      bound_material = first.material;
    }
    const auto count = static_cast<std::uint32_t>(end - begin);
    if (device_.draw_instanced(first.mesh, instances_, static_cast<std::uint32_t>(begin), count)) {
      stats.drawn_parts += count;
      stats.drawn_triangles += static_cast<std::uint64_t>(device_.mesh_info(first.mesh).indices / 3) * count;
      ++stats.draw_calls;
    }
    begin = end;
  }
  stats.drawn_objects = drawn_entities_;
  return stats;
}

void Renderer::select_lods(ecs::World& world, const CameraView& view) {
  if (!lod_enabled_ || lod_frozen_) return;
  world.view<scene::Transform, Renderable>().each(
      [&](ecs::Entity e, const scene::Transform& t, const Renderable& r) {
        if (r.model >= models_.size()) return;
        const glm::vec3 rel(t.position - view.eye);
        lod_for(e, models_[r.model], rel, std::max({t.scale.x, t.scale.y, t.scale.z}), view);
      });
}

RenderStats Renderer::render(ecs::World& world, const CameraView& view, bool clear) {
  if (clear) {
    select_lods(world, view);
    begin_frame(view);
  }
  gather(world, view, false, true);
  return finish_frame();
}

RenderStats Renderer::render(ecs::World& world, const CameraView& view, std::span<const ecs::Entity> visible,
                             bool clear) {
  if (clear) {
    select_lods(world, view);
    begin_frame(view);
  }
  gather_list(world, view, visible, true);
  return finish_frame();
}

RenderStats Renderer::finish_frame() {
  device_.set_state(true, true, true, true);  // submit() binds each material's program
  const RenderStats s = submit(false);
  // What this frame drew: the traversal's shaded batches plus this pass.
  last_stats_ = frame_stats_;
  last_stats_.drawn_objects += s.drawn_objects;
  last_stats_.drawn_parts += s.drawn_parts;
  last_stats_.drawn_triangles += s.drawn_triangles;
  last_stats_.draw_calls += s.draw_calls;
  return last_stats_;
}

bool Renderer::render_ids(ecs::World& world, const CameraView& view, gfx::TargetId target, bool all,
                          std::vector<std::uint32_t>& pixels_per_id) {
  if (!device_.bind_target(target)) return false;
  gather(world, view, all);
  device_.clear_ids(true);
  device_.set_state(true, true, true, true);
  device_.use_program(ids_);
  device_.set_uniform(ids_, ids_view_proj_, view.view_proj);
  submit(true);
  if (!device_.read_ids(target, id_pixels_)) return false;
  std::uint32_t max_id = 0;
  for (const Item& it : items_) max_id = std::max(max_id, it.instance.id);
  pixels_per_id.assign(max_id + 1, 0);
  for (std::uint32_t id : id_pixels_) {
    if (id < pixels_per_id.size()) ++pixels_per_id[id];
  }
  return true;
}

ecs::Status add_render_system(ecs::World& world, Renderer& renderer, int width, int height, bool clear,
                              const std::vector<ecs::Entity>* visible) {
  return world.schedule().add<scene::Transform, Renderable>(
      "render", ecs::Phase::render,
      [&renderer, width, height, clear, visible](ecs::World& w, const ecs::FrameTime&) {
        CameraView view;
        if (!renderer.camera_view(w, width, height, view)) return;
        if (visible) {
          renderer.render(w, view, std::span<const ecs::Entity>(*visible), clear);
        } else {
          renderer.render(w, view, clear);
        }
      });
}

}  // namespace cw::render
