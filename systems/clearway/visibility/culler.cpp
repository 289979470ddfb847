#include "clearway/visibility/culler.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <glm/gtc/matrix_transform.hpp>

#include "clearway/assets/mesh_data.hpp"
#include "clearway/ecs/world.hpp"
#include "clearway/math/aabb.hpp"
#include "clearway/render/components.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/spatial/components.hpp"
#include "clearway/spatial/world_bounds.hpp"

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
    case Algorithm::chcpp:
      return "chc++";
    case Algorithm::adaptive:
      return "adaptive";
    case Algorithm::oracle:
      return "oracle";
  }
  return "?";
}

const char* algorithm_names() {
  return "none, vfc, stop-and-wait, chc, chc++, adaptive or oracle";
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

Status Culler::init(int width, int height) {
  query_program_ = device_.create_program("occlusion query", embedded::scene_vert, kQueryFrag);
  if (!query_program_.valid()) return Status(Errc::unavailable, device_.last_error());
  loc_view_proj_ = device_.uniform(query_program_, "u_view_proj");
  const assets::MeshData box = assets::make_box(glm::vec3(0.5f));
  box_mesh_ = device_.create_mesh(box.vertices, box.indices);
  box_capacity_ = 1024;
  box_instances_ = device_.create_buffer(box_capacity_ * sizeof(gfx::Instance), nullptr, true);
  id_target_ = device_.create_target(width, height, gfx::TargetFormat::r32ui);
  if (!box_mesh_.valid() || !id_target_.valid()) return Status(Errc::unavailable, device_.last_error());
  return Status::ok();
}

void Culler::reset_coherence() {
  for (NodeState& s : nodes_) s = NodeState{};
  stats_.coherence_reset = true;
}

Culler::NodeState& Culler::state(spatial::NodeId n) {
  return nodes_[n];
}

void Culler::refresh(spatial::NodeId n, const spatial::SceneHierarchy& h) {
  NodeState& s = state(n);
  if (s.generation != h.generation(n)) {  // first sight of this node (or a recycled one): visible
    s = NodeState{};
    s.generation = h.generation(n);
    s.last_visited = frame_ - 1;
  }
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
  focal_px_ = std::max(0.5f * view.proj[1][1] * static_cast<float>(std::max(1, view.height)), 1.0f);
  proxy_slope_ = 2.0f * kSnapPx / focal_px_ + 1e-6f;  // + 1e-6: float rounding of corners

  // A teleported camera invalidates every node's history (DESIGN.md §4: temporal coherence).
  if (have_last_eye_ && glm::length(view.eye - last_eye_) > params_.teleport_m) reset_coherence();
  last_eye_ = view.eye;
  have_last_eye_ = true;

  // Per-node history: nodes new to us, or recycled by the dynamic tree, start as visible (last visited
  // in the previous frame), so they are drawn and queried rather than skipped.
  if (nodes_.size() < h.node_capacity()) nodes_.resize(h.node_capacity());
  if (parent_.size() < nodes_.size()) parent_.resize(nodes_.size(), spatial::kNullNode);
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
  group_nodes_.clear();
  i_queue_.clear();
  v_queue_.clear();
  box_slot_ = 0;
  while (!heap_.empty()) heap_.pop();
  prepare_adaptive();
}

void Culler::prepare_adaptive() {
  adaptive_ = params_.algorithm == Algorithm::adaptive;
  const bool chcpp = params_.algorithm == Algorithm::chcpp || (adaptive_ && params_.adaptive_on_chcpp);
  n_av_ = std::max(1, params_.visible_interval);
  if (adaptive_ && params_.speed_aware_interval)
    n_av_ = speed_aware_interval(n_av_, motion_.speed_mps, motion_.yaw_rate_rps);
  stats_.visible_interval = chcpp ? n_av_ : 0;

  // The budget controller sees the previous frame's time and picks this frame's setting.
  const auto now = Clock::now();
  double frame_ms = reported_frame_ms_;
  if (frame_ms < 0.0 && have_last_start_)
    frame_ms = std::chrono::duration<double, std::milli>(now - last_start_).count();
  last_start_ = now;
  have_last_start_ = true;
  reported_frame_ms_ = -1.0;
  BudgetController::Setting setting{params_.cascade.level, 1.0};
  if (adaptive_ && params_.budget) {
    if (budget_.config().budget_ms != params_.budget_config.budget_ms ||
        budget_.config().min_scale != params_.budget_config.min_scale)
      budget_ = BudgetController(params_.budget_config);
    setting = frame_ms >= 0.0 ? budget_.update(frame_ms) : budget_.setting();
  }
  active_cascade_ = params_.cascade;
  active_cascade_.level = setting.level;

  lookahead2_ = 0.0;
  stats_.lookahead_m = 0.0;
  stats_.threshold_level = adaptive_ && params_.cascade.enabled ? setting.level : 0;
  if (adaptive_ && params_.lookahead.enabled) {
    // Never nearer than the scene's fog allows at this level's contrast (adaptive.hpp); the fog itself
    // is read, never changed.
    const double d = effective_lookahead(params_.lookahead, motion_.speed_mps, renderer_.lighting().fog_distance_m,
                                         setting.level, setting.lookahead_scale);
    if (std::isfinite(d)) {
      lookahead2_ = d * d;
      stats_.lookahead_m = d;
    }
  }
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

bool Culler::culled(spatial::NodeId n, const spatial::SceneHierarchy& h) const {
  if (n == h.root()) return false;
  if (lookahead2_ > 0.0 && static_cast<double>(distance2(n, h)) > lookahead2_) return true;
  return !in_frustum(n, h);
}

Culler::NodeLook Culler::node_look(spatial::NodeId n, const spatial::SceneHierarchy& h) const {
  if (n >= nodes_.size() || nodes_[n].generation != h.generation(n)) return NodeLook::not_reached;
  if (culled(n, h)) return NodeLook::culled;
  const NodeState& s = nodes_[n];
  if (s.last_visited != frame_ - 1) return NodeLook::not_reached;  // frame_ counts on after each cull()
  return s.visible ? NodeLook::visible : NodeLook::occluded;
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

std::uint64_t Culler::threshold_of(spatial::NodeId n, const spatial::SceneHierarchy& h) const {
  if (!adaptive_ || !active_cascade_.enabled) return threshold_samples_;
  const double d = std::sqrt(static_cast<double>(distance2(n, h)));
  double projected_px = 0.0;
  if (active_cascade_.screen_relative) {
    // The box's bounding sphere projects to about π (f r / d)² pixels (f: focal length in px).
    const auto& b = h.box(n);
    const double r = 0.5 * glm::length(glm::dvec3(b.max.x - b.min.x, b.max.y - b.min.y, b.max.z - b.min.z));
    const double k = static_cast<double>(focal_px_) * r / std::max(d, static_cast<double>(view_.near_m));
    projected_px = std::numbers::pi * k * k;
  }
  const float px = band_threshold_px(active_cascade_, d, projected_px);
  return static_cast<std::uint64_t>(std::floor(px * static_cast<float>(std::max(1, params_.msaa_samples))));
}

void Culler::push_children(spatial::NodeId n, const spatial::SceneHierarchy& h) {
  for (spatial::NodeId c : h.children(n)) {
    parent_[c] = n;
    heap_.push(QueueEntry{distance2(c, h), c});
  }
}

void Culler::add_query_boxes(spatial::NodeId n, const spatial::SceneHierarchy& h, bool tight) {
  // Tight bounds (Mattausch et al. 2008, §4.5): an interior node is queried with its children's boxes,
  // and theirs, while their summed surface area stays within tight_bounds_ratio × the node's. Fewer
  // empty corners reach the rasteriser, so fewer false "visible" answers; the union still covers every
  // object below the node, so the test stays conservative.
  tight_.clear();
  tight_.push_back(n);
  if (tight && !h.is_leaf(n)) {
    constexpr std::size_t kMaxBoxes = 16;
    auto area = [&](spatial::NodeId x) {
      const auto& b = h.box(x);
      const glm::vec3 e = b.max - b.min;
      return e.x * e.y + e.y * e.z + e.z * e.x;
    };
    for (std::size_t i = 0; i < tight_.size();) {
      const spatial::NodeId x = tight_[i];
      if (h.is_leaf(x)) {
        ++i;
        continue;
      }
      float children_area = 0.0f;
      std::size_t count = 0;
      for (spatial::NodeId c : h.children(x)) {
        children_area += area(c);
        ++count;
      }
      if (count == 0 || children_area > params_.tight_bounds_ratio * area(x) ||
          tight_.size() - 1 + count > kMaxBoxes) {
        ++i;
        continue;
      }
      tight_[i] = tight_.back();
      tight_.pop_back();
      for (spatial::NodeId c : h.children(x)) tight_.push_back(c);
      // The children are examined in turn; tight_[i] is now a different box.
    }
  }
  for (spatial::NodeId x : tight_) {
    const auto& b = h.box(x);
    glm::vec3 lo(glm::dvec3(b.min.x, b.min.y, b.min.z) - view_.eye);
    glm::vec3 hi(glm::dvec3(b.max.x, b.max.y, b.max.z) - view_.eye);
    // Grow the proxy: rasterisers snap vertices to a sub-pixel grid (llvmpipe: 1/256 px), so a box that
    // matches an object's faces exactly (a box-shaped car), or lies within a snap of them, can lose the
    // one pixel a distant object covers. Two snaps of screen space at the box's distance, plus 1 mm for
    // the float rounding of camera-relative corners, keeps the proxy's coverage a superset of the
    // object's. A larger proxy only ever makes the test more conservative.
    const glm::vec3 far_corner = glm::max(glm::abs(lo), glm::abs(hi));
    const float reach = std::max({far_corner.x, far_corner.y, far_corner.z});  // ≥ distance along any axis
    const glm::vec3 margin(kProxyMargin + proxy_slope_ * reach);
    lo -= margin;
    hi += margin;
    const glm::vec3 extent = glm::max(hi - lo, glm::vec3(kMinExtent));
    const glm::mat4 model = glm::scale(glm::translate(glm::mat4(1.0f), 0.5f * (lo + hi)), extent);
    gfx::Instance inst{};
    std::copy(&model[0][0], &model[0][0] + 16, inst.model);
    box_cpu_.push_back(inst);
  }
}

std::uint32_t Culler::upload_query_boxes() {
  // GL calls that issue queries (the proxies' instance data and the query state): query_submit_ms.
  const auto t0 = Clock::now();
  const auto count = static_cast<std::uint32_t>(box_cpu_.size());
  if (box_slot_ + count > box_capacity_) {
    // The buffer is orphaned and grown; boxes already drawn this frame have been consumed by then.
    while (box_capacity_ < count) box_capacity_ *= 2;
    if (box_slot_ > 0) box_capacity_ *= 2;  // this frame needs more than one buffer's worth
    device_.reserve_buffer(box_instances_, box_capacity_ * sizeof(gfx::Instance));
    box_slot_ = 0;
  }
  const std::uint32_t first = box_slot_;
  if (count > 0)
    device_.update_buffer(box_instances_, first * sizeof(gfx::Instance), count * sizeof(gfx::Instance),
                          box_cpu_.data());
  box_slot_ += count;
  device_.set_state(false, false, true, true);
  device_.use_program(query_program_);
  device_.set_uniform(query_program_, loc_view_proj_, view_.view_proj);
  stats_.query_submit_ms += ms_since(t0);
  return first;
}

gfx::QueryId Culler::submit_query(std::uint32_t first_slot, std::uint32_t boxes) {
  const auto t0 = Clock::now();
  const gfx::QueryId q = queries_.acquire(gfx::QueryKind::samples_passed);
  queries_.begin(q);
  device_.draw_instanced(box_mesh_, box_instances_, first_slot, boxes);
  queries_.end(q);
  stats_.query_submit_ms += ms_since(t0);
  ++stats_.queries;
  return q;
}

gfx::QueryId Culler::issue_query(spatial::NodeId n, const spatial::SceneHierarchy& h) {
  box_cpu_.clear();
  add_query_boxes(n, h, false);
  const std::uint32_t first = upload_query_boxes();
  return submit_query(first, static_cast<std::uint32_t>(box_cpu_.size()));
}

bool Culler::poll(gfx::QueryId q, std::uint64_t& samples) {
  // A GL call on the queries (on llvmpipe a poll of a query not yet flushed starts the rasteriser):
  // timed apart from the culler's own work.
  const auto t0 = Clock::now();
  const bool ready = queries_.poll(q, samples);
  stats_.query_read_ms += ms_since(t0);
  return ready;
}

std::uint64_t Culler::wait_result(gfx::QueryId q) {
  std::uint64_t r = 0;
  const auto t0 = Clock::now();
  queries_.wait(q, r);
  stats_.wait_ms += ms_since(t0);
  queries_.release(q);
  return r;
}

bool Culler::mark_visible(ecs::Entity e) {
  const std::uint32_t i = e.index();
  if (i >= culled_.size() || !culled_[i] || visible_[i]) return false;
  if (i < dropped_.size() && dropped_[i]) return false;
  visible_[i] = 1;
  ++stats_.rendered_objects;
  return true;
}

void Culler::inject_dropped(std::span<const ecs::Entity> entities) {
  dropped_.clear();
  for (ecs::Entity e : entities) {
    if (e.index() >= dropped_.size()) dropped_.resize(e.index() + 1, 0);
    dropped_[e.index()] = 1;
  }
}

void Culler::render_leaf(spatial::NodeId n, const spatial::SceneHierarchy& h) {
  NodeState& s = state(n);
  if (s.last_rendered == frame_) return;
  s.last_rendered = frame_;
  const ecs::Entity e = h.entity(n);
  if (mark_visible(e)) pending_.push_back(e);
}

void Culler::flush_renders(ecs::World& world) {
  if (pending_.empty()) return;
  const auto t0 = Clock::now();
  if (params_.shade_in_traversal) {
    renderer_.draw_shaded(world, view_, pending_);
  } else {
    renderer_.draw_depth(world, view_, pending_);
  }
  stats_.depth_pass_ms += ms_since(t0);
  pending_.clear();
}

CullStats Culler::cull(ecs::World& world, const spatial::SceneHierarchy& hierarchy,
                       const render::CameraView& view, const std::function<void()>& bind_target) {
  const auto t0 = Clock::now();
  const bool was_reset = stats_.coherence_reset;
  stats_ = CullStats{};
  stats_.coherence_reset = was_reset;
  prepare(world, hierarchy, view);
  // Every renderable's LOD level, drawn or not (DESIGN.md §5): the renderer's work, timed apart.
  const auto t_lod = Clock::now();
  renderer_.select_lods(world, view);
  stats_.lod_ms = ms_since(t_lod);
  double off_clock_ms = 0.0;
  if (params_.algorithm == Algorithm::oracle) {
    const auto t_id = Clock::now();
    run_oracle(world, bind_target);
    off_clock_ms = ms_since(t_id);
    stats_.off_clock_ms = off_clock_ms;
  }
  renderer_.begin_frame(view);
  const bool occlusion = uses_queries(params_.algorithm);
  if (occlusion && !always_drawn_.empty()) {
    const auto t_depth = Clock::now();
    if (params_.shade_in_traversal) {  // occluders first
      renderer_.draw_shaded(world, view, always_drawn_);
    } else {
      renderer_.draw_depth(world, view, always_drawn_);
    }
    stats_.depth_pass_ms += ms_since(t_depth);
  }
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
    case Algorithm::chcpp:
      run_chcpp(world, hierarchy);
      break;
    case Algorithm::adaptive:
      if (params_.adaptive_on_chcpp) {
        run_chcpp(world, hierarchy);
      } else {
        run_chc(world, hierarchy);
      }
      break;
    case Algorithm::oracle:
      break;
  }
  // Publish the decisions: each Visibility, and the visible list the renderer shades from. The list is
  // in the order the renderer's own walk over (Transform, Renderable) meets them, so batching and draw
  // order are the same either way; renderables without Visibility are always drawn, after them.
  visible_list_.clear();
  world.view<scene::Transform, render::Renderable, scene::Visibility>().each(
      [&](ecs::Entity e, const scene::Transform&, const render::Renderable&, scene::Visibility& v) {
        const std::uint32_t i = e.index();
        v.visible = i < visible_.size() && visible_[i];
        if (v.visible) visible_list_.push_back(e);
      });
  visible_list_.insert(visible_list_.end(), always_drawn_.begin(), always_drawn_.end());
  device_.set_state(true, true, true, true);
  ++frame_;
  stats_.cull_ms = ms_since(t0) - stats_.wait_ms - off_clock_ms - stats_.depth_pass_ms - stats_.lod_ms;
  const CullStats out = stats_;
  stats_.coherence_reset = false;
  return out;
}

ecs::Status add_visibility_system(ecs::World& world, Culler& culler, render::Renderer& renderer,
                                  spatial::SceneHierarchy& hierarchy, int width, int height,
                                  std::function<void()> bind_target, CullStats& stats) {
  return world.schedule().add<render::ActiveCamera>(
      "visibility", ecs::Phase::visibility,
      [&culler, &renderer, &hierarchy, width, height, bind = std::move(bind_target), &stats](
          ecs::World& w, const ecs::FrameTime&) {
        render::CameraView view;
        if (!renderer.camera_view(w, width, height, view)) return;
        bind();
        stats = culler.cull(w, hierarchy, view, bind);
      });
}

ecs::Status add_visibility_systems(ecs::World& world, Culler& culler, render::Renderer& renderer,
                                   spatial::SceneHierarchy& hierarchy, spatial::SpatialUpdate& spatial_update,
                                   int width, int height, std::function<void()> bind_target, CullStats& stats) {
  if (ecs::Status st = spatial::add_world_bounds_system(world); !st) return st;
  if (ecs::Status st = spatial::add_spatial_update_system(world, spatial_update); !st) return st;
  return add_visibility_system(world, culler, renderer, hierarchy, width, height, std::move(bind_target), stats);
}

math::Aabb world_bounds_of(const render::Renderer& renderer, const scene::Transform& t,
                           const render::Renderable& r) {
  const render::RenderModel* m = renderer.model(r.model);
  return m ? spatial::world_box(t, m->bounds) : math::Aabb{};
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
