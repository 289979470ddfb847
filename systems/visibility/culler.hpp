// The visibility system: decides each frame which renderables the renderer may draw.
//
// Which entities it culls: those with render::Renderable and scene::Visibility that are leaves of the
// spatial::SceneHierarchy. Renderables without a Visibility component (a sky, a ground plane) are always
// drawn and, for the occlusion algorithms, laid into depth first as occluders.
//
// A frame, for the target that is bound:
//   cull()    clears colour and depth, runs the chosen algorithm, writes every culled entity's
//             Visibility, and for the occlusion-query algorithms leaves the depth of the visible set in
//             the depth buffer (CHC renders visible nodes during its traversal, so later queries test
//             against a filled depth buffer);
//   Renderer::render(world, view, /*clear=*/false) then shades exactly the visible set.
//
// Pitfalls handled (DESIGN.md §4): a node whose box the camera is inside, or that the near plane cuts,
// is treated as visible without a query (its query would return 0); queries run with colour and depth
// writes off, depth test on and back faces culled, over closed, non-degenerate boxes; a pixel threshold
// is scaled by the MSAA sample count; results are polled at the head of the query queue only, and only
// stop-and-wait blocks on GL_QUERY_RESULT (CHC blocks only when it has nothing else to do); a node seen
// for the first time (or a recycled dynamic node, told by its generation) starts as visible; moving cars
// are queried with this frame's box, since the hierarchy is refitted before cull().
#pragma once

#include <cstdint>
#include <functional>
#include <queue>
#include <string>
#include <vector>

#include "ecs/entity.hpp"
#include "gfx/device.hpp"
#include "gfx/query_pool.hpp"
#include "render/renderer.hpp"
#include "spatial/scene_hierarchy.hpp"
#include "spatial/spatial_update.hpp"
#include "visibility/algorithm.hpp"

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
  Algorithm algorithm = Algorithm::chc;
  float threshold_px = 0.0f;  // a node is visible when its query passes more than this many pixels
  int msaa_samples = 1;       // GL_SAMPLES_PASSED counts samples: the threshold is scaled by this
};

// Per-frame metrics (DESIGN.md §5). Times are CPU milliseconds.
struct CullStats {
  std::uint32_t queries = 0;
  std::uint32_t nodes_traversed = 0;
  std::uint32_t rendered_objects = 0;  // culled entities marked visible this frame
  std::uint32_t candidates = 0;        // culled entities in the hierarchy
  double cull_ms = 0.0;                // time in cull(), less wait_ms and the oracle's id pass
  double wait_ms = 0.0;                // time blocked on query results
};

class Culler {
 public:
  Culler(gfx::Device& device, render::Renderer& renderer) : device_(device), renderer_(renderer) {}
  ~Culler();
  Culler(const Culler&) = delete;
  Culler& operator=(const Culler&) = delete;

  // Builds the query program and box mesh, and (for the oracle) an id target of width × height px.
  bool init(int width, int height, std::string& error);

  CullParams& params() { return params_; }

  // Runs one frame. `bind_target` rebinds the frame's target (the oracle renders ids elsewhere first).
  CullStats cull(ecs::World& world, const spatial::SceneHierarchy& hierarchy, const render::CameraView& view,
                 const std::function<void()>& bind_target);

  // Forgets all temporal coherence (after a camera teleport): every node starts as visible again.
  void reset_coherence();

 private:
  struct NodeState {
    std::uint32_t generation = 0xFFFFFFFFu;  // of the hierarchy node this state belongs to
    std::uint32_t last_visited = 0;          // frame number
    std::uint32_t last_rendered = 0;         // frame number (a leaf is drawn once per frame)
    bool visible = true;
  };
  struct QueueEntry {
    float distance;  // m², from the eye to the box
    spatial::NodeId node;
    bool operator>(const QueueEntry& o) const {
      return distance > o.distance || (distance == o.distance && node > o.node);
    }
  };

  void prepare(ecs::World& world, const spatial::SceneHierarchy& h, const render::CameraView& view);
  NodeState& state(spatial::NodeId n);
  bool in_frustum(spatial::NodeId n, const spatial::SceneHierarchy& h) const;
  bool camera_inside(spatial::NodeId n, const spatial::SceneHierarchy& h) const;
  float distance2(spatial::NodeId n, const spatial::SceneHierarchy& h) const;
  void push_children(spatial::NodeId n, const spatial::SceneHierarchy& h);
  gfx::QueryId issue_query(spatial::NodeId n, const spatial::SceneHierarchy& h);
  std::uint64_t wait_result(gfx::QueryId q);
  void render_leaf(spatial::NodeId n, const spatial::SceneHierarchy& h);
  void flush_renders(ecs::World& world);
  void mark_visible(ecs::Entity e);

  void run_none();
  void run_vfc(const spatial::SceneHierarchy& h);
  void run_stop_and_wait(ecs::World& world, const spatial::SceneHierarchy& h);
  void run_chc(ecs::World& world, const spatial::SceneHierarchy& h);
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
  render::CameraView view_;
  glm::vec4 planes_[6];  // camera-relative, normals pointing inside
  std::uint32_t frame_ = 1;
  std::uint64_t threshold_samples_ = 0;
  std::uint32_t box_slot_ = 0;  // next instance slot of box_instances_ this frame
  std::uint32_t box_capacity_ = 0;
  float proxy_slope_ = 0.0f;  // m of query-proxy growth per m of distance

  std::vector<NodeState> nodes_;
  std::vector<ecs::Entity> pending_;       // visible leaves not yet drawn into depth
  std::vector<std::uint8_t> culled_;       // by entity index: 1 if it is a culled leaf this frame
  std::vector<std::uint8_t> visible_;      // by entity index: 1 if marked visible this frame
  std::vector<ecs::Entity> always_drawn_;  // renderables without Visibility
  std::vector<std::uint32_t> id_pixels_;
  std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<QueueEntry>> heap_;
  struct Pending {
    spatial::NodeId node;
    gfx::QueryId query;
  };
  std::vector<Pending> query_fifo_;
  std::size_t query_head_ = 0;
  std::vector<spatial::NodeId> parent_;  // by node: the parent it was reached from this frame
  std::vector<spatial::NodeId> stack_;
};

// Registers, in order, the systems that keep the hierarchy current and cull: "world_bounds" and
// "spatial_update" (phase late_update) and "visibility" (phase visibility), which culls from the active
// camera into the target that `bind_target` binds. Register the renderer with clear = false after it.
// The latest frame's metrics land in `stats`.
void add_visibility_systems(ecs::World& world, Culler& culler, render::Renderer& renderer,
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
