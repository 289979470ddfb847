// The settings file: round trip, missing file, malformed files (exact messages, file left untouched),
// unknown keys refused, where it lives, and the hand-over to and from the HUD's controls.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "clearway/hud/settings.hpp"
#include "status_check.hpp"

using namespace cw::hud;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(CW_TEST_OUT_DIR) / "settings_test" / name;
  fs::remove_all(dir);
  return dir;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// Parses `text` as FILE and returns the error; the settings must be the defaults.
std::string error_of(const std::string& text) {
  const SettingsLoad l = parse_settings(text, "FILE");
  EXPECT_TRUE(l.found);
  EXPECT_EQ(l.settings, Settings{}) << "defaults are used";
  return l.status.message();
}

TEST(Settings, Save_then_load_gives_the_same_settings) {
  const fs::path dir = fresh_dir("round_trip");
  const std::string path = (dir / "deeper" / "settings.json").string();
  Settings s;
  s.width = 1920;
  s.height = 1080;
  s.fullscreen = true;
  s.vsync = false;
  s.scene = "hills";
  s.vehicle = "van";
  s.algorithm = "chc++";
  s.camera = "culling";
  s.show_hud = false;
  s.traffic_density = 42.5f;
  ASSERT_TRUE(cw::test::succeeded(save_settings(path, s))) << "creates the folder";
  const SettingsLoad l = load_settings(path);
  EXPECT_TRUE(l.found);
  EXPECT_TRUE(cw::test::succeeded(l.status));
  EXPECT_EQ(l.settings, s);
  // Only the file itself is left behind: the temporary was renamed.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir / "deeper")) {
    ++files;
    EXPECT_EQ(e.path().filename(), "settings.json");
  }
  EXPECT_EQ(files, 1);

  // Defaults, with no density override (null), round trip too, over the old file.
  ASSERT_TRUE(cw::test::succeeded(save_settings(path, Settings{})));
  EXPECT_NE(read_text(path).find("\"traffic_density\": null"), std::string::npos);
  const SettingsLoad d = load_settings(path);
  EXPECT_TRUE(cw::test::succeeded(d.status));
  EXPECT_EQ(d.settings, Settings{});
}

TEST(Settings, A_missing_file_gives_the_defaults_without_error) {
  const fs::path dir = fresh_dir("missing");
  const SettingsLoad l = load_settings((dir / "settings.json").string());
  EXPECT_FALSE(l.found);
  EXPECT_TRUE(cw::test::succeeded(l.status));
  EXPECT_EQ(l.settings, Settings{});
  EXPECT_FALSE(fs::exists(dir)) << "loading never writes";
  EXPECT_EQ(load_settings("").settings, Settings{});
}

TEST(Settings, Every_key_is_optional) {
  const SettingsLoad l = parse_settings(R"({"width": 800, "algorithm": "vfc"})", "FILE");
  EXPECT_TRUE(cw::test::succeeded(l.status));
  Settings expected;
  expected.width = 800;
  expected.algorithm = "vfc";
  EXPECT_EQ(l.settings, expected);
  EXPECT_EQ(parse_settings("{}", "FILE").settings, Settings{});
}

TEST(Settings, Malformed_json_names_the_file_line_and_column_and_leaves_it_untouched) {
  const fs::path path = fresh_dir("malformed") / "settings.json";
  const std::string text = "{\n  \"width\": 1280,\n  \"vsync\": tru\n}\n";
  write_text(path, text);
  const SettingsLoad l = load_settings(path.string());
  EXPECT_TRUE(l.found);
  EXPECT_EQ(l.settings, Settings{});
  EXPECT_EQ(l.status.message(),
            path.string() +
                ":3:15: not valid JSON ([json.exception.parse_error.101] parse error at line 4, "
                "column 0: syntax error while parsing value - invalid literal; last read: "
                "'\"vsync\": tru<U+000A>'); using default settings");
  EXPECT_EQ(read_text(path), text) << "the file is left as it was";
}

