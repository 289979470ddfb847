#include "clearway/game/culling_overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <numbers>
#include <string>

#include "clearway/ecs/world.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/physics/collision.hpp"
#include "clearway/render/components.hpp"
#include "clearway/render/lines.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/traffic/traffic_system.hpp"
#include "clearway/visibility/culler.hpp"

namespace cw::game {

CullingOverlay::CullingOverlay() = default;
CullingOverlay::~CullingOverlay() = default;

// The traversal front of the latest cull: nodes are walked from the root and not descended below a culled
// or occluded one; visible leaves are the objects drawn.
void CullingOverlay::collect_front(const SceneParts& s, bool with_culled) {
  const spatial::SceneHierarchy& hierarchy = s.hierarchy;
  counts_ = {};
  if (hierarchy.empty()) return;
  stack_.assign(1, hierarchy.root());
  while (!stack_.empty()) {
    const spatial::NodeId n = stack_.back();
    stack_.pop_back();
    const visibility::Culler::NodeLook look = s.culler.node_look(n, hierarchy);
    const auto& b = hierarchy.box(n);
    const glm::dvec3 lo(b.min.x, b.min.y, b.min.z), hi(b.max.x, b.max.y, b.max.z);
    if (look == visibility::Culler::NodeLook::culled) {
      if (with_culled) lines_->add_box(lo, hi, {0.55f, 0.55f, 0.55f, 0.8f});
      ++counts_.culled;
      continue;
    }
    if (look == visibility::Culler::NodeLook::occluded) {
      lines_->add_box(lo, hi, {0.95f, 0.15f, 0.10f, 1.0f});
      ++counts_.occluded;
      continue;
    }
    if (hierarchy.is_leaf(n)) {
      if (look == visibility::Culler::NodeLook::visible) {
        lines_->add_box(lo, hi, {0.20f, 0.90f, 0.25f, 1.0f});
        ++counts_.visible;
      }
      continue;
    }
    for (const spatial::NodeId c : hierarchy.children(n)) stack_.push_back(c);
  }
}

// The footprint of an entity's model at its pose, as four segments `lift` m above it.
void CullingOverlay::add_footprint(const SceneParts& s, ecs::Entity e, const glm::vec4& colour, double lift) {
  const scene::Transform* t = s.world.try_get<scene::Transform>(e);
  const render::Renderable* r = s.world.try_get<render::Renderable>(e);
  const render::RenderModel* m = r ? s.renderer.model(r->model) : nullptr;
  if (!t || !m || m->bounds.empty()) return;
  const physics::Obb box = physics::box_at_pose(*t, m->bounds);
  // At least 1.5 m across, so a car far away still shows as a mark.
  const glm::dvec3 half = glm::max(box.half, glm::dvec3(1.5));
  glm::dvec3 q[4];
  const double sx[4] = {-1, 1, 1, -1}, sz[4] = {-1, -1, 1, 1};
  for (int i = 0; i < 4; ++i)
    q[i] = box.centre + box.axes * glm::dvec3(sx[i] * half.x, 0.0, sz[i] * half.z) + glm::dvec3(0.0, lift, 0.0);
  for (int i = 0; i < 4; ++i) lines_->add(q[i], q[(i + 1) % 4], colour);
}

void CullingOverlay::draw(const SceneParts& s, bool top) {
  if (failed_) return;
  if (!lines_) {
    lines_ = std::make_unique<render::Lines>(s.device);
    if (const Status st = lines_->init(); !st) {
      std::fprintf(stderr, "clearway: the culling view is off: %s\n", st.message().c_str());
      lines_.reset();
      failed_ = true;
      return;
    }
  }
  gfx::GlContext& gl = s.gl;
  render::Renderer& renderer = s.renderer;
  render::CameraView driver;
  if (!renderer.camera_view(s.world, gl.width(), gl.height(), driver)) return;
  lines_->clear();
  gl.bind_target();
  if (!top) {
    collect_front(s, false);
    lines_->draw(driver, false);
    return;
  }
  // From above: centred ahead of the driver so that the look-ahead distance d fits the height.
  const double d = s.cull_stats.lookahead_m > 0.0 ? s.cull_stats.lookahead_m
                   : s.fog_m > 0.0                ? s.fog_m
                                                  : 500.0;
  const glm::dmat3 to_world = glm::transpose(glm::dmat3(glm::mat3(driver.view_rot)));
  glm::dvec3 fwd = to_world * glm::dvec3(0, 0, -1);
  fwd.y = 0.0;
  fwd = glm::length(fwd) > 1e-6 ? glm::normalize(fwd) : glm::dvec3(0, 0, -1);
  const double half_h = std::max(60.0, 0.55 * d);
  const double half_w = half_h * gl.width() / std::max(1, gl.height());
  render::CameraView view = driver;
  view.eye = driver.eye + fwd * (0.45 * d) + glm::dvec3(0.0, 2000.0, 0.0);
  view.view_rot = glm::mat4(glm::mat3(glm::lookAt(glm::vec3(0.0f), glm::vec3(0, -1, 0), glm::vec3(fwd))));
  view.proj = render::reversed_z_ortho(static_cast<float>(half_w), static_cast<float>(half_h), 1.0f, 4000.0f);
  view.view_proj = view.proj * view.view_rot;
  view.near_m = 1.0f;
  view.far_m = 4000.0f;
  // What the culler let through, unfogged and with LOD state untouched (an off-the-record pass).
  render::Lighting& light = renderer.lighting();
  const double fog = light.fog_distance_m;
  light.fog_distance_m = 0.0;
  renderer.set_lod_frozen(true);
  renderer.begin_frame(view);
  renderer.render(s.world, view, false);  // its counts are the driver view's business, not this picture's
  renderer.set_lod_frozen(false);
  light.fog_distance_m = fog;

  collect_front(s, true);
  s.world.view<traffic::AiCar, scene::Visibility>().each(
      [&](ecs::Entity e, const traffic::AiCar&, const scene::Visibility& v) {
        if (v.visible) return;
        add_footprint(s, e, {1.0f, 0.55f, 0.05f, 1.0f}, 3.0);
        ++counts_.culled_cars;
      });
  add_footprint(s, s.ego_car, {1.0f, 1.0f, 1.0f, 1.0f}, 3.0);
  // The driver's frustum out to d: its two side edges and the arc at d.
  const float fov_y =
      s.world.get<render::Camera>(s.camera).fov_y_deg * static_cast<float>(std::numbers::pi) / 180.0f;
  const double half_fov = std::atan(std::tan(0.5 * fov_y) * gl.width() / std::max(1, gl.height()));
  const glm::vec4 yellow{1.0f, 0.92f, 0.15f, 1.0f};
  const glm::dvec3 eye = driver.eye + glm::dvec3(0.0, 3.0, 0.0);
  auto dir = [&](double a) {  // fwd turned by a about +y
    return glm::dvec3(fwd.x * std::cos(a) + fwd.z * std::sin(a), 0.0, -fwd.x * std::sin(a) + fwd.z * std::cos(a));
  };
  lines_->add(eye, eye + dir(half_fov) * d, yellow);
  lines_->add(eye, eye + dir(-half_fov) * d, yellow);
  constexpr int kArc = 32;
  for (int i = 0; i < kArc; ++i) {
    const double a0 = -half_fov + 2.0 * half_fov * i / kArc, a1 = -half_fov + 2.0 * half_fov * (i + 1) / kArc;
    lines_->add(eye + dir(a0) * d, eye + dir(a1) * d, yellow);
  }
  counts_.frustum = 2 + kArc;
  lines_->draw(view, false);
}

}  // namespace cw::game
