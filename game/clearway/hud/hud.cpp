#include "clearway/hud/hud.hpp"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>

namespace cw::hud {

namespace {

// Shown in the camera combo; the settings file uses kCameraNames.
constexpr std::array<const char*, 5> kCameraLabels = {"Driver", "Chase", "Bumper", "Free", "Culling view"};
static_assert(kCameraLabels.size() == kCameraNames.size());

constexpr float kMargin = 10.0f;
constexpr ImGuiWindowFlags kOverlay = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                      ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                      ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs;
constexpr ImGuiWindowFlags kPanel = ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                                    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoFocusOnAppearing |
                                    ImGuiWindowFlags_NoNav;

// A bold sans-serif for the speedometer where the system has one; ImGui's default font, scaled, otherwise.
constexpr std::array<const char*, 3> kBigFontFiles = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Bold.ttf",
    "/usr/share/fonts/truetype/noto/NotoSans-Bold.ttf",
};

// "m:ss.cc", or "-" for a negative time.
std::string lap_time(double s) {
  if (!(s >= 0.0)) return "-";
  const long centis = std::lround(s * 100.0);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld.%02ld", centis / 6000, (centis / 100) % 60, centis % 100);
  return buf;
}

bool string_item(void* data, int idx, const char** out) {
  const auto* items = static_cast<const std::vector<std::string>*>(data);
  if (idx < 0 || idx >= static_cast<int>(items->size())) return false;
  *out = (*items)[static_cast<std::size_t>(idx)].c_str();
  return true;
}

}  // namespace

int algorithm_index(std::string_view name) {
  for (std::size_t i = 0; i < kAlgorithmNames.size(); ++i)
    if (name == kAlgorithmNames[i]) return static_cast<int>(i);
  return -1;
}

int camera_index(std::string_view name) {
  for (std::size_t i = 0; i < kCameraNames.size(); ++i)
    if (name == kCameraNames[i]) return static_cast<int>(i);
  return -1;
}

void FrameTimes::push(float frame_ms) {
  ms[static_cast<std::size_t>(next)] = frame_ms;
  next = (next + 1) % kFrameHistory;
  count = std::min(count + 1, kFrameHistory);
}

float FrameTimes::latest() const {
  if (count == 0) return 0.0f;
  return ms[static_cast<std::size_t>((next + kFrameHistory - 1) % kFrameHistory)];
}

float FrameTimes::max() const {
  float m = 0.0f;
  for (int i = 0; i < count; ++i) m = std::max(m, ms[static_cast<std::size_t>(i)]);
  return m;
}

float FrameTimes::mean() const {
  if (count == 0) return 0.0f;
  double sum = 0.0;
  for (int i = 0; i < count; ++i) sum += ms[static_cast<std::size_t>(i)];
  return static_cast<float>(sum / count);
}

void ErrorHistory::push(double pixel_error, double ssim_value) {
  pixel[static_cast<std::size_t>(next)] = static_cast<float>(pixel_error);
  ssim[static_cast<std::size_t>(next)] = static_cast<float>(ssim_value);
  next = (next + 1) % kFrames;
  count = std::min(count + 1, kFrames);
}

namespace {

// Mean, the q-quantile by nearest rank, and the extreme (max, or min when low is bad) of v[0..n).
ErrorHistory::Spread spread_of(const std::array<float, ErrorHistory::kFrames>& v, int n, bool low_is_bad) {
  ErrorHistory::Spread out;
  if (n <= 0) return out;
  std::array<float, ErrorHistory::kFrames> sorted = v;
  std::sort(sorted.begin(), sorted.begin() + n);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += sorted[static_cast<std::size_t>(i)];
  out.mean = sum / n;
  const int rank95 = std::clamp(static_cast<int>(std::ceil(0.95 * n)), 1, n);  // the 95th percentile
  const int rank5 = std::clamp(static_cast<int>(std::ceil(0.05 * n)), 1, n);   // the 5th
  out.p95 = sorted[static_cast<std::size_t>((low_is_bad ? rank5 : rank95) - 1)];
  out.max = low_is_bad ? sorted[0] : sorted[static_cast<std::size_t>(n - 1)];
  return out;
}

}  // namespace

ErrorHistory::Spread ErrorHistory::pixel_spread() const {
  return spread_of(pixel, count, false);
}
ErrorHistory::Spread ErrorHistory::ssim_spread() const {
  return spread_of(ssim, count, true);
}

void HudModel::notify(std::string text, double seconds) {
  notices.push_back(Notice{std::move(text), now_s + seconds});
}

