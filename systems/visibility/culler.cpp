#include "visibility/culler.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "assets/mesh_data.hpp"
#include "ecs/world.hpp"
#include "math/aabb.hpp"
#include "render/components.hpp"
#include "scene/components.hpp"
#include "spatial/components.hpp"

namespace cw::embedded {
extern const char* const scene_vert;
}

namespace cw::visibility {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Queries write nothing; colour writes are off anyway.
const char* kQueryFrag = "#version 450 core\nout vec4 o_colour;\nvoid main() { o_colour = vec4(1.0); }\n";

// The smallest extent a query box gets (m): a zero-size box would rasterise nothing and report hidden.
constexpr float kMinExtent = 1e-3f;
// Query proxies grow by 1 mm, plus a slope per metre of distance set from the sub-pixel grid (prepare()).
constexpr float kProxyMargin = 1e-3f;
constexpr float kSnapPx = 1.0f / 256.0f;  // llvmpipe's sub-pixel precision; NVIDIA and AMD use 1/256 too

}  // namespace

const char* to_string(Algorithm a) {
  switch (a) {
    case Algorithm::none:
      return "none";
    case Algorithm::vfc:
      return "vfc";
    case Algorithm::stop_and_wait:
      return "stop-and-wait";
    case Algorithm::chc:
      return "chc";
    case Algorithm::oracle:
      return "oracle";
  }
  return "?";
}

bool parse_algorithm(std::string_view text, Algorithm& out) {
  for (Algorithm a : kAlgorithms) {
    if (text == to_string(a)) {
      out = a;
      return true;
    }
  }
  return false;
}

Culler::~Culler() {
  device_.destroy(query_program_);
  device_.destroy(box_mesh_);
  device_.destroy(box_instances_);
  device_.destroy(id_target_);
}

bool Culler::init(int width, int height, std::string& error) {
  query_program_ = device_.create_program("occlusion query", embedded::scene_vert, kQueryFrag);
  if (!query_program_.valid()) {
    error = device_.last_error();
    return false;
  }
  loc_view_proj_ = device_.uniform(query_program_, "u_view_proj");
  const assets::MeshData box = assets::make_box(glm::vec3(0.5f));
  box_mesh_ = device_.create_mesh(box.vertices, box.indices);
  box_capacity_ = 1024;
  box_instances_ = device_.create_buffer(box_capacity_ * sizeof(gfx::Instance), nullptr, true);
  id_target_ = device_.create_target(width, height, gfx::TargetFormat::r32ui);
  if (!box_mesh_.valid() || !id_target_.valid()) {
    error = device_.last_error();
    return false;
  }
  return true;
}

void Culler::reset_coherence() {
  for (NodeState& s : nodes_) s = NodeState{};
}

Culler::NodeState& Culler::state(spatial::NodeId n) {
  return nodes_[n];
}

