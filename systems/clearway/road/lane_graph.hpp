// The lane graph for traffic: which lane a car drives into at the end of its lane.
//
// Nodes are (road, lane section, lane id) for every non-centre lane. Edges follow the driving direction of
// right-hand traffic (ASAM OpenDRIVE 1.6 §9.4.1): right lanes (id < 0) run with increasing s and leave at
// the section's end, left lanes (id > 0) run against s and leave at its start. Links come from
//   - lane <link> predecessor/successor between consecutive lane sections of a road (§9.4.2);
//   - the road's predecessor/successor (with contactPoint) and the lane links at the road's ends (§8.2);
//   - junction connections with their laneLinks from the incoming road into the connecting road (§10.3);
//     the connecting road's own lane links lead on to the outgoing road.
// A link joins two lane ends; it becomes the edge a → b when traffic on a leaves through its end and
// traffic on b enters through its end, and is dropped when the two directions disagree. A lane without
// any link element continues into the lane of the same id of the next section of its own road.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "clearway/road/network.hpp"

namespace cw::road {

struct LaneKey {
  int road = -1;
  int section = -1;
  int lane = 0;
  bool operator==(const LaneKey&) const = default;
};

class LaneGraph {
 public:
  explicit LaneGraph(const RoadNetwork& net);

  std::size_t size() const { return keys_.size(); }
  const LaneKey& key(int node) const { return keys_[static_cast<std::size_t>(node)]; }
  // The node of (road, section, lane), or −1.
  int node(int road, int section, int lane) const;
  int node(const LaneKey& k) const { return node(k.road, k.section, k.lane); }
  LaneType type(int node) const { return types_[static_cast<std::size_t>(node)]; }
  // All lane nodes of a road, section by section, left lanes then right lanes.
  std::span<const int> lanes_of_road(int road) const;
  // Lanes that traffic on `node` drives into next / came from.
  std::span<const int> successors(int node) const;
  std::span<const int> predecessors(int node) const;

 private:
  std::vector<LaneKey> keys_;
  std::vector<LaneType> types_;
  std::vector<int> road_first_;  // per road: first index into road_nodes_ (size roads + 1)
  std::vector<int> road_nodes_;
  std::vector<int> section_first_;  // per road: index of its first section in section_base_
  std::vector<int> section_base_;  // per (road, section): first node; lanes in order left 1..n, right −1..−m
  std::vector<int> succ_first_, succ_;  // CSR adjacency
  std::vector<int> pred_first_, pred_;
  const RoadNetwork* net_;
};

struct LanePosition {
  int road = -1;
  int section = 0;
  int lane = 0;
  double s = 0;
};

struct WalkResult {
  LanePosition position;
  double travelled = 0;   // m, equal to the distance asked unless the lane ended
  bool dead_end = false;  // the lane graph had no successor before the distance was covered
};

// Moves `distance` m (≥ 0) along the driving direction of the lane, following successors across lane
// sections, roads and junctions. Where a lane has several successors, successor number (choice mod count)
// is taken each time, so a walk is deterministic.
WalkResult walk(const RoadNetwork& net, const LaneGraph& graph, LanePosition from, double distance,
                std::uint32_t choice = 0);

}  // namespace cw::road
