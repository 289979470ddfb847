// Error values of the ECS: the run-time tier of errors (STYLE.md §6).
//
// Operations that can fail on bad input (a stale entity, a missing component, a duplicate system name,
// an ill-formed phase) return a Status or a null pointer and leave the World unchanged. In builds with
// CW_ASSERTS_ENABLED the same conditions also fire CW_ASSERT first, so they stop in the debugger.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace cw::ecs {

enum class Errc {
  ok = 0,
  stale_entity,         // the id's generation no longer matches its slot, or the id is null
  missing_component,    // the entity does not have the requested component
  duplicate_component,  // add<T>() on an entity that already has T (use set<T>() to replace)
  entity_limit,         // all 2^20 - 1 slots are in use or retired
  duplicate_system,     // a system name already registered in the schedule
  unknown_system,       // no system of that name
  bad_phase,            // an ill-formed phase specification
  group_conflict,       // a component type is already owned by another group
};

const char* to_string(Errc code);

// The result of an operation that returns nothing else. Converts to true on success. The message is
// only built on failure, so success costs no allocation.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Errc code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status ok() { return {}; }

  explicit operator bool() const { return code_ == Errc::ok; }
  Errc code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  Errc code_ = Errc::ok;
  std::string message_;
};

// For a run of fallible calls that must all succeed: `first` keeps the first failure among them.
inline void keep_first_failure(Status& first, Status next) {
  if (first && !next) first = std::move(next);
}

// Thrown only by accessors that must return a reference (World::get) when asserts are off.
class Error : public std::runtime_error {
 public:
  Error(Errc code, const std::string& message) : std::runtime_error(message), code_(code) {}
  Errc code() const { return code_; }

 private:
  Errc code_;
};

}  // namespace cw::ecs
