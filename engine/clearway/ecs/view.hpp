// Views: iterate the entities that have every included component and none of the excluded ones.
//
//   world.view<Position, Velocity>().each([](Entity e, Position& p, Velocity& v) { ... });
//   world.view<Position>(exclude<Frozen>).each([](Position& p) { ... });
//
// A view walks the smallest included pool and probes the others through their sparse sets (first at the
// same position, which hits when pools were filled in the same order). When the
// included types are exactly the types of a group (World::group), the pools are already aligned, the
// first n entries of each holding the same entities in the same order, and the view becomes a plain
// loop over parallel arrays with no probing (EnTT's owning groups).
//
// What invalidates iteration: adding or removing a component of any type the view includes or excludes,
// and destroying an entity that has one, move elements inside the pools being walked. Do such changes
// through world.commands(), which the Schedule flushes after each system. Modifying component values,
// creating entities, and changing pools of other types are safe. Debug builds assert on violations.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <tuple>
#include <type_traits>

#include "clearway/ecs/pool.hpp"

namespace cw::ecs {

template <class... Ts>
struct Exclude {};
template <class... Ts>
inline constexpr Exclude<Ts...> exclude{};

template <class... Ts>
struct TypeList {};

template <class Included, class Excluded>
class View;

template <class... Ts, class... Xs>
class View<TypeList<Ts...>, TypeList<Xs...>> {
  static_assert(sizeof...(Ts) > 0, "a view includes at least one component type");
  template <class T>
  static constexpr std::size_t occurrences = (std::size_t{std::is_same_v<T, Ts>} + ...);
  static_assert(((occurrences<Ts> == 1) && ...), "a view names each component type once");

 public:
  // `pools` may hold nullptr for a type no entity ever had; the view is then empty.
  // `group_size` >= 0 when the included pools are aligned by a group over exactly these types.
  View(std::tuple<Pool<Ts>*...> pools, std::array<const PoolBase*, sizeof...(Xs)> excluded,
       std::int64_t group_size)
      : pools_(pools), excluded_(excluded), group_size_(group_size) {}

  // Calls f(Entity, Ts&...) or f(Ts&...) for every matching entity.
  template <class F>
  void each(F&& f) const {
    if (!(std::get<Pool<Ts>*>(pools_) && ...)) return;
    Guard guard{this};
    if (group_size_ >= 0) {
      each_grouped(f);
    } else {
      each_probed(f);
    }
  }

  // Number of entities each() will visit, counted (O(n) when not grouped).
  std::uint32_t count() const {
    std::uint32_t n = 0;
    each([&n](Ts&...) { ++n; });
    return n;
  }

  // Upper bound on count(): the size of the smallest included pool.
  std::uint32_t size_hint() const {
    if (!(std::get<Pool<Ts>*>(pools_) && ...)) return 0;
    return lead()->size();
  }

  bool grouped() const { return group_size_ >= 0; }

 private:
  // Marks every pool of the view as being iterated, so that debug builds catch structural changes.
  struct Guard {
    const View* view;
    explicit Guard(const View* v) : view(v) { view->lock_all(+1); }
    ~Guard() { view->lock_all(-1); }
    Guard(const Guard&) = delete;
    Guard& operator=(const Guard&) = delete;
  };

  template <class F>
  static void call(F& f, Entity e, Ts&... components) {
    if constexpr (std::is_invocable_v<F&, Entity, Ts&...>) {
      f(e, components...);
    } else {
      static_assert(std::is_invocable_v<F&, Ts&...>,
                    "view callback must take (Entity, Components&...) or (Components&...)");
      f(components...);
    }
  }

  void lock_all(int delta) const {
    ((std::get<Pool<Ts>*>(pools_)->add_iteration_lock(delta)), ...);
    for (const PoolBase* p : excluded_) {
      if (p) p->add_iteration_lock(delta);
    }
  }

  bool excluded(Entity e) const {
    if constexpr (sizeof...(Xs) == 0) {
      (void)e;
      return false;
    } else {
      for (const PoolBase* p : excluded_) {
        if (p && p->contains(e)) return true;
      }
      return false;
    }
  }

  const PoolBase* lead() const {
    const PoolBase* best = nullptr;
    ((best =
          (!best || std::get<Pool<Ts>*>(pools_)->size() < best->size()) ? std::get<Pool<Ts>*>(pools_) : best),
     ...);
    return best;
  }

  template <class F>
  void each_grouped(F& f) const {
    const Entity* entities = std::get<0>(pools_)->entities().data();
    std::tuple<Ts*...> data{std::get<Pool<Ts>*>(pools_)->data()...};
    const auto n = static_cast<std::uint32_t>(group_size_);
    for (std::uint32_t i = 0; i < n; ++i) {
      const Entity e = entities[i];
      if (excluded(e)) continue;
      call(f, e, std::get<Ts*>(data)[i]...);
    }
  }

  template <class F>
  void each_probed(F& f) const {
    const PoolBase* lead_pool = lead();
    for (std::uint32_t i = 0; i < lead_pool->size(); ++i) {
      const Entity e = lead_pool->entities().at(i);
      std::array<std::uint32_t, sizeof...(Ts)> pos{
          position_of(std::get<Pool<Ts>*>(pools_)->entities(), e, i)...};
      if (std::find(pos.begin(), pos.end(), SparseSet::kNoPosition) != pos.end()) continue;
      if (excluded(e)) continue;
      invoke_at(f, e, pos, std::index_sequence_for<Ts...>{});
    }
  }

  // Pools filled in the same order hold the same entity at the same position; checking that slot first
  // turns the sparse probe into one compare for them (detected alignment, without declaring a group).
  static std::uint32_t position_of(const SparseSet& set, Entity e, std::uint32_t hint) {
    if (hint < set.size() && set.at(hint) == e) return hint;
    return set.find(e);
  }

  template <class F, std::size_t... I>
  void invoke_at(F& f, Entity e, const std::array<std::uint32_t, sizeof...(Ts)>& pos,
                 std::index_sequence<I...>) const {
    call(f, e, std::get<I>(pools_)->at(pos[I])...);
  }

  std::tuple<Pool<Ts>*...> pools_;
  std::array<const PoolBase*, sizeof...(Xs)> excluded_;
  std::int64_t group_size_;
};

}  // namespace cw::ecs
