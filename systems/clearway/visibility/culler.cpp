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

void Culler::pull_up(spatial::NodeId n) {
  // Visibility propagates to the ancestors; the hierarchy has no parent links in its traversal API,
  // so the parent chain is kept while descending (parent_).
  while (n != spatial::kNullNode && !state(n).visible) {
    state(n).visible = true;
    n = parent_[n];
  }
}

void Culler::traverse(spatial::NodeId n, const spatial::SceneHierarchy& h) {
  if (h.is_leaf(n)) {
    render_leaf(n, h);
  } else {
    push_children(n, h);
  }
}

void Culler::run_none() {
  for (std::size_t i = 0; i < culled_.size(); ++i) {
    if (culled_[i] && !visible_[i] && !(i < dropped_.size() && dropped_[i])) {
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
    if (culled(n, h)) continue;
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
    if (culled(n, h)) continue;
    ++stats_.nodes_traversed;
    bool visible = n == h.root() || camera_inside(n, h);
    if (!visible) {
      flush_renders(world);  // the query must see everything drawn before it
      visible = wait_result(issue_query(n, h)) > threshold_of(n, h);
    }
    if (!visible) continue;
    traverse(n, h);
  }
  flush_renders(world);
}

void Culler::run_chc(ecs::World& world, const spatial::SceneHierarchy& h) {
  // Bittner et al. 2004, Fig. 4. Previously visible interior nodes are opened without a query; every
  // other node in the frustum is queried, and a query's result decides its node's traversal when it
  // arrives. Visible leaves are drawn at once (batched until the next query), so that later queries
  // test against their depth; their own queries tell the next frame whether they are still visible.
  parent_[h.root()] = spatial::kNullNode;
  heap_.push(QueueEntry{0.0f, h.root()});
  while (!heap_.empty() || query_head_ < query_fifo_.size()) {
    // Handle the results that are ready, or wait for one when there is nothing else to do.
    while (query_head_ < query_fifo_.size()) {
      const Pending p = query_fifo_[query_head_];
      std::uint64_t samples = 0;
      if (!poll(p.query, samples)) {
        if (!heap_.empty()) break;
        samples = wait_result(p.query);
      } else {
        queries_.release(p.query);
      }
      ++query_head_;
      if (samples > p.threshold) {
        const spatial::NodeId node = group_nodes_[p.first];
        pull_up(node);
        traverse(node, h);
      }
    }
    if (heap_.empty()) continue;
    const spatial::NodeId n = heap_.top().node;
    heap_.pop();
    if (culled(n, h)) continue;
    ++stats_.nodes_traversed;
    refresh(n, h);
    NodeState& s = state(n);
    const bool was_visible = s.visible && s.last_visited == frame_ - 1;
    const bool leaf_or_was_invisible = !was_visible || h.is_leaf(n);
    s.visible = false;
    s.last_visited = frame_;
    if (n == h.root() || camera_inside(n, h)) {
      // No trustworthy query: treat as visible now (and for the next frame).
      pull_up(n);
      traverse(n, h);
      continue;
    }
    if (leaf_or_was_invisible) {
      flush_renders(world);
      const auto first = static_cast<std::uint32_t>(group_nodes_.size());
      group_nodes_.push_back(n);
      query_fifo_.push_back(Pending{issue_query(n, h), first, 1, threshold_of(n, h), false});
    }
    if (was_visible) traverse(n, h);
  }
  flush_renders(world);
}

namespace {

// MinSG's keep-probability of a node that has been invisible for `age` frames (DESIGN.md §4):
// pKeep = 0.99 − 0.7·e^(−age).
float keep_probability(int age) {
  return 0.99f - 0.7f * std::exp(-static_cast<float>(age));
}

}  // namespace

void Culler::issue_invisible_batch(ecs::World& world, const spatial::SceneHierarchy& h, bool multiqueries) {
  // Mattausch et al. 2008, §4.2–4.3. The batch of previously invisible nodes is queried at once, after
  // the visible geometry gathered so far has been drawn. With multiqueries, nodes are ranked by how
  // likely they are to stay invisible and grouped greedily: a group of k nodes that all stay invisible
  // with probability P costs 1 + (1 − P)·k queries on average (one, plus k single re-queries when it
  // fails), and a group grows while k / (1 + (1 − P)·k), the queries saved per query issued, grows.
  if (i_queue_.empty()) return;
  flush_renders(world);
  if (multiqueries) {
    std::stable_sort(i_queue_.begin(), i_queue_.end(), [&](spatial::NodeId a, spatial::NodeId b) {
      return state(a).invisible_for > state(b).invisible_for;
    });
  }
  box_cpu_.clear();
  std::vector<QueryGroup>& groups = groups_;
  groups.clear();
  std::size_t i = 0;
  while (i < i_queue_.size()) {
    QueryGroup g{static_cast<std::uint32_t>(group_nodes_.size()), 0,
                 static_cast<std::uint32_t>(box_cpu_.size()), 0, ~std::uint64_t{0}};
    double p_all = 1.0, best = 0.0;
    while (i < i_queue_.size()) {
      const spatial::NodeId n = i_queue_[i];
      if (g.nodes > 0) {
        if (!multiqueries || static_cast<int>(g.nodes) >= params_.max_multiquery) break;
        const double p = p_all * keep_probability(state(n).invisible_for);
        const double k = g.nodes + 1.0;
        if (k / (1.0 + (1.0 - p) * k) <= best) break;
      }
      p_all *= keep_probability(state(n).invisible_for);
      const double k = g.nodes + 1.0;
      best = k / (1.0 + (1.0 - p_all) * k);
      group_nodes_.push_back(n);
      add_query_boxes(n, h, params_.tight_bounds);
      g.threshold = std::min(g.threshold, threshold_of(n, h));
      ++g.nodes;
      ++i;
    }
    g.boxes = static_cast<std::uint32_t>(box_cpu_.size()) - g.first_box;
    groups.push_back(g);
  }
  i_queue_.clear();
  const std::uint32_t base = upload_query_boxes();
  for (const QueryGroup& g : groups) {
    if (g.nodes > 1) ++stats_.multiqueries;
    query_fifo_.push_back(
        Pending{submit_query(base + g.first_box, g.boxes), g.first_node, g.nodes, g.threshold, false});
  }
}

void Culler::issue_visible_batch(ecs::World& world, const spatial::SceneHierarchy& h) {
  // Re-queries of visible leaves that are due (every n_av frames); they were drawn when traversed, so
  // their answers only decide the next frame.
  if (v_queue_.empty()) return;
  flush_renders(world);
  box_cpu_.clear();
  const auto first_node = static_cast<std::uint32_t>(group_nodes_.size());
  for (spatial::NodeId n : v_queue_) {
    group_nodes_.push_back(n);
    add_query_boxes(n, h, false);
  }
  const std::uint32_t base = upload_query_boxes();
  for (std::size_t k = 0; k < v_queue_.size(); ++k) {
    const spatial::NodeId n = v_queue_[k];
    query_fifo_.push_back(Pending{submit_query(base + static_cast<std::uint32_t>(k), 1),
                                  first_node + static_cast<std::uint32_t>(k), 1, threshold_of(n, h), true});
  }
  v_queue_.clear();
}

void Culler::handle_result(const Pending& p, std::uint64_t samples, ecs::World& world,
                           const spatial::SceneHierarchy& h) {
  (void)world;
  const bool visible = samples > p.threshold;
  if (p.count > 1) {
    // A multiquery that saw something: its nodes are queried one by one (§4.3).
    if (visible) {
      for (std::uint32_t k = 0; k < p.count; ++k) i_queue_.push_back(group_nodes_[p.first + k]);
      issue_invisible_batch(world, h, false);
    } else {
      for (std::uint32_t k = 0; k < p.count; ++k) {
        NodeState& s = state(group_nodes_[p.first + k]);
        if (s.invisible_for < 0xFFFF) ++s.invisible_for;
      }
    }
    return;
  }
  const spatial::NodeId n = group_nodes_[p.first];
  NodeState& s = state(n);
  if (!visible) {
    if (s.invisible_for < 0xFFFF) ++s.invisible_for;
    return;
  }
  s.invisible_for = 0;
  if (h.is_leaf(n)) s.next_query = frame_ + static_cast<std::uint32_t>(n_av_);
  pull_up(n);
  if (!p.visible_check) traverse(n, h);
}

void Culler::run_chcpp(ecs::World& world, const spatial::SceneHierarchy& h) {
  // Mattausch, Bittner & Wimmer 2008 (CHC++), Fig. 3: a front-to-back traversal that queues previously
  // invisible nodes (i-queue, sent in batches of b with multiqueries) and visible leaves due for a
  // re-query (v-queue, sent whenever the traversal would otherwise wait); visible leaves not due are
  // assumed visible and drawn without a query.
  parent_[h.root()] = spatial::kNullNode;
  heap_.push(QueueEntry{0.0f, h.root()});
  const std::size_t batch = static_cast<std::size_t>(std::max(1, params_.batch_size));
  while (!heap_.empty() || query_head_ < query_fifo_.size() || !i_queue_.empty() || !v_queue_.empty()) {
    while (query_head_ < query_fifo_.size()) {
      const Pending p = query_fifo_[query_head_];
      std::uint64_t samples = 0;
      if (!poll(p.query, samples)) {
        if (!heap_.empty()) break;
        // Nothing to traverse: fill the wait with the queued queries before blocking (§4.4).
        if (!i_queue_.empty()) {
          issue_invisible_batch(world, h, params_.multiqueries);
          continue;
        }
        if (!v_queue_.empty()) {
          issue_visible_batch(world, h);
          continue;
        }
        samples = wait_result(p.query);
      } else {
        queries_.release(p.query);
      }
      ++query_head_;
      handle_result(p, samples, world, h);
    }
    if (heap_.empty()) {
      issue_invisible_batch(world, h, params_.multiqueries);
      issue_visible_batch(world, h);
      continue;
    }
    const spatial::NodeId n = heap_.top().node;
    heap_.pop();
    if (culled(n, h)) continue;
    ++stats_.nodes_traversed;
    refresh(n, h);
    NodeState& s = state(n);
    const bool was_visible = s.visible && s.last_visited == frame_ - 1;
    s.visible = false;
    s.last_visited = frame_;
    if (n == h.root() || camera_inside(n, h)) {
      pull_up(n);
      traverse(n, h);
      continue;
    }
    if (!was_visible) {
      i_queue_.push_back(n);
      if (i_queue_.size() >= batch) issue_invisible_batch(world, h, params_.multiqueries);
      continue;
    }
    if (h.is_leaf(n)) {
      if (s.next_query == 0) {
        // First frame visible: a random first offset in [1, n_av] spreads the re-queries of nodes
        // that became visible together over the next frames (§4.4). A hash keeps it deterministic.
        const std::uint32_t hsh = (n * 2654435761u) ^ (s.generation * 40503u);
        s.next_query = frame_ + 1 + hsh % static_cast<std::uint32_t>(n_av_);
      }
      if (frame_ >= s.next_query) {
        s.next_query = frame_ + static_cast<std::uint32_t>(n_av_);
        v_queue_.push_back(n);  // its answer decides the next frame; until then it is not visible
        if (v_queue_.size() >= batch) issue_visible_batch(world, h);
      } else {
        pull_up(n);  // assumed visible for this and the next frame
      }
      render_leaf(n, h);
    } else {
      traverse(n, h);  // a previously visible interior node: opened without a query
    }
  }
  flush_renders(world);
}

void Culler::run_oracle(ecs::World& world, const std::function<void()>& bind_target) {
  // The exact visible set: every culled entity that covers at least one pixel of an id render of the
  // whole scene (occluders included); with threshold_px > 0, only those covering more than that many
  // pixels, the fastest any culler could draw the frame at that error. This is off the clock: the caller's frame time counts only the
  // drawing of the set.
  renderer_.render_ids(world, view_, id_target_, true, id_pixels_);
  world.view<render::Renderable, scene::Visibility>().each(
      [&](ecs::Entity e, const render::Renderable&, scene::Visibility&) {
        const std::uint32_t id = e.index() + 1;
        if (id < id_pixels_.size() && id_pixels_[id] > threshold_samples_) mark_visible(e);
      });
  bind_target();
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

ecs::Status add_world_bounds_system(ecs::World& world, const render::Renderer& renderer) {
  return world.schedule().add<spatial::WorldBounds>(
      "world_bounds", ecs::Phase::late_update,
      [&renderer](ecs::World& w, const ecs::FrameTime&) { update_world_bounds(w, renderer); });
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
  if (ecs::Status st = add_world_bounds_system(world, renderer); !st) return st;
  if (ecs::Status st = spatial::add_spatial_update_system(world, spatial_update); !st) return st;
  return add_visibility_system(world, culler, renderer, hierarchy, width, height, std::move(bind_target), stats);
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