TEST(Settings, Wrong_values_name_the_json_path_and_what_was_expected) {
  EXPECT_EQ(error_of(R"({"width": "wide"})"),
            R"(FILE: /width: expected an integer in [160, 16384], got "wide"; using default settings)");
  EXPECT_EQ(error_of(R"({"height": 100})"),
            "FILE: /height: expected an integer in [160, 16384], got 100; using default settings");
  EXPECT_EQ(error_of(R"({"vsync": 1})"),
            "FILE: /vsync: expected true or false, got 1; using default settings");
  EXPECT_EQ(
      error_of(R"({"algorithm": "chc+"})"),
      "FILE: /algorithm: expected none, vfc, stop-and-wait, chc, chc++, adaptive or oracle, got \"chc+\"; "
      "using default settings");
  EXPECT_EQ(error_of(R"({"camera": 2})"),
            "FILE: /camera: expected driver, chase, bumper, free or culling, got 2; using default settings");
  EXPECT_EQ(error_of(R"({"scene": ""})"),
            R"(FILE: /scene: expected a non-empty string, got ""; using default settings)");
  EXPECT_EQ(
      error_of(R"({"traffic_density": 75})"),
      "FILE: /traffic_density: expected a number in [0, 60] (cars/km/lane) or null, got 75; using default "
      "settings");
  EXPECT_EQ(error_of(R"({"version": 2})"), "FILE: /version: expected 1, got 2; using default settings");
  EXPECT_EQ(error_of("[1, 2]"), "FILE: /: expected an object, got [1,2]; using default settings");
}

TEST(Settings, Unknown_keys_are_refused) {
  const fs::path path = fresh_dir("unknown") / "settings.json";
  const std::string text = R"({"width": 1024, "widht": 800})";
  write_text(path, text);
  const SettingsLoad l = load_settings(path.string());
  EXPECT_EQ(l.status.message(),
            path.string() +
                ": /widht: unknown key; expected one of version, width, height, fullscreen, vsync, scene, "
                "vehicle, algorithm, camera, show_hud, traffic_density; using default settings");
  EXPECT_EQ(l.settings, Settings{}) << "nothing of a refused file is used, not even its good keys";
  EXPECT_EQ(read_text(path), text);
}

TEST(Settings, Lives_in_the_users_config_directory) {
  const char* old_xdg = std::getenv("XDG_CONFIG_HOME");
  const char* old_home = std::getenv("HOME");
  const std::string saved_xdg = old_xdg ? old_xdg : "", saved_home = old_home ? old_home : "";
  setenv("XDG_CONFIG_HOME", "/tmp/xdg", 1);
  setenv("HOME", "/home/someone", 1);
  EXPECT_EQ(default_settings_path(), "/tmp/xdg/clearway/settings.json");
  setenv("XDG_CONFIG_HOME", "relative/is/ignored", 1);
  EXPECT_EQ(default_settings_path(), "/home/someone/.config/clearway/settings.json");
  unsetenv("XDG_CONFIG_HOME");
  EXPECT_EQ(default_settings_path(), "/home/someone/.config/clearway/settings.json");
  unsetenv("HOME");
  EXPECT_EQ(default_settings_path(), "");
  EXPECT_EQ(cw::test::refused(save_settings("", Settings{})).code(), cw::Errc::bad_file);
  if (old_xdg != nullptr) setenv("XDG_CONFIG_HOME", saved_xdg.c_str(), 1);
  if (old_home != nullptr) setenv("HOME", saved_home.c_str(), 1);
}

TEST(Settings, Save_reports_a_folder_it_cannot_create) {
  const fs::path dir = fresh_dir("blocked");
  write_text(dir / "file", "not a folder");
  const std::string path = (dir / "file" / "settings.json").string();
  const cw::Status st = cw::test::refused(save_settings(path, Settings{}));
  EXPECT_EQ(st.code(), cw::Errc::bad_file);
  const std::string& error = st.message();
  EXPECT_EQ(error.substr(0, path.size() + 24), path + ": cannot create folder: ") << error;
}

TEST(Settings, Hand_over_to_and_from_the_hud_controls) {
  Settings s;
  s.algorithm = "adaptive";
  s.camera = "driver";
  s.vsync = false;
  s.fullscreen = true;
  s.show_hud = false;
  HudControls c;
  apply_settings(s, c);
  EXPECT_EQ(c.algorithm, 5);
  EXPECT_EQ(c.camera, 0);
  EXPECT_FALSE(c.vsync);
  EXPECT_TRUE(c.fullscreen);
  EXPECT_FALSE(c.show_hud);
  EXPECT_EQ(c.traffic_density, HudControls{}.traffic_density) << "no override: the scene's density stays";

  c.algorithm = 2;
  c.camera = 3;
  c.traffic_density = 12.0f;
  Settings back = s;
  store_settings(c, 12.0f, back);
  EXPECT_EQ(back.algorithm, "stop-and-wait");
  EXPECT_EQ(back.camera, "free");
  EXPECT_FALSE(back.traffic_density.has_value()) << "the scene's own density is no override";
  c.traffic_density = 30.0f;
  store_settings(c, 12.0f, back);
  EXPECT_EQ(back.traffic_density, 30.0f);
  HudControls c2;
  apply_settings(back, c2);
  EXPECT_EQ(c2.traffic_density, 30.0f);
}

}  // namespace
