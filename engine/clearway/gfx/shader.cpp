#include "clearway/gfx/shader.hpp"

#include <epoxy/gl.h>

#include <vector>

namespace cw::gfx {
namespace {

std::string info_log(GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program) {
    glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  } else {
    glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  }
  std::vector<char> log(static_cast<std::size_t>(length > 1 ? length : 1), '\0');
  if (is_program) {
    glGetProgramInfoLog(object, length, nullptr, log.data());
  } else {
    glGetShaderInfoLog(object, length, nullptr, log.data());
  }
  return std::string(log.data());
}

GLuint compile(GLenum stage, const char* src, const char* name, std::string& error) {
  GLuint shader = glCreateShader(stage);
  glShaderSource(shader, 1, &src, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    error = std::string(name) + ": " + (stage == GL_VERTEX_SHADER ? "vertex" : "fragment") +
            " shader: " + info_log(shader, false);
    glDeleteShader(shader);
    return 0;
  }
  return shader;
}

}  // namespace

Result<unsigned> build_program(const char* name, const char* vertex_src, const char* fragment_src) {
  std::string error;
  GLuint vs = compile(GL_VERTEX_SHADER, vertex_src, name, error);
  if (!vs) return Status(Errc::bad_format, std::move(error));
  GLuint fs = compile(GL_FRAGMENT_SHADER, fragment_src, name, error);
  if (!fs) {
    glDeleteShader(vs);
    return Status(Errc::bad_format, std::move(error));
  }
  GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    std::string log = info_log(program, true);
    glDeleteProgram(program);
    return Status(Errc::bad_format, std::string(name) + ": link: " + log);
  }
  return program;
}

void destroy_program(unsigned program) {
  if (program) glDeleteProgram(program);
}

}  // namespace cw::gfx
