// The record/replay log: a header and one DriverInput per simulation step, so that a replay feeds the
// simulation exactly what the recorded drive did and reproduces it bit for bit.
//
// Format (text, UTF-8, '\n' line ends; version 1):
//   line 1   a JSON object, the header:
//            {"format":"clearway-input-log","version":1,"program":"0.1.0","build":"3cae031f0a2b",
//             "scene":"highway",
//             "vehicle":"sedan","seed":42,"step_hz":120,"settings":{"algorithm":"chc"}}
//            "settings" (string → string) holds whatever else the drive depends on; it may be empty.
//   steps    "<step> <steer> <throttle> <brake> <clutch> <gear> <flags>", one per simulation step, steps
//            numbered from 0 without gaps. Floats are written in the shortest form that reads back to the
//            same float (std::to_chars), so the round trip is exact. gear is -1..7 or "-" (kNoGearSelect);
//            flags is the DriverInputFlag mask in hex.
//   hashes   "h <step> <hash>", optional, between step lines: the simulation's state hash (16 hex digits)
//            after that step, e.g. once a second, for `clearway replay` to compare against.
//   last     "end <steps> <checksum>": the step count and the FNV-1a 64-bit hash (16 hex digits) of every
//            step and hash line above it, newline included. A file without it was cut short: it is read
//            up to its last state hash (RecordingRead::truncated says so), or refused if it has none.
// The reader refuses, with "FILE:LINE: expected ..., got ...": another format or version, a header field
// missing or of the wrong type, a program version other than the one asked for, a step out of order or
// out of range, a bad checksum, anything after the end line, and a truncated file.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "clearway/input/driver_input.hpp"
#include "clearway/platform/status.hpp"

namespace cw::input {

inline constexpr int kRecordingFormatVersion = 1;

struct RecordingHeader {
  std::string program;  // the program version string that recorded it, e.g. "0.1.0"
  std::string build;    // the build that recorded it (the git commit, and a hash of changes on top); may be ""
  std::string scene;
  std::string vehicle;
  std::uint64_t seed = 0;
  int step_hz = 120;  // fixed-step rate of the simulation, Hz
  std::map<std::string, std::string> settings;

  friend bool operator==(const RecordingHeader&, const RecordingHeader&) = default;
};

struct StateHashMark {
  std::uint32_t step = 0;  // the hash was taken after this step
  std::uint64_t hash = 0;
  friend bool operator==(const StateHashMark&, const StateHashMark&) = default;
};

struct Recording {
  RecordingHeader header;
  std::vector<DriverInput> steps;
  std::vector<StateHashMark> hashes;
};

// Streams a recording to disk: open, one append() per simulation step, close(). Per-step appends do not
// allocate. The file is flushed at every state hash, so a writer destroyed without close() (a crash) leaves
// a file the reader replays up to its last hash and reports as truncated.
class RecordingWriter {
 public:
  RecordingWriter() = default;
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // A failure (bad_file) names the file.
  Status open(const std::string& path, const RecordingHeader& header);
  void append(const DriverInput& input);
  void append_state_hash(std::uint64_t hash);  // after the last appended step
  Status close();                              // writes the end line; a failure names the file
  bool is_open() const { return out_.is_open(); }
  std::uint32_t steps() const { return steps_; }

 private:
  void write_line(const char* data, std::size_t size);
  std::ofstream out_;
  std::string path_;
  std::uint32_t steps_ = 0;
  std::uint64_t checksum_ = 0;
};

struct RecordingReadOptions {
  std::string expected_program;  // if not empty, a recording from another program version is refused
  std::string expected_build;    // if not empty, a recording from another build (or none named) is refused
};

struct RecordingRead {
  Recording recording;
  Status status;  // ok, or why the file was refused: bad_file (cannot be read) or bad_format, naming the line
  // Not empty when the file was cut short (no end line, or a last line without its newline) after at
  // least one state hash: the recording then holds the steps up to that hash, and this says so.
  std::string truncated;
  bool other_build = false;  // refused because another build (expected_build) recorded it
  bool ok() const { return static_cast<bool>(status); }
};

RecordingRead read_recording(const std::string& path, const RecordingReadOptions& options = {});
RecordingRead parse_recording(const std::string& text, const std::string& file_name,
                              const RecordingReadOptions& options = {});
// The whole recording as text, exactly as RecordingWriter writes it.
std::string recording_to_text(const Recording& recording);

}  // namespace cw::input
