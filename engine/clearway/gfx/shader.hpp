// GLSL program building with errors that name the stage and quote the driver's log.
#pragma once

#include <string>

#include "clearway/platform/status.hpp"

namespace cw::gfx {

// Compiles and links a vertex + fragment program. Returns the GL program name, or Errc::bad_format with
// "<name>: <stage> shader: <driver log>" (or "<name>: link: <driver log>").
Result<unsigned> build_program(const char* name, const char* vertex_src, const char* fragment_src);
void destroy_program(unsigned program);

}  // namespace cw::gfx
