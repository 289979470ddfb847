// Deferred structural changes: record now, apply at a sync point.
//
// Adding or removing components and destroying entities while a view iterates would move the very
// elements being visited, so systems record such changes here and the Schedule applies them after each
// system returns (World::flush()), in the order they were recorded. Creating an entity is always safe
// and is not deferred: it touches no pool.
//
// Commands live in a block arena that is reused after each flush, so a steady frame loop records
// commands without allocating. A command whose entity is no longer alive when it is applied (another
// command destroyed it first) is skipped and counted, not treated as an error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "clearway/ecs/entity.hpp"

namespace cw::ecs {

class World;

struct FlushResult {
  std::uint32_t applied = 0;
  std::uint32_t skipped = 0;  // commands whose entity had died before they ran
};

class CommandBuffer {
 public:
  CommandBuffer() = default;
  ~CommandBuffer() { clear(); }
  CommandBuffer(const CommandBuffer&) = delete;
  CommandBuffer& operator=(const CommandBuffer&) = delete;

  void destroy(Entity e);
  template <class T>
  void add(Entity e, T value);  // add, or replace if present (World::set)
  template <class T>
  void remove(Entity e);

  std::size_t size() const { return commands_.size(); }
  bool empty() const { return commands_.empty(); }

  // Applies every command in order, then clears. Defined in world.hpp.
  FlushResult apply(World& world);
  void clear();

 private:
  struct Command {
    bool (*run)(World&, Entity, void* payload);  // returns false when skipped
    void (*destroy)(void* payload);
    void* payload;
    Entity entity;
  };
  static constexpr std::size_t kBlockBytes = 64 * 1024;

  void* allocate(std::size_t bytes, std::size_t align);

  std::vector<Command> commands_;
  std::vector<std::unique_ptr<std::byte[]>> blocks_;
  std::vector<std::unique_ptr<std::byte[]>> oversized_;  // payloads larger than a block
  std::size_t block_ = 0;
  std::size_t offset_ = 0;
};

}  // namespace cw::ecs
