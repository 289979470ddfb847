// The HUD headless in an EGL context: it draws, it leaves the controls alone without input, a click
// through it writes the change back, and the pause menu's buttons set their request flags.
#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "gfx/gl_test.hpp"
#include "clearway/gfx/image_io.hpp"
#include "clearway/hud/hud.hpp"
#include "clearway/visibility/algorithm.hpp"
#include "status_check.hpp"

using namespace cw::hud;

namespace {

constexpr int kW = 1280, kH = 720;
constexpr double kDt = 1.0 / 60.0;

HudModel busy_model() {
  HudModel m;
  m.speed_kmh = 97.4f;
  m.gear = 4;
  m.rpm = 3900.0f;
  m.fps = 58.8f;
  for (int i = 0; i < 300; ++i) m.frame_times.push(16.0f + static_cast<float>(i % 7));
  m.systems = {{"input", "input", 0.02, 0.05, true},       {"physics", "fixed", 0.81, 1.30, true},
               {"traffic", "update", 0.35, 0.60, true},    {"replay", "update", 0.0, 0.0, false},
               {"visibility", "render", 2.10, 3.40, true}, {"renderer", "render", 6.20, 9.90, true}};
  m.culling.algorithm = "chc++";
  m.culling.queries = 412;
  m.culling.rendered_objects = 655;
  m.culling.visible_objects = 598;
  m.culling.pixel_error = 0.0004;
  m.culling.pixel_error_px = 369;
  m.culling.ssim = 0.9991;
  m.culling.popping = 3;
  m.culling.lookahead_m = 120.0f;
  m.culling.threshold_level = 2;
  m.culling.cull_ms = 1.9;
  m.culling.wait_ms = 0.4;
  m.now_s = 10.0;
  m.notify("Wheel unplugged: using the keyboard", 3.0);
  m.input_device = "Keyboard";
  m.lap = LapTimes{83.25, 91.5, 88.04, 2, 5, {21.3, 44.9}};
  m.traffic_density = 18.5f;
  m.scenes = {"highway", "hills", "town"};
  m.vehicles = {"sedan", "van"};
  return m;
}

class HudTest : public cw::test::GlTest {
 protected:
  HudTest() : GlTest(kW, kH) {}

  // Clears the target to a colour no panel uses, draws one HUD frame, and returns the pixels.
  std::vector<std::uint8_t> draw(Hud& hud, const HudModel& m, HudControls& c) {
    gl_->bind_target();
    glViewport(0, 0, kW, kH);
    glClearColor(0.0f, 1.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    hud.frame(m, c, kW, kH, kDt);
    return gl_->read_rgba();
  }

  // Pixels in [x0, x1) x [y0, y1) (top-left origin) that are not the clear colour.
  static long changed(const std::vector<std::uint8_t>& rgba, int x0, int y0, int x1, int y1) {
    long n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * kW + static_cast<std::size_t>(x)) * 4];
        if (!(p[0] == 0 && p[1] == 255 && p[2] == 0)) ++n;
      }
    return n;
  }
  static long changed(const std::vector<std::uint8_t>& rgba) { return changed(rgba, 0, 0, kW, kH); }

  // Moves the headless mouse onto a widget and clicks it over three frames (hover, press, release).
  void click(Hud& hud, const HudModel& m, HudControls& c, const char* label) {
    const auto r = hud.widget_rect(label);
    ASSERT_TRUE(r.has_value()) << label << " was not drawn";
    // Checkboxes are clicked on their box, at the left of the item.
    const float x = r->x + std::min(r->h, r->w) * 0.5f, y = r->y + r->h * 0.5f;
    hud.set_headless_mouse(x, y, false);
    draw(hud, m, c);
    hud.set_headless_mouse(x, y, true);
    draw(hud, m, c);
    hud.set_headless_mouse(x, y, false);
    draw(hud, m, c);
  }
};