void Culler::prepare(ecs::World& world, const spatial::SceneHierarchy& h, const render::CameraView& view) {
  view_ = view;
  // Gribb & Hartmann plane extraction from the camera-relative view-projection matrix: row 3 ± row i.
  const glm::mat4& m = view.view_proj;
  const glm::vec4 r0(m[0][0], m[1][0], m[2][0], m[3][0]), r1(m[0][1], m[1][1], m[2][1], m[3][1]),
      r2(m[0][2], m[1][2], m[2][2], m[3][2]), r3(m[0][3], m[1][3], m[2][3], m[3][3]);
  planes_[0] = r3 + r0;
  planes_[1] = r3 - r0;
  planes_[2] = r3 + r1;
  planes_[3] = r3 - r1;
  planes_[4] = r2;       // clip z >= 0 (the far plane, reversed-Z with [0, 1] depth)
  planes_[5] = r3 - r2;  // clip z <= w (the near plane)
  for (glm::vec4& p : planes_) p /= glm::length(glm::vec3(p));
  // Metres of proxy growth per metre of distance: two snaps of screen space. The focal length in pixels
  // is proj[1][1] · height / 2; the wider of the two axes is the stricter.
  const float focal_px = 0.5f * view.proj[1][1] * static_cast<float>(std::max(1, view.height));
  proxy_slope_ = 2.0f * kSnapPx / std::max(focal_px, 1.0f) + 1e-6f;  // + 1e-6: float rounding of corners

  // Per-node history: nodes new to us, or recycled by the dynamic tree, start as visible (last visited
  // in the previous frame), so they are drawn and queried rather than skipped.
  if (nodes_.size() < h.node_capacity()) nodes_.resize(h.node_capacity());
  threshold_samples_ = static_cast<std::uint64_t>(
      std::floor(params_.threshold_px * static_cast<float>(std::max(1, params_.msaa_samples))));

  // Which renderables are culled: those with a Visibility component. Reset them to hidden.
  always_drawn_.clear();
  std::fill(culled_.begin(), culled_.end(), 0);
  std::fill(visible_.begin(), visible_.end(), 0);
  stats_.candidates = 0;
  world.view<render::Renderable>().each([&](ecs::Entity e, const render::Renderable&) {
    scene::Visibility* v = world.try_get<scene::Visibility>(e);
    if (!v) {
      always_drawn_.push_back(e);
      return;
    }
    v->visible = false;
    const std::uint32_t i = e.index();
    if (i >= culled_.size()) {
      culled_.resize(i + 1, 0);
      visible_.resize(i + 1, 0);
    }
    culled_[i] = 1;
    ++stats_.candidates;
  });
  pending_.clear();
  query_fifo_.clear();
  query_head_ = 0;
  box_slot_ = 0;
  while (!heap_.empty()) heap_.pop();
}

bool Culler::in_frustum(spatial::NodeId n, const spatial::SceneHierarchy& h) const {
  const auto& b = h.box(n);
  const glm::vec3 lo(glm::dvec3(b.min.x, b.min.y, b.min.z) - view_.eye);
  const glm::vec3 hi(glm::dvec3(b.max.x, b.max.y, b.max.z) - view_.eye);
  for (const glm::vec4& p : planes_) {
    // The box corner furthest along the plane normal (the p-vertex): if it is outside, all are.
    const glm::vec3 pv(p.x >= 0 ? hi.x : lo.x, p.y >= 0 ? hi.y : lo.y, p.z >= 0 ? hi.z : lo.z);
    if (glm::dot(glm::vec3(p), pv) + p.w < 0.0f) return false;
  }
  return true;
}

bool Culler::camera_inside(spatial::NodeId n, const spatial::SceneHierarchy& h) const {
  const auto& b = h.box(n);
  math::Aabb rel;
  rel.min = glm::vec3(glm::dvec3(b.min.x, b.min.y, b.min.z) - view_.eye);
  rel.max = glm::vec3(glm::dvec3(b.max.x, b.max.y, b.max.z) - view_.eye);
  // The near plane's corners lie up to near / cos(half-diagonal fov) from the eye; twice the near
  // distance covers every field of view below about 120°.
  return math::camera_inside(rel, glm::vec3(0.0f), 2.0f * view_.near_m);
}

float Culler::distance2(spatial::NodeId n, const spatial::SceneHierarchy& h) const {
  const auto& b = h.box(n);
  const glm::vec3 lo(glm::dvec3(b.min.x, b.min.y, b.min.z) - view_.eye);
  const glm::vec3 hi(glm::dvec3(b.max.x, b.max.y, b.max.z) - view_.eye);
  const glm::vec3 d = glm::max(glm::max(lo, -hi), glm::vec3(0.0f));
  return glm::dot(d, d);
}

void Culler::push_children(spatial::NodeId n, const spatial::SceneHierarchy& h) {
  for (spatial::NodeId c : h.children(n)) heap_.push(QueueEntry{distance2(c, h), c});
}