void HudModel::expire_notices() {
  std::erase_if(notices, [this](const Notice& n) { return n.expires_s <= now_s; });
}

struct Hud::Impl {
  ImGuiContext* context = nullptr;
  GLFWwindow* window = nullptr;
  bool gl_ready = false;
  bool platform_ready = false;
  ImFont* body_font = nullptr;
  ImFont* big_font = nullptr;
  float mouse_x = -FLT_MAX, mouse_y = -FLT_MAX;
  bool mouse_down = false;
  std::vector<std::pair<std::string, WidgetRect>> rects;
  float perf_bottom = kMargin;  // where the performance panel ended last frame
  float culling_right = 0.0f, culling_bottom = 0.0f;  // the culling panel's right and bottom edges, last frame
  float info_height = 0.0f;                           // the info overlay's height, last frame

  void record(const char* label) {
    const ImVec2 min = ImGui::GetItemRectMin(), size = ImGui::GetItemRectSize();
    rects.emplace_back(label, WidgetRect{min.x, min.y, size.x, size.y});
  }

  void speedometer(const HudModel& m, float w, float h);
  void performance(const HudModel& m);
  void culling(const HudModel& m);
  void toggles(const HudModel& m, HudControls& c, float w);
  void info(const HudModel& m, float h);
  void notices(const HudModel& m, float w);
  void menu(const HudModel& m, HudControls& c, float w, float h);
};

Hud::Hud() : impl_(std::make_unique<Impl>()) {}

Hud::~Hud() {
  if (impl_->context == nullptr) return;
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGui::SetCurrentContext(impl_->context);
  if (impl_->gl_ready) ImGui_ImplOpenGL3_Shutdown();
  if (impl_->platform_ready) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext(impl_->context);
  ImGui::SetCurrentContext(previous == impl_->context ? nullptr : previous);
}

Status Hud::init(GLFWwindow* window_or_null) {
  if (impl_->context != nullptr) return {Errc::bad_value, "HUD: init called twice"};
  IMGUI_CHECKVERSION();
  impl_->context = ImGui::CreateContext();
  ImGui::SetCurrentContext(impl_->context);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // panels are placed each frame; no imgui.ini in the working directory
  io.LogFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 4.0f;
  style.Colors[ImGuiCol_WindowBg].w = 0.85f;

  impl_->body_font = io.Fonts->AddFontDefault();
  for (const char* file : kBigFontFiles) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) continue;
    impl_->big_font = io.Fonts->AddFontFromFileTTF(file, 48.0f);
    if (impl_->big_font != nullptr) break;
  }
  if (impl_->big_font == nullptr) {
    ImFontConfig big;
    big.SizePixels = 39.0f;  // ProggyClean is drawn at multiples of 13 px
    impl_->big_font = io.Fonts->AddFontDefault(&big);
  }

  impl_->window = window_or_null;
  if (window_or_null != nullptr) {
    // Installs the mouse, scroll, key and char callbacks, chained to those the window already had.
    if (!ImGui_ImplGlfw_InitForOpenGL(window_or_null, true))
      return {Errc::unavailable, "HUD: ImGui's GLFW back end did not start"};
    impl_->platform_ready = true;
  }
  if (!ImGui_ImplOpenGL3_Init("#version 410 core")) {
    return {Errc::unavailable,
            "HUD: ImGui's OpenGL 3 renderer did not start (no GL context current, or libGL.so.1 missing)"};
  }
  impl_->gl_ready = true;
  return Status::ok();
}

void Hud::set_headless_mouse(float x, float y, bool down) {
  impl_->mouse_x = x;
  impl_->mouse_y = y;
  impl_->mouse_down = down;
}

std::optional<WidgetRect> Hud::widget_rect(std::string_view label) const {
  for (const auto& [name, rect] : impl_->rects)
    if (name == label) return rect;
  return std::nullopt;
}

bool Hud::wants_keyboard() const {
  if (impl_->context == nullptr) return false;
  ImGui::SetCurrentContext(impl_->context);
  return ImGui::GetIO().WantCaptureKeyboard;
}

bool Hud::wants_mouse() const {
  if (impl_->context == nullptr) return false;
  ImGui::SetCurrentContext(impl_->context);
  return ImGui::GetIO().WantCaptureMouse;
}

