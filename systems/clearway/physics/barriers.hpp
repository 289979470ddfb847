// Static barriers (guardrails, walls) and the broad phase that finds the ones near a car.
//
// A scene can hold thousands of barrier boxes (a guardrail box every few metres on both sides of every
// road), and step_cars tests each car against barriers every sub-step, so it must not test them all. The
// broad phase is a uniform grid of square cells on the engine x–z plane (y up), built once: each box is
// entered in every cell its axis-aligned bounds touch. Only the occupied cells are kept, as sorted 64-bit
// keys with their boxes in one array (compressed rows), so memory follows the barriers and not the area
// they span (a dense grid over a 20 km road would be mostly empty cells). A query reads the cells under a
// car's bounding cube by binary search over the keys and reports each box once: from the first cell (in x,
// then z) that the box's cells and the query's cells share, so no duplicate removal is needed.
//
//   physics::BarrierSet walls(physics::guardrail_barriers(net));
//   walls.for_each_near(car.state.position, car.model->max_reach, [&](std::uint32_t i) { ... });
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "clearway/physics/collision.hpp"

namespace cw::physics {

struct Barrier {
  Obb box;
  // Guardrail segments lie end to end, and a car sliding along a rail would catch on the end face of the
  // next segment whenever that face were the axis of least penetration (an "internal edge"). So for them
  // the contact normal is always the box's axes[0], across the rail (obb_overlap_across). false: the
  // separating-axis normal (obb_overlap), for free-standing walls.
  bool across_only = false;
};

// Axis-aligned bounds (engine frame, m).
struct Aabb {
  glm::dvec3 lo{0.0}, hi{0.0};
};
Aabb bounds_of(const Obb& box);
inline bool overlaps(const Aabb& a, const Aabb& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y && a.lo.z <= b.hi.z &&
         b.lo.z <= a.hi.z;
}

class BarrierSet {
 public:
  BarrierSet() = default;
  // `cell_size` (m, > 0): the grid's cell edge; a few metres, about a car's reach, is best.
  explicit BarrierSet(std::vector<Barrier> barriers, double cell_size = 8.0);

  std::span<const Barrier> barriers() const { return barriers_; }
  const Barrier& operator[](std::size_t i) const { return barriers_[i]; }
  std::size_t size() const { return barriers_.size(); }
  bool empty() const { return barriers_.empty(); }
  const Aabb& bounds(std::size_t i) const { return bounds_[i]; }
  std::size_t cell_count() const { return keys_.size(); }

  // Calls f(i) once for every barrier i whose bounds meet the cube of half-edge `radius` (m) about
  // `centre` (engine frame): every box that can touch a body within `radius` of `centre`. No allocation.
  template <class F>
  void for_each_near(const glm::dvec3& centre, double radius, F&& f) const;
  // The same into `out` (cleared first), in the order visited.
  void query(const glm::dvec3& centre, double radius, std::vector<std::uint32_t>& out) const;

 private:
  struct CellRange {
    std::int32_t x0, z0, x1, z1;
  };
  static std::uint64_t key(std::int32_t x, std::int32_t z) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) | static_cast<std::uint32_t>(z);
  }
  std::int32_t cell_of(double v) const;
  // Index into keys_ of cell (x, z), or keys_.size() when the cell is empty.
  std::size_t find(std::int32_t x, std::int32_t z) const;

  std::vector<Barrier> barriers_;
  std::vector<Aabb> bounds_;          // per barrier
  std::vector<CellRange> cells_;      // per barrier: the cells its bounds touch
  double inv_cell_ = 1.0 / 8.0;       // 1/m
  std::vector<std::uint64_t> keys_;   // occupied cells, sorted
  std::vector<std::uint32_t> start_;  // barriers of keys_[k]: items_[start_[k] .. start_[k + 1])
  std::vector<std::uint32_t> items_;
};

template <class F>
void BarrierSet::for_each_near(const glm::dvec3& centre, double radius, F&& f) const {
  if (barriers_.empty()) return;
  const Aabb q{centre - glm::dvec3(radius), centre + glm::dvec3(radius)};
  const CellRange r{cell_of(q.lo.x), cell_of(q.lo.z), cell_of(q.hi.x), cell_of(q.hi.z)};
  // A query wider than the occupied cells (a huge radius): testing every box is cheaper.
  if ((static_cast<double>(r.x1) - r.x0 + 1) * (static_cast<double>(r.z1) - r.z0 + 1) >
      static_cast<double>(keys_.size())) {
    for (std::uint32_t i = 0; i < barriers_.size(); ++i)
      if (overlaps(bounds_[i], q)) f(i);
    return;
  }
  for (std::int32_t x = r.x0; x <= r.x1; ++x) {
    for (std::int32_t z = r.z0; z <= r.z1; ++z) {
      const std::size_t k = find(x, z);
      if (k == keys_.size()) continue;
      for (std::uint32_t j = start_[k]; j < start_[k + 1]; ++j) {
        const std::uint32_t i = items_[j];
        const CellRange& c = cells_[i];
        // Report a box only from the first cell it shares with the query.
        if (x != (c.x0 > r.x0 ? c.x0 : r.x0) || z != (c.z0 > r.z0 ? c.z0 : r.z0)) continue;
        if (overlaps(bounds_[i], q)) f(i);
      }
    }
  }
}

}  // namespace cw::physics
