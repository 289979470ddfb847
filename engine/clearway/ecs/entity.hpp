// Entity ids: 32 bits, a 20-bit slot index and a 12-bit generation (the EnTT layout).
//
// The generation of a slot is bumped each time its entity is destroyed, so an id kept past destroy() no
// longer matches the slot and every use of it is detected. A slot whose generation would wrap is retired
// instead of reused, so a stale id can never alias a newer entity. Up to 2^20 - 1 entities live at once.
#pragma once

#include <cstdint>

namespace cw::ecs {

struct Entity {
  static constexpr std::uint32_t kIndexBits = 20;
  static constexpr std::uint32_t kGenerationBits = 12;
  static constexpr std::uint32_t kIndexMask = (1u << kIndexBits) - 1u;
  static constexpr std::uint32_t kGenerationMask = (1u << kGenerationBits) - 1u;
  static constexpr std::uint32_t kMaxIndex = kIndexMask - 1u;  // kIndexMask itself marks "null"
  static constexpr std::uint32_t kMaxGeneration = kGenerationMask;

  std::uint32_t id = 0xFFFFFFFFu;  // the null entity

  static constexpr Entity make(std::uint32_t index, std::uint32_t generation) {
    return Entity{(generation << kIndexBits) | (index & kIndexMask)};
  }
  constexpr std::uint32_t index() const { return id & kIndexMask; }
  constexpr std::uint32_t generation() const { return id >> kIndexBits; }
  constexpr bool is_null() const { return index() == kIndexMask; }

  friend constexpr bool operator==(Entity a, Entity b) { return a.id == b.id; }
  friend constexpr bool operator<(Entity a, Entity b) { return a.id < b.id; }
};

static_assert(Entity::kIndexBits + Entity::kGenerationBits == 32, "an entity id is exactly 32 bits");
static_assert((Entity::kIndexMask & (Entity::kGenerationMask << Entity::kIndexBits)) == 0,
              "index and generation bits do not overlap");
static_assert(sizeof(Entity) == 4);

inline constexpr Entity kNullEntity{};

}  // namespace cw::ecs
