// A 64-bit hash of chosen components, for determinism tests (STYLE.md §7): the same scene, seed and
// inputs must give the same hash frame after frame.
//
// Each (entity, component) pair is hashed on its own with FNV-1a over the bytes, salted by the type's
// name, then finalised with the splitmix64 mixer; the pairs are combined by addition, so the result does
// not depend on the order of the pools (which swap-and-pop and groups change) but only on their content.
//
// A component is hashed through a free function `void hash_append(StateHasher&, const T&)` found by
// argument-dependent lookup when one exists, else byte-wise when T is trivially copyable. A struct with
// padding bytes must provide hash_append: padding has no defined value.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <type_traits>

namespace cw::ecs {

class StateHasher {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 0x100000001b3ull;  // FNV-1a 64-bit prime
    }
  }
  template <class T>
  requires std::is_arithmetic_v<T>
  void value(T v) {
    if constexpr (std::is_floating_point_v<T>) {
      if (v == T(0)) v = T(0);  // +0 and -0 compare equal and hash equal
    }
    bytes(&v, sizeof v);
  }
  std::uint64_t state() const { return h_; }

  static std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ull;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  }
  static std::uint64_t of_string(std::string_view s) {
    StateHasher h;
    h.bytes(s.data(), s.size());
    return h.state();
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;  // FNV-1a 64-bit offset basis
};

namespace detail {
template <class T>
concept HasHashAppend = requires(StateHasher& h, const T& v) {
  hash_append(h, v);
};

template <class T>
void hash_component(StateHasher& h, const T& v) {
  if constexpr (HasHashAppend<T>) {
    hash_append(h, v);
  } else {
    static_assert(std::is_trivially_copyable_v<T>,
                  "component needs a hash_append(StateHasher&, const T&) overload to be hashed");
    h.bytes(&v, sizeof v);
  }
}
}  // namespace detail

}  // namespace cw::ecs
