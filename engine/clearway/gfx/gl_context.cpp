#include "clearway/gfx/gl_context.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "clearway/gfx/debug_output.hpp"
#include "clearway/platform/log.hpp"

namespace cw::gfx {
namespace {

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

// Initialises `display` and creates a 4.5 core context on it. Returns the context or EGL_NO_CONTEXT.
EGLContext create_core_context(EGLDisplay display, bool debug, std::string& why) {
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    char code[32];
    std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(eglGetError()));
    why = std::string("eglInitialize failed (EGL error ") + code + ")";
    return EGL_NO_CONTEXT;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    why = "the EGL display has no desktop OpenGL API";
    eglTerminate(display);
    return EGL_NO_CONTEXT;
  }
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &count) || count == 0) {
    if (!has_extension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
      why = "no EGL config renders desktop OpenGL";
      eglTerminate(display);
      return EGL_NO_CONTEXT;
    }
    config = EGL_NO_CONFIG_KHR;
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                    4,
                                    EGL_CONTEXT_MINOR_VERSION,
                                    5,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_CONTEXT_OPENGL_DEBUG,
                                    debug ? EGL_TRUE : EGL_FALSE,
                                    EGL_NONE};
  EGLContext ctx = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (ctx == EGL_NO_CONTEXT) {
    why = "eglCreateContext for OpenGL 4.5 core failed";
    eglTerminate(display);
    return EGL_NO_CONTEXT;
  }
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    why = "eglMakeCurrent without a surface failed";
    eglDestroyContext(display, ctx);
    eglTerminate(display);
    return EGL_NO_CONTEXT;
  }
  return ctx;
}

}  // namespace

Result<std::unique_ptr<GlContext>> GlContext::create(const ContextDesc& desc) {
  std::unique_ptr<GlContext> ctx(new GlContext());
  ctx->width_ = desc.width;
  ctx->height_ = desc.height;
  if (desc.width <= 0 || desc.height <= 0 || desc.width > 16384 || desc.height > 16384) {
    return Status(Errc::bad_value, "resolution " + std::to_string(desc.width) + "x" +
                                       std::to_string(desc.height) +
                                       " is out of range: expected 1..16384 in each dimension");
  }
  if (Status st = desc.headless ? ctx->init_headless(desc) : ctx->init_window(desc); !st) return st;
  if (Status st = ctx->init_common(); !st) return st;
  if (desc.debug) install_debug_output();
  return ctx;
}

Status GlContext::init_headless(const ContextDesc& desc) {
  const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  std::string why_surfaceless = "EGL_MESA_platform_surfaceless is not offered";
  if (has_extension(client_ext, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY) {
      EGLContext c = create_core_context(d, desc.debug, why_surfaceless);
      if (c != EGL_NO_CONTEXT) {
        egl_display_ = d;
        egl_context_ = c;
        origin_ = "EGL surfaceless";
        return Status::ok();
      }
    }
  }
  std::string why_device = "EGL_EXT_platform_device is not offered";
  if (has_extension(client_ext, "EGL_EXT_platform_device") &&
      has_extension(client_ext, "EGL_EXT_device_enumeration")) {
    EGLDeviceEXT devices[16];
    EGLint n = 0;
    if (eglQueryDevicesEXT(16, devices, &n) && n > 0) {
      for (EGLint i = 0; i < n; ++i) {
        EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        if (d == EGL_NO_DISPLAY) continue;
        EGLContext c = create_core_context(d, desc.debug, why_device);
        if (c != EGL_NO_CONTEXT) {
          egl_display_ = d;
          egl_context_ = c;
          origin_ = "EGL device " + std::to_string(i);
          return Status::ok();
        }
      }
    } else {
      why_device = "eglQueryDevicesEXT found no device";
    }
  }
  return Status(Errc::unavailable,
                "headless OpenGL 4.5 core through EGL is not available: surfaceless: " + why_surfaceless +
                    "; device: " + why_device + " (install libegl-mesa0 and libgl1-mesa-dri)");
}

