#include "clearway/render/lines.hpp"

#include <epoxy/gl.h>

namespace cw::render {
namespace {

constexpr const char* kVertex = R"(#version 450 core
layout(location = 0) in vec3 rel;  // camera-relative position, m
layout(location = 1) in vec4 colour;
uniform mat4 view_proj;
out vec4 v_colour;
void main() {
  v_colour = colour;
  gl_Position = view_proj * vec4(rel, 1.0);
}
)";

constexpr const char* kFragment = R"(#version 450 core
in vec4 v_colour;
out vec4 frag;
void main() { frag = v_colour; }
)";

}  // namespace

Lines::~Lines() {
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (program_.valid()) device_.destroy(program_);
}

Status Lines::init() {
  program_ = device_.create_program("lines", kVertex, kFragment);
  if (!program_.valid()) return Status(Errc::unavailable, device_.last_error());
  loc_view_proj_ = device_.uniform(program_, "view_proj");
  glCreateVertexArrays(1, &vao_);
  glEnableVertexArrayAttrib(vao_, 0);
  glVertexArrayAttribFormat(vao_, 0, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao_, 0, 0);
  glEnableVertexArrayAttrib(vao_, 1);
  glVertexArrayAttribFormat(vao_, 1, 4, GL_FLOAT, GL_FALSE, 3 * sizeof(float));
  glVertexArrayAttribBinding(vao_, 1, 0);
  return Status::ok();
}

void Lines::add(const glm::dvec3& a, const glm::dvec3& b, const glm::vec4& colour) {
  points_.push_back({a, colour});
  points_.push_back({b, colour});
}

void Lines::add_box(const glm::dvec3& lo, const glm::dvec3& hi, const glm::vec4& colour) {
  const auto corner = [&](int i) {
    return glm::dvec3((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
  };
  // Corners differing in one bit share an edge: 12 of them.
  for (int i = 0; i < 8; ++i) {
    for (int bit = 1; bit < 8; bit <<= 1) {
      if ((i & bit) == 0) add(corner(i), corner(i | bit), colour);
    }
  }
}

void Lines::draw(const CameraView& view, bool depth_test) {
  if (points_.empty() || !program_.valid()) return;
  upload_.resize(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const glm::vec3 rel(points_[i].p - view.eye);
    const glm::vec4& c = points_[i].colour;
    upload_[i] = Vertex{rel.x, rel.y, rel.z, c.r, c.g, c.b, c.a};
  }
  if (upload_.size() > vbo_capacity_) {
    if (vbo_) glDeleteBuffers(1, &vbo_);
    glCreateBuffers(1, &vbo_);
    vbo_capacity_ = upload_.size() * 2;
    glNamedBufferStorage(vbo_, static_cast<GLsizeiptr>(vbo_capacity_ * sizeof(Vertex)), nullptr,
                         GL_DYNAMIC_STORAGE_BIT);
    glVertexArrayVertexBuffer(vao_, 0, vbo_, 0, sizeof(Vertex));
  }
  glNamedBufferSubData(vbo_, 0, static_cast<GLsizeiptr>(upload_.size() * sizeof(Vertex)), upload_.data());
  device_.set_state(true, false, depth_test, false);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  device_.use_program(program_);
  device_.set_uniform(program_, loc_view_proj_, view.view_proj);
  glBindVertexArray(vao_);
  glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(upload_.size()));
  glBindVertexArray(0);
  glDisable(GL_BLEND);
}

}  // namespace cw::render
