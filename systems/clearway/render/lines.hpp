// Coloured line segments over the frame: the culling view's frustum, hierarchy boxes and car outlines,
// and the HUD's "wireframe boxes" in the driver's view. Positions are world doubles, made relative to the
// view's eye in double before they become floats (camera-relative, as the renderer does), so lines stay
// exact far from the origin.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "clearway/render/renderer.hpp"

namespace cw::render {

class Lines {
 public:
  explicit Lines(gfx::Device& device) : device_(device) {}
  ~Lines();
  Lines(const Lines&) = delete;
  Lines& operator=(const Lines&) = delete;

  // Builds the program and the vertex array. Errc::unavailable, naming the shader, on failure.
  Status init();

  void clear() { points_.clear(); }
  void add(const glm::dvec3& a, const glm::dvec3& b, const glm::vec4& colour);
  // The 12 edges of an axis-aligned box.
  void add_box(const glm::dvec3& lo, const glm::dvec3& hi, const glm::vec4& colour);
  std::size_t segments() const { return points_.size() / 2; }

  // Draws every segment into the bound target through `view` (camera-relative to view.eye). With
  // `depth_test` lines behind the frame's depth are hidden (reversed-Z: GL_GEQUAL); else they are on top.
  void draw(const CameraView& view, bool depth_test);

 private:
  struct Point {
    glm::dvec3 p;
    glm::vec4 colour;
  };
  struct Vertex {
    float x, y, z;
    float r, g, b, a;
  };
  gfx::Device& device_;
  gfx::ProgramId program_;
  int loc_view_proj_ = -1;
  unsigned vao_ = 0, vbo_ = 0;
  std::size_t vbo_capacity_ = 0;  // vertices
  std::vector<Point> points_;
  std::vector<Vertex> upload_;
};

}  // namespace cw::render