gfx::QueryId Culler::issue_query(spatial::NodeId n, const spatial::SceneHierarchy& h) {
  const auto& b = h.box(n);
  glm::vec3 lo(glm::dvec3(b.min.x, b.min.y, b.min.z) - view_.eye);
  glm::vec3 hi(glm::dvec3(b.max.x, b.max.y, b.max.z) - view_.eye);
  // Grow the proxy: rasterisers snap vertices to a sub-pixel grid (llvmpipe: 1/256 px), so a box that
  // matches an object's faces exactly (a box-shaped car), or lies within a snap of them, can lose the one
  // pixel a distant object covers. Two snaps of screen space at the box's distance, plus 1 mm for the
  // float rounding of camera-relative corners, keeps the proxy's coverage a superset of the object's.
  // A larger proxy only ever makes the test more conservative.
  const glm::vec3 far_corner = glm::max(glm::abs(lo), glm::abs(hi));
  const float reach = std::max({far_corner.x, far_corner.y, far_corner.z});  // ≥ the distance along any axis
  const glm::vec3 margin(kProxyMargin + proxy_slope_ * reach);
  lo -= margin;
  hi += margin;
  const glm::vec3 extent = glm::max(hi - lo, glm::vec3(kMinExtent));
  const glm::mat4 model = glm::scale(glm::translate(glm::mat4(1.0f), 0.5f * (lo + hi)), extent);
  gfx::Instance inst{};
  std::copy(&model[0][0], &model[0][0] + 16, inst.model);
  if (box_slot_ >= box_capacity_) {
    // The buffer is orphaned and grown; boxes already drawn this frame have been consumed by then.
    box_capacity_ *= 2;
    device_.reserve_buffer(box_instances_, box_capacity_ * sizeof(gfx::Instance));
    box_slot_ = 0;
  }
  device_.update_buffer(box_instances_, box_slot_ * sizeof(gfx::Instance), sizeof inst, &inst);
  device_.set_state(false, false, true, true);
  device_.use_program(query_program_);
  device_.set_uniform(query_program_, loc_view_proj_, view_.view_proj);
  const gfx::QueryId q = queries_.acquire(gfx::QueryKind::samples_passed);
  queries_.begin(q);
  device_.draw_instanced(box_mesh_, box_instances_, box_slot_, 1);
  queries_.end(q);
  ++box_slot_;
  ++stats_.queries;
  return q;
}

std::uint64_t Culler::wait_result(gfx::QueryId q) {
  std::uint64_t r = 0;
  const auto t0 = Clock::now();
  queries_.wait(q, r);
  stats_.wait_ms += ms_since(t0);
  queries_.release(q);
  return r;
}

void Culler::mark_visible(ecs::Entity e) {
  const std::uint32_t i = e.index();
  if (i < culled_.size() && culled_[i] && !visible_[i]) {
    visible_[i] = 1;
    ++stats_.rendered_objects;
  }
}

void Culler::render_leaf(spatial::NodeId n, const spatial::SceneHierarchy& h) {
  NodeState& s = state(n);
  if (s.last_rendered == frame_) return;
  s.last_rendered = frame_;
  const ecs::Entity e = h.entity(n);
  const std::uint32_t i = e.index();
  if (i < culled_.size() && culled_[i] && !visible_[i]) {
    mark_visible(e);
    pending_.push_back(e);
  }
}

void Culler::flush_renders(ecs::World& world) {
  if (pending_.empty()) return;
  renderer_.draw_depth(world, view_, pending_);
  pending_.clear();
}

void Culler::run_none() {
  for (std::size_t i = 0; i < culled_.size(); ++i) {
    if (culled_[i] && !visible_[i]) {
      visible_[i] = 1;
      ++stats_.rendered_objects;
    }
  }
}

void Culler::run_vfc(const spatial::SceneHierarchy& h) {
  std::vector<spatial::NodeId>& stack = stack_;
  stack.clear();
  stack.push_back(h.root());
  while (!stack.empty()) {
    const spatial::NodeId n = stack.back();
    stack.pop_back();
    ++stats_.nodes_traversed;
    if (n != h.root() && !in_frustum(n, h)) continue;
    if (h.is_leaf(n)) {
      mark_visible(h.entity(n));
    } else {
      for (spatial::NodeId c : h.children(n)) stack.push_back(c);
    }
  }
}