Status GlContext::init_window(const ContextDesc& desc) {
  if (!glfwInit()) {
    const char* msg = nullptr;
    glfwGetError(&msg);
    return Status(Errc::unavailable, std::string("cannot open a window: ") + (msg ? msg : "glfwInit failed") +
                                         ". Without a display, run with --headless (or under xvfb-run -a)");
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_RESIZABLE, desc.resizable ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, desc.debug ? GLFW_TRUE : GLFW_FALSE);
  window_ = glfwCreateWindow(desc.width, desc.height, desc.title, nullptr, nullptr);
  if (!window_) {
    const char* msg = nullptr;
    glfwGetError(&msg);
    std::string error =
        std::string("cannot create an OpenGL 4.5 core window: ") + (msg ? msg : "unknown GLFW error");
    glfwTerminate();
    return Status(Errc::unavailable, std::move(error));
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(desc.vsync ? 1 : 0);
  if (desc.fullscreen) set_fullscreen(true);
  origin_ = "GLFW window";
  return Status::ok();
}

Status GlContext::init_common() {
  if (epoxy_gl_version() < 45) {
    return Status(Errc::unavailable, "OpenGL 4.5 core is required, the context offers " +
                                         std::to_string(epoxy_gl_version() / 10) + "." +
                                         std::to_string(epoxy_gl_version() % 10));
  }
  // Reversed-Z: clip depth in [0, 1] with the near plane at 1, stored as 32-bit float, so depth precision
  // is nearly uniform in relative terms (Reed, "Depth Precision Visualized", 2015). A driving scene spans
  // 0.1 m to kilometres; with 24-bit fixed depth, objects touching the road a kilometre away would tie
  // with it, and culled and full frames could then differ by draw order.
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  renderer_ = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  version_ = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  glCreateRenderbuffers(1, &color_rb_);
  glNamedRenderbufferStorage(color_rb_, GL_RGBA8, width_, height_);
  glCreateRenderbuffers(1, &depth_rb_);
  glNamedRenderbufferStorage(depth_rb_, GL_DEPTH_COMPONENT32F, width_, height_);
  glCreateFramebuffers(1, &fbo_);
  glNamedFramebufferRenderbuffer(fbo_, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb_);
  glNamedFramebufferRenderbuffer(fbo_, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
  if (glCheckNamedFramebufferStatus(fbo_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    return Status(Errc::unavailable, "the off-screen framebuffer is incomplete");
  bind_target();
  return Status::ok();
}

GlContext::~GlContext() {
  if (fbo_) {
    glDeleteFramebuffers(1, &fbo_);
    glDeleteRenderbuffers(1, &color_rb_);
    glDeleteRenderbuffers(1, &depth_rb_);
  }
  if (egl_display_) {
    eglMakeCurrent(egl_display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (egl_context_) eglDestroyContext(egl_display_, egl_context_);
    eglTerminate(egl_display_);
  }
  if (window_) {
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
}

void GlContext::bind_target() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
}

void GlContext::present() {
  if (window_) {
    if (!shown_) show_frame();
    shown_ = false;
    glfwSwapBuffers(window_);
    glfwPollEvents();
  } else {
    glFinish();
  }
}

bool GlContext::should_close() const {
  return window_ && glfwWindowShouldClose(window_);
}

namespace {
// Reads `framebuffer`'s colour (GL_COLOR_ATTACHMENT0, or the back buffer of the default framebuffer) as
// RGBA8, top row first (GL's origin is the bottom-left corner).
std::vector<std::uint8_t> read_framebuffer(unsigned framebuffer, int width, int height) {
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  std::vector<std::uint8_t> pixels(row * static_cast<std::size_t>(height));
  GLint previous = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previous);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(framebuffer ? GL_COLOR_ATTACHMENT0 : GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(previous));
  std::vector<std::uint8_t> flipped(pixels.size());
  for (int y = 0; y < height; ++y) {
    std::memcpy(flipped.data() + static_cast<std::size_t>(y) * row,
                pixels.data() + static_cast<std::size_t>(height - 1 - y) * row, row);
  }
  return flipped;
}
}  // namespace

std::vector<std::uint8_t> GlContext::read_rgba() const {
  return read_framebuffer(fbo_, width_, height_);
}

std::vector<std::uint8_t> GlContext::read_shown_rgba(int& width, int& height) const {
  if (!window_) {
    width = width_;
    height = height_;
    return read_rgba();
  }
  framebuffer_size(width, height);
  return read_framebuffer(0, width, height);
}

void GlContext::framebuffer_size(int& width, int& height) const {
  width = width_;
  height = height_;
  if (window_) glfwGetFramebufferSize(window_, &width, &height);
}

void GlContext::show_frame() {
  if (!window_) {
    bind_target();
    return;
  }
  int w = 0, h = 0;
  framebuffer_size(w, h);
  // The largest rectangle of the frame's aspect ratio that fits the window, centred; bars are black.
  const double scale = std::min(static_cast<double>(w) / width_, static_cast<double>(h) / height_);
  const int dw = std::max(1, static_cast<int>(std::lround(width_ * scale)));
  const int dh = std::max(1, static_cast<int>(std::lround(height_ * scale)));
  const int dx = (w - dw) / 2, dy = (h - dh) / 2;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, w, h);
  if (dw != w || dh != h) {
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  const bool same = dw == width_ && dh == height_;
  glBlitNamedFramebuffer(fbo_, 0, 0, 0, width_, height_, dx, dy, dx + dw, dy + dh, GL_COLOR_BUFFER_BIT,
                         same ? GL_NEAREST : GL_LINEAR);
  shown_ = true;
}

void GlContext::set_vsync(bool on) {
  if (window_) glfwSwapInterval(on ? 1 : 0);
}

void GlContext::set_fullscreen(bool on) {
  if (!window_ || on == fullscreen_) return;
  if (on) {
    GLFWmonitor* monitor = glfwGetPrimaryMonitor();
    const GLFWvidmode* mode = monitor ? glfwGetVideoMode(monitor) : nullptr;
    if (!mode) return;  // no monitor to fill: stay windowed
    glfwGetWindowPos(window_, &windowed_x_, &windowed_y_);
    glfwGetWindowSize(window_, &windowed_w_, &windowed_h_);
    glfwSetWindowMonitor(window_, monitor, 0, 0, mode->width, mode->height, mode->refreshRate);
  } else {
    glfwSetWindowMonitor(window_, nullptr, windowed_x_, windowed_y_, std::max(windowed_w_, 160),
                         std::max(windowed_h_, 90), GLFW_DONT_CARE);
  }
  fullscreen_ = on;
}

}  // namespace cw::gfx
