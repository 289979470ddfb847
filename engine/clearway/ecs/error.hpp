// Error values of the ECS: the run-time tier of errors (STYLE.md §6).
//
// Operations that can fail on bad input (a stale entity, a missing component, a duplicate system name,
// an ill-formed phase) return a cw::Status or a null pointer and leave the World unchanged. In builds with
// CW_ASSERTS_ENABLED the same conditions also fire CW_ASSERT first, so they stop in the debugger.
#pragma once

#include <stdexcept>
#include <string>

#include "clearway/platform/status.hpp"

namespace cw::ecs {

// The ECS reports failures with Clearway's one error value (platform/status.hpp).
using cw::Errc;
using cw::keep_first_failure;
using cw::Status;
using cw::to_string;

// Thrown only by accessors that must return a reference (World::get) when asserts are off.
class Error : public std::runtime_error {
 public:
  Error(Errc code, const std::string& message) : std::runtime_error(message), code_(code) {}
  Errc code() const { return code_; }

 private:
  Errc code_;
};

}  // namespace cw::ecs
