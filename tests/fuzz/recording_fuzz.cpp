// libFuzzer target: a recording file through the reader, and a successful read written back and read
// again, which must give the same recording.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_target.hpp"
#include "clearway/input/recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const cw::input::RecordingRead r = cw::input::parse_recording(text, "fuzz.cwrec");
  if (!r.ok()) return 0;
  const cw::input::RecordingRead back = cw::input::parse_recording(cw::input::recording_to_text(r.recording), "back");
  if (!back.ok() || !(back.recording.header == r.recording.header) || back.recording.steps != r.recording.steps)
    std::abort();  // the writer and the reader disagree
  return 0;
}
