#include "clearway/input/recording.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string_view>

#include <nlohmann/json.hpp>

#include "clearway/platform/json_text.hpp"
#include "clearway/platform/user_files.hpp"

namespace cw::input {

namespace {

using nlohmann::json;

constexpr const char* kFormatName = "clearway-input-log";
constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull;
constexpr std::uint64_t kFnvPrime = 0x100000001b3ull;

std::uint64_t fnv1a(std::uint64_t h, std::string_view bytes) {
  for (unsigned char c : bytes) h = (h ^ c) * kFnvPrime;
  return h;
}

std::string header_line(const RecordingHeader& h) {
  json settings = json::object();
  for (const auto& [k, v] : h.settings) settings[k] = v;
  json j = {{"format", kFormatName}, {"version", kRecordingFormatVersion},
            {"program", h.program},  {"scene", h.scene},
            {"vehicle", h.vehicle},  {"seed", h.seed},
            {"step_hz", h.step_hz},  {"settings", settings}};
  if (!h.build.empty()) j["build"] = h.build;
  return platform::dump_json(j) + "\n";
}

// Longest step line: 10 digits + 4 floats of at most 15 chars + gear + 8 hex + separators < 128.
constexpr std::size_t kLineMax = 128;

char* put_float(char* p, char* end, float v) {
  return std::to_chars(p, end, v).ptr;
}

std::size_t format_step(char* buf, std::uint32_t step, const DriverInput& in) {
  char* end = buf + kLineMax;
  char* p = std::to_chars(buf, end, step).ptr;
  for (float v : {in.steer, in.throttle, in.brake, in.clutch}) {
    *p++ = ' ';
    p = put_float(p, end, v);
  }
  *p++ = ' ';
  if (in.gear_select == kNoGearSelect)
    *p++ = '-';
  else
    p = std::to_chars(p, end, static_cast<int>(in.gear_select)).ptr;
  *p++ = ' ';
  p = std::to_chars(p, end, pack_flags(in), 16).ptr;
  *p++ = '\n';
  return static_cast<std::size_t>(p - buf);
}

std::size_t format_hash(char* buf, std::uint32_t step, std::uint64_t hash) {
  const int n = std::snprintf(buf, kLineMax, "h %u %016llx\n", step, static_cast<unsigned long long>(hash));
  return static_cast<std::size_t>(n);
}

std::string end_line(std::uint32_t steps, std::uint64_t checksum) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "end %u %016llx\n", steps, static_cast<unsigned long long>(checksum));
  return buf;
}

// ---- reading ----

struct Reader {
  const std::string& file;
  std::string error;

  bool fail(std::size_t line, const std::string& what) {
    error = file;
    error.append(":").append(std::to_string(line)).append(": ").append(what);
    return false;
  }
};

std::string shown(std::string_view s) {
  std::string out = "\"";
  out.append(s.substr(0, 40));
  if (s.size() > 40) out.append("...");
  out.append("\"");
  return out;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && line[i] == ' ') ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

template <class T>
bool parse_number(std::string_view s, T& out, int base = 10) {
  const char* end = s.data() + s.size();
  std::from_chars_result r;
  if constexpr (std::is_floating_point_v<T>)
    r = std::from_chars(s.data(), end, out);
  else
    r = std::from_chars(s.data(), end, out, base);
  return r.ec == std::errc() && r.ptr == end;
}

bool read_header(Reader& rd, std::string_view line, const RecordingReadOptions& opt, RecordingHeader& h,
                 bool& other_build) {
  json j;
  if (Status st = platform::parse_json(line, "the header", j); !st)
    return rd.fail(1, "expected a JSON header line (" + st.message() + "), got " + shown(line));
  if (!j.is_object()) return rd.fail(1, "expected a JSON object as the header, got " + shown(line));
  const auto str = [&](const char* key, std::string& out) {
    auto it = j.find(key);
    if (it == j.end() || !it->is_string())
      return rd.fail(1, std::string("header field \"") + key + "\": expected a string");
    out = it->get<std::string>();
    return true;
  };
  std::string format;
  if (!str("format", format)) return false;
  if (format != kFormatName)
    return rd.fail(1, std::string("expected format \"") + kFormatName + "\", got " + shown(format) +
                          ": not a Clearway input recording");
  auto version = j.find("version");
  if (version == j.end() || !version->is_number_integer())
    return rd.fail(1, "header field \"version\": expected an integer");
  if (version->get<long long>() != kRecordingFormatVersion)
    return rd.fail(1, "recorded with format version " + std::to_string(version->get<long long>()) +
                          "; this build reads version " + std::to_string(kRecordingFormatVersion));
  if (!str("program", h.program) || !str("scene", h.scene) || !str("vehicle", h.vehicle)) return false;
  if (!opt.expected_program.empty() && h.program != opt.expected_program)
    return rd.fail(1, "recorded by clearway " + h.program + ", this is clearway " + opt.expected_program +
                          ": a replay is bit-exact only with the version that recorded it");
  h.build.clear();
  if (auto b = j.find("build"); b != j.end()) {
    if (!b->is_string()) return rd.fail(1, "header field \"build\": expected a string");
    h.build = b->get<std::string>();
  }
  other_build = !opt.expected_build.empty() && h.build != opt.expected_build;
  if (other_build)
    return rd.fail(1, "recorded by build " + (h.build.empty() ? std::string("(unnamed)") : h.build) +
                          ", this is build " + opt.expected_build +
                          ": a replay is bit-exact only with the build that recorded it");
  auto seed = j.find("seed");
  if (seed == j.end() || !seed->is_number_unsigned())
    return rd.fail(1, "header field \"seed\": expected an unsigned integer");
  h.seed = seed->get<std::uint64_t>();
  auto hz = j.find("step_hz");
  if (hz == j.end() || !hz->is_number_integer() || hz->get<long long>() < 1 || hz->get<long long>() > 100000)
    return rd.fail(1, "header field \"step_hz\": expected an integer in [1, 100000]");
  h.step_hz = hz->get<int>();
  h.settings.clear();
  if (auto s = j.find("settings"); s != j.end()) {
    if (!s->is_object()) return rd.fail(1, "header field \"settings\": expected an object of strings");
    for (auto it = s->begin(); it != s->end(); ++it) {
      if (!it->is_string())
        return rd.fail(1, "header field \"settings/" + it.key() + "\": expected a string");
      h.settings[it.key()] = it->get<std::string>();
    }
  }
  return true;
}

