// A moving object's handle in the dynamic tree: its leaf node and that node's generation, so an id kept
// past destroy_proxy() is detected (the sokol / EnTT pattern of engine/clearway/ecs/entity.hpp). Generations are
// 32-bit: a node would have to be freed 2^32 times before an id could alias.
#pragma once

#include <cstdint>

namespace cw::spatial {

struct ProxyId {
  std::uint32_t index = 0xFFFFFFFFu;
  std::uint32_t generation = 0;
  bool is_null() const { return index == 0xFFFFFFFFu; }
  friend bool operator==(const ProxyId&, const ProxyId&) = default;
};

}  // namespace cw::spatial