void Culler::run_stop_and_wait(ecs::World& world, const spatial::SceneHierarchy& h) {
  heap_.push(QueueEntry{0.0f, h.root()});
  while (!heap_.empty()) {
    const spatial::NodeId n = heap_.top().node;
    heap_.pop();
    if (n != h.root() && !in_frustum(n, h)) continue;
    ++stats_.nodes_traversed;
    bool visible = n == h.root() || camera_inside(n, h);
    if (!visible) {
      flush_renders(world);  // the query must see everything drawn before it
      visible = wait_result(issue_query(n, h)) > threshold_samples_;
    }
    if (!visible) continue;
    if (h.is_leaf(n)) {
      render_leaf(n, h);
    } else {
      push_children(n, h);
    }
  }
  flush_renders(world);
}

void Culler::run_chc(ecs::World& world, const spatial::SceneHierarchy& h) {
  // Bittner et al. 2004, Fig. 4. Previously visible interior nodes are opened without a query; every
  // other node in the frustum is queried, and a query's result decides its node's traversal when it
  // arrives. Visible leaves are drawn at once (batched until the next query), so that later queries
  // test against their depth; their own queries tell the next frame whether they are still visible.
  auto traverse = [&](spatial::NodeId n) {
    if (h.is_leaf(n)) {
      render_leaf(n, h);
    } else {
      push_children(n, h);
    }
  };
  auto pull_up = [&](spatial::NodeId n) {
    // Visibility propagates to the ancestors; the hierarchy has no parent links in its traversal API,
    // so the parent chain is kept while descending (parent_ below).
    while (n != spatial::kNullNode && !state(n).visible) {
      state(n).visible = true;
      n = parent_[n];
    }
  };
  if (parent_.size() < nodes_.size()) parent_.resize(nodes_.size(), spatial::kNullNode);
  parent_[h.root()] = spatial::kNullNode;
  heap_.push(QueueEntry{0.0f, h.root()});
  while (!heap_.empty() || query_head_ < query_fifo_.size()) {
    // Handle the results that are ready, or wait for one when there is nothing else to do.
    while (query_head_ < query_fifo_.size()) {
      const Pending p = query_fifo_[query_head_];
      std::uint64_t samples = 0;
      if (!queries_.poll(p.query, samples)) {
        if (!heap_.empty()) break;
        samples = wait_result(p.query);
      } else {
        queries_.release(p.query);
      }
      ++query_head_;
      if (samples > threshold_samples_) {
        pull_up(p.node);
        traverse(p.node);
      }
    }
    if (heap_.empty()) continue;
    const spatial::NodeId n = heap_.top().node;
    heap_.pop();
    if (n != h.root() && !in_frustum(n, h)) continue;
    ++stats_.nodes_traversed;
    for (spatial::NodeId c : h.children(n)) parent_[c] = n;
    NodeState& s = state(n);
    if (s.generation != h.generation(n)) {  // first sight of this node: it starts as visible
      s = NodeState{};
      s.generation = h.generation(n);
      s.last_visited = frame_ - 1;
    }
    const bool was_visible = s.visible && s.last_visited == frame_ - 1;
    const bool leaf_or_was_invisible = !was_visible || h.is_leaf(n);
    s.visible = false;
    s.last_visited = frame_;
    if (n == h.root() || camera_inside(n, h)) {
      // No trustworthy query: treat as visible now (and for the next frame).
      pull_up(n);
      traverse(n);
      continue;
    }
    if (leaf_or_was_invisible) {
      flush_renders(world);
      query_fifo_.push_back(Pending{n, issue_query(n, h)});
    }
    if (was_visible) traverse(n);
  }
  flush_renders(world);
}

void Culler::run_oracle(ecs::World& world, const std::function<void()>& bind_target) {
  // The exact visible set: every culled entity that covers at least one pixel of an id render of the
  // whole scene (occluders included). This is off the clock: the caller's frame time counts only the
  // drawing of the set.
  renderer_.render_ids(world, view_, id_target_, true, id_pixels_);
  world.view<render::Renderable, scene::Visibility>().each(
      [&](ecs::Entity e, const render::Renderable&, scene::Visibility&) {
        const std::uint32_t id = e.index() + 1;
        if (id < id_pixels_.size() && id_pixels_[id] > 0) mark_visible(e);
      });
  bind_target();
}