void Hud::frame(const HudModel& model, HudControls& controls, int width, int height, double dt_s) {
  if (!impl_->gl_ready) return;
  ImGui::SetCurrentContext(impl_->context);
  ImGuiIO& io = ImGui::GetIO();
  ImGui_ImplOpenGL3_NewFrame();
  if (impl_->platform_ready) {
    ImGui_ImplGlfw_NewFrame();
  } else {
    io.DisplaySize = ImVec2(static_cast<float>(std::max(width, 1)), static_cast<float>(std::max(height, 1)));
    io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
    io.DeltaTime = static_cast<float>(std::clamp(dt_s, 1e-4, 1.0));
    io.MousePos = ImVec2(impl_->mouse_x, impl_->mouse_y);
    io.MouseDown[0] = impl_->mouse_down;
  }
  ImGui::NewFrame();
  impl_->rects.clear();

  const float w = io.DisplaySize.x, h = io.DisplaySize.y;
  if (controls.show_hud) {
    impl_->speedometer(model, w, h);
    impl_->performance(model);
    impl_->culling(model);
    impl_->toggles(model, controls, w);
    impl_->info(model, h);
  }
  impl_->notices(model, w);
  if (model.paused) impl_->menu(model, controls, w, h);

  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void Hud::Impl::speedometer(const HudModel& m, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(w - kMargin, h - kMargin), ImGuiCond_Always, ImVec2(1.0f, 1.0f));
  ImGui::SetNextWindowBgAlpha(0.6f);
  if (ImGui::Begin("##speedometer", nullptr, kOverlay)) {
    char gear[16];
    if (m.gear < 0)
      std::snprintf(gear, sizeof gear, "R");
    else if (m.gear == 0)
      std::snprintf(gear, sizeof gear, "N");
    else
      std::snprintf(gear, sizeof gear, "%d", m.gear);
    char speed[16];
    std::snprintf(speed, sizeof speed, "%3.0f", static_cast<double>(std::max(m.speed_kmh, 0.0f)));
    ImGui::PushFont(big_font);
    ImGui::TextUnformatted(speed);
    ImGui::PopFont();
    ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::TextUnformatted("km/h");
    ImGui::TextUnformatted("gear");
    ImGui::EndGroup();
    ImGui::SameLine();
    ImGui::PushFont(big_font);
    ImGui::TextUnformatted(gear);
    ImGui::PopFont();
    const float fraction = m.redline_rpm > 0.0f ? std::clamp(m.rpm / m.redline_rpm, 0.0f, 1.0f) : 0.0f;
    char rpm[32];
    std::snprintf(rpm, sizeof rpm, "%.0f rpm", static_cast<double>(m.rpm));
    ImGui::PushStyleColor(ImGuiCol_PlotHistogram,
                          fraction > 0.9f ? ImVec4(0.9f, 0.2f, 0.2f, 1.0f) : ImVec4(0.3f, 0.7f, 0.3f, 1.0f));
    ImGui::ProgressBar(fraction, ImVec2(220.0f, 0.0f), rpm);
    ImGui::PopStyleColor();
  }
  ImGui::End();
}

void Hud::Impl::performance(const HudModel& m) {
  ImGui::SetNextWindowPos(ImVec2(kMargin, kMargin), ImGuiCond_Always);
  if (ImGui::Begin("Performance", nullptr, kPanel)) {
    const FrameTimes& ft = m.frame_times;
    ImGui::Text("%.1f fps   %.2f ms  (mean %.2f, max %.2f)", static_cast<double>(m.fps),
                static_cast<double>(ft.latest()), static_cast<double>(ft.mean()),
                static_cast<double>(ft.max()));
    const float scale = std::max(ft.max() * 1.1f, 1000.0f / 30.0f);
    char overlay[32];
    std::snprintf(overlay, sizeof overlay, "frame ms (0..%.0f)", static_cast<double>(scale));
    const int offset = ft.count == FrameTimes::kFrameHistory ? ft.next : 0;
    ImGui::PlotLines("##frame_ms", ft.ms.data(), ft.count, offset, overlay, 0.0f, scale,
                     ImVec2(360.0f, 60.0f));
    if (!m.systems.empty() && ImGui::BeginTable("systems", 4,
                                                ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                                                    ImGuiTableFlags_SizingFixedFit)) {
      ImGui::TableSetupColumn("System");
      ImGui::TableSetupColumn("Phase");
      ImGui::TableSetupColumn("mean ms");
      ImGui::TableSetupColumn("max ms");
      ImGui::TableHeadersRow();
      const ImVec4 grey = ImGui::GetStyle().Colors[ImGuiCol_TextDisabled];
      for (const SystemTiming& s : m.systems) {
        ImGui::TableNextRow();
        if (!s.ran) ImGui::PushStyleColor(ImGuiCol_Text, grey);
        ImGui::TableSetColumnIndex(0);
        ImGui::TextUnformatted(s.name.c_str());
        ImGui::TableSetColumnIndex(1);
        ImGui::TextUnformatted(s.phase.c_str());
        ImGui::TableSetColumnIndex(2);
        if (s.ran)
          ImGui::Text("%7.3f", s.mean_ms);
        else
          ImGui::TextUnformatted("skipped");
        ImGui::TableSetColumnIndex(3);
        ImGui::Text("%7.3f", s.max_ms);
        if (!s.ran) ImGui::PopStyleColor();
      }
      ImGui::EndTable();
    }
    perf_bottom = ImGui::GetWindowPos().y + ImGui::GetWindowSize().y;
  }
  ImGui::End();
}

