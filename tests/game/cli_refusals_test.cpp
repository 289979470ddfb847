// The game's command line refuses what would check or write nothing, with a clear message and a
// non-zero exit: a recording with no step or no state hash to replay, no frames, a screenshot past the
// last frame. The program is run as a user runs it, without a shell (platform::run_process).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "clearway/input/recording.hpp"
#include "clearway/platform/process.hpp"
#include "clearway/game/replay.hpp"
#include "status_check.hpp"

namespace fs = std::filesystem;
using cw::platform::run_process;

namespace {

struct Outcome {
  int exit_code = -1;
  std::string err;
};

Outcome clearway(std::vector<std::string> args) {
  // One error file per test and process: ctest runs this binary's tests side by side, and a shared file
  // let one test read the other's (or an emptied) stderr.
  const fs::path log = fs::temp_directory_path() /
                       ("cw_cli_refusals_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                        "_" + std::to_string(::getpid()) + ".err");
  args.insert(args.begin(), CW_CLEARWAY_EXE);
  const auto r = run_process(args, {}, log.string());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {r.started ? r.exit_code : -1, text.str()};
}

}  // namespace

TEST(CliRefusals, a_recording_with_no_steps_or_no_state_hash_is_refused) {
  const fs::path dir = fs::temp_directory_path() / "cw_cli_refusals";
  fs::create_directories(dir);
  cw::input::RecordingHeader h;
  h.program = cw::game::program_version();
  h.build = cw::game::build_id();
  h.scene = "highway";
  h.vehicle = "sedan";
  // No steps at all.
  {
    cw::input::RecordingWriter w;
    ASSERT_TRUE(cw::test::succeeded(w.open((dir / "empty.cwrec").string(), h)));
    ASSERT_TRUE(cw::test::succeeded(w.close()));
  }
  // 30 steps, less than the second after which the first state hash is taken.
  {
    cw::input::RecordingWriter w;
    ASSERT_TRUE(cw::test::succeeded(w.open((dir / "short.cwrec").string(), h)));
    for (int k = 0; k < 30; ++k) w.append(cw::input::DriverInput{});
    ASSERT_TRUE(cw::test::succeeded(w.close()));
  }
  for (const char* name : {"empty.cwrec", "short.cwrec"}) {
    const Outcome r = clearway({"replay", (dir / name).string(), "--headless"});
    EXPECT_EQ(r.exit_code, 1) << name << ": " << r.err;
    EXPECT_NE(r.err.find("nothing to check"), std::string::npos) << name << ": " << r.err;
  }
}

TEST(CliRefusals, no_frames_or_a_screenshot_past_the_last_frame_is_an_error) {
  Outcome r = clearway({"demo", "--headless", "--frames", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--frames: expected a whole number from 1 to 10000000, got '0'"), std::string::npos) << r.err;
  r = clearway({"demo", "--headless", "--frames", "10", "--screenshot-at", "10"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--screenshot-at: frame 10 is past the last frame (9)"), std::string::npos) << r.err;
  r = clearway({"demo", "--headless", "--screenshot-at", "500"});  // the headless default is 120 frames
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("past the last frame (119)"), std::string::npos) << r.err;
}

TEST(CliRefusals, the_traffic_benchmarks_thread_count_is_checked) {
  for (const char* bad : {"257", "-1", "two"}) {
    const Outcome r = clearway({"bench", "traffic", "--threads", bad});
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find(std::string("--threads: expected a whole number from 0 to 256, got '") + bad + "'"),
              std::string::npos)
        << r.err;
  }
}

// The SUMO options: a bad source or address, options that need SUMO without it, an order past the
// number of drivers, and a recording (SUMO's state is another program's) are usage errors; a server
// that is not there is an error that names the address.
TEST(CliRefusals, sumo_options_are_checked) {
  struct Case {
    std::vector<std::string> args;
    const char* message;
  };
  const std::vector<Case> cases = {
      {{"demo", "--headless", "--traffic", "sumo:/x"},
       "--traffic: expected embedded, sumo, sumo://HOST:PORT or libsumo, got 'sumo:/x'"},
      {{"demo", "--headless", "--traffic", "sumo://host"}, "expected sumo://HOST:PORT with a port from 1 to 65535, got 'sumo://host'"},
      {{"demo", "--headless", "--traffic", "sumo://host:99999"}, "with a port from 1 to 65535"},
      {{"demo", "--headless", "--sumo-config", "a.xml"}, "--sumo-config: expected a .sumocfg file, got 'a.xml'"},
      {{"demo", "--headless", "--traffic", "embedded", "--sumo-config", "a.sumocfg"}, "is for --traffic sumo"},
      {{"demo", "--headless", "--num-clients", "2"}, "add --traffic sumo"},
      {{"demo", "--headless", "--traffic", "sumo", "--num-clients", "2", "--client-order", "3"},
       "--client-order 3: expected 1 to --num-clients (2)"},
      {{"demo", "--headless", "--traffic", "sumo", "--num-clients", "65"}, "--num-clients: expected a whole number from 1 to 64"},
      {{"demo", "--headless", "--traffic", "sumo", "--smoke"}, "needs a road scene, not --smoke"},
      {{"play", "--traffic", "sumo", "--record", "x.cwrec"}, "--record: records drives with the embedded traffic"},
      {{"play", "--traffic", "libsumo", "--record", "x.cwrec"}, "--record: records drives with the embedded traffic"},
      {{"demo", "--headless", "--traffic", "libsumo", "--num-clients", "2"}, "runs SUMO in this process, for one driver"},
      {{"demo", "--headless", "--traffic", "libsumo", "--smoke"}, "needs a road scene, not --smoke"},
  };
  for (const Case& c : cases) {
    const Outcome r = clearway(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args.back() << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
#if CW_WITH_SUMO
  // Port 1 on loopback: nothing listens there.
  const Outcome r = clearway({"demo", "--headless", "--frames", "5", "--traffic", "sumo://127.0.0.1:1"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("SUMO at 127.0.0.1:1"), std::string::npos) << r.err;
  const Outcome town = clearway({"demo", "--headless", "--frames", "5", "--scene", "town", "--traffic", "sumo"});
  EXPECT_EQ(town.exit_code, 1) << town.err;
  EXPECT_NE(town.err.find("names no SUMO configuration"), std::string::npos) << town.err;
#endif
}
