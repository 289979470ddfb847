// platform::run_process: a program run with an argument vector, no shell. Arguments that a shell would
// split, expand or run reach the program verbatim; the working folder and the standard error file are
// where the caller says (a relative error file from the caller's folder); failures are reported.
#include "clearway/platform/process.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;
using cw::platform::run_process;

namespace {

fs::path fresh_dir(const char* name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(RunProcess, arguments_reach_the_program_verbatim_and_nothing_runs_in_a_shell) {
  const fs::path dir = fresh_dir("cw_process_args");
  const std::string hostile = "it's $(touch pwned) `touch pwned2`; touch pwned3";
  const auto r = run_process({"touch", hostile}, dir.string());
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(fs::exists(dir / hostile)) << "one file, named by the whole argument";
  for (const char* f : {"pwned", "pwned2", "pwned3"}) EXPECT_FALSE(fs::exists(dir / f)) << f;
}

TEST(RunProcess, the_error_file_is_taken_from_the_callers_folder_and_the_exit_status_reported) {
  const fs::path dir = fresh_dir("cw_process_err");
  fs::create_directories(dir / "logs");
  const fs::path old = fs::current_path();
  fs::current_path(dir);
  // ls of a missing file in a sub-folder: exit status 2, and its complaint in logs/err.log.
  fs::create_directories("work");
  const auto r = run_process({"ls", "no_such_file"}, "work", "logs/err.log");
  fs::current_path(old);
  EXPECT_TRUE(r.started) << r.error;
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.error.find("exited with status 2"), std::string::npos) << r.error;
  std::ifstream in(dir / "logs" / "err.log");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("no_such_file"), std::string::npos) << text.str();
}

TEST(RunProcess, a_missing_program_or_folder_is_reported_without_starting) {
  const auto missing = run_process({"clearway-no-such-program"});
  EXPECT_FALSE(missing.started);
  EXPECT_NE(missing.error.find("cannot run 'clearway-no-such-program'"), std::string::npos) << missing.error;
  const auto folder = run_process({"true"}, "/no/such/folder");
  EXPECT_FALSE(folder.started);
  EXPECT_NE(folder.error.find("/no/such/folder"), std::string::npos) << folder.error;
  EXPECT_FALSE(run_process({}).started);
}

// ChildProcess: started as run_process starts a program, running beside the caller until it ends or is
// stopped (SIGTERM, then SIGKILL), its output where the caller says, how it ended reported.
TEST(ChildProcess, runs_beside_the_caller_and_stops) {
  const fs::path dir = fresh_dir("cw_child_process");
  cw::platform::ChildProcess p;
  cw::Status st = p.start({"sh", "-c", "echo ready; exec sleep 30", "it's $(touch pwned)"}, dir.string(), {},
                          (dir / "out.txt").string());
  ASSERT_TRUE(st) << st.message();
  EXPECT_TRUE(p.running());
  // It runs beside the test: its line arrives while it is still running.
  for (int i = 0; i < 500 && fs::file_size(dir / "out.txt") == 0; ++i) usleep(10000);
  EXPECT_TRUE(p.running());
  p.stop();
  EXPECT_FALSE(p.running());
  EXPECT_NE(p.ended().find("killed by signal 15"), std::string::npos) << p.ended();
  std::ifstream out(dir / "out.txt");
  std::string line;
  std::getline(out, line);
  EXPECT_EQ(line, "ready");
  EXPECT_FALSE(fs::exists(dir / "pwned"));

  st = p.start({"sh", "-c", "exit 3"});
  ASSERT_TRUE(st) << st.message();
  for (int i = 0; i < 500 && p.running(); ++i) usleep(10000);
  EXPECT_FALSE(p.running());
  EXPECT_NE(p.ended().find("exited with status 3"), std::string::npos) << p.ended();

  st = p.start({"clearway-no-such-program"});
  EXPECT_FALSE(st);
  EXPECT_EQ(st.code(), cw::Errc::unavailable);
  EXPECT_NE(st.message().find("cannot run 'clearway-no-such-program'"), std::string::npos) << st.message();
}
