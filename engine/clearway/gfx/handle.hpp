// Typed GPU resource handles: a pool index and a generation in 32 bits (sokol_gfx style, STYLE.md §1).
//
// Each resource kind has its own handle type, so passing a MeshId where a TextureId is expected does not
// compile. Zero is the invalid handle, so a value-initialised handle means "none". When a resource is
// destroyed its slot's generation is bumped, and every later use of the old handle is detected (the
// 12-bit generation wraps after 4095 reuses of one slot).
#pragma once

#include <cstdint>
#include <vector>

namespace cw::gfx {

template <class Tag>
struct Handle {
  static constexpr std::uint32_t kIndexBits = 20;
  static constexpr std::uint32_t kIndexMask = (1u << kIndexBits) - 1u;

  std::uint32_t id = 0;  // 0: invalid

  static constexpr Handle make(std::uint32_t index, std::uint32_t generation) {
    return Handle{(generation << kIndexBits) | ((index + 1) & kIndexMask)};
  }
  constexpr bool valid() const { return id != 0; }
  constexpr std::uint32_t index() const { return (id & kIndexMask) - 1; }
  constexpr std::uint32_t generation() const { return id >> kIndexBits; }
  friend constexpr bool operator==(Handle a, Handle b) { return a.id == b.id; }
};

struct BufferTag;
struct TextureTag;
struct MeshTag;
struct ProgramTag;
struct QueryTag;
struct TargetTag;
using BufferId = Handle<BufferTag>;
using TextureId = Handle<TextureTag>;
using MeshId = Handle<MeshTag>;
using ProgramId = Handle<ProgramTag>;
using QueryId = Handle<QueryTag>;
using TargetId = Handle<TargetTag>;

// Slots of one resource kind: dense storage, a free list, generations. get() returns nullptr for an
// invalid, stale or out-of-range handle.
template <class Tag, class T>
class HandlePool {
 public:
  using Id = Handle<Tag>;

  Id insert(T value) {
    std::uint32_t index;
    if (!free_.empty()) {
      index = free_.back();
      free_.pop_back();
      items_[index] = std::move(value);
    } else {
      index = static_cast<std::uint32_t>(items_.size());
      items_.push_back(std::move(value));
      generations_.push_back(1);
      live_.push_back(false);
    }
    live_[index] = true;
    return Id::make(index, generations_[index]);
  }

  T* get(Id id) {
    if (!id.valid()) return nullptr;
    const std::uint32_t i = id.index();
    if (i >= items_.size() || !live_[i] || generations_[i] != id.generation()) return nullptr;
    return &items_[i];
  }
  const T* get(Id id) const { return const_cast<HandlePool*>(this)->get(id); }

  // Frees the slot; false for an invalid or stale handle.
  bool erase(Id id) {
    if (!get(id)) return false;
    const std::uint32_t i = id.index();
    live_[i] = false;
    generations_[i] = (generations_[i] + 1) & 0xFFFu;
    if (generations_[i] == 0) generations_[i] = 1;  // generation 0 never appears in a live handle
    free_.push_back(i);
    return true;
  }

  std::uint32_t size() const { return static_cast<std::uint32_t>(items_.size() - free_.size()); }

  template <class F>
  void for_each(F&& f) {
    for (std::uint32_t i = 0; i < items_.size(); ++i) {
      if (live_[i]) f(items_[i]);
    }
  }

 private:
  std::vector<T> items_;
  std::vector<std::uint32_t> generations_;
  std::vector<bool> live_;
  std::vector<std::uint32_t> free_;
};

}  // namespace cw::gfx
