// Dense, process-wide ids for component types, used to index the World's pool table.
//
// Ids are handed out on first use, so their values depend on the order in which types are first
// touched. Nothing that must be deterministic (state hashes, iteration order, schedule order) depends
// on them.
#pragma once

#include <cstdint>
#include <string_view>

namespace cw::ecs {

using TypeId = std::uint32_t;

namespace detail {
TypeId next_type_id();

template <class T>
constexpr std::string_view pretty_name() {
  constexpr std::string_view f = __PRETTY_FUNCTION__;  // "... [with T = Name; ...]"
  constexpr auto start = f.find("T = ") + 4;
  constexpr auto end = f.find_first_of(";]", start);
  return f.substr(start, end - start);
}
}  // namespace detail

template <class T>
TypeId type_id() {
  static const TypeId id = detail::next_type_id();
  return id;
}

// Human-readable type name for error messages, e.g. "Position" or "game::Transform".
template <class T>
constexpr std::string_view type_name() {
  return detail::pretty_name<T>();
}

}  // namespace cw::ecs
