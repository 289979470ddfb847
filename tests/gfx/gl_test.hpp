// A GoogleTest fixture with a headless GL 4.5 debug context. Every test fails if the GL reported an error
// (glGetError or a KHR_debug message of type error) that the test did not expect.
#pragma once

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "clearway/gfx/debug_output.hpp"
#include "clearway/gfx/gl_context.hpp"

namespace cw::test {

inline std::unique_ptr<gfx::GlContext> make_headless(int width, int height) {
  gfx::ContextDesc d;
  d.width = width;
  d.height = height;
  d.headless = true;
  d.debug = true;
  auto ctx = gfx::GlContext::create(d);
  EXPECT_TRUE(ctx) << ctx.message();
  return std::move(*ctx);  // nullptr on a failure
}

class GlTest : public ::testing::Test {
 protected:
  GlTest(int width = 160, int height = 90) : width_(width), height_(height) {}
  void SetUp() override {
    gl_ = make_headless(width_, height_);
    ASSERT_NE(gl_, nullptr);
    errors_before_ = gfx::gl_debug_error_count();
  }
  void TearDown() override {
    if (!gl_) return;
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR)) << "a GL call failed unchecked";
    EXPECT_EQ(gfx::gl_debug_error_count(), errors_before_) << "KHR_debug reported a GL error (see the log)";
  }
  int width_, height_;
  std::unique_ptr<gfx::GlContext> gl_;
  std::uint32_t errors_before_ = 0;
};

}  // namespace cw::test
