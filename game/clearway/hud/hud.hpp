// The driving game's HUD and in-game menu, drawn with Dear ImGui.
//
// The game fills a HudModel each frame (plain data: nothing here reads the World) and keeps a HudControls
// with the current toggles. Hud::frame() draws both into the bound framebuffer and writes the user's
// changes back into the HudControls; the game compares with its own state and applies what changed.
//
//   - With a GLFW window, Hud::init(window) installs ImGui's GLFW back end (mouse, keyboard, scroll and
//     char callbacks, chained to any callbacks the window had before init) and ImGui's OpenGL 3 renderer.
//   - With a null window it runs headless (tests, the headless demo): no GLFW back end; frame() sets
//     io.DisplaySize and io.DeltaTime from its arguments, and set_headless_mouse() stands in for a mouse.
//
// Panels: speedometer and gear (bottom right), fps and frame-time graph with the per-system timings
// (top left, skipped systems greyed), culling stats (left), toggles (top right), lap and traffic (bottom
// left), notices (top centre), and the pause menu (centre, only while paused). HudControls::show_hud =
// false hides all but the notices and the pause menu; bind a key in the game to bring it back.
// All text is ASCII: ImGui's default font has no glyph for '-' dashes or degree signs.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "clearway/platform/status.hpp"

struct GLFWwindow;

namespace cw::hud {

// Combo entries, in the order of HudControls::algorithm and ::camera. The algorithm names are those of
// visibility::parse_algorithm; the camera names are the settings file's.
inline constexpr std::array<const char*, 7> kAlgorithmNames = {"none",  "vfc",      "stop-and-wait", "chc",
                                                               "chc++", "adaptive", "oracle"};
inline constexpr std::array<const char*, 5> kCameraNames = {"driver", "chase", "bumper", "free", "culling"};
// Index into kAlgorithmNames / kCameraNames, or -1 for a name not listed.
int algorithm_index(std::string_view name);
int camera_index(std::string_view name);

// The last kFrameHistory frame times, oldest first once full.
struct FrameTimes {
  static constexpr int kFrameHistory = 240;
  std::array<float, kFrameHistory> ms{};
  int next = 0;   // where the next sample goes
  int count = 0;  // samples held, up to kFrameHistory
  void push(float frame_ms);
  float latest() const;
  float max() const;
  float mean() const;
};

struct SystemTiming {
  std::string name;
  std::string phase;  // e.g. "input", "fixed", "update", "render"
  double mean_ms = 0.0;
  double max_ms = 0.0;
  bool ran = true;  // false: skipped this frame (greyed out)
};

// The errors of the latest measured frames against the reference (DESIGN.md §5), for the HUD's mean,
// 95th percentile and maximum over them (for SSIM, where low is bad: mean, 5th percentile, minimum).
struct ErrorHistory {
  static constexpr int kFrames = 240;  // 4 s at 60 fps
  struct Spread {
    double mean = 0.0, p95 = 0.0, max = 0.0;
  };
  std::array<float, kFrames> pixel{}, ssim{};
  int next = 0;   // where the next frame goes
  int count = 0;  // frames held
  void push(double pixel_error, double ssim_value);
  void clear() { next = count = 0; }
  Spread pixel_spread() const;
  Spread ssim_spread() const;  // mean, p5, min
};

struct CullingStats {
  std::string algorithm;  // e.g. "chc++"
  long queries = 0;
  long rendered_objects = 0;
  // Against the reference (DESIGN.md §5), only while the ground-truth overlay is on; < 0 when it is off.
  long visible_objects = -1;
  double pixel_error = -1.0;  // fraction of pixels differing by more than 8/255
  long pixel_error_px = -1;   // the same as a count of pixels
  double ssim = -1.0;
  long popping = -1;  // objects the reference shows that the frame left out
  ErrorHistory history;  // the frames measured since the overlay was switched on (up to 4 s)
  float lookahead_m = 0.0f;
  int threshold_level = 0;
  double cull_ms = 0.0;
  double wait_ms = 0.0;
};

// A message shown top centre until `expires_s` on HudModel::now_s's clock (it fades over its last 0.5 s).
struct Notice {
  std::string text;
  double expires_s = 0.0;
};

struct LapTimes {
  double current_s = 0.0;        // time on the running lap
  double last_s = -1.0;          // < 0: none yet
  double best_s = -1.0;          // < 0: none yet
  int checkpoint = 0;            // checkpoints passed on this lap
  int checkpoints = 0;           // on the whole lap
  std::vector<double> splits_s;  // this lap's checkpoint times
};

struct HudModel {
  // Driving.
  float speed_kmh = 0.0f;
  int gear = 0;  // 0 = N, -1 = R, 1.. forward
  float rpm = 0.0f;
  float redline_rpm = 7000.0f;  // the rpm bar's full scale
  // Timing.
  float fps = 0.0f;
  FrameTimes frame_times;
  std::vector<SystemTiming> systems;
  // Culling.
  CullingStats culling;
  // Messages and state.
  double now_s = 0.0;  // the clock Notice::expires_s counts on (e.g. wall time since start)
  std::vector<Notice> notices;
  std::string input_device;  // e.g. "Keyboard", "Logitech G29"
  bool paused = false;
  std::optional<LapTimes> lap;   // only on scenes with checkpoints (hills)
  float traffic_density = 0.0f;  // the density in effect, cars/km/lane
  // Where the traffic comes from when it is not Clearway's own ("SUMO, 271 cars"): shown instead of the
  // density, and the density slider gives way to it (the source sets its own). Empty: the embedded traffic.
  std::string traffic_source;
  // The pause menu's lists; HudControls::scene and ::vehicle index them.
  std::vector<std::string> scenes;
  std::vector<std::string> vehicles;

