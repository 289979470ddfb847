// The visibility system: decides each frame which renderables the renderer may draw.
//
// Which entities it culls: those with render::Renderable and scene::Visibility that are leaves of the
// spatial::SceneHierarchy. Renderables without a Visibility component (a sky, a ground plane) are always
// drawn and, for the occlusion algorithms, drawn first as occluders.
//
// Algorithms (algorithm.hpp): none, vfc, stop-and-wait, chc (Bittner et al. 2004), chc++ (Mattausch et
// al. 2008: queues, batches, multiqueries, n_av re-queries, tight bounds) and adaptive (Mokhtar 2013:
// chc++ or chc with look-ahead distance culling, cascaded thresholds, a frame-budget controller and a
// speed-aware n_av; adaptive.hpp), and the oracle.
//
// A frame, for the target that is bound:
//   cull()    clears colour and depth, runs the chosen algorithm and writes every culled entity's
//             Visibility. The occlusion-query algorithms draw the visible set as the traversal finds it
//             (shaded, Renderer::draw_shaded; or depth only with shade_in_traversal = false), so later
//             queries test against a filled depth buffer;
//   the render system then shades the rest of the visible set from visible_list() (everything, for the
//             algorithms without queries) and skips what is already shaded.
//
// Pitfalls handled (DESIGN.md §4): a node whose box the camera is inside, or that the near plane cuts,
// is treated as visible without a query (its query would return 0); queries run with colour and depth
// writes off, depth test on and back faces culled, over closed, non-degenerate boxes; a pixel threshold
// is scaled by the MSAA sample count; results are polled at the head of the query queue only, and only
// stop-and-wait blocks on GL_QUERY_RESULT (CHC blocks only when it has nothing else to do); a node seen
// for the first time (or a recycled dynamic node, told by its generation) starts as visible; moving cars
// are queried with this frame's box, since the hierarchy is refitted before cull().
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <queue>
#include <span>
#include <string>
#include <vector>

#include "clearway/ecs/entity.hpp"
#include "clearway/gfx/device.hpp"
#include "clearway/gfx/query_pool.hpp"
#include "clearway/render/renderer.hpp"
#include "clearway/spatial/scene_hierarchy.hpp"
#include "clearway/spatial/spatial_update.hpp"
#include "clearway/visibility/adaptive.hpp"
#include "clearway/visibility/algorithm.hpp"

namespace cw::ecs {
class World;
}
namespace cw::scene {
struct Transform;
}
namespace cw::render {
struct Renderable;
}

namespace cw::visibility {

struct CullParams {
  Algorithm algorithm = Algorithm::chcpp;
  float threshold_px = 0.0f;  // a node is visible when its query (the oracle: its id count) passes more
                              // than this many pixels
  int msaa_samples = 1;       // GL_SAMPLES_PASSED counts samples: every threshold is scaled by this

  // CHC++ (Mattausch, Bittner & Wimmer 2008), also the base of `adaptive`. Defaults are the paper's.
  int batch_size = 50;       // b: previously invisible nodes gathered before their queries go out
  int visible_interval = 5;  // n_av: a visible leaf is assumed visible this many frames between queries
  bool multiqueries = true;  // group invisible nodes into one query, ranked by keep-probability
  int max_multiquery = 32;   // nodes in one multiquery at most
  bool tight_bounds = true;  // query interior nodes with their children's boxes ...
  float tight_bounds_ratio = 1.4f;  // ... while the children's surface area stays ≤ this × the parent's

  // adaptive (Mokhtar 2013) and its extensions; each part switches on and off on its own.
  bool adaptive_on_chcpp = true;  // false: adaptive runs on CHC instead
  Lookahead lookahead;
  Cascade cascade;
  bool budget = false;  // the frame-budget controller (BudgetController) moves level and look-ahead
  BudgetController::Config budget_config;
  bool speed_aware_interval = true;  // n_av shrinks with the ego car's speed and yaw rate

  // The visible set found during an occlusion traversal is shaded at once, front to back (true), or
  // only laid into depth and shaded by the render system afterwards (false: a depth pre-pass, which
  // draws the visible geometry twice but shades each pixel once).
  bool shade_in_traversal = true;

