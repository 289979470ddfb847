#include "clearway/input/input_config.hpp"

#include <cstdio>
#include <cstdlib>
#include <initializer_list>

#include <nlohmann/json.hpp>

#include "clearway/platform/json_text.hpp"
#include "clearway/platform/user_files.hpp"

namespace cw::input {

namespace {

using nlohmann::json;

// Thrown inside this file only, caught by parse_input_config: carries "/json/path: expected ..., got ...".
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

void check_keys(const json& obj, const std::string& path, std::initializer_list<const char*> allowed) {
  if (!obj.is_object()) fail(path.empty() ? "/" : path, "an object", obj);
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool ok = false;
    for (const char* key : allowed) ok = ok || it.key() == key;
    if (!ok) {
      std::string expected = "one of the keys";
      const char* sep = " ";
      for (const char* key : allowed) expected.append(sep).append(key), sep = ", ";
      std::string msg = path;
      msg.append("/").append(it.key()).append(": unknown key; expected ").append(expected);
      throw FieldError{msg};
    }
  }
}

void read_float(const json& obj, const std::string& path, const char* key, float lo, float hi, float& out) {
  auto it = obj.find(key);
  if (it == obj.end()) return;
  const std::string p = path + "/" + key;
  char expected[96];
  std::snprintf(expected, sizeof expected, "a number in [%g, %g]", static_cast<double>(lo),
                static_cast<double>(hi));
  if (!it->is_number()) fail(p, expected, *it);
  const double v = it->get<double>();
  if (!(v >= lo && v <= hi)) fail(p, expected, *it);
  out = static_cast<float>(v);
}

void read_int(const json& obj, const std::string& path, const char* key, int lo, int hi, int& out) {
  auto it = obj.find(key);
  if (it == obj.end()) return;
  const std::string p = path + "/" + key;
  char expected[96];
  std::snprintf(expected, sizeof expected, "an integer in [%d, %d]", lo, hi);
  if (!it->is_number_integer()) fail(p, expected, *it);
  const long long v = it->get<long long>();
  if (v < lo || v > hi) fail(p, expected, *it);
  out = static_cast<int>(v);
}

void read_bool(const json& obj, const std::string& path, const char* key, bool& out) {
  auto it = obj.find(key);
  if (it == obj.end()) return;
  if (!it->is_boolean()) fail(path + "/" + key, "true or false", *it);
  out = it->get<bool>();
}

void read_axis(const json& axes, const char* name, bool is_steer, AxisCalibration& cal) {
  auto it = axes.find(name);
  if (it == axes.end()) return;
  const std::string path = std::string("/axes/") + name;
  if (is_steer) {
    check_keys(*it, path, {"min", "max", "centre", "dead_zone", "invert"});
    read_float(*it, path, "min", -1.0f, 0.0f, cal.min);
    read_float(*it, path, "max", 0.0f, 1.0f, cal.max);
    read_float(*it, path, "centre", -0.5f, 0.5f, cal.centre);
  } else {
    check_keys(*it, path, {"min", "max", "dead_zone", "invert"});
    read_float(*it, path, "min", 0.0f, 1.0f, cal.min);
    read_float(*it, path, "max", 0.0f, 1.0f, cal.max);
  }
  read_float(*it, path, "dead_zone", 0.0f, 0.9f, cal.dead_zone);
  read_bool(*it, path, "invert", cal.invert);
  if (cal.max - cal.min < 0.05f) {
    std::string msg = path;
    msg.append(": expected max - min >= 0.05 (a usable travel)");
    throw FieldError{msg};
  }
  if (is_steer && !(cal.centre > cal.min && cal.centre < cal.max)) {
    std::string msg = path;
    msg.append("/centre: expected a value between min and max");
    throw FieldError{msg};
  }
}

void read_config(const json& root, InputConfig& c) {
  check_keys(root, "", {"version", "axes", "force_feedback", "keyboard", "gamepad", "joystick"});
  if (auto it = root.find("version"); it != root.end() && (!it->is_number_integer() || it->get<int>() != 1))
    fail("/version", "1", *it);
  if (auto it = root.find("axes"); it != root.end()) {
    check_keys(*it, "/axes", {"steer", "throttle", "brake", "clutch"});
    read_axis(*it, "steer", true, c.steer);
    read_axis(*it, "throttle", false, c.throttle);
    read_axis(*it, "brake", false, c.brake);
    read_axis(*it, "clutch", false, c.clutch);
  }
  if (auto it = root.find("force_feedback"); it != root.end()) {
    const std::string p = "/force_feedback";
    check_keys(*it, p, {"enabled", "gain", "max_torque_nm", "invert", "range_deg"});
    auto& f = c.force_feedback;
    read_bool(*it, p, "enabled", f.enabled);
    read_float(*it, p, "gain", 0.0f, 2.0f, f.gain);
    read_float(*it, p, "max_torque_nm", 0.1f, 100.0f, f.max_torque_nm);
    read_bool(*it, p, "invert", f.invert);
    read_int(*it, p, "range_deg", 40, 1080, f.range_deg);
  }
  if (auto it = root.find("keyboard"); it != root.end()) {
    const std::string p = "/keyboard";
    check_keys(*it, p, {"steer_rate", "return_rate", "pedal_rate"});
    read_float(*it, p, "steer_rate", 0.1f, 50.0f, c.keyboard.steer_rate);
    read_float(*it, p, "return_rate", 0.1f, 50.0f, c.keyboard.return_rate);
    read_float(*it, p, "pedal_rate", 0.1f, 50.0f, c.keyboard.pedal_rate);
  }
  if (auto it = root.find("gamepad"); it != root.end()) {
    check_keys(*it, "/gamepad", {"dead_zone"});
    read_float(*it, "/gamepad", "dead_zone", 0.0f, 0.9f, c.gamepad.dead_zone);
  }
  if (auto it = root.find("joystick"); it != root.end()) {
    const std::string p = "/joystick";
    check_keys(*it, p, {"steer_axis", "throttle_axis", "brake_axis", "clutch_axis", "pedals_inverted"});
    auto& j = c.joystick;
    read_int(*it, p, "steer_axis", -1, 15, j.steer_axis);
    read_int(*it, p, "throttle_axis", -1, 15, j.throttle_axis);
    read_int(*it, p, "brake_axis", -1, 15, j.brake_axis);
    read_int(*it, p, "clutch_axis", -1, 15, j.clutch_axis);
    read_bool(*it, p, "pedals_inverted", j.pedals_inverted);
  }
}

json axis_json(const AxisCalibration& a, bool is_steer) {
  json j = {{"min", a.min}, {"max", a.max}, {"dead_zone", a.dead_zone}, {"invert", a.invert}};
  if (is_steer) j["centre"] = a.centre;
  return j;
}

}  // namespace

