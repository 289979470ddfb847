// Hostile JSON through the one reading path (platform/json_text.hpp) and through every file that takes
// it: settings, input, scenes, vehicles and recordings. A number beyond the double range, nesting
// 300,000 deep and a string that is not UTF-8 each give a clear error naming the file, or are written
// safely; none aborts or overflows the stack.
#include "clearway/platform/json_text.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "clearway/content/vehicle_def.hpp"
#include "clearway/hud/settings.hpp"
#include "clearway/input/input_config.hpp"
#include "clearway/input/recording.hpp"
#include "clearway/game/road_scene.hpp"
#include "status_check.hpp"

namespace fs = std::filesystem;
using cw::platform::parse_json;

namespace {

std::string nested(int levels) {
  return std::string(static_cast<std::size_t>(levels), '[') + std::string(static_cast<std::size_t>(levels), ']');
}

std::string write(const char* name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "cw_json_text";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

}  // namespace

TEST(JsonText, a_number_beyond_the_double_range_is_an_error_naming_the_file) {
  nlohmann::json j;
  const cw::Status st = parse_json(R"({"width": 1e400})", "settings.json", j);
  EXPECT_FALSE(st);
  EXPECT_EQ(st.code(), cw::Errc::bad_format);
  const std::string& error = st.message();
  EXPECT_NE(error.find("settings.json: not valid JSON: a number beyond the range of a double"), std::string::npos)
      << error;
}

TEST(JsonText, nesting_is_refused_beyond_64_levels_without_building_it) {
  nlohmann::json j;
  const cw::Status ok = parse_json(nested(64), "f", j);
  EXPECT_TRUE(ok) << ok.message();
  const cw::Status st = parse_json(nested(65), "f", j);
  EXPECT_FALSE(st);
  EXPECT_EQ(st.message(), "f: not valid JSON: arrays and objects nested deeper than 64 levels");
  EXPECT_FALSE(parse_json(nested(300000), "f", j)) << "300,000 levels: refused, no stack overflow";
  EXPECT_FALSE(parse_json(std::string(300000, '['), "f", j)) << "unclosed, too";
}

TEST(JsonText, a_syntax_error_names_line_and_column) {
  nlohmann::json j;
  const cw::Status st = parse_json("{\n  \"a\": tru\n}", "x.json", j);
  EXPECT_FALSE(st);
  const std::string& error = st.message();
  EXPECT_EQ(error.rfind("x.json:2:", 0), 0u) << error;
  EXPECT_NE(error.find("not valid JSON"), std::string::npos) << error;
}

TEST(JsonText, writing_a_string_that_is_not_utf8_replaces_its_bad_bytes) {
  const std::string bad = "scene-\xff\xfe.json";
  const nlohmann::json j = {{"scene", bad}};
  std::string text;
  ASSERT_NO_THROW(text = cw::platform::dump_json(j));
  EXPECT_NE(text.find("scene-\xEF\xBF\xBD"), std::string::npos) << "U+FFFD in place of the bad bytes";
  nlohmann::json back;
  const cw::Status st = parse_json(text, "back", back);
  EXPECT_TRUE(st) << st.message();
}

TEST(JsonText, every_file_that_reads_json_refuses_hostile_input_with_its_name) {
  const std::string big = R"({"x": 1e400})", deep = nested(300000);
  {
    const auto l = cw::hud::parse_settings(big, "settings.json");
    EXPECT_NE(l.status.message().find("settings.json: not valid JSON"), std::string::npos)
        << l.status.message();
    EXPECT_NE(cw::hud::parse_settings(deep, "settings.json").status.message().find("nested deeper"),
              std::string::npos);
  }
  {
    const auto l = cw::input::parse_input_config(big, "input.json");
    EXPECT_NE(l.status.message().find("input.json: not valid JSON"), std::string::npos) << l.status.message();
    EXPECT_NE(cw::input::parse_input_config(deep, "input.json").status.message().find("nested deeper"),
              std::string::npos);
  }
  {
    const std::string header = R"({"format":"clearway-input-log","version":1,"seed":1e400})";
    const auto r = cw::input::parse_recording(header + "\n", "drive.cwrec");
    EXPECT_NE(r.status.message().find("drive.cwrec:1: expected a JSON header line"), std::string::npos)
        << r.status.message();
    EXPECT_NE(r.status.message().find("beyond the range of a double"), std::string::npos)
        << r.status.message();
  }
  {
    cw::game::SceneDesc d;
    const std::string path = write("deep_scene.json", deep);
    std::string error = cw::test::refused(cw::game::load_scene_desc(path, d)).message();
    EXPECT_NE(error.find(path + ": not valid JSON: arrays and objects nested deeper"), std::string::npos) << error;
    const std::string path2 = write("big_scene.json", R"({"name": "x", "fog_m": 1e400})");
    error = cw::test::refused(cw::game::load_scene_desc(path2, d)).message();
    EXPECT_NE(error.find(path2 + ": not valid JSON: a number beyond"), std::string::npos) << error;
  }
  {
    cw::content::VehicleDef v;
    const std::string path = write("deep_vehicle.json", deep);
    const cw::Status st = cw::test::refused(cw::content::load_vehicle_def(path, v));
    EXPECT_EQ(st.code(), cw::Errc::bad_format);
    const std::string& error = st.message();
    EXPECT_NE(error.find(path + ": not valid JSON"), std::string::npos) << error;
  }
}

TEST(JsonText, settings_and_recordings_with_paths_that_are_not_utf8_are_written) {
  cw::hud::Settings s;
  s.scene = std::string("roads/\xc3") + "(bad.json";  // an invalid two-byte sequence, as a command line can hold
  std::string text;
  ASSERT_NO_THROW(text = cw::hud::settings_to_json(s));
  const auto back = cw::hud::parse_settings(text, "settings.json");
  EXPECT_EQ(back.status.message(), "") << "what was written reads back";
  cw::input::RecordingHeader h;
  h.program = "test";
  h.scene = s.scene;
  h.vehicle = "sedan";
  cw::input::RecordingWriter w;
  const fs::path dir = fs::temp_directory_path() / "cw_json_text";
  fs::create_directories(dir);
  cw::Status opened;
  ASSERT_NO_THROW(opened = w.open((dir / "bad_utf8.cwrec").string(), h));
  EXPECT_TRUE(cw::test::succeeded(opened));
  EXPECT_TRUE(cw::test::succeeded(w.close()));
  const auto r = cw::input::read_recording((dir / "bad_utf8.cwrec").string());
  EXPECT_TRUE(r.ok()) << r.status.message();
}
