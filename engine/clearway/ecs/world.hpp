// The World: entities, their components, groups, deferred commands and the system schedule.
//
//   World world;
//   Entity car = world.create();
//   world.add<Position>(car, 0.0f, 0.0f);
//   world.view<Position, Velocity>().each([](Position& p, Velocity& v) { p.x += v.x; });
//
// Errors (see error.hpp). Every call that takes an Entity checks that the id is alive: its generation
// matches its slot. A stale id, a missing component or a duplicate add is reported as an error value
// (a Status, or nullptr from the pointer-returning calls) and the World is left as it was; the message
// is also kept in last_error(). With CW_ASSERTS_ENABLED the contract assert fires first. get<T>() must
// return a reference, so without asserts it throws ecs::Error instead.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <new>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "clearway/ecs/command_buffer.hpp"
#include "clearway/ecs/entity.hpp"
#include "clearway/ecs/error.hpp"
#include "clearway/ecs/pool.hpp"
#include "clearway/ecs/schedule.hpp"
#include "clearway/ecs/state_hash.hpp"
#include "clearway/ecs/type_id.hpp"
#include "clearway/ecs/view.hpp"
#include "clearway/platform/assert.hpp"

namespace cw::ecs {

class World {
 public:
  World() = default;
  // Resources go first, newest first, so that each may still refer to the entities and to the resources
  // made before it while it is destroyed.
  ~World() {
    while (!resource_order_.empty()) {
      resources_[resource_order_.back()].reset();
      resource_order_.pop_back();
    }
  }
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // ---- entities -------------------------------------------------------------------------------------
  // A new entity with no components. Returns kNullEntity (and sets last_error) when all slots are used.
  Entity create();
  // Removes every component of `e` and frees its slot for reuse with the next generation.
  Status destroy(Entity e);
  bool alive(Entity e) const {
    const std::uint32_t i = e.index();
    return i < slots_.size() && slots_[i] == e.generation() && !e.is_null();
  }
  std::uint32_t alive_count() const { return alive_; }

  // ---- components -----------------------------------------------------------------------------------
  // Adds a T built from args. nullptr on a stale entity or when `e` already has a T.
  template <class T, class... Args>
  T* add(Entity e, Args&&... args) {
    static_assert(std::is_same_v<T, std::remove_cvref_t<T>>, "component types are plain, unqualified");
    if (!check_alive(e, "add", type_name<T>())) return nullptr;
    Pool<T>& p = pool<T>();
    if (p.contains(e)) {
      report(Errc::duplicate_component, "add", e, type_name<T>());
      return nullptr;
    }
    check_unlocked(p);
    T& c = p.emplace(e, std::forward<Args>(args)...);
    if (p.owner_group() >= 0) {
      group_on_add(p.owner_group(), e);
      return p.find(e);  // the group moved it
    }
    return &c;
  }

  // Adds or replaces the T of `e`. nullptr on a stale entity.
  template <class T>
  T* set(Entity e, T value) {
    if (T* existing = try_get<T>(e)) {
      *existing = std::move(value);
      return existing;
    }
    if (!check_alive(e, "set", type_name<T>())) return nullptr;
    return add<T>(e, std::move(value));
  }

  template <class T>
  Status remove(Entity e) {
    if (!check_alive(e, "remove", type_name<T>())) return last_status_;
    Pool<T>* p = find_pool<T>();
    const std::uint32_t pos = p ? p->entities().find(e) : SparseSet::kNoPosition;
    if (pos == SparseSet::kNoPosition) return report(Errc::missing_component, "remove", e, type_name<T>());
    check_unlocked(*p);
    erase_from(*p, e);
    return Status::ok();
  }

  template <class T>
  bool has(Entity e) const {
    const Pool<T>* p = find_pool<T>();
    return p && p->contains(e);
  }

  // nullptr when `e` is stale or has no T. Not an error: this is the query form.
  template <class T>
  T* try_get(Entity e) {
    Pool<T>* p = find_pool<T>();
    return p ? p->find(e) : nullptr;
  }
  template <class T>
  const T* try_get(Entity e) const {
    return const_cast<World*>(this)->try_get<T>(e);
  }

  // The T of `e`. A stale entity or a missing component is a contract violation: it asserts with
  // CW_ASSERTS_ENABLED and throws ecs::Error otherwise.
  template <class T>
  T& get(Entity e) {
    if (T* c = try_get<T>(e)) return *c;
    if (check_alive(e, "get", type_name<T>())) report(Errc::missing_component, "get", e, type_name<T>());
    throw Error(last_status_.code(), last_status_.message());
  }
  template <class T>
  const T& get(Entity e) const {
    return const_cast<World*>(this)->get<T>(e);
  }