TEST_F(HudTest, Runs_headless_for_a_few_frames_and_draws_every_panel) {
  Hud hud;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(hud.init(nullptr)));
  HudModel m = busy_model();
  HudControls c;
  std::vector<std::uint8_t> rgba;
  for (int i = 0; i < 5; ++i) {
    m.frame_times.push(16.6f);
    rgba = draw(hud, m, c);
  }
  ASSERT_EQ(rgba.size(), static_cast<std::size_t>(kW) * kH * 4);
  const cw::Status st = cw::gfx::write_png(std::string(CW_TEST_OUT_DIR) + "/hud.png", kW, kH, rgba);
  EXPECT_TRUE(st) << st.message();
  EXPECT_GT(changed(rgba), kW * kH / 20) << "the panels cover a good part of the frame";
  EXPECT_GT(changed(rgba, kW - 200, kH - 60, kW, kH), 1000) << "speedometer, bottom right";
  EXPECT_GT(changed(rgba, 0, 0, 200, 100), 1000) << "performance panel, top left";
  EXPECT_GT(changed(rgba, kW - 200, 0, kW, 100), 1000) << "controls panel, top right";
  EXPECT_GT(changed(rgba, kW / 2 - 50, 0, kW / 2 + 50, 40), 100) << "notice, top centre";
  EXPECT_EQ(changed(rgba, kW / 2 - 50, kH / 2 - 30, kW / 2 + 50, kH / 2 + 30), 0)
      << "no menu when not paused";
  EXPECT_FALSE(hud.wants_mouse());
  EXPECT_FALSE(hud.wants_keyboard());
}

TEST_F(HudTest, Frames_without_input_leave_the_controls_unchanged) {
  Hud hud;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(hud.init(nullptr)));
  HudModel m = busy_model();
  m.paused = true;  // the menu's widgets too
  HudControls c;
  c.algorithm = 5;
  c.threshold_level = 3;
  c.lookahead = false;
  c.budget = true;
  c.budget_ms = 2.5f;
  c.lod = false;
  c.ground_truth_overlay = true;
  c.wireframe_boxes = true;
  c.traffic_density = 33.3f;
  c.camera = 4;
  c.vsync = false;
  c.fullscreen = true;
  c.scene = 2;
  c.vehicle = 1;
  const HudControls before = c;
  for (int i = 0; i < 6; ++i) draw(hud, m, c);
  EXPECT_EQ(c, before);
  const std::vector<std::uint8_t> rgba = draw(hud, m, c);
  EXPECT_GT(changed(rgba, kW / 2 - 50, kH / 2 - 30, kW / 2 + 50, kH / 2 + 30), 1000)
      << "the pause menu, centre";
  const cw::Status st = cw::gfx::write_png(std::string(CW_TEST_OUT_DIR) + "/hud_paused.png", kW, kH, rgba);
  EXPECT_TRUE(st) << st.message();
  EXPECT_EQ(c, before);
}

TEST_F(HudTest, A_click_on_a_toggle_is_written_back_and_nothing_else_changes) {
  Hud hud;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(hud.init(nullptr)));
  const HudModel m = busy_model();
  HudControls c;
  for (int i = 0; i < 3; ++i) draw(hud, m, c);  // auto-sized panels settle over their first frames
  const HudControls before = c;
  click(hud, m, c, "Wireframe boxes");
  EXPECT_TRUE(c.wireframe_boxes);
  EXPECT_TRUE(hud.wants_mouse()) << "the pointer is over the controls panel";
  HudControls expected = before;
  expected.wireframe_boxes = true;
  EXPECT_EQ(c, expected);
  click(hud, m, c, "Wireframe boxes");
  EXPECT_EQ(c, before);
}