  // A camera that moves further than this in one frame has teleported: temporal coherence is reset.
  double teleport_m = 100.0;
};

// What the ego car does this frame, for the adaptive parts: m/s and rad/s.
struct EgoMotion {
  double speed_mps = 0.0;
  double yaw_rate_rps = 0.0;
};

// Per-frame metrics (DESIGN.md §5). Times are CPU milliseconds.
struct CullStats {
  std::uint32_t queries = 0;
  std::uint32_t nodes_traversed = 0;
  std::uint32_t rendered_objects = 0;  // culled entities marked visible this frame
  std::uint32_t candidates = 0;        // culled entities in the hierarchy
  double cull_ms = 0.0;                // time in cull(), less wait_ms, depth_pass_ms, lod_ms and off_clock_ms
  double wait_ms = 0.0;                // time blocked on query results
  // The part of cull_ms spent inside the GL calls that issue the queries (the proxy boxes' upload and
  // the query state, begin, draw the proxy boxes, end). On llvmpipe the proxy's vertex and binning work runs inside the draw call on this thread, so
  // this is most of cull_ms there; on a GPU it is the driver's few µs per query.
  double query_submit_ms = 0.0;
  // The part of cull_ms inside the polls of query results (GL_QUERY_RESULT_AVAILABLE), which on llvmpipe
  // flush the commands queued before them. cull_ms less both is the culler's own work.
  double query_read_ms = 0.0;
  double off_clock_ms = 0.0;   // the oracle's id pass: not part of its frame time
  double lod_ms = 0.0;         // the renderer's LOD selection for every renderable (select_lods)
  double depth_pass_ms = 0.0;  // drawing the visible set during the traversal (shaded, or into
                               // depth only): that is rendering (the GPU's vertex work, on
                               // llvmpipe done in the draw call), so it is not counted in cull_ms
  // The adaptive state this frame (0 when not adaptive).
  double lookahead_m = 0.0;  // d(v) after the budget controller's scale; 0 = no distance culling
  int threshold_level = 0;
  int visible_interval = 0;        // n_av used this frame (CHC++ and adaptive)
  std::uint32_t multiqueries = 0;  // queries that covered more than one node
  bool coherence_reset = false;    // the camera teleported (or the caller reset) before this frame
};

class Culler {
 public:
  Culler(gfx::Device& device, render::Renderer& renderer) : device_(device), renderer_(renderer) {}
  ~Culler();
  Culler(const Culler&) = delete;
  Culler& operator=(const Culler&) = delete;

  // Builds the query program and box mesh, and (for the oracle) an id target of width × height px.
  // Errc::unavailable when the device refuses one of them.
  Status init(int width, int height);

  CullParams& params() { return params_; }
  // The ego car's motion for this frame (look-ahead distance, speed-aware n_av).
  void set_motion(const EgoMotion& m) { motion_ = m; }
  // The measured time of the previous frame, for the budget controller. Without it, the controller
  // uses the wall time between the starts of consecutive cull() calls.
  void report_frame_ms(double ms) { reported_frame_ms_ = ms; }
  const BudgetController& budget() const { return budget_; }

  // The renderables the latest cull() marked visible, and those without Visibility (always drawn): what
  // the render system shades (render::add_render_system's `visible`).
  const std::vector<ecs::Entity>& visible_list() const { return visible_list_; }

  // Runs one frame. `bind_target` rebinds the frame's target (the oracle renders ids elsewhere first).
  CullStats cull(ecs::World& world, const spatial::SceneHierarchy& hierarchy, const render::CameraView& view,
                 const std::function<void()>& bind_target);

  // Forgets all temporal coherence (after a camera teleport): every node starts as visible again.
  void reset_coherence();

  // Fault injection for the metrics' positive controls: from the next cull() on, these entities are
  // never marked visible, whatever the algorithm finds, as a broken culler would miss them. An empty
  // list ends it.
  void inject_dropped(std::span<const ecs::Entity> entities);

  // How the latest cull() left node n, for the culling view: outside the frustum or beyond the
  // look-ahead distance (culled), visited and found occluded, visited and visible, or not reached
  // (below a culled or occluded node, or not traversed by this algorithm).
  enum class NodeLook : std::uint8_t { not_reached, culled, occluded, visible };
  NodeLook node_look(spatial::NodeId n, const spatial::SceneHierarchy& h) const;