void Hud::Impl::culling(const HudModel& m) {
  ImGui::SetNextWindowPos(ImVec2(kMargin, perf_bottom + kMargin), ImGuiCond_Always);
  if (ImGui::Begin("Culling", nullptr, kPanel)) {
    const CullingStats& c = m.culling;
    ImGui::Text("algorithm       %s", c.algorithm.empty() ? "-" : c.algorithm.c_str());
    ImGui::Text("queries         %ld", c.queries);
    ImGui::Text("rendered        %ld", c.rendered_objects);
    if (c.visible_objects < 0 || c.pixel_error < 0.0) {
      ImGui::TextDisabled("visible         -");
      ImGui::TextDisabled("pixel error     - (ground truth off)");
      ImGui::TextDisabled("SSIM            -");
      ImGui::TextDisabled("popping         -");
    } else {
      ImGui::Text("visible         %ld", c.visible_objects);
      ImGui::Text("pixel error     %.3f %% (%ld px)", 100.0 * c.pixel_error, c.pixel_error_px);
      const ErrorHistory::Spread px = c.history.pixel_spread();
      ImGui::Text("  over %3d frames: mean %.3f  p95 %.3f  max %.3f %%", c.history.count, 100.0 * px.mean,
                  100.0 * px.p95, 100.0 * px.max);
      ImGui::Text("SSIM            %.5f", c.ssim);
      const ErrorHistory::Spread ss = c.history.ssim_spread();
      ImGui::Text("  mean %.5f  p5 %.5f  min %.5f", ss.mean, ss.p95, ss.max);
      ImGui::Text("popping         %ld", c.popping);
    }
    ImGui::Text("look-ahead      %.0f m", static_cast<double>(c.lookahead_m));
    ImGui::Text("threshold level %d", c.threshold_level);
    ImGui::Text("cull            %.3f ms", c.cull_ms);
    ImGui::Text("query wait      %.3f ms", c.wait_ms);
  }
  culling_right = ImGui::GetWindowPos().x + ImGui::GetWindowSize().x;
  culling_bottom = ImGui::GetWindowPos().y + ImGui::GetWindowSize().y;
  ImGui::End();
}

void Hud::Impl::toggles(const HudModel& m, HudControls& c, float w) {
  ImGui::SetNextWindowPos(ImVec2(w - kMargin, kMargin), ImGuiCond_Always, ImVec2(1.0f, 0.0f));
  if (ImGui::Begin("Controls", nullptr, kPanel)) {
    ImGui::PushItemWidth(180.0f);
    ImGui::Combo("Algorithm", &c.algorithm, kAlgorithmNames.data(), static_cast<int>(kAlgorithmNames.size()));
    record("Algorithm");
    ImGui::SliderInt("Threshold level", &c.threshold_level, 1, 4);
    record("Threshold level");
    ImGui::Checkbox("Look-ahead", &c.lookahead);
    record("Look-ahead");
    ImGui::Checkbox("Frame budget", &c.budget);
    record("Frame budget");
    ImGui::BeginDisabled(!c.budget);
    ImGui::SliderFloat("Budget", &c.budget_ms, 0.5f, 33.0f, "%.1f ms");
    record("Budget");
    ImGui::EndDisabled();
    ImGui::Checkbox("LOD", &c.lod);
    record("LOD");
    ImGui::Checkbox("Ground-truth overlay", &c.ground_truth_overlay);
    record("Ground-truth overlay");
    ImGui::Checkbox("Wireframe boxes", &c.wireframe_boxes);
    record("Wireframe boxes");
    ImGui::Separator();
    if (m.traffic_source.empty()) {
      ImGui::SliderFloat("Traffic", &c.traffic_density, 0.0f, 60.0f, "%.1f cars/km/lane");
      record("Traffic");
    } else {
      ImGui::Text("Traffic from %s", m.traffic_source.c_str());
    }
    ImGui::Combo("Camera", &c.camera, kCameraLabels.data(), static_cast<int>(kCameraLabels.size()));
    record("Camera");
    ImGui::Separator();
    ImGui::Checkbox("Vsync", &c.vsync);
    record("Vsync");
    ImGui::SameLine();
    ImGui::Checkbox("Fullscreen", &c.fullscreen);
    record("Fullscreen");
    ImGui::SameLine();
    if (ImGui::Button("Hide HUD")) c.show_hud = false;
    record("Hide HUD");
    ImGui::PopItemWidth();
  }
  ImGui::End();
}

