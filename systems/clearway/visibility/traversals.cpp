// The traversals of the culling algorithms (culler.hpp has what each does and where it comes from): none,
// view-frustum culling, hierarchical stop-and-wait, CHC (Bittner et al. 2004), CHC++ (Mattausch et al.
// 2008) with the adaptive variant's thresholds, and the oracle. Frame set-up, the queries, the visible-set
// bookkeeping and the registration of the systems are in culler.cpp.
#include <algorithm>
#include <cmath>

#include "clearway/ecs/world.hpp"
#include "clearway/render/components.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/visibility/culler.hpp"

namespace cw::visibility {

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
  // pixels, the fastest any culler could draw the frame at that error. This is off the clock: the caller's
  // frame time counts only the drawing of the set.
  renderer_.render_ids(world, view_, id_target_, true, id_pixels_);
  world.view<render::Renderable, scene::Visibility>().each(
      [&](ecs::Entity e, const render::Renderable&, scene::Visibility&) {
        const std::uint32_t id = e.index() + 1;
        if (id < id_pixels_.size() && id_pixels_[id] > threshold_samples_) mark_visible(e);
      });
  bind_target();
}

}  // namespace cw::visibility
