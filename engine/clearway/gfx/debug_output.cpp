#include "clearway/gfx/debug_output.hpp"

#include <epoxy/gl.h>

#include <atomic>

#include "clearway/platform/log.hpp"

namespace cw::gfx {
namespace {

std::atomic<std::uint32_t> g_errors{0};

void GLAPIENTRY on_message(GLenum, GLenum type, GLuint id, GLenum severity, GLsizei, const GLchar* message,
                           const void*) {
  if (type == GL_DEBUG_TYPE_ERROR) {
    g_errors.fetch_add(1, std::memory_order_relaxed);
    cw::log(LogLevel::error, "GL error %u: %s", id, message);
  } else if (severity == GL_DEBUG_SEVERITY_HIGH || severity == GL_DEBUG_SEVERITY_MEDIUM) {
    cw::log(LogLevel::warn, "GL: %s", message);
  } else {
    cw::log(LogLevel::debug, "GL: %s", message);
  }
}

}  // namespace

bool install_debug_output() {
  if (epoxy_gl_version() < 43 && !epoxy_has_gl_extension("GL_KHR_debug")) return false;
  glEnable(GL_DEBUG_OUTPUT);
  glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  glDebugMessageCallback(on_message, nullptr);
  glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_TRUE);
  return true;
}

std::uint32_t gl_debug_error_count() {
  return g_errors.load(std::memory_order_relaxed);
}

}  // namespace cw::gfx
