// Reading and writing JSON one way for every file Clearway reads or writes (settings, input, scenes,
// vehicles, recordings, benchmark results), so that no input can crash it:
//   - every nlohmann::json exception is caught and reported with the file's name (and, for a syntax
//     error, its line and column): malformed text, a number beyond the range of a double (1e400), a
//     string that is not UTF-8;
//   - arrays and objects nested deeper than kMaxJsonDepth are refused while parsing, before they are
//     built, so nothing downstream (a value's description in an error, its destruction) recurses deeply;
//   - writing never throws: a string that is not valid UTF-8 (a path from the command line) is written
//     with U+FFFD in place of its bad bytes.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "clearway/platform/status.hpp"

namespace cw::platform {

// Clearway's files nest a few levels; no file it reads needs more.
inline constexpr int kMaxJsonDepth = 64;

// Parses `text`. Errc::bad_format, with a message naming `what` (a file name) and what was wrong:
//   "WHAT:LINE:COLUMN: not valid JSON (nlohmann's message)" for a syntax error,
//   "WHAT: not valid JSON: a number beyond the range of a double (...)" for one like 1e400,
//   "WHAT: not valid JSON: arrays and objects nested deeper than 64 levels".
Status parse_json(std::string_view text, std::string_view what, nlohmann::json& out,
                  int max_depth = kMaxJsonDepth);

// Reads the file at `path` and parses it; errors name the file (Errc::bad_file, "PATH: " and `cannot_read`
// when it cannot be read, so that a loader can say what the file was meant to be).
Status read_json_file(const std::string& path, nlohmann::json& out,
                      std::string_view cannot_read = "cannot read it", int max_depth = kMaxJsonDepth);

// nlohmann's dump (indent < 0: one line), but with invalid UTF-8 replaced instead of thrown.
std::string dump_json(const nlohmann::json& j, int indent = -1);

}  // namespace cw::platform