  template <class T>
  std::uint32_t count() const {
    const Pool<T>* p = find_pool<T>();
    return p ? p->size() : 0;
  }
  // Number of components in the pool with this type id (0 if none): what the schedule checks to skip.
  std::uint32_t pool_size(TypeId id) const {
    return id < pools_.size() && pools_[id] ? pools_[id]->size() : 0;
  }

  // T's components as one contiguous array, in pool order, and their entities in the same order. For
  // the types of a group the first group-size rows of each are the group's entities, aligned across its
  // pools. Valid until T's pool next changes structure (an add, remove or destroy that involves a T).
  template <class T>
  std::span<T> components() {
    Pool<T>* p = find_pool<T>();
    return p ? std::span<T>(p->data(), p->size()) : std::span<T>();
  }
  template <class T>
  std::span<const Entity> entities() const {
    const Pool<T>* p = find_pool<T>();
    return p ? std::span<const Entity>(p->entities().data(), p->size()) : std::span<const Entity>();
  }

  template <class T>
  void reserve(std::uint32_t n) {
    pool<T>().reserve(n);
  }

  // ---- views and groups -----------------------------------------------------------------------------
  template <class... Ts, class... Xs>
  View<TypeList<Ts...>, TypeList<Xs...>> view(Exclude<Xs...> = {}) {
    std::tuple<Pool<Ts>*...> pools{find_pool<Ts>()...};
    std::array<const PoolBase*, sizeof...(Xs)> excluded{find_pool<Xs>()...};
    return View<TypeList<Ts...>, TypeList<Xs...>>(pools, excluded, group_size_for({type_id<Ts>()...}));
  }

  // Declares that Ts... are iterated together: their pools are kept aligned from now on, entities that
  // have all of them first and in the same order in every pool, so view<Ts...>() is a linear walk.
  // A type can belong to one group only (group_conflict). Declaring the same group twice is a no-op.
  template <class... Ts>
  Status group() {
    static_assert(sizeof...(Ts) >= 2, "a group aligns two or more component types");
    (void)std::initializer_list<int>{((void)pool<Ts>(), 0)...};
    return make_group({type_id<Ts>()...});
  }

  // ---- resources --------------------------------------------------------------------------------------
  // At most one value of each type that the World owns beside its entities: state the systems share that
  // belongs to no one entity (a road network, a traffic back end, the frame's counts). A system takes it
  // with resource<T>() when it runs. A resource stays at one address until it is replaced or erased.
  //
  // Makes a T from args, replacing (and destroying) a T the World already holds.
  template <class T, class... Args>
  T& emplace_resource(Args&&... args) {
    static_assert(std::is_same_v<T, std::remove_cvref_t<T>>, "resource types are plain, unqualified");
    const TypeId id = type_id<T>();
    if (id >= resources_.size()) resources_.resize(id + 1);
    erase_resource<T>();
    auto value = std::make_shared<T>(std::forward<Args>(args)...);
    T& ref = *value;
    resources_[id] = std::move(value);
    resource_order_.push_back(id);
    return ref;
  }
  // The World's T, or nullptr when it holds none.
  template <class T>
  T* try_resource() {
    const TypeId id = type_id<T>();
    return id < resources_.size() ? static_cast<T*>(resources_[id].get()) : nullptr;
  }
  template <class T>
  const T* try_resource() const {
    return const_cast<World*>(this)->try_resource<T>();
  }
  // The World's T. Holding none is a caller's bug: the contract assert fires, or without asserts it
  // throws ecs::Error (missing_resource), as get() does.
  template <class T>
  T& resource() {
    if (T* r = try_resource<T>()) return *r;
    last_status_ =
        Status(Errc::missing_resource, "resource: the World holds no " + std::string(type_name<T>()));
    CW_ASSERT(false, last_status_.message().c_str());
    throw Error(last_status_.code(), last_status_.message());
  }
  template <class T>
  const T& resource() const {
    return const_cast<World*>(this)->resource<T>();
  }
  // Destroys the World's T; false when it held none.
  template <class T>
  bool erase_resource() {
    const TypeId id = type_id<T>();
    if (id >= resources_.size() || !resources_[id]) return false;
    resources_[id].reset();
    for (auto it = resource_order_.begin(); it != resource_order_.end(); ++it) {
      if (*it == id) {
        resource_order_.erase(it);
        break;
      }
    }
    return true;
  }

  // ---- deferred changes -----------------------------------------------------------------------------
  // The World's own command buffer, applied by flush() (the Schedule calls it after each system).
  CommandBuffer& commands() { return commands_; }
  FlushResult flush() { return commands_.apply(*this); }

  // ---- schedule ---------------------------------------------------------------------------------------
  Schedule& schedule() { return schedule_; }
  const Schedule& schedule() const { return schedule_; }
  // Runs one frame of the schedule; `frame_seconds` is the wall time since the previous frame.
  void run_frame(double frame_seconds);
  void run_frame_ns(std::int64_t frame_ns) { schedule_.run_frame(*this, frame_ns); }

