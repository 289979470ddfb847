// The record/replay log: exact round trip, header validation, truncation and corruption, with errors that
// name the file, the line and what was expected.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "clearway/input/recording.hpp"
#include "status_check.hpp"

using namespace cw::input;

namespace {

RecordingHeader header() {
  RecordingHeader h;
  h.program = "0.1.0";
  h.scene = "hills";
  h.vehicle = "sedan";
  h.seed = 18446744073709551557ull;  // the largest 64-bit prime: seeds use all 64 bits
  h.step_hz = 120;
  h.settings = {{"algorithm", "chc"}, {"traffic_density", "0.5"}};
  return h;
}

Recording sample(int steps) {
  Recording r;
  r.header = header();
  for (int i = 0; i < steps; ++i) {
    DriverInput in;
    in.steer = std::sin(static_cast<float>(i) * 0.37f);  // values with long decimal expansions
    in.throttle = static_cast<float>(i % 7) / 7.0f;
    in.brake = i % 11 == 0 ? 1.0f : 0.0f;
    in.clutch = 1.0f / 3.0f;
    in.gear_select = static_cast<std::int8_t>(i % 3 == 0 ? kNoGearSelect : (i % 9) - 1);
    in.gear_up = i % 5 == 0;
    in.reset = i == 3;
    in.handbrake = i % 2 == 1;
    in.camera_prev = i == 4;
    r.steps.push_back(in);
  }
  return r;
}

std::string replace_line(std::string text, int line_index, const std::string& with) {
  std::size_t start = 0;
  for (int i = 0; i < line_index; ++i) start = text.find('\n', start) + 1;
  const std::size_t end = text.find('\n', start);
  return text.replace(start, end - start, with);
}

}  // namespace

TEST(Recording, Text_round_trip_is_bit_exact) {
  Recording r = sample(500);
  r.hashes = {{119, 0x0123456789abcdefull}, {239, 0xfedcba9876543210ull}};
  const std::string text = recording_to_text(r);
  const RecordingRead back = parse_recording(text, "drive.cwrec");
  ASSERT_TRUE(back.ok()) << back.status.message();
  EXPECT_EQ(back.recording.header, r.header);
  ASSERT_EQ(back.recording.steps.size(), r.steps.size());
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    EXPECT_EQ(back.recording.steps[i], r.steps[i]) << "step " << i;
    EXPECT_EQ(std::memcmp(&back.recording.steps[i].steer, &r.steps[i].steer, sizeof(float)), 0);
  }
  EXPECT_EQ(back.recording.hashes, r.hashes);
}

TEST(Recording, Writer_and_reader_through_a_file) {
  const auto path = (std::filesystem::temp_directory_path() / "cw_recording_test.cwrec").string();
  const Recording r = sample(50);
  RecordingWriter w;
  ASSERT_TRUE(cw::test::succeeded(w.open(path, r.header)));
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    w.append(r.steps[i]);
    if (i == 19) w.append_state_hash(0xabcdull);
  }
  EXPECT_EQ(w.steps(), 50u);
  ASSERT_TRUE(cw::test::succeeded(w.close()));
  const RecordingRead back = read_recording(path, {"0.1.0", ""});
  ASSERT_TRUE(back.ok()) << back.status.message();
  EXPECT_EQ(back.recording.steps, r.steps);
  ASSERT_EQ(back.recording.hashes.size(), 1u);
  EXPECT_EQ(back.recording.hashes[0].step, 19u);
  // The writer's file is byte-identical to recording_to_text.
  Recording with_hash = r;
  with_hash.hashes = {{19, 0xabcdull}};
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, recording_to_text(with_hash));
  std::filesystem::remove(path);
}

TEST(Recording, Header_line_is_documented_json) {
  const std::string text = recording_to_text(sample(1));
  EXPECT_EQ(text.substr(0, text.find('\n')),
            R"({"format":"clearway-input-log","program":"0.1.0","scene":"hills","seed":18446744073709551557,)"
            R"("settings":{"algorithm":"chc","traffic_density":"0.5"},"step_hz":120,"vehicle":"sedan",)"
            R"("version":1})");
}

TEST(Recording, Another_program_version_is_refused) {
  const RecordingRead r = parse_recording(recording_to_text(sample(3)), "old.cwrec", {"0.2.0", ""});
  EXPECT_EQ(r.status.message(),
            "old.cwrec:1: recorded by clearway 0.1.0, this is clearway 0.2.0: a replay is bit-exact "
            "only with the version that recorded it");
  EXPECT_TRUE(r.recording.steps.empty());
}

