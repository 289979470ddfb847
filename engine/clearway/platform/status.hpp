// Clearway's one error value, the run-time tier of errors (STYLE.md §6), for the engine and the systems.
//
// An operation that can fail on bad input (a stale entity, a missing component, a duplicate system name,
// an ill-formed phase, a box with NaN in it, a stale proxy id) returns a Status and leaves its object as
// it was. The code says what kind of failure it was; the message names the object and the field.
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>

#include "clearway/platform/assert.hpp"

namespace cw {

enum class Errc : std::uint8_t {
  ok = 0,
  // The ECS (engine/clearway/ecs).
  stale_entity,         // the id's generation no longer matches its slot, or the id is null
  missing_component,    // the entity does not have the requested component
  duplicate_component,  // add<T>() on an entity that already has T (use set<T>() to replace)
  entity_limit,         // all 2^20 - 1 slots are in use or retired
  duplicate_system,     // a system name already registered in the schedule
  unknown_system,       // no system of that name
  bad_phase,            // an ill-formed phase specification
  group_conflict,       // a component type is already owned by another group
  missing_resource,     // the World holds no resource of the requested type
  // The spatial hierarchy (systems/clearway/spatial).
  non_finite_box,  // a coordinate is NaN or ±inf
  out_of_range,    // |coordinate| > kMaxCoordinate (areas would overflow float)
  inverted_box,    // min > max on some axis
  stale_proxy,     // the id's generation no longer matches its node, or the node is not a leaf
  invalid_tree,    // validate(): a broken invariant (the message says which)
  // Parameters (the systems' validate() functions).
  bad_value,  // a parameter outside its range, or not finite (the message names it and the range)
  // Files and text.
  bad_file,    // a file or folder that cannot be read, written or made (the message names it and why)
  bad_format,  // a file or text that does not read as expected (the message names it and the part)
  // Devices, drivers and services.
  unavailable,  // a GL context, window, device, process or service that cannot be opened or started
};

const char* to_string(Errc code);

// Converts to true on success. The message is only built on failure, so success costs no allocation.
class [[nodiscard]] Status {
 public:
  // User-provided, not defaulted: `return Status::ok()` on a per-frame path (the dynamic tree's
  // move_proxy) then constructs only the code and an empty string, where value-initialising a defaulted
  // one first zero-fills the whole object.
  Status() {}  // NOLINT(modernize-use-equals-default)
  Status(Errc code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status ok() { return {}; }

  explicit operator bool() const { return code_ == Errc::ok; }
  Errc code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  Errc code_ = Errc::ok;
  std::string message_;
};

// What a fallible factory returns: a value, or the Status that says why there is none.
// `if (auto r = make(...)) use(*r); else report(r.message());`
template <class T>
class [[nodiscard]] Result {
 public:
  // The value, or anything T is made from (`return std::make_unique<Derived>(...);` for a base pointer).
  template <class U = T>
  requires(std::is_constructible_v<T, U&&> && !std::is_same_v<std::remove_cvref_t<U>, Status> &&
           !std::is_same_v<std::remove_cvref_t<U>, Result>) Result(U&& value)
      : value_(std::forward<U>(value)) {}  // NOLINT(google-explicit-constructor)
  // A failure. An ok Status with no value is a caller's bug.
  Result(Status failure) : status_(std::move(failure)) {  // NOLINT(google-explicit-constructor)
    CW_ASSERT(!status_, "Result built from an ok Status carries no value");
  }

  explicit operator bool() const { return static_cast<bool>(status_); }
  const Status& status() const { return status_; }
  Errc code() const { return status_.code(); }
  const std::string& message() const { return status_.message(); }

  // The value; on a failure, T's default (a null pointer, an invalid id).
  T& value() & { return value_; }
  const T& value() const& { return value_; }
  T&& value() && { return std::move(value_); }
  T& operator*() & { return value_; }
  const T& operator*() const& { return value_; }
  T&& operator*() && { return std::move(value_); }
  T* operator->() { return &value_; }
  const T* operator->() const { return &value_; }

 private:
  Status status_;
  T value_{};
};

// For a run of fallible calls that must all succeed: `first` keeps the first failure among them.
inline void keep_first_failure(Status& first, Status next) {
  if (first && !next) first = std::move(next);
}

}  // namespace cw