CullStats Culler::cull(ecs::World& world, const spatial::SceneHierarchy& hierarchy,
                       const render::CameraView& view, const std::function<void()>& bind_target) {
  const auto t0 = Clock::now();
  stats_ = CullStats{};
  prepare(world, hierarchy, view);
  double off_clock_ms = 0.0;
  if (params_.algorithm == Algorithm::oracle) {
    const auto t_id = Clock::now();
    run_oracle(world, bind_target);
    off_clock_ms = ms_since(t_id);
  }
  renderer_.begin_frame(view);
  const bool occlusion = params_.algorithm == Algorithm::stop_and_wait || params_.algorithm == Algorithm::chc;
  if (occlusion && !always_drawn_.empty())
    renderer_.draw_depth(world, view, always_drawn_);  // occluders first
  switch (params_.algorithm) {
    case Algorithm::none:
      run_none();
      break;
    case Algorithm::vfc:
      run_vfc(hierarchy);
      break;
    case Algorithm::stop_and_wait:
      run_stop_and_wait(world, hierarchy);
      break;
    case Algorithm::chc:
      run_chc(world, hierarchy);
      break;
    case Algorithm::oracle:
      break;
  }
  // Publish the decisions to the renderer.
  world.view<render::Renderable, scene::Visibility>().each(
      [&](ecs::Entity e, const render::Renderable&, scene::Visibility& v) {
        const std::uint32_t i = e.index();
        v.visible = i < visible_.size() && visible_[i];
      });
  device_.set_state(true, true, true, true);
  ++frame_;
  stats_.cull_ms = ms_since(t0) - stats_.wait_ms - off_clock_ms;
  return stats_;
}

void add_visibility_systems(ecs::World& world, Culler& culler, render::Renderer& renderer,
                            spatial::SceneHierarchy& hierarchy, spatial::SpatialUpdate& spatial_update,
                            int width, int height, std::function<void()> bind_target, CullStats& stats) {
  ecs::Schedule& s = world.schedule();
  (void)s.add<spatial::WorldBounds>(
      "world_bounds", ecs::Phase::late_update,
      [&renderer](ecs::World& w, const ecs::FrameTime&) { update_world_bounds(w, renderer); });
  // No required components: it must also run on the frame the last car is removed, to drop its proxy.
  (void)s.add("spatial_update", ecs::Phase::late_update,
              [&spatial_update](ecs::World& w, const ecs::FrameTime& t) { spatial_update(w, t); });
  (void)s.add<render::ActiveCamera>(
      "visibility", ecs::Phase::visibility,
      [&culler, &renderer, &hierarchy, width, height, bind = std::move(bind_target), &stats](
          ecs::World& w, const ecs::FrameTime&) {
        render::CameraView view;
        if (!renderer.camera_view(w, width, height, view)) return;
        bind();
        stats = culler.cull(w, hierarchy, view, bind);
      });
}

math::Aabb world_bounds_of(const render::Renderer& renderer, const scene::Transform& t,
                           const render::Renderable& r) {
  const render::RenderModel* m = renderer.model(r.model);
  if (!m || m->bounds.empty()) return math::Aabb{};
  // The model box under rotation and scale (Arvo), offset in double and rounded outward to float so the
  // float box still holds the object far from the origin (floats are 6 cm apart at 1e6 m).
  const glm::mat4 rs = glm::scale(glm::mat4_cast(t.rotation), t.scale);
  const math::Aabb local = math::transform(m->bounds, rs);
  const double lo[3] = {t.position.x + local.min.x, t.position.y + local.min.y, t.position.z + local.min.z};
  const double hi[3] = {t.position.x + local.max.x, t.position.y + local.max.y, t.position.z + local.max.z};
  const math::Aabb b = spatial::outward_box(lo, hi);
  return b;
}

void update_world_bounds(ecs::World& world, const render::Renderer& renderer, bool dynamic_only) {
  world.view<scene::Transform, render::Renderable, spatial::WorldBounds>().each(
      [&](ecs::Entity e, const scene::Transform& t, const render::Renderable& r, spatial::WorldBounds& wb) {
        if (dynamic_only && !world.has<spatial::Dynamic>(e)) return;
        const math::Aabb b = world_bounds_of(renderer, t, r);
        if (!b.empty()) wb.box = b;
      });
}

}  // namespace cw::visibility