TEST_F(HudTest, Pause_menu_buttons_set_their_requests) {
  Hud hud;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(hud.init(nullptr)));
  HudModel m = busy_model();
  m.paused = true;
  HudControls c;
  for (int i = 0; i < 3; ++i) draw(hud, m, c);
  ASSERT_TRUE(hud.widget_rect("Scene").has_value());
  ASSERT_TRUE(hud.widget_rect("Vehicle").has_value());
  click(hud, m, c, "Restart");
  EXPECT_TRUE(c.restart_requested);
  EXPECT_FALSE(c.resume_requested);
  click(hud, m, c, "Resume");
  EXPECT_TRUE(c.resume_requested);
  EXPECT_FALSE(c.quit_requested);
  m.paused = false;
  draw(hud, m, c);
  EXPECT_FALSE(hud.widget_rect("Restart").has_value()) << "no menu when not paused";
}

TEST_F(HudTest, Hidden_hud_draws_only_notices_and_nothing_without_them) {
  Hud hud;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(hud.init(nullptr)));
  HudModel m = busy_model();
  HudControls c;
  c.show_hud = false;
  std::vector<std::uint8_t> rgba;
  for (int i = 0; i < 3; ++i) rgba = draw(hud, m, c);
  EXPECT_GT(changed(rgba, kW / 2 - 50, 0, kW / 2 + 50, 40), 100) << "the notice stays";
  EXPECT_EQ(changed(rgba, 0, 60, kW, kH), 0) << "no panels";
  m.now_s = 20.0;  // the notice has expired
  for (int i = 0; i < 2; ++i) rgba = draw(hud, m, c);
  EXPECT_EQ(changed(rgba), 0);
  EXPECT_TRUE(c.show_hud == false);
}

TEST_F(HudTest, Two_huds_keep_their_own_state) {
  Hud a, b;
  std::string error;
  ASSERT_TRUE(cw::test::succeeded(a.init(nullptr)));
  ASSERT_TRUE(cw::test::succeeded(b.init(nullptr)));
  const HudModel m = busy_model();
  HudControls ca, cb;
  for (int i = 0; i < 3; ++i) {
    draw(a, m, ca);
    draw(b, m, cb);
  }
  click(a, m, ca, "LOD");
  EXPECT_FALSE(ca.lod);
  EXPECT_TRUE(cb.lod);
  EXPECT_FALSE(b.wants_mouse());
  EXPECT_TRUE(a.wants_mouse());
}

// With a real GLFW window: ImGui's GLFW back end (callbacks, window size, time). Needs a display; run the
// binary under `xvfb-run -a` to include it, it is skipped otherwise.
TEST(HudWindow, Draws_into_a_glfw_window) {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || display[0] == '\0') GTEST_SKIP() << "no DISPLAY (run under xvfb-run -a)";
  cw::gfx::ContextDesc d;
  d.width = 640;
  d.height = 360;
  d.headless = false;
  d.vsync = false;
  d.debug = true;
  auto made = cw::gfx::GlContext::create(d);
  ASSERT_TRUE(made) << made.message();
  const std::unique_ptr<cw::gfx::GlContext> gl = std::move(*made);
  std::string error;
  const std::uint32_t errors_before = cw::gfx::gl_debug_error_count();
  std::vector<std::uint8_t> rgba;
  {
    Hud hud;  // destroyed before the window: its GLFW back end puts the window's callbacks back
    ASSERT_TRUE(cw::test::succeeded(hud.init(gl->window())));
    const HudModel m = busy_model();
    HudControls c;
    const HudControls before = c;
    for (int i = 0; i < 4; ++i) {
      gl->bind_target();
      glViewport(0, 0, d.width, d.height);
      glClearColor(0.0f, 1.0f, 0.0f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      hud.frame(m, c, d.width, d.height, kDt);
      if (i == 3) rgba = gl->read_rgba();
      gl->present();
    }
    EXPECT_EQ(c, before);
  }
  ASSERT_EQ(rgba.size(), static_cast<std::size_t>(d.width) * d.height * 4);
  long n = 0;
  for (std::size_t i = 0; i < rgba.size(); i += 4)
    n += !(rgba[i] == 0 && rgba[i + 1] == 255 && rgba[i + 2] == 0);
  EXPECT_GT(n, d.width * d.height / 20);
  const cw::Status st =
      cw::gfx::write_png(std::string(CW_TEST_OUT_DIR) + "/hud_window.png", d.width, d.height, rgba);
  EXPECT_TRUE(st) << st.message();
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  EXPECT_EQ(cw::gfx::gl_debug_error_count(), errors_before);
}