  // ---- determinism ------------------------------------------------------------------------------------
  // Hash of the listed components of every entity that has them (state_hash.hpp). Independent of pool
  // order, dependent on entity ids and component values.
  template <class... Ts>
  std::uint64_t state_hash() const {
    std::uint64_t h = StateHasher::mix(alive_);
    ((h += hash_pool<Ts>()), ...);
    return h;
  }
  // The term one entity's T adds to state_hash<..., T, ...>() (0 when it has none), so that a caller can
  // leave out an entity whose value does not belong to the state, e.g. a camera that follows frames.
  template <class T>
  std::uint64_t state_hash_term(Entity e) const {
    const Pool<T>* p = find_pool<T>();
    const std::uint32_t i = p ? p->entities().find(e) : SparseSet::kNoPosition;
    return i == SparseSet::kNoPosition ? 0 : hash_entry(*p, i, StateHasher::of_string(type_name<T>()));
  }

  // Message of the most recent failed operation, empty if none failed yet.
  const std::string& last_error() const { return last_status_.message(); }

 private:
  friend class CommandBuffer;

  struct Group {
    std::vector<TypeId> types;
    std::uint32_t size = 0;  // entities [0, size) of every owned pool are the group's, aligned
  };

  template <class T>
  Pool<T>& pool() {
    const TypeId id = type_id<T>();
    if (id >= pools_.size()) pools_.resize(id + 1);
    if (!pools_[id]) pools_[id] = std::make_unique<Pool<T>>();
    return static_cast<Pool<T>&>(*pools_[id]);
  }
  template <class T>
  Pool<T>* find_pool() const {
    const TypeId id = type_id<T>();
    return id < pools_.size() ? static_cast<Pool<T>*>(pools_[id].get()) : nullptr;
  }

  template <class T>
  std::uint64_t hash_pool() const {
    const Pool<T>* p = find_pool<T>();
    if (!p) return 0;
    const std::uint64_t salt = StateHasher::of_string(type_name<T>());
    std::uint64_t sum = 0;
    for (std::uint32_t i = 0; i < p->size(); ++i) sum += hash_entry(*p, i, salt);
    return sum;
  }
  template <class T>
  static std::uint64_t hash_entry(const Pool<T>& p, std::uint32_t i, std::uint64_t salt) {
    StateHasher h;
    h.value(salt);
    h.value(p.entities().at(i).id);
    detail::hash_component(h, p.data()[i]);
    return StateHasher::mix(h.state());
  }

  bool check_alive(Entity e, const char* op, std::string_view type) {
    if (alive(e)) return true;
    report(Errc::stale_entity, op, e, type);
    return false;
  }
  void check_unlocked(const PoolBase& p) const {
    CW_ASSERT(!p.iteration_locked(),
              "structural change to a pool while a view iterates it: record it in world.commands()");
    (void)p;
  }
  const Status& report(Errc code, const char* op, Entity e, std::string_view type);
  void erase_from(PoolBase& p, Entity e);
  void group_on_add(int group, Entity e);
  Status make_group(std::vector<TypeId> types);
  std::int64_t group_size_for(std::initializer_list<TypeId> types) const;

  std::vector<std::uint32_t> slots_;  // generation of each slot (kMaxGeneration+1 marks a free one)
  std::vector<std::uint32_t> free_;   // free slot indices, reused last-in first-out
  std::uint32_t alive_ = 0;
  std::vector<std::unique_ptr<PoolBase>> pools_;  // indexed by TypeId
  std::vector<Group> groups_;
  CommandBuffer commands_;
  Schedule schedule_;
  Status last_status_;
  std::vector<std::shared_ptr<void>> resources_;  // indexed by TypeId; shared_ptr<void> keeps T's deleter
  std::vector<TypeId> resource_order_;            // the ids held, oldest first
};

// ---- CommandBuffer templates (they need the complete World) ---------------------------------------------

template <class T>
void CommandBuffer::add(Entity e, T value) {
  static_assert(alignof(T) <= alignof(std::max_align_t), "over-aligned components are not deferred");
  void* mem = allocate(sizeof(T), alignof(T));
  ::new (mem) T(std::move(value));
  commands_.push_back(Command{[](World& w, Entity target, void* payload) {
                                if (!w.alive(target)) return false;
                                w.set<T>(target, std::move(*static_cast<T*>(payload)));
                                return true;
                              },
                              [](void* payload) { static_cast<T*>(payload)->~T(); }, mem, e});
}

template <class T>
void CommandBuffer::remove(Entity e) {
  commands_.push_back(Command{[](World& w, Entity target, void*) {
                                // Counted as skipped when the entity died or lost T first.
                                return w.has<T>(target) && static_cast<bool>(w.remove<T>(target));
                              },
                              nullptr, nullptr, e});
}

}  // namespace cw::ecs
