// KHR_debug output routed to the log. Messages of type error are also counted, so a test can fail on a
// GL error it did not check for with glGetError (the gfx test fixture asserts the count stays zero).
#pragma once

#include <cstdint>

namespace cw::gfx {

// Installs the callback on the current context (synchronous, so the message points at the call).
// Returns false when the context has no KHR_debug.
bool install_debug_output();

// Errors reported through KHR_debug since start-up, on any context.
std::uint32_t gl_debug_error_count();

}  // namespace cw::gfx
