// A paged sparse set of entities: the index structure behind every component pool.
//
// `sparse` maps an entity's slot index to its position in `dense`, in pages of 4096 entries allocated on
// first touch, so a pool over a few entities with large indices stays small. `dense` holds the full ids
// (index and generation) packed without holes, which is what views iterate. contains() compares the full
// id stored in dense, so a stale id is never mistaken for the live entity in the same slot.
// Removal is swap-and-pop: the last entity moves into the hole, which changes the order of dense.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "clearway/ecs/entity.hpp"

namespace cw::ecs {

class SparseSet {
 public:
  static constexpr std::uint32_t kPageBits = 12;
  static constexpr std::uint32_t kPageSize = 1u << kPageBits;
  static constexpr std::uint32_t kNoPosition = 0xFFFFFFFFu;

  std::uint32_t size() const { return static_cast<std::uint32_t>(dense_.size()); }
  bool empty() const { return dense_.empty(); }
  const Entity* data() const { return dense_.data(); }
  Entity at(std::uint32_t position) const { return dense_[position]; }

  // Position of `e` in dense, or kNoPosition when `e` (with this generation) is not in the set.
  std::uint32_t find(Entity e) const {
    const std::uint32_t index = e.index();
    const std::uint32_t page = index >> kPageBits;
    if (page >= pages_.size() || !pages_[page]) return kNoPosition;
    const std::uint32_t pos = pages_[page][index & (kPageSize - 1)];
    return (pos != kNoPosition && dense_[pos] == e) ? pos : kNoPosition;
  }
  bool contains(Entity e) const { return find(e) != kNoPosition; }

  // Appends `e`; the caller guarantees it is not already present. Returns its position.
  std::uint32_t push(Entity e) {
    const auto pos = static_cast<std::uint32_t>(dense_.size());
    slot(e.index()) = pos;
    dense_.push_back(e);
    return pos;
  }

  // Removes the entity at `pos` by moving the last entity into its place. Returns the position the moved
  // entity came from (the old last position), so the owner can move its payload the same way.
  std::uint32_t swap_and_pop(std::uint32_t pos) {
    const auto last = static_cast<std::uint32_t>(dense_.size() - 1);
    const Entity moved = dense_[last];
    slot(dense_[pos].index()) = kNoPosition;
    if (pos != last) {
      dense_[pos] = moved;
      slot(moved.index()) = pos;
    }
    dense_.pop_back();
    return last;
  }

  // Exchanges the entities at two positions (used by groups to keep owned pools aligned).
  void swap_positions(std::uint32_t a, std::uint32_t b) {
    if (a == b) return;
    std::swap(dense_[a], dense_[b]);
    slot(dense_[a].index()) = a;
    slot(dense_[b].index()) = b;
  }

  void clear() {
    for (Entity e : dense_) slot(e.index()) = kNoPosition;
    dense_.clear();
  }

  void reserve(std::uint32_t n) { dense_.reserve(n); }

 private:
  std::uint32_t& slot(std::uint32_t index) {
    const std::uint32_t page = index >> kPageBits;
    if (page >= pages_.size()) pages_.resize(page + 1);
    if (!pages_[page]) {
      pages_[page] = std::make_unique<std::uint32_t[]>(kPageSize);
      std::fill_n(pages_[page].get(), kPageSize, kNoPosition);
    }
    return pages_[page][index & (kPageSize - 1)];
  }

  std::vector<std::unique_ptr<std::uint32_t[]>> pages_;
  std::vector<Entity> dense_;
};

}  // namespace cw::ecs