std::string default_config_path() {
  return user_config_file("input.json");
}

InputConfigLoad parse_input_config(const std::string& text, const std::string& file_name) {
  InputConfigLoad out;
  out.found = true;
  json root;
  if (Status st = platform::parse_json(text, file_name, root); !st) {
    out.status = Status(st.code(), st.message() + "; using default input settings");
    return out;
  }
  InputConfig parsed;
  try {
    read_config(root, parsed);
  } catch (const FieldError& e) {
    out.status = Status(Errc::bad_format, file_name + ": " + e.message + "; using default input settings");
    return out;
  }
  out.config = parsed;
  return out;
}

InputConfigLoad load_input_config(const std::string& path) {
  std::string text;
  switch (read_text_file(path, text)) {
    case FileRead::missing:
      return {};
    case FileRead::unreadable: {
      InputConfigLoad out;
      out.found = true;
      out.status = Status(Errc::bad_file, path + ": cannot be read; using default input settings");
      return out;
    }
    case FileRead::ok:
      break;
  }
  return parse_input_config(text, path);
}

std::string input_config_to_json(const InputConfig& c) {
  const auto& f = c.force_feedback;
  const auto& j = c.joystick;
  json root = {
      {"version", 1},
      {"axes",
       {{"steer", axis_json(c.steer, true)},
        {"throttle", axis_json(c.throttle, false)},
        {"brake", axis_json(c.brake, false)},
        {"clutch", axis_json(c.clutch, false)}}},
      {"force_feedback",
       {{"enabled", f.enabled},
        {"gain", f.gain},
        {"max_torque_nm", f.max_torque_nm},
        {"invert", f.invert},
        {"range_deg", f.range_deg}}},
      {"keyboard",
       {{"steer_rate", c.keyboard.steer_rate},
        {"return_rate", c.keyboard.return_rate},
        {"pedal_rate", c.keyboard.pedal_rate}}},
      {"gamepad", {{"dead_zone", c.gamepad.dead_zone}}},
      {"joystick",
       {{"steer_axis", j.steer_axis},
        {"throttle_axis", j.throttle_axis},
        {"brake_axis", j.brake_axis},
        {"clutch_axis", j.clutch_axis},
        {"pedals_inverted", j.pedals_inverted}}},
  };
  return platform::dump_json(root, 2) + "\n";
}

Status save_input_config(const std::string& path, const InputConfig& config) {
  return write_file_atomically(path, input_config_to_json(config));
}

}  // namespace cw::input