 private:
  struct NodeState {
    std::uint32_t generation = 0xFFFFFFFFu;  // of the hierarchy node this state belongs to
    std::uint32_t last_visited = 0;          // frame number
    std::uint32_t last_rendered = 0;         // frame number (a leaf is drawn once per frame)
    std::uint32_t next_query = 0;            // CHC++: frame at which a visible leaf is queried again
    std::uint16_t invisible_for = 0;         // CHC++: consecutive frames found invisible (the age)
    bool visible = true;
  };
  struct QueueEntry {
    float distance;  // m², from the eye to the box
    spatial::NodeId node;
    bool operator>(const QueueEntry& o) const {
      return distance > o.distance || (distance == o.distance && node > o.node);
    }
  };
  // A query in flight: `count` nodes starting at `first` in group_nodes_ (1 for a plain query).
  struct Pending {
    gfx::QueryId query;
    std::uint32_t first;
    std::uint32_t count;
    std::uint64_t threshold;  // samples; the smallest over the group's nodes
    bool visible_check;       // CHC++ re-query of a visible leaf (already drawn)
  };

  struct QueryGroup {  // one query of an invisible batch, before it is submitted
    std::uint32_t first_node, nodes, first_box, boxes;
    std::uint64_t threshold;
  };

  void prepare(ecs::World& world, const spatial::SceneHierarchy& h, const render::CameraView& view);
  void prepare_adaptive();
  NodeState& state(spatial::NodeId n);
  void refresh(spatial::NodeId n, const spatial::SceneHierarchy& h);
  bool in_frustum(spatial::NodeId n, const spatial::SceneHierarchy& h) const;
  bool culled(spatial::NodeId n, const spatial::SceneHierarchy& h) const;  // frustum and look-ahead
  bool camera_inside(spatial::NodeId n, const spatial::SceneHierarchy& h) const;
  float distance2(spatial::NodeId n, const spatial::SceneHierarchy& h) const;
  std::uint64_t threshold_of(spatial::NodeId n, const spatial::SceneHierarchy& h) const;
  void push_children(spatial::NodeId n, const spatial::SceneHierarchy& h);
  void add_query_boxes(spatial::NodeId n, const spatial::SceneHierarchy& h, bool tight);
  std::uint32_t upload_query_boxes();  // box_cpu_ → GPU; returns the first slot; sets the query state
  gfx::QueryId submit_query(std::uint32_t first_slot, std::uint32_t boxes);
  gfx::QueryId issue_query(spatial::NodeId n, const spatial::SceneHierarchy& h);
  std::uint64_t wait_result(gfx::QueryId q);
  bool poll(gfx::QueryId q, std::uint64_t& samples);  // queries_.poll, timed into query_read_ms
  void render_leaf(spatial::NodeId n, const spatial::SceneHierarchy& h);
  void flush_renders(ecs::World& world);
  bool mark_visible(ecs::Entity e);  // false if it was already visible, not culled, or dropped
  void pull_up(spatial::NodeId n);
  void traverse(spatial::NodeId n, const spatial::SceneHierarchy& h);
  // Queries the i-queue; `multiqueries` off sends one query per node (a failed multiquery's re-queries).
  void issue_invisible_batch(ecs::World& world, const spatial::SceneHierarchy& h, bool multiqueries);
  void issue_visible_batch(ecs::World& world, const spatial::SceneHierarchy& h);
  void handle_result(const Pending& p, std::uint64_t samples, ecs::World& world,
                     const spatial::SceneHierarchy& h);

  void run_none();
  void run_vfc(const spatial::SceneHierarchy& h);
  void run_stop_and_wait(ecs::World& world, const spatial::SceneHierarchy& h);
  void run_chc(ecs::World& world, const spatial::SceneHierarchy& h);
  void run_chcpp(ecs::World& world, const spatial::SceneHierarchy& h);
  void run_oracle(ecs::World& world, const std::function<void()>& bind_target);

