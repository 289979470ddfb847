#include "clearway/platform/json_text.hpp"

#include "clearway/platform/user_files.hpp"

namespace cw::platform {
namespace {

struct TooDeep {};

}  // namespace

Status parse_json(std::string_view text, std::string_view what, nlohmann::json& out, int max_depth) {
  using json = nlohmann::json;
  // The callback sees each event with its depth as the parser meets it: a structure too deep is refused
  // at its first level too many, before it is built.
  const json::parser_callback_t depth_guard = [max_depth](int depth, json::parse_event_t, json&) {
    if (depth >= max_depth) throw TooDeep{};  // depth counts from 0: the 65th level is depth 64
    return true;
  };
  const std::string name(what);
  std::string error;
  try {
    out = json::parse(text.begin(), text.end(), depth_guard);
    return Status::ok();
  } catch (const TooDeep&) {
    error = name + ": not valid JSON: arrays and objects nested deeper than " + std::to_string(max_depth) +
            " levels";
  } catch (const json::parse_error& e) {
    error = name + ":" + text_position(text, e.byte == 0 ? 0 : e.byte - 1) + ": not valid JSON (" + e.what() + ")";
  } catch (const json::out_of_range& e) {
    error = name + ": not valid JSON: a number beyond the range of a double (" + e.what() + ")";
  } catch (const json::exception& e) {
    error = name + ": not valid JSON (" + e.what() + ")";
  } catch (const std::bad_alloc&) {
    error = name + ": not valid JSON: too large to hold in memory";
  }
  out = json();
  return Status(Errc::bad_format, std::move(error));
}

Status read_json_file(const std::string& path, nlohmann::json& out, std::string_view cannot_read,
                      int max_depth) {
  std::string text;
  if (read_text_file(path, text) != FileRead::ok) {
    std::string error = path + ": ";
    error.append(cannot_read);
    return Status(Errc::bad_file, std::move(error));
  }
  return parse_json(text, path, out, max_depth);
}

std::string dump_json(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace cw::platform
