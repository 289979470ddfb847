#include "clearway/ecs/world.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>

namespace cw::ecs {

namespace detail {
TypeId next_type_id() {
  static std::atomic<TypeId> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace detail

namespace {
// A free slot keeps the generation its next entity will get, with this bit set so no id matches it.
constexpr std::uint32_t kDeadBit = 0x80000000u;
// A slot whose generation is exhausted stays dead for good.
constexpr std::uint32_t kRetired = 0xFFFFFFFFu;
}  // namespace

Entity World::create() {
  std::uint32_t index;
  if (!free_.empty()) {
    index = free_.back();
    free_.pop_back();
    slots_[index] &= ~kDeadBit;
  } else {
    if (slots_.size() > Entity::kMaxIndex) {
      last_status_ = Status(Errc::entity_limit, "create: all " + std::to_string(Entity::kMaxIndex + 1) +
                                                    " entity slots are in use or retired");
      return kNullEntity;
    }
    index = static_cast<std::uint32_t>(slots_.size());
    slots_.push_back(0);
  }
  ++alive_;
  return Entity::make(index, slots_[index]);
}

Status World::destroy(Entity e) {
  if (!check_alive(e, "destroy", "")) return last_status_;
  // Check every pool before touching any, so a violated contract leaves the entity whole.
  for (const auto& p : pools_) {
    if (p && p->contains(e)) check_unlocked(*p);
  }
  for (auto& p : pools_) {
    if (p && p->contains(e)) erase_from(*p, e);
  }
  const std::uint32_t index = e.index();
  const std::uint32_t next = e.generation() + 1;
  if (next > Entity::kMaxGeneration) {
    slots_[index] = kRetired;  // never reused: a stale id of this slot can never alias a new entity
  } else {
    slots_[index] = next | kDeadBit;
    free_.push_back(index);
  }
  --alive_;
  return Status::ok();
}

const Status& World::report(Errc code, const char* op, Entity e, std::string_view type) {
  // Built with snprintf rather than operator+ chains: GCC 12 emits a false -Wrestrict on the latter.
  const std::string t(type);
  const char* open = t.empty() ? "" : "<";
  const char* close = t.empty() ? "" : ">";
  char msg[320];
  const unsigned index = e.index(), generation = e.generation();
  switch (code) {
    case Errc::stale_entity:
      if (e.is_null()) {
        std::snprintf(msg, sizeof msg, "%s%s%s%s: the null entity", op, open, t.c_str(), close);
      } else if (index >= slots_.size()) {
        std::snprintf(msg, sizeof msg, "%s%s%s%s: entity %u:v%u was never created by this world", op, open,
                      t.c_str(), close, index, generation);
      } else {
        std::snprintf(msg, sizeof msg, "%s%s%s%s: entity %u:v%u is stale: it was destroyed", op, open,
                      t.c_str(), close, index, generation);
      }
      break;
    case Errc::missing_component:
      std::snprintf(msg, sizeof msg, "%s%s%s%s: entity %u:v%u has no %s", op, open, t.c_str(), close, index,
                    generation, t.c_str());
      break;
    case Errc::duplicate_component:
      std::snprintf(msg, sizeof msg, "%s%s%s%s: entity %u:v%u already has a %s (use set<> to replace it)", op,
                    open, t.c_str(), close, index, generation, t.c_str());
      break;
    default:
      std::snprintf(msg, sizeof msg, "%s%s%s%s: entity %u:v%u: %s", op, open, t.c_str(), close, index,
                    generation, to_string(code));
      break;
  }
  last_status_ = Status(code, msg);
  if constexpr (kAssertsEnabled)
    assert_failed(__FILE__, __LINE__, to_string(code), last_status_.message().c_str());
  return last_status_;
}

void World::erase_from(PoolBase& p, Entity e) {
  std::uint32_t pos = p.entities().find(e);
  if (p.owner_group() >= 0) {
    Group& g = groups_[static_cast<std::size_t>(p.owner_group())];
    if (pos < g.size) {
      // Move e to the end of the group region in every owned pool, then shrink the region.
      const std::uint32_t last = g.size - 1;
      for (TypeId t : g.types) {
        PoolBase& q = *pools_[t];
        check_unlocked(q);
        q.swap_at(q.entities().find(e), last);
      }
      --g.size;
      pos = last;
    }
  }
  p.erase_at(pos);
}

void World::group_on_add(int group, Entity e) {
  Group& g = groups_[static_cast<std::size_t>(group)];
  for (TypeId t : g.types) {
    if (!pools_[t]->contains(e)) return;
  }
  for (TypeId t : g.types) {
    PoolBase& q = *pools_[t];
    check_unlocked(q);
    q.swap_at(q.entities().find(e), g.size);
  }
  ++g.size;
}

Status World::make_group(std::vector<TypeId> types) {
  std::sort(types.begin(), types.end());
  if (std::adjacent_find(types.begin(), types.end()) != types.end()) {
    return last_status_ = Status(Errc::group_conflict, "group: a type is listed twice");
  }
  for (TypeId t : types) {
    const int owner = pools_[t]->owner_group();
    if (owner < 0) continue;
    if (groups_[static_cast<std::size_t>(owner)].types == types) return Status::ok();  // declared before
    return last_status_ = Status(Errc::group_conflict, "group: " + std::string(pools_[t]->type_name()) +
                                                           " is already owned by another group");
  }
  for (TypeId t : types) {
    if (pools_[t]->iteration_locked()) {
      CW_ASSERT(false, "group: declared while a view iterates one of its pools");
    }
  }
  const int index = static_cast<int>(groups_.size());
  groups_.push_back(Group{types, 0});
  const PoolBase* lead = nullptr;
  for (TypeId t : types) {
    pools_[t]->set_owner_group(index);
    if (!lead || pools_[t]->size() < lead->size()) lead = pools_[t].get();
  }
  const std::vector<Entity> members(lead->entities().data(), lead->entities().data() + lead->size());
  for (Entity e : members) group_on_add(index, e);
  return Status::ok();
}

std::int64_t World::group_size_for(std::initializer_list<TypeId> types) const {
  if (types.size() < 2) return -1;
  const TypeId first = *types.begin();
  if (first >= pools_.size() || !pools_[first]) return -1;
  const int owner = pools_[first]->owner_group();
  if (owner < 0) return -1;
  const Group& g = groups_[static_cast<std::size_t>(owner)];
  if (g.types.size() != types.size()) return -1;
  for (TypeId t : types) {
    if (t >= pools_.size() || !pools_[t] || pools_[t]->owner_group() != owner) return -1;
  }
  return g.size;
}

void World::run_frame(double frame_seconds) {
  run_frame_ns(static_cast<std::int64_t>(frame_seconds * 1e9 + (frame_seconds >= 0 ? 0.5 : -0.5)));
}

// ---- CommandBuffer --------------------------------------------------------------------------------------

void CommandBuffer::destroy(Entity e) {
  commands_.push_back(Command{[](World& w, Entity target, void*) {
                                // Counted as skipped when the entity died first.
                                return w.alive(target) && static_cast<bool>(w.destroy(target));
                              },
                              nullptr, nullptr, e});
}

void* CommandBuffer::allocate(std::size_t bytes, std::size_t align) {
  if (bytes > kBlockBytes / 4) {
    oversized_.push_back(std::make_unique<std::byte[]>(bytes));  // operator new aligns to max_align_t
    return oversized_.back().get();
  }
  offset_ = (offset_ + align - 1) / align * align;
  if (block_ < blocks_.size() && offset_ + bytes > kBlockBytes) {
    ++block_;
    offset_ = 0;
  }
  if (block_ >= blocks_.size()) {
    blocks_.push_back(std::make_unique<std::byte[]>(kBlockBytes));
    offset_ = 0;
  }
  void* p = blocks_[block_].get() + offset_;
  offset_ += bytes;
  return p;
}

FlushResult CommandBuffer::apply(World& world) {
  FlushResult result;
  // Commands recorded while applying (a component's set() is plain, but be safe) land after these.
  for (std::size_t i = 0; i < commands_.size(); ++i) {
    const Command c = commands_[i];
    if (c.run(world, c.entity, c.payload)) {
      ++result.applied;
    } else {
      ++result.skipped;
    }
  }
  clear();
  return result;
}

void CommandBuffer::clear() {
  for (const Command& c : commands_) {
    if (c.destroy) c.destroy(c.payload);
  }
  commands_.clear();
  oversized_.clear();
  block_ = 0;
  offset_ = 0;
}

}  // namespace cw::ecs