TEST(HudModel, Notices_expire_and_frame_times_wrap) {
  HudModel m;
  m.now_s = 1.0;
  m.notify("a", 1.0);
  m.notify("b", 3.0);
  m.now_s = 2.5;
  m.expire_notices();
  ASSERT_EQ(m.notices.size(), 1u);
  EXPECT_EQ(m.notices[0].text, "b");

  FrameTimes ft;
  EXPECT_EQ(ft.latest(), 0.0f);
  for (int i = 1; i <= FrameTimes::kFrameHistory + 10; ++i) ft.push(static_cast<float>(i));
  EXPECT_EQ(ft.count, FrameTimes::kFrameHistory);
  EXPECT_EQ(ft.next, 10);
  EXPECT_EQ(ft.latest(), static_cast<float>(FrameTimes::kFrameHistory + 10));
  EXPECT_EQ(ft.max(), static_cast<float>(FrameTimes::kFrameHistory + 10));
  EXPECT_FLOAT_EQ(ft.mean(), (11.0f + FrameTimes::kFrameHistory + 10) / 2.0f);
}

TEST(ErrorHistory, Spreads_are_the_mean_nearest_rank_percentile_and_extreme_of_the_held_frames) {
  ErrorHistory h;
  EXPECT_EQ(h.pixel_spread().max, 0.0) << "empty";
  // 100 frames with pixel errors 0.01 .. 1.00 and SSIM 1 − that / 10: mean 0.505, p95 the 95th value.
  for (int i = 1; i <= 100; ++i) h.push(0.01 * i, 1.0 - 0.001 * i);
  const ErrorHistory::Spread px = h.pixel_spread(), ss = h.ssim_spread();
  EXPECT_NEAR(px.mean, 0.505, 1e-6);
  EXPECT_NEAR(px.p95, 0.95, 1e-6);
  EXPECT_NEAR(px.max, 1.00, 1e-6);
  EXPECT_NEAR(ss.mean, 1.0 - 0.0505, 1e-6);
  EXPECT_NEAR(ss.p95, 1.0 - 0.096, 1e-6) << "SSIM's low tail: the 5th percentile is the 96th worst error";
  EXPECT_NEAR(ss.max, 0.9, 1e-6) << "and its extreme the minimum";
  // It keeps the latest kFrames only.
  for (int i = 0; i < ErrorHistory::kFrames; ++i) h.push(0.0, 1.0);
  EXPECT_EQ(h.pixel_spread().max, 0.0);
  h.clear();
  EXPECT_EQ(h.count, 0);
}

TEST(HudNames, Algorithm_and_camera_indices) {
  EXPECT_EQ(algorithm_index("none"), 0);
  EXPECT_EQ(algorithm_index("chc++"), 4);
  EXPECT_EQ(algorithm_index("oracle"), 6);
  EXPECT_EQ(algorithm_index("chc+"), -1);
  // The combo's order is the visibility::Algorithm enum's: the game may cast the index.
  for (std::size_t i = 0; i < kAlgorithmNames.size(); ++i) {
    cw::visibility::Algorithm a{};
    ASSERT_TRUE(cw::visibility::parse_algorithm(kAlgorithmNames[i], a)) << kAlgorithmNames[i];
    EXPECT_EQ(static_cast<std::size_t>(a), i);
    EXPECT_STREQ(cw::visibility::to_string(cw::visibility::kAlgorithms[i]), kAlgorithmNames[i]);
  }
  EXPECT_EQ(camera_index("culling"), 4);
  EXPECT_EQ(camera_index("cockpit"), -1);
}

}  // namespace
