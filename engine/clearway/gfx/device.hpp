// The GPU device: creates, binds and destroys buffers, meshes, textures, programs and render targets,
// all behind typed handles (handle.hpp). Raw GL names never leave engine/clearway/gfx/.
//
// It needs a current GL 4.5 core context (GlContext) for its whole life, and uses direct state access
// (glCreate*, glNamed*), so creating a resource never disturbs the current bindings. A stale or invalid
// handle is refused: creation returns an invalid handle with the reason in last_error(); use on a stale
// handle is a no-op that returns false where a result is expected.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <span>
#include <string>
#include <vector>

#include "clearway/gfx/handle.hpp"
#include "clearway/gfx/vertex.hpp"
#include "clearway/math/aabb.hpp"

namespace cw::gfx {

struct TextureDesc {
  int width = 0, height = 0;           // px
  const std::uint8_t* rgba = nullptr;  // width·height·4 bytes, top row first
  bool mipmaps = true;
  bool repeat = true;  // else clamp to edge
};

enum class TargetFormat : std::uint8_t {
  rgba8,  // colour + 24-bit depth
  r32ui,  // unsigned integer ids + 24-bit depth (the object-id pass)
};

struct MeshInfo {
  std::uint32_t vertices = 0;
  std::uint32_t indices = 0;  // triangles = indices / 3
  math::Aabb bounds;          // of the vertex positions, object space (m)
};

class Device {
 public:
  Device() = default;
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  // ---- resources ------------------------------------------------------------------------------------
  BufferId create_buffer(std::size_t bytes, const void* data, bool dynamic);
  bool update_buffer(BufferId buffer, std::size_t offset, std::size_t bytes, const void* data);
  // Grows (reallocates) a dynamic buffer to at least `bytes`; contents are lost when it grows.
  bool reserve_buffer(BufferId buffer, std::size_t bytes);
  MeshId create_mesh(std::span<const Vertex> vertices, std::span<const std::uint32_t> indices);
  MeshInfo mesh_info(MeshId mesh) const;
  TextureId create_texture(const TextureDesc& desc);
  ProgramId create_program(const char* name, const char* vertex_src, const char* fragment_src);
  TargetId create_target(int width, int height, TargetFormat format);

  bool destroy(BufferId id);
  bool destroy(MeshId id);
  bool destroy(TextureId id);
  bool destroy(ProgramId id);
  bool destroy(TargetId id);

  // ---- state and drawing ----------------------------------------------------------------------------
  // Binds an off-screen target and sets the viewport to its size.
  bool bind_target(TargetId target);
  bool use_program(ProgramId program);
  int uniform(ProgramId program, const char* name) const;  // -1 when absent
  void set_uniform(ProgramId program, int location, const glm::mat4& m);
  void set_uniform(ProgramId program, int location, const glm::vec3& v);
  void set_uniform(ProgramId program, int location, const glm::vec4& v);
  void set_uniform(ProgramId program, int location, float v);
  void set_uniform(ProgramId program, int location, int v);
  bool bind_texture(unsigned unit, TextureId texture);

  // Draws `count` instances of `mesh`, reading per-instance data from `instances` starting at instance
  // `first` (Instance layout, vertex.hpp).
  bool draw_instanced(MeshId mesh, BufferId instances, std::uint32_t first, std::uint32_t count);

  // Pipeline state for the passes: colour writes, depth writes, depth test (GL_GEQUAL: reversed-Z, see
  // gl_context.hpp), back-face culling.
  void set_state(bool colour_write, bool depth_write, bool depth_test, bool cull_back);
  void clear(const glm::vec4& colour, bool colour_buffer, bool depth_buffer);
  void clear_ids(bool depth_buffer);  // r32ui target: every id to 0

  // Reads an r32ui target back, top row first.
  bool read_ids(TargetId target, std::vector<std::uint32_t>& out) const;
  // Reads an rgba8 target back as 8-bit RGBA, top row first.
  bool read_rgba(TargetId target, std::vector<std::uint8_t>& out) const;

  // ---- counters -------------------------------------------------------------------------------------
  std::uint64_t draw_calls() const { return draw_calls_; }
  std::uint64_t triangles_submitted() const { return triangles_; }
  void reset_counters() { draw_calls_ = triangles_ = 0; }
  const std::string& last_error() const { return last_error_; }

 private:
  struct Buffer {
    unsigned name = 0;
    std::size_t bytes = 0;
    bool dynamic = false;
  };
  struct Mesh {
    unsigned vao = 0, vbo = 0, ibo = 0;
    MeshInfo info;
  };
  struct Texture {
    unsigned name = 0;
  };
  struct Program {
    unsigned name = 0;
  };
  struct Target {
    unsigned fbo = 0, colour = 0, depth = 0;
    int width = 0, height = 0;
    TargetFormat format = TargetFormat::rgba8;
  };

  HandlePool<BufferTag, Buffer> buffers_;
  HandlePool<MeshTag, Mesh> meshes_;
  HandlePool<TextureTag, Texture> textures_;
  HandlePool<ProgramTag, Program> programs_;
  HandlePool<TargetTag, Target> targets_;
  std::uint64_t draw_calls_ = 0, triangles_ = 0;
  std::string last_error_;
};

}  // namespace cw::gfx
