#include "clearway/hud/settings.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>

#include <nlohmann/json.hpp>

#include "clearway/platform/json_text.hpp"
#include "clearway/platform/user_files.hpp"

namespace cw::hud {

namespace {

using nlohmann::json;

constexpr const char* kUsingDefaults = "; using default settings";

// Thrown inside this file only, caught by parse_settings: carries "/json/path: expected ..., got ...".
struct FieldError {
  std::string message;
};

std::string describe(const json& v) {
  std::string dumped = platform::dump_json(v);
  if (dumped.size() > 40) dumped = dumped.substr(0, 37) + "...";
  return dumped;
}

[[noreturn]] void fail(const std::string& path, const std::string& expected, const json& got) {
  std::string msg = path;
  msg.append(": expected ").append(expected).append(", got ").append(describe(got));
  throw FieldError{msg};
}

template <std::size_t N>
std::string one_of(const std::array<const char*, N>& names) {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) s.append(i + 1 == N ? " or " : ", ");
    s.append(names[i]);
  }
  return s;
}

void check_keys(const json& obj, std::initializer_list<const char*> allowed) {
  if (!obj.is_object()) fail("/", "an object", obj);
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool ok = false;
    for (const char* key : allowed) ok = ok || it.key() == key;
    if (!ok) {
      std::string msg = "/";
      msg.append(it.key()).append(": unknown key; expected one of");
      const char* sep = " ";
      for (const char* key : allowed) msg.append(sep).append(key), sep = ", ";
      throw FieldError{msg};
    }
  }
}

void read_int(const json& obj, const char* key, int lo, int hi, int& out) {
  auto it = obj.find(key);
  if (it == obj.end()) return;
  char expected[64];
  std::snprintf(expected, sizeof expected, "an integer in [%d, %d]", lo, hi);
  if (!it->is_number_integer()) fail(std::string("/") + key, expected, *it);
  const long long v = it->get<long long>();
  if (v < lo || v > hi) fail(std::string("/") + key, expected, *it);
  out = static_cast<int>(v);
}

void read_bool(const json& obj, const char* key, bool& out) {
  auto it = obj.find(key);
  if (it == obj.end()) return;
  if (!it->is_boolean()) fail(std::string("/") + key, "true or false", *it);
  out = it->get<bool>();
}

void read_name(const json& obj, const char* key, std::string& out) {
  auto it = obj.find(key);
  if (it == obj.end()) return;
  if (!it->is_string() || it->get<std::string>().empty())
    fail(std::string("/") + key, "a non-empty string", *it);
  out = it->get<std::string>();
}

template <std::size_t N>
void read_choice(const json& obj, const char* key, const std::array<const char*, N>& names,
                 std::string& out) {
  auto it = obj.find(key);
  if (it == obj.end()) return;
  const std::string p = std::string("/") + key;
  if (!it->is_string()) fail(p, one_of(names), *it);
  const std::string v = it->get<std::string>();
  if (std::none_of(names.begin(), names.end(), [&](const char* n) { return v == n; }))
    fail(p, one_of(names), *it);
  out = v;
}

void read_settings(const json& root, Settings& s) {
  check_keys(root, {"version", "width", "height", "fullscreen", "vsync", "scene", "vehicle", "algorithm",
                    "camera", "show_hud", "traffic_density"});
  if (auto it = root.find("version");
      it != root.end() && (!it->is_number_integer() || it->get<long long>() != 1))
    fail("/version", "1", *it);
  read_int(root, "width", 160, 16384, s.width);
  read_int(root, "height", 160, 16384, s.height);
  read_bool(root, "fullscreen", s.fullscreen);
  read_bool(root, "vsync", s.vsync);
  read_name(root, "scene", s.scene);
  read_name(root, "vehicle", s.vehicle);
  read_choice(root, "algorithm", kAlgorithmNames, s.algorithm);
  read_choice(root, "camera", kCameraNames, s.camera);
  read_bool(root, "show_hud", s.show_hud);
  if (auto it = root.find("traffic_density"); it != root.end()) {
    constexpr const char* expected = "a number in [0, 60] (cars/km/lane) or null";
    if (it->is_null()) {
      s.traffic_density.reset();
    } else {
      if (!it->is_number()) fail("/traffic_density", expected, *it);
      const double v = it->get<double>();
      if (!(v >= 0.0 && v <= 60.0)) fail("/traffic_density", expected, *it);
      s.traffic_density = static_cast<float>(v);
    }
  }
}

}  // namespace

std::string default_settings_path() {
  return user_config_file("settings.json");
}

SettingsLoad parse_settings(const std::string& text, const std::string& file_name) {
  SettingsLoad out;
  out.found = true;
  json root;
  if (Status st = platform::parse_json(text, file_name, root); !st) {
    out.status = Status(st.code(), st.message() + kUsingDefaults);
    return out;
  }
  Settings parsed;
  try {
    read_settings(root, parsed);
  } catch (const FieldError& e) {
    out.status = Status(Errc::bad_format, file_name + ": " + e.message + kUsingDefaults);
    return out;
  }
  out.settings = parsed;
  return out;
}

SettingsLoad load_settings(const std::string& path) {
  std::string text;
  switch (read_text_file(path, text)) {
    case FileRead::missing:
      return {};
    case FileRead::unreadable: {
      SettingsLoad out;
      out.found = true;
      out.status = Status(Errc::bad_file, path + ": cannot be read" + kUsingDefaults);
      return out;
    }
    case FileRead::ok:
      break;
  }
  return parse_settings(text, path);
}

std::string settings_to_json(const Settings& s) {
  json root = {
      {"version", 1},       {"width", s.width},       {"height", s.height},   {"fullscreen", s.fullscreen},
      {"vsync", s.vsync},   {"scene", s.scene},       {"vehicle", s.vehicle}, {"algorithm", s.algorithm},
      {"camera", s.camera}, {"show_hud", s.show_hud},
  };
  if (s.traffic_density)
    root["traffic_density"] = *s.traffic_density;
  else
    root["traffic_density"] = nullptr;
  return platform::dump_json(root, 2) + "\n";
}

Status save_settings(const std::string& path, const Settings& settings) {
  if (path.empty()) return {Errc::bad_file, "settings: no path (neither XDG_CONFIG_HOME nor HOME is set)"};
  return write_file_atomically(path, settings_to_json(settings));
}

void apply_settings(const Settings& s, HudControls& c) {
  if (const int a = algorithm_index(s.algorithm); a >= 0) c.algorithm = a;
  if (const int cam = camera_index(s.camera); cam >= 0) c.camera = cam;
  c.vsync = s.vsync;
  c.fullscreen = s.fullscreen;
  c.show_hud = s.show_hud;
  if (s.traffic_density) c.traffic_density = *s.traffic_density;
}

void store_settings(const HudControls& c, float scene_density, Settings& s) {
  if (c.algorithm >= 0 && c.algorithm < static_cast<int>(kAlgorithmNames.size()))
    s.algorithm = kAlgorithmNames[static_cast<std::size_t>(c.algorithm)];
  if (c.camera >= 0 && c.camera < static_cast<int>(kCameraNames.size()))
    s.camera = kCameraNames[static_cast<std::size_t>(c.camera)];
  s.vsync = c.vsync;
  s.fullscreen = c.fullscreen;
  s.show_hud = c.show_hud;
  if (s.traffic_density || c.traffic_density != scene_density) s.traffic_density = c.traffic_density;
}

}  // namespace cw::hud