  gfx::Device& device_;
  render::Renderer& renderer_;
  gfx::QueryPool queries_;
  gfx::ProgramId query_program_;
  gfx::MeshId box_mesh_;
  gfx::BufferId box_instances_;
  gfx::TargetId id_target_;
  int loc_view_proj_ = -1;
  CullParams params_;
  CullStats stats_;
  EgoMotion motion_;
  BudgetController budget_;
  double reported_frame_ms_ = -1.0;
  bool have_last_start_ = false;
  std::chrono::steady_clock::time_point last_start_;
  render::CameraView view_;
  glm::dvec3 last_eye_{0.0};
  bool have_last_eye_ = false;
  glm::vec4 planes_[6];  // camera-relative, normals pointing inside
  std::uint32_t frame_ = 1;
  std::uint64_t threshold_samples_ = 0;
  bool adaptive_ = false;    // this frame runs the adaptive parts
  double lookahead2_ = 0.0;  // m², 0 = no look-ahead culling
  int n_av_ = 1;
  Cascade active_cascade_;  // the cascade this frame (the budget controller may raise the level)
  float focal_px_ = 1.0f;
  std::uint32_t box_capacity_ = 0;
  std::uint32_t box_slot_ = 0;  // next free instance slot of box_instances_ this frame
  float proxy_slope_ = 0.0f;    // m of query-proxy growth per m of distance

  std::vector<NodeState> nodes_;
  std::vector<ecs::Entity> pending_;       // visible leaves not yet drawn into depth
  std::vector<std::uint8_t> culled_;       // by entity index: 1 if it is a culled leaf this frame
  std::vector<std::uint8_t> visible_;      // by entity index: 1 if marked visible this frame
  std::vector<std::uint8_t> dropped_;      // by entity index: 1 if inject_dropped() named it
  std::vector<ecs::Entity> always_drawn_;  // renderables without Visibility
  std::vector<ecs::Entity> visible_list_;  // visible_list()
  std::vector<std::uint32_t> id_pixels_;
  std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<QueueEntry>> heap_;
  std::vector<Pending> query_fifo_;
  std::size_t query_head_ = 0;
  std::vector<spatial::NodeId> group_nodes_;  // nodes of the queries in flight, by Pending::first
  std::vector<QueryGroup> groups_;
  std::vector<gfx::Instance> box_cpu_;    // query boxes of the current batch
  std::vector<spatial::NodeId> i_queue_;  // CHC++: previously invisible nodes awaiting a query
  std::vector<spatial::NodeId> v_queue_;  // CHC++: visible leaves due for a re-query
  std::vector<spatial::NodeId> parent_;   // by node: the parent it was reached from this frame
  std::vector<spatial::NodeId> stack_;
  std::vector<spatial::NodeId> tight_;  // scratch for tight bounds
};

// "visibility" (phase visibility): culls from the active camera into the target that `bind_target` binds;
// the latest frame's metrics land in `stats`.
ecs::Status add_visibility_system(ecs::World& world, Culler& culler, render::Renderer& renderer,
                                  spatial::SceneHierarchy& hierarchy, int width, int height,
                                  std::function<void()> bind_target, CullStats& stats);
// Registers, in order, the systems that keep the hierarchy current and cull: "world_bounds"
// (spatial/world_bounds.hpp: the moving entities need LocalBounds) and
// "spatial_update" (phase late_update) and "visibility" (phase visibility), which culls from the active
// camera into the target that `bind_target` binds. Register the renderer with clear = false after it.
// The latest frame's metrics land in `stats`. Fails (naming the system) when one cannot be added.
ecs::Status add_visibility_systems(ecs::World& world, Culler& culler, render::Renderer& renderer,
                            spatial::SceneHierarchy& hierarchy, spatial::SpatialUpdate& spatial_update,
                            int width, int height, std::function<void()> bind_target, CullStats& stats);

// The world box of a renderable at its pose: the model's bounds under the entity's transform, rounded
// outward to float. Empty when the model has no bounds.
math::Aabb world_bounds_of(const render::Renderer& renderer, const scene::Transform& t,
                           const render::Renderable& r);

// Writes spatial::WorldBounds from world_bounds_of() for the entities with scene::Transform +
// render::Renderable + spatial::WorldBounds, by default only the moving ones (spatial::Dynamic): static
// boxes enter the static BVH once, in pre-processing, and must not change afterwards.
void update_world_bounds(ecs::World& world, const render::Renderer& renderer, bool dynamic_only = true);

}  // namespace cw::visibility
