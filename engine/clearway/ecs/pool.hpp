// A component pool: a SparseSet of entities plus a dense array of components in the same order.
//
// PoolBase is the type-erased face the World uses for destroy() and groups; Pool<T> adds the payload.
// Components are plain structs, moved (not copied) when swap-and-pop or a group reorders the pool.
#pragma once

#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "clearway/ecs/sparse_set.hpp"
#include "clearway/ecs/type_id.hpp"

namespace cw::ecs {

class PoolBase {
 public:
  explicit PoolBase(std::string_view type_name) : type_name_(type_name) {}
  virtual ~PoolBase() = default;
  PoolBase(const PoolBase&) = delete;
  PoolBase& operator=(const PoolBase&) = delete;

  const SparseSet& entities() const { return set_; }
  std::uint32_t size() const { return set_.size(); }
  bool contains(Entity e) const { return set_.contains(e); }
  std::string_view type_name() const { return type_name_; }

  // Views in progress over this pool. Structural changes while it is non-zero are contract violations.
  bool iteration_locked() const { return iteration_locks_ != 0; }
  void add_iteration_lock(int delta) const { iteration_locks_ += delta; }

  // Index of the group that keeps this pool aligned with others, or -1.
  int owner_group() const { return owner_group_; }
  void set_owner_group(int group) { owner_group_ = group; }

  // Removes the component at `pos` (swap-and-pop of entity and payload).
  virtual void erase_at(std::uint32_t pos) = 0;
  // Exchanges entity and payload at two positions.
  virtual void swap_at(std::uint32_t a, std::uint32_t b) = 0;
  virtual void clear() = 0;

 protected:
  SparseSet set_;

 private:
  std::string_view type_name_;
  int owner_group_ = -1;
  mutable int iteration_locks_ = 0;
};

template <class T>
class Pool final : public PoolBase {
 public:
  Pool() : PoolBase(ecs::type_name<T>()) {}

  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  T& at(std::uint32_t pos) { return data_[pos]; }

  T* find(Entity e) {
    const std::uint32_t pos = set_.find(e);
    return pos == SparseSet::kNoPosition ? nullptr : &data_[pos];
  }

  // The caller guarantees `e` is not present. Returns the new component.
  template <class... Args>
  T& emplace(Entity e, Args&&... args) {
    set_.push(e);
    if constexpr (std::is_aggregate_v<T>) {
      data_.push_back(T{std::forward<Args>(args)...});
    } else {
      data_.emplace_back(std::forward<Args>(args)...);
    }
    return data_.back();
  }

  void erase_at(std::uint32_t pos) override {
    const std::uint32_t last = set_.swap_and_pop(pos);
    if (pos != last) data_[pos] = std::move(data_[last]);
    data_.pop_back();
  }

  void swap_at(std::uint32_t a, std::uint32_t b) override {
    if (a == b) return;
    set_.swap_positions(a, b);
    using std::swap;
    swap(data_[a], data_[b]);
  }

  void clear() override {
    set_.clear();
    data_.clear();
  }

  void reserve(std::uint32_t n) {
    set_.reserve(n);
    data_.reserve(n);
  }

 private:
  std::vector<T> data_;
};

}  // namespace cw::ecs
