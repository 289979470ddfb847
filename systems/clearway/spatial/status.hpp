// Error values of the spatial hierarchy: the run-time tier of errors (STYLE.md §6).
//
// A box with a NaN, an infinity, a coordinate beyond kMaxCoordinate or min > max, and a stale proxy id,
// are refused with a SpatialStatus whose message names the object (its user id) and the field. The tree
// is left exactly as it was, so validate() still passes and every query still answers correctly.
#pragma once

#include <cstdint>
#include <string>
#include <utility>

namespace cw::spatial {

enum class SpatialErrc : std::uint8_t {
  ok = 0,
  non_finite_box,  // a coordinate is NaN or ±inf
  out_of_range,    // |coordinate| > kMaxCoordinate (areas would overflow float)
  inverted_box,    // min > max on some axis
  stale_proxy,     // the id's generation no longer matches its node, or the node is not a leaf
  invalid_tree,    // validate(): a broken invariant (the message says which)
};

const char* to_string(SpatialErrc code);

// Converts to true on success. The message is only built on failure.
class [[nodiscard]] SpatialStatus {
 public:
  // User-provided, not defaulted: `return SpatialStatus::ok()` on the per-frame path then constructs
  // only the code and an empty string, where value-initialising a defaulted one first zero-fills all
  // 40 bytes, a cost that shows in move_proxy.
  SpatialStatus() {}  // NOLINT(modernize-use-equals-default)
  SpatialStatus(SpatialErrc code, std::string message) : code_(code), message_(std::move(message)) {}
  static SpatialStatus ok() { return {}; }

  explicit operator bool() const { return code_ == SpatialErrc::ok; }
  SpatialErrc code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  SpatialErrc code_ = SpatialErrc::ok;
  std::string message_;
};

}  // namespace cw::spatial