  // Adds a notice shown for `seconds` from now_s.
  void notify(std::string text, double seconds = 4.0);
  // Drops the notices whose time is up.
  void expire_notices();
};

// Current values shown as widgets. frame() writes the user's changes back and leaves everything else as
// it was: a frame without input changes nothing. The *_requested flags are only ever set by frame(); the
// game clears them once it has acted.
struct HudControls {
  int algorithm = 4;        // index into kAlgorithmNames (chc++, the default: README "Culling")
  int threshold_level = 2;  // 1..4
  bool lookahead = true;
  bool budget = false;
  float budget_ms = 4.0f;  // the frame budget for culling, when `budget`
  bool lod = true;
  bool ground_truth_overlay = false;
  bool wireframe_boxes = false;
  float traffic_density = 20.0f;  // cars/km/lane, 0..60
  int camera = 1;                 // index into kCameraNames (chase)
  bool vsync = true;
  bool fullscreen = false;
  bool show_hud = true;
  // Pause menu.
  int scene = 0;                   // index into HudModel::scenes
  int vehicle = 0;                 // index into HudModel::vehicles
  bool restart_requested = false;  // "Restart" pressed: restart with scene and vehicle
  bool resume_requested = false;   // "Resume" pressed
  bool quit_requested = false;     // "Quit" pressed

  bool operator==(const HudControls&) const = default;
};

// A widget's screen rectangle in pixels, from the last frame (for tests that click through the HUD).
struct WidgetRect {
  float x = 0, y = 0, w = 0, h = 0;
};

class Hud {
 public:
  Hud();
  ~Hud();
  Hud(const Hud&) = delete;
  Hud& operator=(const Hud&) = delete;

  // Needs the GL 4.5 context current. Fails (unavailable) when ImGui's GL renderer cannot start.
  Status init(GLFWwindow* window_or_null);
  // Builds the frame and renders it into the bound framebuffer over what is there (no clear). width and
  // height are the framebuffer's, in pixels; with a window, ImGui's GLFW back end reads the window's size
  // and time instead. dt_s is the time since the last frame.
  void frame(const HudModel& model, HudControls& controls, int width, int height, double dt_s);

  // After frame(): true when ImGui wants the keyboard (a widget has focus) or the mouse (the pointer is
  // over a panel); the game should then ignore those for driving and camera control.
  bool wants_keyboard() const;
  bool wants_mouse() const;

  // Headless only: the mouse for the next frame (pixels from the top left; down = left button).
  void set_headless_mouse(float x, float y, bool down);
  // The last frame's rectangle of a toggles or menu widget by its label ("Wireframe boxes", "Restart",
  // ...); nullopt if it was not drawn.
  std::optional<WidgetRect> widget_rect(std::string_view label) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cw::hud
