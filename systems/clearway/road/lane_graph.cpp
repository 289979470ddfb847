#include "clearway/road/lane_graph.hpp"

#include <algorithm>
#include <utility>

namespace cw::road {

namespace {

enum class End : std::uint8_t { start, end };

End end_of(Contact c) {
  return c == Contact::start ? End::start : End::end;
}

// Traffic on `lane` leaves its section through this end (right-hand traffic, §9.4.1).
End exit_end(int lane) {
  return lane < 0 ? End::end : End::start;
}
End entry_end(int lane) {
  return lane < 0 ? End::start : End::end;
}

}  // namespace

int LaneGraph::node(int road, int section, int lane) const {
  if (road < 0 || static_cast<std::size_t>(road) >= net_->roads.size()) return -1;
  const Road& r = net_->roads[static_cast<std::size_t>(road)];
  if (section < 0 || static_cast<std::size_t>(section) >= r.sections.size() || lane == 0) return -1;
  const LaneSection& sec = r.sections[static_cast<std::size_t>(section)];
  const int base =
      section_base_[static_cast<std::size_t>(section_first_[static_cast<std::size_t>(road)] + section)];
  const std::vector<Lane>& side = lane > 0 ? sec.left : sec.right;
  for (std::size_t i = 0; i < side.size(); ++i) {
    if (side[i].id == lane) return base + static_cast<int>(lane > 0 ? i : sec.left.size() + i);
  }
  return -1;
}

std::span<const int> LaneGraph::lanes_of_road(int road) const {
  if (road < 0 || static_cast<std::size_t>(road) + 1 >= road_first_.size()) return {};
  const auto b = static_cast<std::size_t>(road_first_[static_cast<std::size_t>(road)]);
  const auto e = static_cast<std::size_t>(road_first_[static_cast<std::size_t>(road) + 1]);
  return {road_nodes_.data() + b, e - b};
}

std::span<const int> LaneGraph::successors(int n) const {
  if (n < 0 || static_cast<std::size_t>(n) >= keys_.size()) return {};
  const auto b = static_cast<std::size_t>(succ_first_[static_cast<std::size_t>(n)]);
  const auto e = static_cast<std::size_t>(succ_first_[static_cast<std::size_t>(n) + 1]);
  return {succ_.data() + b, e - b};
}

std::span<const int> LaneGraph::predecessors(int n) const {
  if (n < 0 || static_cast<std::size_t>(n) >= keys_.size()) return {};
  const auto b = static_cast<std::size_t>(pred_first_[static_cast<std::size_t>(n)]);
  const auto e = static_cast<std::size_t>(pred_first_[static_cast<std::size_t>(n) + 1]);
  return {pred_.data() + b, e - b};
}

LaneGraph::LaneGraph(const RoadNetwork& net) : net_(&net) {
  road_first_.push_back(0);
  for (std::size_t ri = 0; ri < net.roads.size(); ++ri) {
    const Road& r = net.roads[ri];
    section_first_.push_back(static_cast<int>(section_base_.size()));
    for (std::size_t si = 0; si < r.sections.size(); ++si) {
      const LaneSection& sec = r.sections[si];
      section_base_.push_back(static_cast<int>(keys_.size()));
      for (const std::vector<Lane>* side : {&sec.left, &sec.right}) {
        for (const Lane& l : *side) {
          road_nodes_.push_back(static_cast<int>(keys_.size()));
          keys_.push_back({static_cast<int>(ri), static_cast<int>(si), l.id});
          types_.push_back(l.type);
        }
      }
    }
    road_first_.push_back(static_cast<int>(road_nodes_.size()));
  }

  std::vector<std::pair<int, int>> edges;
  auto link = [&](int ra, int sa, int la, End ea, int rb, int sb, int lb, End eb) {
    const int a = node(ra, sa, la), b = node(rb, sb, lb);
    if (a < 0 || b < 0) return;
    if (exit_end(la) == ea && entry_end(lb) == eb) {
      edges.emplace_back(a, b);
    } else if (exit_end(lb) == eb && entry_end(la) == ea) {
      edges.emplace_back(b, a);
    }
  };
  auto last = [&](int road) {
    return static_cast<int>(net.roads[static_cast<std::size_t>(road)].sections.size()) - 1;
  };

  for (std::size_t ri = 0; ri < net.roads.size(); ++ri) {
    const Road& r = net.roads[ri];
    const int rr = static_cast<int>(ri);
    const int n = static_cast<int>(r.sections.size());
    for (int si = 0; si < n; ++si) {
      const LaneSection& sec = r.sections[static_cast<std::size_t>(si)];
      for (const std::vector<Lane>* side : {&sec.left, &sec.right}) {
        for (const Lane& l : *side) {
          const bool unlinked = l.successors.empty() && l.predecessors.empty();
          // Towards higher s: the next section, or the road's successor.
          if (si + 1 < n) {
            if (unlinked) link(rr, si, l.id, End::end, rr, si + 1, l.id, End::start);
            for (int m : l.successors) link(rr, si, l.id, End::end, rr, si + 1, m, End::start);
          } else if (r.successor.type == LinkType::road) {
            const int rb = r.successor.index;
            const int sb = r.successor.contact == Contact::start ? 0 : last(rb);
            for (int m : l.successors) link(rr, si, l.id, End::end, rb, sb, m, end_of(r.successor.contact));
          }
          // Towards lower s.
          if (si > 0) {
            for (int m : l.predecessors) link(rr, si, l.id, End::start, rr, si - 1, m, End::end);
          } else if (r.predecessor.type == LinkType::road) {
            const int rb = r.predecessor.index;
            const int sb = r.predecessor.contact == Contact::start ? 0 : last(rb);
            for (int m : l.predecessors)
              link(rr, si, l.id, End::start, rb, sb, m, end_of(r.predecessor.contact));
          }
        }
      }
    }
  }

  for (std::size_t ji = 0; ji < net.junctions.size(); ++ji) {
    for (const Connection& c : net.junctions[ji].connections) {
      const Road& in = net.roads[static_cast<std::size_t>(c.incoming_road)];
      const int j = static_cast<int>(ji);
      End in_end;
      if (in.successor.type == LinkType::junction && in.successor.index == j) {
        in_end = End::end;
      } else if (in.predecessor.type == LinkType::junction && in.predecessor.index == j) {
        in_end = End::start;
      } else if (in.successor.type == LinkType::road && in.successor.index == c.connecting_road) {
        in_end = End::end;
      } else if (in.predecessor.type == LinkType::road && in.predecessor.index == c.connecting_road) {
        in_end = End::start;
      } else {
        continue;  // the incoming road does not touch this junction: nothing to link
      }
      const int sa = in_end == End::start ? 0 : last(c.incoming_road);
      const int sb = c.contact == Contact::start ? 0 : last(c.connecting_road);
      for (const LaneLink& ll : c.lane_links) {
        link(c.incoming_road, sa, ll.from, in_end, c.connecting_road, sb, ll.to, end_of(c.contact));
      }
    }
  }

  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  const std::size_t nodes = keys_.size();
  succ_first_.assign(nodes + 1, 0);
  pred_first_.assign(nodes + 1, 0);
  for (const auto& [a, b] : edges) {
    ++succ_first_[static_cast<std::size_t>(a) + 1];
    ++pred_first_[static_cast<std::size_t>(b) + 1];
  }
  for (std::size_t i = 0; i < nodes; ++i) {
    succ_first_[i + 1] += succ_first_[i];
    pred_first_[i + 1] += pred_first_[i];
  }
  succ_.resize(edges.size());
  pred_.resize(edges.size());
  std::vector<int> sfill(succ_first_.begin(), succ_first_.end() - 1),
      pfill(pred_first_.begin(), pred_first_.end() - 1);
  for (const auto& [a, b] : edges) {
    succ_[static_cast<std::size_t>(sfill[static_cast<std::size_t>(a)]++)] = b;
    pred_[static_cast<std::size_t>(pfill[static_cast<std::size_t>(b)]++)] = a;
  }
}

WalkResult walk(const RoadNetwork& net, const LaneGraph& graph, LanePosition from, double distance,
                std::uint32_t choice) {
  WalkResult res;
  res.position = from;
  int n = graph.node(from.road, from.section, from.lane);
  if (n < 0 || !(distance >= 0)) {
    res.dead_end = true;
    return res;
  }
  double left = distance;
  LanePosition p = from;
  // Each step leaves a section; the bound only stops a walk over a cycle of empty sections.
  for (int steps = 0; steps < 1000000; ++steps) {
    const Road& r = net.roads[static_cast<std::size_t>(p.road)];
    const LaneSection& sec = r.sections[static_cast<std::size_t>(p.section)];
    const double s0 = sec.s0, s1 = std::min(sec.s1, r.length);
    p.s = std::clamp(p.s, s0, s1);
    const double avail = p.lane < 0 ? s1 - p.s : p.s - s0;
    if (left <= avail) {
      p.s += p.lane < 0 ? left : -left;
      left = 0;
      break;
    }
    left -= avail;
    p.s = p.lane < 0 ? s1 : s0;
    const std::span<const int> next = graph.successors(n);
    if (next.empty()) {
      res.dead_end = true;
      break;
    }
    n = next[choice % next.size()];
    const LaneKey& k = graph.key(n);
    const Road& nr = net.roads[static_cast<std::size_t>(k.road)];
    const LaneSection& ns = nr.sections[static_cast<std::size_t>(k.section)];
    p.road = k.road;
    p.section = k.section;
    p.lane = k.lane;
    p.s = k.lane < 0 ? ns.s0 : std::min(ns.s1, nr.length);
  }
  res.position = p;
  res.travelled = distance - left;
  return res;
}

}  // namespace cw::road
