// Reading typed fields out of JSON files with errors that name the file, the JSON path and what was
// expected ("sedan.json: /wheels/2/axle: expected \"front\" or \"rear\", got \"middle\""). Shared by the
// vehicle definitions and the scene files. Each getter returns false after recording the error; an absent
// optional field keeps the caller's default.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "clearway/platform/status.hpp"

namespace cw::content {

class JsonFields {
 public:
  explicit JsonFields(std::string file) : file_(std::move(file)) {}

  // A field of the wrong type, or missing, is bad_format; a number outside its range is bad_value.
  bool fail(const std::string& path, const std::string& what, Errc code = Errc::bad_format) {
    status_ = Status(code, file_ + ": " + path + ": " + what);
    return false;
  }
  // The failure recorded last (the loaders stop at the first), or ok.
  const Status& status() const { return status_; }

  // A required string must be present and non-empty.
  bool string(const nlohmann::json& j, const std::string& path, const char* key, std::string& out,
              bool required) {
    const auto it = j.find(key);
    if (it == j.end()) return required ? fail(path + "/" + key, "missing; expected a string") : true;
    if (!it->is_string())
      return fail(path + "/" + key, std::string("expected a string, got ") + it->type_name());
    out = it->get<std::string>();
    if (required && out.empty()) return fail(path + "/" + key, "expected a non-empty string");
    return true;
  }

  bool boolean(const nlohmann::json& j, const std::string& path, const char* key, bool& out) {
    const auto it = j.find(key);
    if (it == j.end()) return true;
    if (!it->is_boolean())
      return fail(path + "/" + key, std::string("expected true or false, got ") + it->type_name());
    out = it->get<bool>();
    return true;
  }

  // An optional number in [lo, hi].
  bool number(const nlohmann::json& j, const std::string& path, const char* key, double lo, double hi,
              double& out) {
    const auto it = j.find(key);
    if (it == j.end()) return true;
    if (!it->is_number())
      return fail(path + "/" + key, std::string("expected a number, got ") + it->type_name());
    const double v = it->get<double>();
    if (!(v >= lo && v <= hi)) {
      return fail(path + "/" + key,
                  "expected a number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " +
                      std::to_string(v),
                  Errc::bad_value);
    }
    out = v;
    return true;
  }

  // An optional object; `out` is null when absent.
  bool object(const nlohmann::json& j, const std::string& path, const char* key, const nlohmann::json*& out) {
    const auto it = j.find(key);
    out = nullptr;
    if (it == j.end()) return true;
    if (!it->is_object())
      return fail(path + "/" + key, std::string("expected an object, got ") + it->type_name());
    out = &*it;
    return true;
  }

  // A required string that must be `a` or `b`; `is_a` tells which.
  bool choice(const nlohmann::json& j, const std::string& path, const char* key, const char* a, const char* b,
              bool& is_a) {
    std::string v;
    if (!string(j, path, key, v, true)) return false;
    if (v != a && v != b) {
      return fail(path + "/" + key,
                  std::string("expected \"") + a + "\" or \"" + b + "\", got \"" + v + "\"");
    }
    is_a = v == a;
    return true;
  }

 private:
  std::string file_;
  Status status_;
};

}  // namespace cw::content
