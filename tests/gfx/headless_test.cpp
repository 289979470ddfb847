// Headless OpenGL through EGL on this machine's Mesa llvmpipe, which renders bit-exactly from run to run
// (DESIGN.md §6). These tests need no display.
#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "clearway/game/demo_scene.hpp"
#include "clearway/ecs/state_hash.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/gfx/image_io.hpp"
#include "clearway/gfx/shader.hpp"
#include "status_check.hpp"

using cw::gfx::ContextDesc;
using cw::gfx::GlContext;

namespace {

std::unique_ptr<GlContext> headless(int w, int h) {
  ContextDesc d;
  d.width = w;
  d.height = h;
  d.headless = true;
  auto ctx = GlContext::create(d);
  EXPECT_TRUE(ctx) << ctx.message();
  return std::move(*ctx);  // nullptr on a failure
}

std::uint64_t hash_bytes(const std::vector<std::uint8_t>& v) {
  cw::ecs::StateHasher h;
  h.bytes(v.data(), v.size());
  return h.state();
}

// Renders the demo for `frames` 60 Hz frames in a fresh context and returns the last frame.
std::vector<std::uint8_t> render_demo(int frames, std::uint64_t seed) {
  auto gl = headless(320, 180);
  if (!gl) return {};
  std::string error;
  cw::game::DemoOptions opt;
  opt.seed = seed;
  auto scene = cw::test::value_of(cw::game::DemoScene::create(*gl, opt));
  if (!scene) return {};
  for (int k = 0; k < frames; ++k) scene->frame(1'000'000'000 / 60);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  gl->bind_target();
  return gl->read_rgba();
}

}  // namespace

TEST(HeadlessContext, creates_a_gl_4_5_core_context_without_a_display) {
  auto gl = headless(64, 32);
  ASSERT_NE(gl, nullptr);
  EXPECT_TRUE(gl->headless());
  EXPECT_GE(epoxy_gl_version(), 45);
  EXPECT_FALSE(gl->renderer().empty());
  EXPECT_NE(gl->origin().find("EGL"), std::string::npos);
  GLint profile = 0;
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
}

TEST(HeadlessContext, clear_colour_reads_back_exactly) {
  auto gl = headless(16, 8);
  ASSERT_NE(gl, nullptr);
  glClearColor(1.0f, 0.5f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  const std::vector<std::uint8_t> px = gl->read_rgba();
  ASSERT_EQ(px.size(), 16u * 8u * 4u);
  for (std::size_t i = 0; i < px.size(); i += 4) {
    ASSERT_EQ(px[i + 0], 255);
    ASSERT_EQ(px[i + 1], 128);  // 0.5 · 255 rounds to 128 (GL 4.5 §2.3.5.2)
    ASSERT_EQ(px[i + 2], 0);
    ASSERT_EQ(px[i + 3], 255);
  }
}

TEST(HeadlessContext, read_back_puts_the_top_row_first) {
  auto gl = headless(8, 8);
  ASSERT_NE(gl, nullptr);
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 6, 8, 2);  // GL's rows 6–7 are the top of the image
  glClearColor(1, 1, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  const std::vector<std::uint8_t> px = gl->read_rgba();
  EXPECT_EQ(px[0], 255);          // image row 0
  EXPECT_EQ(px[(7 * 8) * 4], 0);  // image row 7
}

TEST(HeadlessContext, bad_resolution_is_refused_with_a_message) {
  ContextDesc d;
  d.width = 0;
  d.height = 100;
  const auto made = GlContext::create(d);
  EXPECT_FALSE(made);
  EXPECT_EQ(made.code(), cw::Errc::bad_value);
  EXPECT_EQ(*made, nullptr);
  EXPECT_NE(made.message().find("out of range"), std::string::npos) << made.message();
}

TEST(Shader, compile_error_names_the_program_and_stage) {
  auto gl = headless(8, 8);
  ASSERT_NE(gl, nullptr);
  const cw::Result<unsigned> p =
      cw::gfx::build_program("broken", "#version 450 core\nvoid main() { gl_Position = vec4(0); }\n",
                             "#version 450 core\nvoid main() { this is not glsl }\n");
  EXPECT_FALSE(p);
  EXPECT_EQ(p.code(), cw::Errc::bad_format);
  EXPECT_EQ(*p, 0u);
  EXPECT_NE(p.message().find("broken: fragment shader"), std::string::npos) << p.message();
}

TEST(DemoFrame, is_bit_identical_across_runs) {
  const auto a = render_demo(30, 1);
  const auto b = render_demo(30, 1);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(hash_bytes(a), hash_bytes(b));
}

TEST(DemoFrame, traffic_moves_between_frames_and_depends_on_the_seed) {
  const auto early = render_demo(5, 1);
  const auto late = render_demo(60, 1);
  const auto other = render_demo(60, 2);
  ASSERT_FALSE(early.empty());
  EXPECT_NE(hash_bytes(early), hash_bytes(late));
  EXPECT_NE(hash_bytes(late), hash_bytes(other));
}

TEST(DemoFrame, shows_sky_above_and_road_below) {
  const auto px = render_demo(1, 1);
  ASSERT_EQ(px.size(), 320u * 180u * 4u);
  // Top-centre pixel is the sky clear colour (0.62, 0.75, 0.90) → (158, 191, 230).
  const std::size_t top = (0 * 320 + 160) * 4;
  EXPECT_EQ(px[top + 0], 158);
  EXPECT_EQ(px[top + 1], 191);
  EXPECT_EQ(px[top + 2], 230);
  // Bottom-centre pixel is asphalt: grey, darker than the sky, channels within a few levels.
  const std::size_t bottom = (179 * 320 + 160) * 4;
  EXPECT_LT(px[bottom + 0], 100);
  EXPECT_NEAR(px[bottom + 0], px[bottom + 1], 6);
  EXPECT_NEAR(px[bottom + 1], px[bottom + 2], 6);
}

TEST(ImageIo, refuses_a_size_mismatch_and_an_unwritable_path) {
  const std::vector<std::uint8_t> px(4 * 4 * 4, 0);
  cw::Status st = cw::gfx::write_png("/tmp/x.png", 5, 4, px);
  EXPECT_FALSE(st);
  EXPECT_EQ(st.code(), cw::Errc::bad_value);
  EXPECT_NE(st.message().find("does not match 5x4"), std::string::npos) << st.message();
  st = cw::gfx::write_png("/nonexistent-dir/x.png", 4, 4, px);
  EXPECT_FALSE(st);
  EXPECT_EQ(st.code(), cw::Errc::bad_file);
  EXPECT_NE(st.message().find("/nonexistent-dir/x.png"), std::string::npos) << st.message();
}
