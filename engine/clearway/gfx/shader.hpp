// GLSL program building with errors that name the stage and quote the driver's log.
#pragma once

#include <string>

namespace cw::gfx {

// Compiles and links a vertex + fragment program. Returns the GL program name, or 0 with `error` set to
// "<name>: <stage> shader: <driver log>".
unsigned build_program(const char* name, const char* vertex_src, const char* fragment_src,
                       std::string& error);
void destroy_program(unsigned program);

}  // namespace cw::gfx