bool read_step(Reader& rd, std::size_t line_no, std::string_view line, std::uint32_t expected_step,
               DriverInput& in) {
  const auto f = split(line);
  if (f.size() != 7)
    return rd.fail(
        line_no, "expected a step line \"<step> <steer> <throttle> <brake> <clutch> <gear> <flags>\", got " +
                     shown(line));
  std::uint32_t step = 0;
  if (!parse_number(f[0], step)) return rd.fail(line_no, "expected a step number, got " + shown(f[0]));
  if (step != expected_step)
    return rd.fail(line_no,
                   "expected step " + std::to_string(expected_step) + ", got " + std::to_string(step));
  float v[4];
  const char* names[4] = {"steer", "throttle", "brake", "clutch"};
  for (int i = 0; i < 4; ++i) {
    const float lo = i == 0 ? -1.0f : 0.0f;
    if (!parse_number(f[static_cast<std::size_t>(i) + 1], v[i]) || !(v[i] >= lo && v[i] <= 1.0f))
      return rd.fail(line_no, std::string(names[i]) + ": expected a number in [" + (i == 0 ? "-1" : "0") +
                                  ", 1], got " + shown(f[static_cast<std::size_t>(i) + 1]));
  }
  in = DriverInput{};
  in.steer = v[0];
  in.throttle = v[1];
  in.brake = v[2];
  in.clutch = v[3];
  if (f[5] == "-") {
    in.gear_select = kNoGearSelect;
  } else {
    int gear = 0;
    if (!parse_number(f[5], gear) || gear < -1 || gear > 7)
      return rd.fail(line_no, "gear: expected -1..7 or -, got " + shown(f[5]));
    in.gear_select = static_cast<std::int8_t>(gear);
  }
  std::uint32_t flags = 0;
  if (!parse_number(f[6], flags, 16) || (flags & ~static_cast<std::uint32_t>(kFlagAll)) != 0)
    return rd.fail(line_no, "flags: expected a hex mask of at most 7f, got " + shown(f[6]));
  unpack_flags(flags, in);
  return true;
}

}  // namespace

// ---- writer ----

RecordingWriter::~RecordingWriter() = default;

Status RecordingWriter::open(const std::string& path, const RecordingHeader& header) {
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) return {Errc::bad_file, path + ": cannot be created for writing"};
  path_ = path;
  steps_ = 0;
  checksum_ = kFnvOffset;
  const std::string h = header_line(header);
  out_.write(h.data(), static_cast<std::streamsize>(h.size()));
  return out_ ? Status::ok() : Status(Errc::bad_file, path + ": write failed");
}

void RecordingWriter::write_line(const char* data, std::size_t size) {
  checksum_ = fnv1a(checksum_, std::string_view(data, size));
  out_.write(data, static_cast<std::streamsize>(size));
}

void RecordingWriter::append(const DriverInput& input) {
  if (!out_.is_open()) return;
  char buf[kLineMax];
  write_line(buf, format_step(buf, steps_, input));
  ++steps_;
}

void RecordingWriter::append_state_hash(std::uint64_t hash) {
  if (!out_.is_open() || steps_ == 0) return;
  char buf[kLineMax];
  write_line(buf, format_hash(buf, steps_ - 1, hash));
  out_.flush();  // a crash after this loses only the steps since this hash
}

Status RecordingWriter::close() {
  if (!out_.is_open()) return Status::ok();
  const std::string e = end_line(steps_, checksum_);
  out_.write(e.data(), static_cast<std::streamsize>(e.size()));
  out_.close();
  return out_ ? Status::ok() : Status(Errc::bad_file, path_ + ": write failed");
}

// ---- reader ----

