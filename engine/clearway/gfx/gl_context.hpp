// An OpenGL 4.5 core context from one of two places, served by the same renderer code:
//   - window:   a GLFW window (the game); needs a display, e.g. under `xvfb-run -a`;
//   - headless: EGL with no X server (tests, benchmarks, the headless demo, GPU servers). It tries
//               EGL_PLATFORM_SURFACELESS_MESA first, then EGL_PLATFORM_DEVICE_EXT, and renders into an
//               off-screen framebuffer of the requested size.
// GL functions come from libepoxy, which follows whichever context is current.
//
// Depth convention, everywhere: reversed-Z. glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE) is set at
// creation, projections map the near plane to depth 1 and the far plane to 0 (render::reversed_z_
// perspective), depth clears to 0 and tests with GL_GEQUAL, and the off-screen depth is 32-bit float.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "clearway/platform/assert.hpp"
#include "clearway/platform/status.hpp"

struct GLFWwindow;

namespace cw::gfx {

struct ContextDesc {
  int width = 1280;  // px
  int height = 720;  // px
  bool headless = true;
  const char* title = "Clearway";
  bool vsync = true;        // window only
  bool resizable = true;    // window only: the frame is scaled to the window, letterboxed
  bool fullscreen = false;  // window only: on the primary monitor, at its current video mode
  // A debug context with KHR_debug output routed to the log (debug_output.hpp). On by default in builds
  // with contract asserts, and in tests.
  bool debug = kDebugDefault;

#if defined(CW_ASSERTS_ENABLED)
  static constexpr bool kDebugDefault = true;
#else
  static constexpr bool kDebugDefault = false;
#endif
};

class GlContext {
 public:
  // Creates and makes current a context. Errc::bad_value for a resolution out of range; Errc::unavailable
  // with a message that names what was missing (no display, no EGL platform, no GL 4.5 core).
  static Result<std::unique_ptr<GlContext>> create(const ContextDesc& desc);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  bool headless() const { return window_ == nullptr; }
  int width() const { return width_; }
  int height() const { return height_; }
  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& renderer() const { return renderer_; }
  const std::string& version() const { return version_; }
  // How the headless context was obtained: "EGL surfaceless", "EGL device", or "GLFW window".
  const std::string& origin() const { return origin_; }

  // Binds the frame's target: an off-screen framebuffer of width() × height(), in a window too. A window
  // shows it scaled to its own size (letterboxed to keep the aspect ratio), so it can be resized or go
  // fullscreen while the renderer and the culler keep their resolution.
  void bind_target() const;
  // Window: copies the frame into the window's framebuffer and binds that at the window's size, for
  // overlays drawn at the window's resolution (the HUD). Headless: binds the frame's target.
  void show_frame();
  // Window: shows the frame (show_frame() first if it was not called) and polls events. Headless: waits
  // for the frame to finish.
  void present();
  // The window's framebuffer size in pixels (headless: the frame's).
  void framebuffer_size(int& width, int& height) const;
  // Window only; no effect headless.
  void set_vsync(bool on);
  void set_fullscreen(bool on);
  bool fullscreen() const { return fullscreen_; }
  // Window: true once the user asked to close it. Headless: always false.
  bool should_close() const;
  GLFWwindow* window() const { return window_; }

  // Reads the frame's colour back as tightly packed RGBA8, top row first.
  std::vector<std::uint8_t> read_rgba() const;
  // Window: the window's framebuffer as shown (after show_frame() and any overlay), with its size.
  // Headless: the frame, as read_rgba().
  std::vector<std::uint8_t> read_shown_rgba(int& width, int& height) const;

 private:
  GlContext() = default;
  Status init_headless(const ContextDesc& desc);
  Status init_window(const ContextDesc& desc);
  Status init_common();

  int width_ = 0, height_ = 0;
  std::string renderer_, version_, origin_;
  GLFWwindow* window_ = nullptr;
  void* egl_display_ = nullptr;
  void* egl_context_ = nullptr;
  unsigned fbo_ = 0, color_rb_ = 0, depth_rb_ = 0;
  bool shown_ = false;  // show_frame() ran for the current frame
  bool fullscreen_ = false;
  int windowed_x_ = 0, windowed_y_ = 0, windowed_w_ = 0, windowed_h_ = 0;  // to return from fullscreen
};

}  // namespace cw::gfx