void Hud::Impl::info(const HudModel& m, float h) {
  // Bottom left, under the panels; in a window too short for both it moves right of the culling panel.
  const bool room_below = h - kMargin - info_height >= culling_bottom + kMargin;
  const float x = room_below ? kMargin : culling_right + kMargin;
  ImGui::SetNextWindowPos(ImVec2(x, h - kMargin), ImGuiCond_Always, ImVec2(0.0f, 1.0f));
  ImGui::SetNextWindowBgAlpha(0.6f);
  if (ImGui::Begin("##info", nullptr, kOverlay)) {
    ImGui::Text("input    %s", m.input_device.empty() ? "-" : m.input_device.c_str());
    if (m.traffic_source.empty()) {
      ImGui::Text("traffic  %.1f cars/km/lane", static_cast<double>(m.traffic_density));
    } else {
      ImGui::Text("traffic  %s", m.traffic_source.c_str());
    }
    if (m.lap) {
      const LapTimes& lap = *m.lap;
      ImGui::Separator();
      ImGui::Text("lap      %s", lap_time(lap.current_s).c_str());
      ImGui::Text("last     %s", lap_time(lap.last_s).c_str());
      ImGui::Text("best     %s", lap_time(lap.best_s).c_str());
      ImGui::Text("checkpoint %d/%d", lap.checkpoint, lap.checkpoints);
      for (std::size_t i = 0; i < lap.splits_s.size(); ++i)
        ImGui::Text("  split %zu  %s", i + 1, lap_time(lap.splits_s[i]).c_str());
    }
    if (m.paused) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.2f, 1.0f), "PAUSED");
  }
  info_height = ImGui::GetWindowSize().y;
  ImGui::End();
}

void Hud::Impl::notices(const HudModel& m, float w) {
  bool any = false;
  for (const Notice& n : m.notices) any = any || n.expires_s > m.now_s;
  if (!any) return;
  ImGui::SetNextWindowPos(ImVec2(w * 0.5f, kMargin), ImGuiCond_Always, ImVec2(0.5f, 0.0f));
  ImGui::SetNextWindowBgAlpha(0.7f);
  if (ImGui::Begin("##notices", nullptr, kOverlay)) {
    for (const Notice& n : m.notices) {
      const double left = n.expires_s - m.now_s;
      if (left <= 0.0) continue;
      const float alpha = static_cast<float>(std::clamp(left / 0.5, 0.0, 1.0));
      ImGui::TextColored(ImVec4(1.0f, 0.9f, 0.4f, alpha), "%s", n.text.c_str());
    }
  }
  ImGui::End();
}

void Hud::Impl::menu(const HudModel& m, HudControls& c, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(w * 0.5f, h * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  constexpr ImGuiWindowFlags flags = ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize |
                                     ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove;
  if (ImGui::Begin("Paused", nullptr, flags)) {
    ImGui::PushItemWidth(220.0f);
    auto list = [&](const char* label, int* index, const std::vector<std::string>& items) {
      if (items.empty()) {
        ImGui::TextDisabled("%s: none available", label);
        return;
      }
      // The combo takes a void* to its data; it only reads through it.
      ImGui::Combo(label, index, string_item, const_cast<std::vector<std::string>*>(&items),
                   static_cast<int>(items.size()));
      record(label);
    };
    list("Scene", &c.scene, m.scenes);
    list("Vehicle", &c.vehicle, m.vehicles);
    ImGui::PopItemWidth();
    ImGui::Spacing();
    if (ImGui::Button("Resume")) c.resume_requested = true;
    record("Resume");
    ImGui::SameLine();
    if (ImGui::Button("Restart")) c.restart_requested = true;
    record("Restart");
    ImGui::SameLine();
    if (ImGui::Button("Quit")) c.quit_requested = true;
    record("Quit");
    ImGui::TextDisabled("Restart drives the chosen scene and vehicle.");
  }
  ImGui::End();
}

}  // namespace cw::hud