std::string recording_to_text(const Recording& r) {
  std::string out = header_line(r.header);
  std::uint64_t sum = kFnvOffset;
  char buf[kLineMax];
  std::size_t next_hash = 0;
  for (std::uint32_t i = 0; i < r.steps.size(); ++i) {
    std::size_t n = format_step(buf, i, r.steps[i]);
    sum = fnv1a(sum, std::string_view(buf, n));
    out.append(buf, n);
    for (; next_hash < r.hashes.size() && r.hashes[next_hash].step == i; ++next_hash) {
      n = format_hash(buf, i, r.hashes[next_hash].hash);
      sum = fnv1a(sum, std::string_view(buf, n));
      out.append(buf, n);
    }
  }
  out += end_line(static_cast<std::uint32_t>(r.steps.size()), sum);
  return out;
}

RecordingRead parse_recording(const std::string& text, const std::string& file_name,
                              const RecordingReadOptions& options) {
  RecordingRead result;
  Reader rd{file_name, {}};
  Recording& rec = result.recording;
  std::uint64_t sum = kFnvOffset;
  std::size_t pos = 0, line_no = 0;
  bool ended = false;
  std::string cut;  // how the file was cut short, when it was
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    ++line_no;
    if (nl == std::string::npos) {
      cut = "the file ends in the middle of line " + std::to_string(line_no) + " (byte " +
            std::to_string(text.size()) + ")";
      rd.fail(line_no, "truncated: the file ends in the middle of a line (byte " +
                           std::to_string(text.size()) + "); the recording was cut short");
      break;
    }
    const std::string_view raw(text.data() + pos, nl + 1 - pos);
    std::string_view line = raw.substr(0, raw.size() - 1);
    pos = nl + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (ended) {
      rd.fail(line_no, "expected nothing after the end line, got " + shown(line));
      break;
    }
    if (line_no == 1) {
      if (!read_header(rd, line, options, rec.header, result.other_build)) break;
      continue;
    }
    if (line.starts_with("end")) {
      const auto f = split(line);
      std::uint32_t count = 0;
      std::uint64_t expected = 0;
      if (f.size() != 3 || f[0] != "end" || !parse_number(f[1], count) || !parse_number(f[2], expected, 16)) {
        rd.fail(line_no, "expected \"end <steps> <checksum>\", got " + shown(line));
        break;
      }
      if (count != rec.steps.size()) {
        rd.fail(line_no, "end line counts " + std::to_string(count) + " steps, the file has " +
                             std::to_string(rec.steps.size()));
        break;
      }
      if (expected != sum) {
        rd.fail(line_no, "checksum mismatch: the step lines were altered or corrupted");
        break;
      }
      ended = true;
      continue;
    }
    sum = fnv1a(sum, raw);
    if (line.starts_with("h ")) {
      const auto f = split(line);
      StateHashMark mark;
      if (f.size() != 3 || !parse_number(f[1], mark.step) || !parse_number(f[2], mark.hash, 16)) {
        rd.fail(line_no, "expected \"h <step> <hash>\", got " + shown(line));
        break;
      }
      if (rec.steps.empty() || mark.step != rec.steps.size() - 1) {
        rd.fail(line_no, "state hash: expected it after step " +
                             (rec.steps.empty() ? std::string("0") : std::to_string(rec.steps.size() - 1)) +
                             ", got step " + std::to_string(mark.step));
        break;
      }
      rec.hashes.push_back(mark);
      continue;
    }
    DriverInput in;
    if (!read_step(rd, line_no, line, static_cast<std::uint32_t>(rec.steps.size()), in)) break;
    rec.steps.push_back(in);
  }
  if (rd.error.empty() && line_no == 0) rd.fail(1, "expected a JSON header line, got an empty file");
  if (rd.error.empty() && !ended) {
    cut = "it has no end line after step " + std::to_string(rec.steps.size()) + " (byte " +
          std::to_string(text.size()) + ")";
    rd.fail(line_no + 1, "truncated: expected \"end <steps> <checksum>\" after " +
                             std::to_string(rec.steps.size()) + " steps (byte " +
                             std::to_string(text.size()) + "); the recording was cut short");
  }
  // A drive cut short (a crash, a killed process) keeps what its last state hash vouches for: the writer
  // flushes at every hash, so that is at most a second from the end. Without a hash nothing can be checked.
  if (!cut.empty() && !rec.hashes.empty() && line_no > 1) {
    const std::uint32_t last = rec.hashes.back().step;
    rec.steps.resize(last + 1);
    result.truncated = file_name + ": cut short (" + cut + "); replaying its first " +
                       std::to_string(last + 1) + " steps, up to its last state hash";
    rd.error.clear();
  }
  if (!rd.error.empty()) result.status = Status(Errc::bad_format, std::move(rd.error));
  if (!result.ok()) result.recording = Recording{};
  return result;
}

RecordingRead read_recording(const std::string& path, const RecordingReadOptions& options) {
  std::string text;
  if (read_text_file(path, text) != FileRead::ok) {
    RecordingRead r;
    r.status = Status(Errc::bad_file, path + ": cannot be opened for reading");
    return r;
  }
  return parse_recording(text, path, options);
}

}  // namespace cw::input
