#include "clearway/gfx/device.hpp"

#include <epoxy/gl.h>

#include <cmath>
#include <cstring>
#include <glm/gtc/type_ptr.hpp>

#include "clearway/gfx/shader.hpp"

namespace cw::gfx {

Device::~Device() {
  buffers_.for_each([](Buffer& b) { glDeleteBuffers(1, &b.name); });
  meshes_.for_each([](Mesh& m) {
    glDeleteVertexArrays(1, &m.vao);
    glDeleteBuffers(1, &m.vbo);
    glDeleteBuffers(1, &m.ibo);
  });
  textures_.for_each([](Texture& t) { glDeleteTextures(1, &t.name); });
  programs_.for_each([](Program& p) { glDeleteProgram(p.name); });
  targets_.for_each([](Target& t) {
    glDeleteFramebuffers(1, &t.fbo);
    glDeleteRenderbuffers(1, &t.colour);
    glDeleteRenderbuffers(1, &t.depth);
  });
}

BufferId Device::create_buffer(std::size_t bytes, const void* data, bool dynamic) {
  Buffer b;
  b.bytes = bytes;
  b.dynamic = dynamic;
  glCreateBuffers(1, &b.name);
  glNamedBufferData(b.name, static_cast<GLsizeiptr>(bytes), data, dynamic ? GL_STREAM_DRAW : GL_STATIC_DRAW);
  return buffers_.insert(b);
}

bool Device::update_buffer(BufferId id, std::size_t offset, std::size_t bytes, const void* data) {
  Buffer* b = buffers_.get(id);
  if (!b || offset + bytes > b->bytes) {
    last_error_ =
        b ? "update_buffer: write past the end of the buffer" : "update_buffer: stale buffer handle";
    return false;
  }
  glNamedBufferSubData(b->name, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
  return true;
}

bool Device::reserve_buffer(BufferId id, std::size_t bytes) {
  Buffer* b = buffers_.get(id);
  if (!b) {
    last_error_ = "reserve_buffer: stale buffer handle";
    return false;
  }
  if (bytes <= b->bytes) return true;
  std::size_t grown = b->bytes ? b->bytes : 1024;
  while (grown < bytes) grown *= 2;
  glNamedBufferData(b->name, static_cast<GLsizeiptr>(grown), nullptr,
                    b->dynamic ? GL_STREAM_DRAW : GL_STATIC_DRAW);
  b->bytes = grown;
  return true;
}

MeshId Device::create_mesh(std::span<const Vertex> vertices, std::span<const std::uint32_t> indices) {
  if (vertices.empty() || indices.empty() || indices.size() % 3 != 0) {
    last_error_ = "create_mesh: needs vertices and a whole number of triangles";
    return {};
  }
  for (std::uint32_t i : indices) {
    if (i >= vertices.size()) {
      last_error_ = "create_mesh: index " + std::to_string(i) + " is out of range for " +
                    std::to_string(vertices.size()) + " vertices";
      return {};
    }
  }
  Mesh m;
  m.info.vertices = static_cast<std::uint32_t>(vertices.size());
  m.info.indices = static_cast<std::uint32_t>(indices.size());
  for (const Vertex& v : vertices) m.info.bounds.grow(glm::vec3(v.position[0], v.position[1], v.position[2]));
  glCreateBuffers(1, &m.vbo);
  glNamedBufferStorage(m.vbo, static_cast<GLsizeiptr>(vertices.size_bytes()), vertices.data(), 0);
  glCreateBuffers(1, &m.ibo);
  glNamedBufferStorage(m.ibo, static_cast<GLsizeiptr>(indices.size_bytes()), indices.data(), 0);
  glCreateVertexArrays(1, &m.vao);
  glVertexArrayVertexBuffer(m.vao, 0, m.vbo, 0, sizeof(Vertex));
  glVertexArrayElementBuffer(m.vao, m.ibo);
  const GLuint attribs[3][2] = {{0, 3}, {1, 3}, {2, 2}};
  const GLuint offsets[3] = {offsetof(Vertex, position), offsetof(Vertex, normal), offsetof(Vertex, uv)};
  for (int a = 0; a < 3; ++a) {
    glEnableVertexArrayAttrib(m.vao, attribs[a][0]);
    glVertexArrayAttribFormat(m.vao, attribs[a][0], static_cast<GLint>(attribs[a][1]), GL_FLOAT, GL_FALSE,
                              offsets[a]);
    glVertexArrayAttribBinding(m.vao, attribs[a][0], 0);
  }
  // Per-instance attributes come from binding 1, attached at draw time.
  for (GLuint column = 0; column < 4; ++column) {
    glEnableVertexArrayAttrib(m.vao, 3 + column);
    glVertexArrayAttribFormat(m.vao, 3 + column, 4, GL_FLOAT, GL_FALSE,
                              static_cast<GLuint>(offsetof(Instance, model) + column * 16));
    glVertexArrayAttribBinding(m.vao, 3 + column, 1);
  }
  glEnableVertexArrayAttrib(m.vao, 7);
  glVertexArrayAttribFormat(m.vao, 7, 4, GL_FLOAT, GL_FALSE, offsetof(Instance, colour));
  glVertexArrayAttribBinding(m.vao, 7, 1);
  glEnableVertexArrayAttrib(m.vao, 8);
  glVertexArrayAttribIFormat(m.vao, 8, 1, GL_UNSIGNED_INT, offsetof(Instance, id));
  glVertexArrayAttribBinding(m.vao, 8, 1);
  glVertexArrayBindingDivisor(m.vao, 1, 1);
  return meshes_.insert(m);
}

MeshInfo Device::mesh_info(MeshId id) const {
  const Mesh* m = meshes_.get(id);
  return m ? m->info : MeshInfo{};
}

TextureId Device::create_texture(const TextureDesc& d) {
  if (d.width <= 0 || d.height <= 0 || !d.rgba) {
    last_error_ = "create_texture: needs a positive size and pixel data";
    return {};
  }
  Texture t;
  glCreateTextures(GL_TEXTURE_2D, 1, &t.name);
  int levels = 1;
  if (d.mipmaps) levels = 1 + static_cast<int>(std::floor(std::log2(std::max(d.width, d.height))));
  // Stored as plain RGBA8: shading works in display space, like the framebuffer (no sRGB decode).
  glTextureStorage2D(t.name, levels, GL_RGBA8, d.width, d.height);
  // Our images are top row first; GL's texture origin is the bottom row, and glTF's UV origin is the
  // top-left corner, so uploading top-first makes v = 0 the top row as glTF expects.
  glTextureSubImage2D(t.name, 0, 0, 0, d.width, d.height, GL_RGBA, GL_UNSIGNED_BYTE, d.rgba);
  if (d.mipmaps) glGenerateTextureMipmap(t.name);
  glTextureParameteri(t.name, GL_TEXTURE_MIN_FILTER, d.mipmaps ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
  glTextureParameteri(t.name, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  // Roads are seen at grazing angles; without anisotropic filtering their markings blur to grey. Not on
  // llvmpipe: Mesa 22.3's software anisotropic filter can take seconds for one road tile seen at a grazing
  // angle (measured here: 11.6 s for a single 3-lane tile from a driver's eye 1.2 m above it), which
  // froze the game; there the markings fall back to trilinear filtering.
  static const bool software = [] {
    const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return r && (std::strstr(r, "llvmpipe") || std::strstr(r, "softpipe"));
  }();
  if (d.mipmaps && !software && epoxy_has_gl_extension("GL_EXT_texture_filter_anisotropic")) {
    glTextureParameterf(t.name, GL_TEXTURE_MAX_ANISOTROPY_EXT, 8.0f);
  }
  const GLint wrap = d.repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
  glTextureParameteri(t.name, GL_TEXTURE_WRAP_S, wrap);
  glTextureParameteri(t.name, GL_TEXTURE_WRAP_T, wrap);
  return textures_.insert(t);
}

ProgramId Device::create_program(const char* name, const char* vertex_src, const char* fragment_src) {
  Result<unsigned> p = build_program(name, vertex_src, fragment_src);
  if (!p) {
    last_error_ = p.message();
    return {};
  }
  return programs_.insert(Program{*p});
}

TargetId Device::create_target(int width, int height, TargetFormat format) {
  if (width <= 0 || height <= 0) {
    last_error_ = "create_target: needs a positive size";
    return {};
  }
  Target t;
  t.width = width;
  t.height = height;
  t.format = format;
  glCreateRenderbuffers(1, &t.colour);
  glNamedRenderbufferStorage(t.colour, format == TargetFormat::r32ui ? GL_R32UI : GL_RGBA8, width, height);
  glCreateRenderbuffers(1, &t.depth);
  glNamedRenderbufferStorage(t.depth, GL_DEPTH_COMPONENT32F, width, height);  // reversed-Z (gl_context.hpp)
  glCreateFramebuffers(1, &t.fbo);
  glNamedFramebufferRenderbuffer(t.fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.colour);
  glNamedFramebufferRenderbuffer(t.fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth);
  if (glCheckNamedFramebufferStatus(t.fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    glDeleteFramebuffers(1, &t.fbo);
    glDeleteRenderbuffers(1, &t.colour);
    glDeleteRenderbuffers(1, &t.depth);
    last_error_ = "create_target: framebuffer incomplete";
    return {};
  }
  return targets_.insert(t);
}

bool Device::destroy(BufferId id) {
  Buffer* b = buffers_.get(id);
  if (!b) return false;
  glDeleteBuffers(1, &b->name);
  return buffers_.erase(id);
}

bool Device::destroy(MeshId id) {
  Mesh* m = meshes_.get(id);
  if (!m) return false;
  glDeleteVertexArrays(1, &m->vao);
  glDeleteBuffers(1, &m->vbo);
  glDeleteBuffers(1, &m->ibo);
  return meshes_.erase(id);
}

bool Device::destroy(TextureId id) {
  Texture* t = textures_.get(id);
  if (!t) return false;
  glDeleteTextures(1, &t->name);
  return textures_.erase(id);
}

bool Device::destroy(ProgramId id) {
  Program* p = programs_.get(id);
  if (!p) return false;
  glDeleteProgram(p->name);
  return programs_.erase(id);
}

bool Device::destroy(TargetId id) {
  Target* t = targets_.get(id);
  if (!t) return false;
  glDeleteFramebuffers(1, &t->fbo);
  glDeleteRenderbuffers(1, &t->colour);
  glDeleteRenderbuffers(1, &t->depth);
  return targets_.erase(id);
}

bool Device::bind_target(TargetId id) {
  const Target* t = targets_.get(id);
  if (!t) return false;
  glBindFramebuffer(GL_FRAMEBUFFER, t->fbo);
  glViewport(0, 0, t->width, t->height);
  return true;
}

bool Device::use_program(ProgramId id) {
  const Program* p = programs_.get(id);
  if (!p) return false;
  glUseProgram(p->name);
  return true;
}

int Device::uniform(ProgramId id, const char* name) const {
  const Program* p = programs_.get(id);
  return p ? glGetUniformLocation(p->name, name) : -1;
}

void Device::set_uniform(ProgramId id, int loc, const glm::mat4& m) {
  if (const Program* p = programs_.get(id))
    glProgramUniformMatrix4fv(p->name, loc, 1, GL_FALSE, glm::value_ptr(m));
}
void Device::set_uniform(ProgramId id, int loc, const glm::vec3& v) {
  if (const Program* p = programs_.get(id)) glProgramUniform3fv(p->name, loc, 1, glm::value_ptr(v));
}
void Device::set_uniform(ProgramId id, int loc, const glm::vec4& v) {
  if (const Program* p = programs_.get(id)) glProgramUniform4fv(p->name, loc, 1, glm::value_ptr(v));
}
void Device::set_uniform(ProgramId id, int loc, float v) {
  if (const Program* p = programs_.get(id)) glProgramUniform1f(p->name, loc, v);
}
void Device::set_uniform(ProgramId id, int loc, int v) {
  if (const Program* p = programs_.get(id)) glProgramUniform1i(p->name, loc, v);
}

bool Device::bind_texture(unsigned unit, TextureId id) {
  const Texture* t = textures_.get(id);
  glBindTextureUnit(unit, t ? t->name : 0);
  return t != nullptr;
}

bool Device::draw_instanced(MeshId mesh, BufferId instances, std::uint32_t first, std::uint32_t count) {
  const Mesh* m = meshes_.get(mesh);
  const Buffer* b = buffers_.get(instances);
  if (!m || !b || (static_cast<std::size_t>(first) + count) * sizeof(Instance) > b->bytes) return false;
  if (count == 0) return true;
  glVertexArrayVertexBuffer(m->vao, 1, b->name, static_cast<GLintptr>(first) * sizeof(Instance),
                            sizeof(Instance));
  glBindVertexArray(m->vao);
  glDrawElementsInstanced(GL_TRIANGLES, static_cast<GLsizei>(m->info.indices), GL_UNSIGNED_INT, nullptr,
                          static_cast<GLsizei>(count));
  ++draw_calls_;
  triangles_ += static_cast<std::uint64_t>(m->info.indices / 3) * count;
  return true;
}

void Device::set_state(bool colour_write, bool depth_write, bool depth_test, bool cull_back) {
  const GLboolean c = colour_write ? GL_TRUE : GL_FALSE;
  glColorMask(c, c, c, c);
  glDepthMask(depth_write ? GL_TRUE : GL_FALSE);
  if (depth_test) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_GEQUAL);  // reversed-Z: nearer is larger
  } else {
    glDisable(GL_DEPTH_TEST);
  }
  if (cull_back) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
  } else {
    glDisable(GL_CULL_FACE);
  }
}

void Device::clear(const glm::vec4& colour, bool colour_buffer, bool depth_buffer) {
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glClearColor(colour.r, colour.g, colour.b, colour.a);
  glClearDepth(0.0);  // reversed-Z: 0 is the far plane
  glClear((colour_buffer ? GL_COLOR_BUFFER_BIT : 0u) | (depth_buffer ? GL_DEPTH_BUFFER_BIT : 0u));
}

void Device::clear_ids(bool depth_buffer) {
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  const GLuint zero[4] = {0, 0, 0, 0};
  glClearBufferuiv(GL_COLOR, 0, zero);
  if (depth_buffer) {
    glDepthMask(GL_TRUE);
    const GLfloat far_depth = 0.0f;  // reversed-Z
    glClearBufferfv(GL_DEPTH, 0, &far_depth);
  }
}

bool Device::read_ids(TargetId id, std::vector<std::uint32_t>& out) const {
  const Target* t = targets_.get(id);
  if (!t || t->format != TargetFormat::r32ui) return false;
  const std::size_t w = static_cast<std::size_t>(t->width), h = static_cast<std::size_t>(t->height);
  out.resize(w * h);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, t->fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, t->width, t->height, GL_RED_INTEGER, GL_UNSIGNED_INT, out.data());
  // Flip to top row first, in place.
  for (std::size_t y = 0; y < h / 2; ++y) {
    std::swap_ranges(out.begin() + static_cast<std::ptrdiff_t>(y * w),
                     out.begin() + static_cast<std::ptrdiff_t>((y + 1) * w),
                     out.begin() + static_cast<std::ptrdiff_t>((h - 1 - y) * w));
  }
  return true;
}

bool Device::read_rgba(TargetId id, std::vector<std::uint8_t>& out) const {
  const Target* t = targets_.get(id);
  if (!t || t->format != TargetFormat::rgba8) return false;
  const std::size_t row = static_cast<std::size_t>(t->width) * 4, h = static_cast<std::size_t>(t->height);
  out.resize(row * h);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, t->fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, t->width, t->height, GL_RGBA, GL_UNSIGNED_BYTE, out.data());
  for (std::size_t y = 0; y < h / 2; ++y) {
    std::swap_ranges(out.begin() + static_cast<std::ptrdiff_t>(y * row),
                     out.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
                     out.begin() + static_cast<std::ptrdiff_t>((h - 1 - y) * row));
  }
  return true;
}

}  // namespace cw::gfx
