#include "render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "ecs/world.hpp"
#include "render/components.hpp"
#include "scene/components.hpp"

namespace cw::embedded {
extern const char* const scene_vert;
extern const char* const scene_frag;
extern const char* const ids_frag;
}  // namespace cw::embedded

namespace cw::render {

Renderer::~Renderer() {
  device_.destroy(shade_);
  device_.destroy(ids_);
  device_.destroy(instances_);
}

bool Renderer::init(std::string& error) {
  shade_ = device_.create_program("scene", embedded::scene_vert, embedded::scene_frag);
  if (!shade_.valid()) {
    error = device_.last_error();
    return false;
  }
  ids_ = device_.create_program("ids", embedded::scene_vert, embedded::ids_frag);
  if (!ids_.valid()) {
    error = device_.last_error();
    return false;
  }
  loc_.view_proj = device_.uniform(shade_, "u_view_proj");
  loc_.base_colour = device_.uniform(shade_, "u_base_colour");
  loc_.has_texture = device_.uniform(shade_, "u_has_texture");
  loc_.texture = device_.uniform(shade_, "u_texture");
  loc_.sun_dir = device_.uniform(shade_, "u_sun_dir");
  loc_.sun_colour = device_.uniform(shade_, "u_sun_colour");
  loc_.ambient = device_.uniform(shade_, "u_ambient");
  loc_.sky = device_.uniform(shade_, "u_sky");
  loc_.fog_density = device_.uniform(shade_, "u_fog_density");
  ids_view_proj_ = device_.uniform(ids_, "u_view_proj");
  device_.set_uniform(shade_, loc_.texture, 0);
  instances_ = device_.create_buffer(64 * sizeof(gfx::Instance), nullptr, true);
  materials_.push_back(Material{});  // material 0: plain white
  return true;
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
        out.proj = glm::perspective(glm::radians(c.fov_y_deg), aspect, c.near_m, c.far_m);
        out.view_proj = out.proj * out.view_rot;
        out.near_m = c.near_m;
        out.far_m = c.far_m;
        out.width = width;
        out.height = height;
      });
  return found;
}

void Renderer::gather(ecs::World& world, const CameraView& view, bool all) {
  items_.clear();
  world.view<scene::Transform, Renderable>().each(
      [&](ecs::Entity e, const scene::Transform& t, const Renderable& r) {
        if (!all) {
          if (const scene::Visibility* v = world.try_get<scene::Visibility>(e); v && !v->visible) return;
        }
        Item item;
        item.mesh = r.mesh;
        item.material = r.material < materials_.size() ? r.material : 0;
        item.key = (static_cast<std::uint64_t>(item.material) << 32) | r.mesh.id;
        // Camera-relative translation computed in double, then rounded once to float.
        const glm::vec3 rel(t.position - view.eye);
        const glm::mat4 model =
            glm::scale(glm::translate(glm::mat4(1.0f), rel) * glm::mat4_cast(t.rotation), t.scale);
        std::copy(&model[0][0], &model[0][0] + 16, item.instance.model);
        item.instance.colour[0] = r.tint.r;
        item.instance.colour[1] = r.tint.g;
        item.instance.colour[2] = r.tint.b;
        item.instance.colour[3] = r.tint.a;
        item.instance.id = e.index() + 1;
        item.instance.pad[0] = item.instance.pad[1] = item.instance.pad[2] = 0;
        items_.push_back(item);
      });
  // Stable on equal keys, and entity order is deterministic, so draw order is reproducible.
  std::stable_sort(items_.begin(), items_.end(), [](const Item& a, const Item& b) { return a.key < b.key; });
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
      device_.set_uniform(shade_, loc_.base_colour, m.base_colour);
      const bool textured = device_.bind_texture(0, m.texture);
      device_.set_uniform(shade_, loc_.has_texture, textured ? 1 : 0);
      bound_material = first.material;
    }
    const auto count = static_cast<std::uint32_t>(end - begin);
    if (device_.draw_instanced(first.mesh, instances_, static_cast<std::uint32_t>(begin), count)) {
      stats.drawn_objects += count;
      stats.drawn_triangles += static_cast<std::uint64_t>(device_.mesh_info(first.mesh).indices / 3) * count;
      ++stats.draw_calls;
    }
    begin = end;
  }
  return stats;
}

RenderStats Renderer::render(ecs::World& world, const CameraView& view) {
  gather(world, view, false);
  device_.clear(glm::vec4(lighting_.sky, 1.0f), true, true);
  device_.set_state(true, true, true, true);
  device_.use_program(shade_);
  device_.set_uniform(shade_, loc_.view_proj, view.view_proj);
  device_.set_uniform(shade_, loc_.sun_dir, glm::normalize(lighting_.sun_direction));
  device_.set_uniform(shade_, loc_.sun_colour, lighting_.sun_colour);
  device_.set_uniform(shade_, loc_.ambient, lighting_.ambient);
  device_.set_uniform(shade_, loc_.sky, lighting_.sky);
  // rho = sqrt(ln 255) / d puts the 1/255 point of exp(-(rho d)^2) at the fog distance.
  const double d = lighting_.fog_distance_m;
  device_.set_uniform(shade_, loc_.fog_density,
                      d > 0.0 ? static_cast<float>(std::sqrt(std::log(255.0)) / d) : 0.0f);
  last_stats_ = submit(false);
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

void add_render_system(ecs::World& world, Renderer& renderer, int width, int height) {
  (void)world.schedule().add<scene::Transform, Renderable>(
      "render", ecs::Phase::render, [&renderer, width, height](ecs::World& w, const ecs::FrameTime&) {
        CameraView view;
        if (renderer.camera_view(w, width, height, view)) renderer.render(w, view);
      });
}

}  // namespace cw::render