TEST(Recording, Bad_headers_are_refused_with_the_field_named) {
  const std::string good = recording_to_text(sample(2));
  EXPECT_EQ(
      parse_recording(replace_line(good, 0, R"({"format":"something-else","version":1})"), "a")
          .status.message(),
      "a:1: expected format \"clearway-input-log\", got \"something-else\": not a Clearway input recording");
  EXPECT_EQ(parse_recording(replace_line(good, 0, R"({"format":"clearway-input-log","version":2})"), "a")
                .status.message(),
            "a:1: recorded with format version 2; this build reads version 1");
  EXPECT_EQ(parse_recording(replace_line(good, 0,
                                         R"({"format":"clearway-input-log","version":1,"program":"0.1.0",)"
                                         R"("scene":"s","vehicle":"v","seed":-4,"step_hz":120})"),
                            "a")
                .status.message(),
            "a:1: header field \"seed\": expected an unsigned integer");
  EXPECT_EQ(parse_recording(replace_line(good, 0,
                                         R"({"format":"clearway-input-log","version":1,"program":"0.1.0",)"
                                         R"("vehicle":"v","seed":4,"step_hz":120})"),
                            "a")
                .status.message(),
            "a:1: header field \"scene\": expected a string");
  EXPECT_NE(parse_recording("PK\x03\x04 binary junk\n", "z.zip")
                .status.message()
                .find("z.zip:1: expected a JSON header line"),
            std::string::npos);
  EXPECT_EQ(parse_recording("", "empty").status.message(),
            "empty:1: expected a JSON header line, got an empty file");
}

TEST(Recording, Truncated_file_is_reported) {
  const std::string text = recording_to_text(sample(10));
  // Cut after the 6th step line: complete lines, but no end line.
  std::size_t cut = 0;
  for (int i = 0; i < 7; ++i) cut = text.find('\n', cut) + 1;
  const RecordingRead r = parse_recording(text.substr(0, cut), "cut.cwrec");
  EXPECT_EQ(r.status.message(),
            "cut.cwrec:8: truncated: expected \"end <steps> <checksum>\" after 6 steps (byte " +
                std::to_string(cut) + "); the recording was cut short");
  // Cut in the middle of a line.
  const RecordingRead mid = parse_recording(text.substr(0, cut + 5), "cut.cwrec");
  EXPECT_EQ(mid.status.message(), "cut.cwrec:8: truncated: the file ends in the middle of a line (byte " +
                                      std::to_string(cut + 5) + "); the recording was cut short");
}

TEST(Recording, Corrupt_step_lines_are_refused_with_line_and_expectation) {
  const std::string good = recording_to_text(sample(5));
  EXPECT_EQ(parse_recording(replace_line(good, 3, "2 0.5 1.5 0 0 - 0"), "c").status.message(),
            "c:4: throttle: expected a number in [0, 1], got \"1.5\"");
  EXPECT_EQ(parse_recording(replace_line(good, 3, "7 0 0 0 0 - 0"), "c").status.message(),
            "c:4: expected step 2, got 7");
  EXPECT_EQ(parse_recording(replace_line(good, 2, "1 nan 0 0 0 - 0"), "c").status.message(),
            "c:3: steer: expected a number in [-1, 1], got \"nan\"");
  EXPECT_EQ(parse_recording(replace_line(good, 2, "1 0 0 0 0 9 0"), "c").status.message(),
            "c:3: gear: expected -1..7 or -, got \"9\"");
  EXPECT_EQ(parse_recording(replace_line(good, 2, "1 0 0 0 0 - 80"), "c").status.message(),
            "c:3: flags: expected a hex mask of at most 7f, got \"80\"");
  EXPECT_NE(
      parse_recording(replace_line(good, 2, "1 0 0"), "c").status.message().find("c:3: expected a step line"),
      std::string::npos);
}

TEST(Recording, Checksum_catches_a_plausible_edit) {
  const std::string good = recording_to_text(sample(5));
  // A valid-looking step line with a different steer: only the checksum can tell.
  const RecordingRead r = parse_recording(replace_line(good, 2, "1 0.25 0.14285715 0 0.33333334 0 5"), "e");
  EXPECT_EQ(r.status.message(), "e:7: checksum mismatch: the step lines were altered or corrupted");
}

TEST(Recording, Step_count_mismatch_and_trailing_data_are_refused) {
  std::string good = recording_to_text(sample(3));
  EXPECT_EQ(parse_recording(good + "1 0 0 0 0 - 0\n", "t").status.message(),
            "t:6: expected nothing after the end line, got \"1 0 0 0 0 - 0\"");
  // Drop the last step line: the end line no longer matches.
  const std::size_t a = good.find('\n', good.find('\n', good.find('\n') + 1) + 1) + 1;
  const std::size_t b = good.find('\n', a) + 1;
  EXPECT_EQ(parse_recording(good.substr(0, a) + good.substr(b), "t").status.message(),
            "t:4: end line counts 3 steps, the file has 2");
}

TEST(Recording, Missing_file_is_named) {
  EXPECT_EQ(read_recording("/nonexistent/drive.cwrec").status.message(),
            "/nonexistent/drive.cwrec: cannot be opened for reading");
}

// A drive cut short by a crash: the writer flushes at every state hash, so what is on disk after the
// process dies holds every step up to the last hash. It replays up to that hash, and says so; without any
// hash it is refused as before (Truncated_file_is_reported).
TEST(Recording, a_drive_cut_short_after_a_state_hash_reads_up_to_that_hash) {
  const std::string path = (std::filesystem::temp_directory_path() / "cw_recording_crash.cwrec").string();
  {
    auto w = std::make_unique<RecordingWriter>();
    ASSERT_TRUE(cw::test::succeeded(w->open(path, header())));
    const Recording r = sample(25);
    for (int i = 0; i < 25; ++i) {
      w->append(r.steps[static_cast<std::size_t>(i)]);
      if (i == 9 || i == 19) w->append_state_hash(0x1234u + static_cast<unsigned>(i));
    }
    // What a crash here leaves: the file as it is while the writer still holds steps 20–24 unflushed.
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string on_disk = ss.str();
    const RecordingRead cut = parse_recording(on_disk, "crash.cwrec");
    ASSERT_TRUE(cut.ok()) << cut.status.message();
    EXPECT_EQ(cut.recording.steps.size(), 20u);
    ASSERT_EQ(cut.recording.hashes.size(), 2u);
    EXPECT_EQ(cut.recording.hashes[1].step, 19u);
    for (int i = 0; i < 20; ++i) EXPECT_EQ(cut.recording.steps[static_cast<std::size_t>(i)], r.steps[static_cast<std::size_t>(i)]);
    EXPECT_NE(cut.truncated.find("crash.cwrec: cut short"), std::string::npos) << cut.truncated;
    EXPECT_NE(cut.truncated.find("replaying its first 20 steps, up to its last state hash"), std::string::npos)
        << cut.truncated;
    // Cut in the middle of the line after the second hash: the same 20 steps.
    const RecordingRead mid = parse_recording(on_disk + "20 0.5 0", "crash.cwrec");
    ASSERT_TRUE(mid.ok()) << mid.status.message();
    EXPECT_EQ(mid.recording.steps.size(), 20u);
    EXPECT_NE(mid.truncated.find("in the middle of line"), std::string::npos) << mid.truncated;
  }
  // The writer destroyed without close() (an exception unwinding past it): its buffer reaches the file,
  // its end line does not; still read up to the last hash.
  const RecordingRead after = read_recording(path);
  ASSERT_TRUE(after.ok()) << after.status.message();
  EXPECT_EQ(after.recording.steps.size(), 20u);
  EXPECT_NE(after.truncated.find("no end line after step 25"), std::string::npos) << after.truncated;
  std::filesystem::remove(path);
}

TEST(Recording, another_build_is_refused_by_name_when_a_build_is_expected) {
  Recording r = sample(3);
  r.header.build = "aaaaaaaaaaaa";
  RecordingReadOptions o;
  o.expected_build = "bbbbbbbbbbbb+01234567";
  EXPECT_EQ(parse_recording(recording_to_text(r), "a.cwrec", o).status.message(),
            "a.cwrec:1: recorded by build aaaaaaaaaaaa, this is build bbbbbbbbbbbb+01234567: a replay is "
            "bit-exact only with the build that recorded it");
  r.header.build.clear();  // a recording from before builds were named
  EXPECT_NE(parse_recording(recording_to_text(r), "a.cwrec", o)
                .status.message()
                .find("recorded by build (unnamed)"),
            std::string::npos);
  r.header.build = o.expected_build;
  const RecordingRead same = parse_recording(recording_to_text(r), "a.cwrec", o);
  ASSERT_TRUE(same.ok()) << same.status.message();
  EXPECT_EQ(same.recording.header.build, o.expected_build);
}
